"""Fuzzing the run options (issue 15, item 11): the assembly's `run:` and `outputs:` blocks and the
command line's --t-end, --dt, --output-dt, --method, --rtol and --atol, drawn from extreme, wrong
and sane values, go through `gearnet run` in-process. Every case ends with exit 0 or 2, every line
on stderr is located (`file:line: key: message`, or `gearnet run: error|warning: --option: message`),
there is no traceback and no warning, no case over 10 s and none that takes 1 GB. Every run that
is accepted has settings in their physical ranges (gearnet.run_settings.RANGES), writes at least 2
samples within MAX_STEPS, and uses every value given (a value not used is a note on stderr).

Accepted runs are integrated for real when they are short (CHEAP_SAMPLES, CHEAP_STEPS); a longer
accepted run stops after its settings are checked, before the static solve (the `Accepted`
signal), so that the case count stays affordable. GEARNET_FUZZ_CASES sets the count (150 by
default; CI sets 500; 1000 took 44 s here, under load). Derandomized, no example database: a failure in CI
is the same here.
"""
from __future__ import annotations

import contextlib
import io
import math
import re
import tempfile
from pathlib import Path

import pytest

hypothesis = pytest.importorskip("hypothesis")
from fuzz_rules import bounded, check_rule, fuzz_cases, fuzz_settings  # noqa: E402
from hypothesis import event, given  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

import gearnet.cli.run as run_command  # noqa: E402
from gearnet.cli import main  # noqa: E402
from gearnet.input.units import to_si  # noqa: E402
from gearnet.run_settings import MAX_STEPS, METHODS, RANGES  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
BASE = ROOT / "assemblies" / "lin_parker_1999.yaml"  # 18 DOFs, no input speed: cheap to load and run
CASES = fuzz_cases(150)
CHEAP_SAMPLES, CHEAP_STEPS, CHEAP_T_END = 200, 2000, 5e-3  # an accepted run this small is integrated
LOCATED = re.compile(r"^([^:\s]+):\d+: (?:[^\s']|'[^']*')+: .+")  # file:line: key: message
OPTION = re.compile(r"^gearnet run: (?:error|warning): (?:--[a-z-]+|[^:\s]+:\d+: [\w.]+)[: ].+")

WILD_TIMES = ["100 s", "1e5 s", "1e6 s", "1e-9 s", "1e-12 s", "1e300 s", "0 s", "-1 s", "nan", "inf", "5 m", "fast", 0,
              -1, 1e-5, 1e300, True, None, [], {}]
WILD_TOLS = [1e-12, 1e-13, 1e-2, 0.5, 2, 0, -1e-6, 1e-320, "2 m", "nan", "1 s", True, None, [], "1e-6"]
SANE = {"t_end": ["1 ms", "2 ms", "5 ms", "0.1 s"], "dt": ["1e-5 s", "2e-5 s", "5e-6 s"],
        "output_dt": ["1e-4 s", "5e-4 s", "1e-5 s", "3e-5 s"], "rtol": [1e-5, 1e-8, "1e-6"], "atol": [1e-9, "1e-12 m"],
        "spectrum_skip": ["1 ms", "0 s"]}
METHOD_VALUES = [*METHODS, "euler", 3, True, None, ""]


def _value(key, wild):
    return st.one_of(st.sampled_from(SANE[key]), st.sampled_from(wild))


RUN_KEYS = {k: _value(k, WILD_TOLS if k in ("rtol", "atol") else WILD_TIMES) for k in SANE}
RUN_KEYS["method"] = st.sampled_from(METHOD_VALUES)
OPTION_WILD_TIMES = ["1", "1e5", "1e6", "1e300", "1e-12", "0", "-1", "nan", "inf", "fast", "5 m", "1e-4 s"]
OPTION_WILD_TOLS = ["1e-12", "1e-13", "0.01", "0.5", "2", "0", "-1", "1e-320", "2 m", "nan", "1 s", "1e-9 m"]
OPTION_SANE = {"--t-end": ["1e-3", "2 ms", "0.005"], "--dt": ["1e-5", "2e-5"], "--output-dt": ["1e-4", "5e-5", "2e-4"],
               "--rtol": ["1e-5", "1e-7"], "--atol": ["1e-10", "1e-12"]}
OPTIONS = {k: st.one_of(st.sampled_from(v), st.sampled_from(OPTION_WILD_TOLS if k in ("--rtol", "--atol")
                                                            else OPTION_WILD_TIMES)) for k, v in OPTION_SANE.items()}
OPTIONS["--method"] = st.sampled_from(list(METHODS))  # argparse refuses other names itself


class Accepted(BaseException):
    """The settings of an accepted run that is too long to integrate here: the case stops."""


def _yaml_value(v) -> str:
    import json
    return json.dumps(v) if not isinstance(v, str) else (v if v else "''")


def case_text(run, outputs) -> str:
    text = BASE.read_text(encoding="utf-8")
    if run is not None:
        text += "run:\n" + "".join(f"  {k}: {_yaml_value(v)}\n" for k, v in run.items())
    if outputs is not None:
        text += "outputs:\n" + "".join(f"  {k}: {_yaml_value(v)}\n" for k, v in outputs.items())
    return text


def check_settings(s, options):
    """An accepted run's settings are physical, and every option given is used."""
    assert s.method in METHODS
    for key in ("t_end", "output_dt", "dt", "rtol", "atol"):
        value = getattr(s, key)
        if value is None:
            continue
        lo, hi, _ = RANGES[key]
        assert math.isfinite(value) and (value > lo if lo == 0 else value >= lo) and value <= hi, (key, value)
    assert s.t_end >= s.output_dt * (1 - 1e-9), "fewer than 2 samples"
    assert s.t_end / s.output_dt <= MAX_STEPS
    entry = METHODS[s.method]
    assert (s.dt is None) is entry.adaptive
    if s.dt is not None:
        assert s.t_end / s.dt <= MAX_STEPS
    quantities = {"--t-end": ("t_end", "time"), "--dt": ("dt", "time"), "--output-dt": ("output_dt", "time"),
                  "--rtol": ("rtol", "dimensionless"), "--atol": ("atol", "length")}
    for option, value in options.items():
        if option == "--method":
            assert s.method == value
        else:
            key, quantity = quantities[option]
            assert getattr(s, key) == pytest.approx(to_si(value, quantity), rel=1e-12), f"{option} {value} not used"


def run_case(folder: Path, text, options):
    """(the Case, settings or None, whether it ran)."""
    target = folder / "a.yaml"
    target.write_text(text, encoding="utf-8")
    argv = ["run", str(target), "-o", str(folder / "a.npz"), "--quiet", "--no-check-step"]
    argv += [f"{k}={v}" for k, v in options.items()]
    seen = {}
    real = run_command._settings

    def settings_then_maybe_stop(args, m):
        s = real(args, m)
        seen["settings"] = s
        steps = s.t_end / s.dt if s.dt else 0
        if s.t_end / s.output_dt > CHEAP_SAMPLES or steps > CHEAP_STEPS or s.t_end > CHEAP_T_END:
            raise Accepted()
        return s

    err = io.StringIO()
    ran = False
    try:
        run_command._settings = settings_then_maybe_stop
        with bounded() as case, contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(err):
            try:
                case.code = main(argv)
                ran = "settings" in seen
            except Accepted:
                case.code = 0
    finally:
        run_command._settings = real
    case.err = err.getvalue()
    return case, seen.get("settings"), ran


@pytest.fixture(scope="module", autouse=True)
def warm_kernels():
    """Compile (or load) the kernels once, outside the timed cases: every method's (Radau's numerical
    Jacobian calls the right-hand side with strided columns, a signature of its own)."""
    with tempfile.TemporaryDirectory(prefix="gearnet-fuzz-") as tmp, contextlib.redirect_stdout(io.StringIO()):
        for method in METHODS:
            assert main(["run", str(BASE), "--t-end", "1 ms", "--method", method, "-o", f"{tmp}/w.npz", "--quiet",
                         "--no-check-step"]) == 0


RUN_BLOCK = st.one_of(st.none(), st.fixed_dictionaries({}, optional=RUN_KEYS))
OUTPUTS_BLOCK = st.one_of(st.none(), st.fixed_dictionaries({}, optional={
    "interval": _value("output_dt", WILD_TIMES),
    "channels": st.sampled_from([["*"], ["*.theta"], ["nothing.*"], "*", 3])}))
OPTION_SET = st.fixed_dictionaries({}, optional=OPTIONS)


@fuzz_settings(CASES)
@given(run=RUN_BLOCK, outputs=OUTPUTS_BLOCK, options=OPTION_SET)
def test_run_options_are_reported_never_crash(run, outputs, options):
    text = case_text(run, outputs)
    with tempfile.TemporaryDirectory(prefix="gearnet-fuzz-") as tmp:
        case, s, ran = run_case(Path(tmp), text, options)
        wrote = (Path(tmp) / "a.npz").exists()
    event(f"exit {case.code}" + (", integrated" if ran else ""))
    check_rule(case, lambda line: LOCATED.match(line) or OPTION.match(line))
    if case.code == 0:
        assert s is not None
        check_settings(s, options)
        if run and run.get("dt") is not None and s.dt is None:  # the file's dt, under an adaptive --method
            assert any("not used" in line for line in case.lines), "the file's dt was dropped silently"
        if ran:
            assert wrote, "an accepted short run wrote nothing"
