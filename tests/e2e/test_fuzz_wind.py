"""Fuzzing the wind's input boundary (issue 15, item 11): `gearnet wind` with its options' values
mutated, and the `wind:` block of a WindTorque load mutated and read by `gearnet info`, both in
process. The rule of tests/e2e/test_fuzz.py: every case ends with exit 0 or exit 2; an error is
one located line (`gearnet wind: error: --option: message`, or argparse's usage and its
`argument --option` line; `file:line: key: message` for the YAML); no traceback, no warning, no case
over 10 s or 1 GB. A case that succeeds has a physical wind: finite, never below 0 m/s, its mean
over the analysed window the one asked for (1e-9, docs/model.md section 11.1).

GEARNET_FUZZ_CASES cases in all, half per surface (100 by default; CI sets 500; 1000 took about
30 s of CPU, measured); derandomized, no example
database, so a failure in CI is the same failure here. The AR model's fits are costly (a second
each): its cases draw the mean wind and dt from a few values, fitted once before the timed cases.
"""
from __future__ import annotations

import contextlib
import io
import math
import re
import tempfile
from pathlib import Path

import numpy as np
import pytest
import yaml

hypothesis = pytest.importorskip("hypothesis")
from fuzz_rules import (  # noqa: E402
    FILE_LINE,
    MESSAGE_MAX,
    bounded_cli,
    check_ending,
    check_lines,
    fuzz_cases,
    fuzz_settings,  # noqa: E402
)
from hypothesis import given  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

from gearnet.cli import main  # noqa: E402
from gearnet.input.units import to_si  # noqa: E402
from gearnet.physics.wind_realisation import time_average  # noqa: E402

CASES = max(fuzz_cases(100) // 2, 1)  # per surface
CLI_LINE = re.compile(r"^gearnet wind: error: (argument )?(--[a-z-]+|-o)\b.+")  # names its option

TEXTS = ["0", "-1", "1e300", "-1e300", "5e-324", "1e-300", "nan", "inf", "-inf", "0.5", "1", "3", "4", "12",
         "25", "70", "71", "1000", "12 m/s", "43 km/h", "3 mm", "1e300 m/s", "12 rpm", "", "x", "1/0", "(-1)**0.5",
         "9**9**9", "0.05", "0.6", "1.0", "1.01", "12%", "150%", "0.01 s", "1e-4 s", "10 s", "11 s", "1e7 s", "1e5",
         "30 s", "600 s", "700 s", "-5 s", "0 s", "80 m", "300 m", "301 m", "1 km", "2 MW", "A", "B", "kaimal", "ar"]
NUMBERS = st.floats(-100, 1000, allow_nan=False).map(lambda x: f"{x:.6g}")
VALUE = st.one_of(st.sampled_from(TEXTS), NUMBERS)
# The AR model's cases: a few (mean, dt, hub height) whose fits are made before the timed cases.
AR_MEANS, AR_DTS, AR_HUBS = ("12", "4 m/s", "25"), ("0.05", "0.1 s"), ("80 m", "90")
OPTIONS = {"--mean": "12", "--class": "B", "--intensity": None, "--hub-height": "90 m", "--duration": "60 s",
           "--dt": "0.05 s", "--seed": "1", "--order": None, "--model": "kaimal", "--window-start": None,
           "--window-end": None}
INTS = st.one_of(st.sampled_from(["0", "-1", "1", "2015", "x", "1.5", "9" * 30, "2", "32", "5000"]),
                 st.integers(-10, 10 ** 6).map(str))

ROTOR = """\
name: wind_rotor
description: a rotor and a generator on a shaft, driven by the wind
speed: {body: hub, value: 17 rpm}
bodies:
  hub: {type: Inertia, inertia: 3.5e6 kg*m^2}
  generator: {type: Inertia, inertia: 7.3e5 kg*m^2}
connectors:
  main_shaft: {type: Shaft, between: [hub, generator], stiffness: 1.5e8 N*m/rad}
loads:
  rotor_torque:
    type: WindTorque
    body: hub
    rotor_radius: 40 m
    power_coefficient: 0.376
    wind: WIND
  generator_torque: {type: Torque, body: generator, value: balance}
"""
WIND = {"mean": "12 m/s", "class": "B", "hub_height": "80 m", "duration": "120 s", "dt": "0.05 s", "seed": 2015,
        "window_start": "1 s", "window_end": "4 s"}
WIND_KEYS = ["mean", "class", "intensity", "hub_height", "duration", "dt", "model", "window_start", "window_end",
             "order", "seed", "means", "window"]
YAML_VALUE = st.one_of(VALUE, st.sampled_from([None, True, [], {}, [1, 2], {"x": 1}, 12, 0, -1, 1e300, 0.6,
                                               math.nan, 2 ** 63, "ar", "kaimal", "turbsim", "C"]))


def _check_realised(t, v, mean, w0, w1):
    assert np.all(np.isfinite(v)) and v.min() >= 0.0, "a negative or non-finite wind speed"
    assert time_average(t, v, w0, w1) == pytest.approx(mean, rel=1e-9)


@pytest.fixture(scope="module", autouse=True)
def warm_fits():
    """Compile the kernels and fit the AR models of the AR cases once, outside the timed cases."""
    from gearnet.physics import wind
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "rotor.yaml"
        path.write_text(ROTOR.replace("WIND", yaml.safe_dump(WIND, default_flow_style=True).strip()))
        with contextlib.redirect_stdout(io.StringIO()):
            assert main(["info", str(path)]) == 0
    for mean in AR_MEANS:
        for dt in AR_DTS:
            for order in (None, 2, 32):
                v = to_si(mean, "speed")
                wind.fit_ar(to_si(dt, "time"), order, v, wind.kaimal_sigma(v), wind.kaimal_length(80.0))


@fuzz_settings(CASES)
@given(data=st.data())
def test_wind_options_are_reported_never_crash(data):
    options = dict(OPTIONS)
    for name in data.draw(st.lists(st.sampled_from(sorted(OPTIONS)), min_size=1, max_size=4, unique=True),
                          label="options"):
        options[name] = data.draw(INTS if name in ("--seed", "--order") else
                                  st.sampled_from(["A", "B", "C", "b", "D", ""]) if name == "--class" else
                                  st.sampled_from(["kaimal", "ar", "turbsim"]) if name == "--model" else VALUE,
                                  label=name)
    if options["--model"] == "ar":  # a few fits (made beforehand): mean, dt and hub height from their lists
        options["--mean"] = data.draw(st.sampled_from(AR_MEANS), label="ar mean")
        options["--dt"] = data.draw(st.sampled_from(AR_DTS), label="ar dt")
        options["--hub-height"] = data.draw(st.sampled_from(AR_HUBS), label="ar hub height")
        options["--order"] = data.draw(st.sampled_from([None, "2", "32", "0", "5000", "x"]), label="ar order")
    with tempfile.TemporaryDirectory(prefix="gearnet-fuzz-wind-") as tmp:
        out = Path(tmp) / "wind.csv"
        argv = ["wind", "-o", out] + [a for k, v in options.items() if v is not None for a in (f"{k}={v}",)]
        case = bounded_cli(*argv)
        check_ending(case)
        lines = case.lines
        if case.code == 2:
            message = lines[-1]
            assert CLI_LINE.match(message), f"not `gearnet wind: error: --option: message`: {message!r}"
            assert all(ln.startswith(("usage:", " ")) for ln in lines[:-1]), case.err  # argparse's usage block
            assert len(message) < MESSAGE_MAX
            return
        data_ = np.loadtxt(out, delimiter=",", skiprows=1, ndmin=2)
        duration = to_si(options["--duration"], "time")
        w0 = 0.0 if options["--window-start"] is None else to_si(options["--window-start"], "time")
        w1 = duration if options["--window-end"] is None else to_si(options["--window-end"], "time")
        _check_realised(data_[:, 0], data_[:, 1], to_si(options["--mean"], "speed"), w0, w1)


@fuzz_settings(CASES)
@given(data=st.data())
def test_wind_block_is_reported_never_crashes(data):
    import gearnet
    block = dict(WIND)
    for key in data.draw(st.lists(st.sampled_from(WIND_KEYS), min_size=1, max_size=4, unique=True), label="keys"):
        if data.draw(st.integers(0, 5), label="delete?") == 0:
            block.pop(key, None)
        else:
            block[key] = data.draw(YAML_VALUE, label=key)
    if block.get("model") == "ar":
        block.update(mean=data.draw(st.sampled_from(AR_MEANS), label="ar mean"),
                     dt=data.draw(st.sampled_from(AR_DTS), label="ar dt"), hub_height="80 m")
        block["order"] = data.draw(st.sampled_from([None, 2, 32, 0, 5000, "x"]), label="ar order")
        if block["order"] is None:
            del block["order"]
    text = ROTOR.replace("WIND", yaml.safe_dump(block, default_flow_style=True, width=10_000).strip())
    with tempfile.TemporaryDirectory(prefix="gearnet-fuzz-wind-") as tmp:
        path = Path(tmp) / "rotor.yaml"
        path.write_text(text, encoding="utf-8")
        case = bounded_cli("info", path)
        check_ending(case)
        check_lines(case.lines, lambda line: bool(m := FILE_LINE.match(line)) and m.group(1) == str(path),
                    f"not {path}:line: key: message")
        if case.code == 0:
            load = gearnet.load(path).spec.loads["rotor_torque"]
            t, v = load.wind()
            _check_realised(t, v, load.mean_speed, *load.window)


def test_the_issue_s_inputs_are_refused_on_one_line(capsys, tmp_path):
    # Issue 15, item 11: `--mean 1e300` and a huge `--hub-height` raised OverflowError (exit 3);
    # a 1000 m/s mean was accepted; extreme intensities and tiny means wrote negative speeds.
    base = ["wind", "--class", "B", "--duration", "600 s", "--dt", "0.05 s", "--seed", "1", "-o", tmp_path / "w.csv"]
    for extra, option in ((["--mean", "1e300", "--hub-height", "90 m"], "--mean"),
                          (["--mean", "12", "--hub-height", "1e300"], "--hub-height"),
                          (["--mean", "1000", "--hub-height", "90 m"], "--mean"),
                          (["--mean", "3", "--intensity", "0.9", "--hub-height", "90 m"], "--intensity"),
                          (["--mean", "0.01", "--hub-height", "90 m"], "--mean"),
                          (["--mean", "1.5", "--hub-height", "90 m"], "--class")):
        assert main([str(a) for a in base + extra]) == 2
        err = capsys.readouterr().err
        assert err.startswith(f"gearnet wind: error: {option}: ") and len(err.splitlines()) == 1, err
    path = tmp_path / "rotor.yaml"
    path.write_text(ROTOR.replace("WIND", "{mean: 3 m/s, intensity: 0.9, seed: 1}"))
    assert main(["info", str(path)]) == 2
    err = capsys.readouterr().err
    assert f"{path}:15: loads.rotor_torque.wind.intensity: the wind would go below 0 m/s" in err
    assert len(err.splitlines()) == 1
