"""`gearnet run`'s settings (issue 15, items 6 and 11), each a bug of the command before the one
resolver (gearnet.run_settings): the YAML's run.method refused for every method, --dt silently
ignored by dopri5 (and a huge one an OverflowError in the warm-up), a tiny atol a ZeroDivisionError,
rtol 0.5 and atol 2 m accepted, a run that writes one sample reported ok."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from conftest import run_cli

ROOT = Path(__file__).resolve().parents[2]
HELICAL = ROOT / "assemblies" / "helical_pair.yaml"
SWEEP_BASE = ROOT / "assemblies" / "helical_pair.yaml"


def assembly(tmp_path, extra):
    path = tmp_path / "a.yaml"
    path.write_text(HELICAL.read_text() + extra)
    return path


@pytest.mark.parametrize("method", ["rk4", "dopri5", "DOP853"])
def test_yaml_run_method_is_used(capsys, tmp_path, method):
    path = assembly(tmp_path, f"run: {{method: {method}, t_end: 2 ms}}\n")
    code, out, err = run_cli(capsys, "run", path, "-o", tmp_path / "a.npz", "--no-check-step")
    assert code == 0, err
    assert f"method:           {method}" in out
    with np.load(tmp_path / "a.npz") as z:
        assert len(z["time"]) == 21


def test_dt_with_the_default_method_is_refused_not_ignored(capsys, tmp_path):
    code, out, err = run_cli(capsys, "run", HELICAL, "--t-end", "2 ms", "--dt", "2e-5", "-o", tmp_path / "a.npz")
    assert code == 2
    assert err.strip().splitlines()[-1] == (
        "gearnet run: error: --dt: dopri5 (the default method) chooses its own steps and takes no dt: set its "
        "accuracy with --rtol/--atol, or a fixed step with --method rk4")
    assert not (tmp_path / "a.npz").exists()


def test_the_files_dt_under_an_adaptive_method_option_is_a_warning(capsys, tmp_path):
    path = assembly(tmp_path, "run: {method: rk4, dt: 2e-5 s, t_end: 2 ms}\n")
    code, out, err = run_cli(capsys, "run", path, "--method", "dopri5", "-o", tmp_path / "a.npz")
    assert code == 0, err
    assert f"gearnet run: warning: {path}:26: run.dt (2e-05) not used: --method dopri5 chooses its own steps" in err


@pytest.mark.parametrize("options, message", [
    (["--dt", "1e300"], "--dt: 1e+300 s is out of range: must be >= 1e-09 and <= 0.1 s"),  # was OverflowError, exit 3
    (["--method", "rk4", "--dt", "1e300"], "--dt: 1e+300 s is out of range"),
    # was a ZeroDivisionError
    (["--atol", "1e-320"], "--atol: 9.99989e-321 m is out of range: must be >= 1e-20 and <= 1e-07 m"),
    (["--atol", "0"], "--atol: must be positive"),
    (["--rtol", "0.5"], "--rtol: 0.5 is out of range: must be >= 1e-12 and <= 0.01"),  # was accepted
    (["--atol", "2"], "--atol: 2 m is out of range"),  # metres: was accepted
    (["--method", "rk4", "--t-end", "1e-4", "--output-dt", "1e-3"], "--t-end: t_end (0.0001 s) is shorter than one "
                                                                     "output_dt (0.001 s)"),  # one sample, was ok
    (["--t-end", "5e-5"], "--t-end: t_end (5e-05 s) is shorter than one output_dt (0.0001 s)"),
    (["--method", "rk4", "--rtol", "1e-6"], "--rtol: rk4 takes a fixed step dt, not rtol"),
])
def test_bad_run_options_exit_2_on_one_line(capsys, tmp_path, options, message):
    code, out, err = run_cli(capsys, "run", HELICAL, "--t-end", "2 ms", *options, "-o", tmp_path / "a.npz")
    lines = [line for line in err.strip().splitlines() if not line.startswith(("load ", "static solve"))]
    assert code == 2, err
    assert len(lines) == 1 and lines[0].startswith(f"gearnet run: error: {message}"), err


@pytest.mark.parametrize("extra, message", [
    ("run: {atol: 1e-320 m}\n", "run.atol: 9.99989e-321 m is below the minimum of 1e-20 m"),  # ZeroDivisionError
    ("run: {rtol: 0.5}\n", "run.rtol: 0.5 is above the limit of 0.01"),
    ("run: {atol: 2 m}\n", "run.atol: 2 m is above the limit of 1e-07 m"),
    ("run: {dt: 2e-5 s}\n", "run.dt: dopri5 (the default method) chooses its own steps and takes no dt: set its "
                            "accuracy with run.rtol/run.atol, or a fixed step with run.method: rk4"),
    ("run: {method: rk4, t_end: 1e-4 s, output_dt: 1e-3 s}\n", "run.t_end: t_end (0.0001 s) is shorter"),
])
def test_bad_run_section_exits_2_located(capsys, tmp_path, extra, message):
    path = assembly(tmp_path, extra)
    code, out, err = run_cli(capsys, "run", path, "-o", tmp_path / "a.npz")
    assert code == 2, err
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"{path}:26: {message}"), err


def test_report_runs_with_the_files_settings(capsys, tmp_path):
    """`gearnet report` resolves as `gearnet run` does: the assembly's method (the bundled Ren et
    al. file pins rk4, where the report's figures were calibrated) and a refused --t-end."""
    import gearnet
    model = gearnet.load(ROOT / "assemblies" / "ren2015_wind_turbine.yaml")
    s = model.run_settings()
    assert (s.method, s.dt, s.output_dt, s.t_end) == ("rk4", 1e-5, 5e-5, 4.0)
    code, out, err = run_cli(capsys, "report", ROOT / "assemblies" / "ren2015_wind_turbine.yaml", "--t-end", "1e-5")
    assert code == 2
    assert err.strip().splitlines()[-1].startswith("gearnet report: error: --t-end: t_end (1e-05 s) is shorter "
                                                   "than one output_dt (5e-05 s)"), err


def test_sweep_case_settings_are_resolved_as_run_resolves_them(tmp_path):
    from gearnet.errors import SpecErrors
    from gearnet.sweep.case import resolve_cases
    from gearnet.sweep.spec import load_sweep
    path = tmp_path / "s.yaml"
    path.write_text(f"base: {SWEEP_BASE}\nset: {{run.t_end: 2 ms}}\ncases:\n  - {{label: a, run: {{dt: 1e-5 s}}}}\n"
                    f"  - {{label: b, run: {{method: rk4, dt: 1e-5 s}}}}\n  - {{label: c}}\n")
    with pytest.raises(SpecErrors) as info:
        resolve_cases(load_sweep(path))
    (error,) = info.value.errors
    assert str(error).startswith(f"{path}:4: case 0 (a): run.dt: dopri5 (the default method) chooses its own steps")
    path.write_text(path.read_text().replace("  - {label: a, run: {dt: 1e-5 s}}\n", ""))
    b, c = resolve_cases(load_sweep(path))
    assert b.run == {"t_end": pytest.approx(2e-3), "dt": 1e-5, "output_dt": 1e-4, "method": "rk4"}
    assert c.run == {"t_end": pytest.approx(2e-3), "dt": None, "output_dt": 1e-4, "method": "dopri5", "rtol": 1e-5,
                     "atol": None}
