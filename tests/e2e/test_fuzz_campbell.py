"""Fuzzing `gearnet campbell`'s options (issue 15, item 11): --speed, --harmonics, --operating and
--loads drawn from extreme, malformed and ordinary values, on a fixed-speed and a variable-speed
(operating curve) drivetrain of two inertias. Every case ends with exit 0 or exit 2; exit 2 has
one error line naming the option or the file; no traceback, no warning, no case over 10 s or
1 GB. Grids are either a few speeds (MIN, MAX and a third or half of the span) or steps that
only a refusal can answer (a grid over MAX_GRID_SIZE speeds x DOFs), so that the cases stay fast.

The number of cases is GEARNET_FUZZ_CASES (60 by default; CI sets 500), derandomized, the
example database off (as tests/e2e/test_fuzz.py).
"""
from __future__ import annotations

import contextlib
import io

import pytest

hypothesis = pytest.importorskip("hypothesis")
from fuzz_rules import MESSAGE_MAX, bounded_cli, check_ending, fuzz_cases, fuzz_settings  # noqa: E402
from hypothesis import given  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

from gearnet.cli import main  # noqa: E402

CASES = fuzz_cases(60)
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


@fuzz_settings(CASES)
@given(which=st.sampled_from([0, 1]), args=argv())
def test_campbell_options_are_reported_never_crash(files, which, args):
    path = files[which]
    case = bounded_cli("campbell", path, *args)
    check_ending(case)
    errors = [ln for ln in case.lines if "error" in ln]
    if case.code == 2:
        assert len(errors) == 1, case.err
        assert any(opt in errors[0] for opt in OPTIONS) or str(path) in errors[0], f"not located: {errors[0]!r}"
        assert len(errors[0]) < MESSAGE_MAX, errors[0]
    else:
        assert not errors, case.err
