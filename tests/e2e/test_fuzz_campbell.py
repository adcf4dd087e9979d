"""Fuzzing `gearnet campbell`'s options (issue 15, item 11): --speed, --harmonics, --operating and
--loads drawn from extreme, malformed and ordinary values, on a fixed-speed and a variable-speed
(operating curve) drivetrain of two inertias. Every case ends with exit 0 or exit 2; exit 2 has
one error line naming the option or the file; no traceback, no warning, no case over 10 s or
1 GB. Grids are either a few speeds (MIN, MAX and a third or half of the span) or steps that
only a refusal can answer (a grid over MAX_GRID_SIZE speeds x DOFs), so that the cases stay fast.

The number of cases is GEARNET_FUZZ_CASES (60 by default; CI sets 1000), derandomized, the
example database off (as tests/e2e/test_fuzz.py).
"""
from __future__ import annotations

import contextlib
import io
import os
import resource
import signal
import warnings

import pytest

hypothesis = pytest.importorskip("hypothesis")
from hypothesis import HealthCheck, given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

from gearnet.cli import main  # noqa: E402

CASES = int(os.environ.get("GEARNET_FUZZ_CASES", "60"))
TIME_LIMIT = 10  # s per case
MEMORY_LIMIT = 1 << 30  # bytes per case
OPTIONS = ("--speed", "--harmonics", "--operating", "--loads")

FIXED = """\
name: fuzz_fixed
speed: {body: rotor, value: 1000 rpm}
bodies:
  rotor: {type: Inertia, inertia: 0.4 kg*m^2}
  generator: {type: Inertia, inertia: 1.7 kg*m^2}
connectors:
  shaft: {type: Shaft, between: [rotor, generator], stiffness: 2.5e5 N*m/rad}
loads:
  drive: {type: Torque, body: rotor, value: 100 N*m, sense: driving}
  brake: {type: Torque, body: generator, value: balance}
"""
CURVE = """\
name: fuzz_curve
speed: {body: hub, value: operating_curve}
bodies:
  hub: {type: Inertia, inertia: 3.5e6 kg*m^2}
  generator: {type: Inertia, inertia: 5.0e4 kg*m^2}
connectors:
  shaft: {type: Shaft, between: [hub, generator], stiffness: 1.5e8 N*m/rad, damping_ratio: 0.02}
loads:
  rotor_torque:
    type: WindTorque
    body: hub
    rotor_radius: 40 m
    power_coefficient: 0.47
    wind: {mean: 8 m/s, duration: 10 s, dt: 0.05 s, seed: 1}
    operating_curve: {cut_in: 3.5 m/s, cut_out: 25 m/s, rated_power: 2 MW, rated_rotor_speed: 17 rpm,
                      min_rotor_speed: 9 rpm, optimal_tsr: 7.5}
  generator_torque: {type: Torque, body: generator, value: operating_curve}
"""

SANE = ["0", "9", "11", "13", "17", "25", "1000"]  # rpm
NUMBERS = ["0", "9", "13", "17", "25", "-17", "1000", "954929", "954931", "1e10", "-1e10", "1e300", "nan",
           "inf", "-inf", "1e-300", "x", "", " ", "0x10", "1,5", "9 rpm", "1 rad/s", "1e5 rad/s", "2e5 rad/s",
           "5 kg", "3 Hz", "9**9"]
UNITS = ["", "", " rpm", " rad/s", " kg", " deg/s"]
STEPS = ["0", "-1", "1e-300", "1e-9", "1e-6", "nan", "inf", "x", "1 kg", "5e-324"]
HARMONICS = ["-1", "0", "1", "3", "50", "51", "1000000", "99999999999999999999", "x", "1.5", "nan", ""]
LOADS = ["operating", "speed", "wind", ""]


def _number(text):
    try:
        return float(text)
    except ValueError:
        return None


@st.composite
def speed_text(draw):
    """MIN:MAX:STEP (or a wrong count of parts): a step of span / k when both ends are numbers, else
    one of STEPS; a unit after the last number sometimes. Half the grids are ordinary (SANE)."""
    if draw(st.booleans()):
        lo, hi = sorted(draw(st.lists(st.sampled_from(SANE), min_size=2, max_size=2, unique=True)), key=float)
        return f"{lo}:{hi}:{(float(hi) - float(lo)) / draw(st.sampled_from([1, 2, 4]))!r}"
    lo, hi = draw(st.sampled_from(NUMBERS)), draw(st.sampled_from(NUMBERS))
    a, b = _number(lo), _number(hi)
    if a is not None and b is not None and draw(st.booleans()):
        step = repr((b - a) / draw(st.sampled_from([1, 2, 3])))
    else:
        step = draw(st.sampled_from(STEPS))
    parts = draw(st.sampled_from([[lo, hi, step]] * 4 + [[lo, hi], [lo, hi, step, step], [lo]]))
    return ":".join(parts) + draw(st.sampled_from(UNITS))


@st.composite
def argv(draw):
    """--speed always; each other option left out, ordinary or wild (a third each)."""
    out = ["--speed", draw(speed_text())]
    how = st.sampled_from(["none", "sane", "wild"])
    kind = draw(how)
    if kind != "none":
        out += ["--harmonics", draw(st.sampled_from(["1", "2", "3", "50"] if kind == "sane" else HARMONICS))]
    kind = draw(how)
    if kind == "sane":
        lo, hi = sorted(draw(st.lists(st.sampled_from(SANE), min_size=2, max_size=2)), key=float)
        out += ["--operating", f"{lo}:{hi}"]
    elif kind == "wild":
        parts = [draw(st.sampled_from(NUMBERS)) for _ in range(draw(st.sampled_from([2, 2, 2, 1, 3])))]
        out += ["--operating", ":".join(parts) + draw(st.sampled_from(UNITS))]
    kind = draw(how)
    if kind != "none":
        out += ["--loads", draw(st.sampled_from(["operating", "speed"] if kind == "sane" else LOADS))]
    return out


def _rss() -> int:
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")


class CaseTimeout(BaseException):
    """Raised by the alarm in a case that runs too long (no `except Exception` swallows it)."""


def _alarm(signum, frame):
    raise CaseTimeout(f"over {TIME_LIMIT} s")


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    folder = tmp_path_factory.mktemp("fuzz-campbell")
    paths = []
    for name, text in (("fixed.yaml", FIXED), ("curve.yaml", CURVE)):
        (folder / name).write_text(text)
        paths.append(folder / name)
    with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO()):
        for path in paths:  # compile (or load) the kernels outside the timed cases
            assert main(["campbell", str(path), "--speed", "9:17:8"]) == 0
    return paths


def run_case(path, args):
    """(exit code, stderr, peak bytes over the start) of `gearnet campbell` in this process."""
    err = io.StringIO()
    start_rss = _rss()
    old = signal.signal(signal.SIGALRM, _alarm)
    signal.alarm(TIME_LIMIT)
    try:
        with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(err):
            code = main(["campbell", str(path), *args])
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, old)
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024 - start_rss
    return code, err.getvalue(), peak


@settings(max_examples=CASES, derandomize=True, database=None, deadline=None, print_blob=True,
          suppress_health_check=list(HealthCheck))
@given(which=st.sampled_from([0, 1]), args=argv())
def test_campbell_options_are_reported_never_crash(files, which, args):
    path = files[which]
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        code, err, peak = run_case(path, args)
    assert code in (0, 2), f"exit {code}\n{err}"
    assert "Traceback" not in err, err
    errors = [ln for ln in err.splitlines() if "error" in ln]
    if code == 2:
        assert len(errors) == 1, err
        assert any(opt in errors[0] for opt in OPTIONS) or str(path) in errors[0], f"not located: {errors[0]!r}"
        assert len(errors[0]) < 600, errors[0]
    else:
        assert not errors, err
    assert not caught, "warnings: " + "; ".join(f"{w.category.__name__}: {w.message}" for w in caught[:3])
    assert peak < MEMORY_LIMIT, f"{peak / 1e9:.2f} GB in one case"
