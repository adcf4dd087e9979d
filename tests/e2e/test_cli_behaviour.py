"""How the command line behaves: --version, global options before or after the command, a
closed pipe, --quiet and --verbose, internal errors (exit 3), the stages on stderr, report's
check of saved results, and the step check of `gearnet run`."""
from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import gearnet
from gearnet.cli import main
from gearnet.sinks import write_results

ROOT = Path(__file__).resolve().parents[2]
LIN_PARKER = ROOT / "assemblies" / "lin_parker_1999.yaml"
HELICAL = ROOT / "assemblies" / "helical_pair.yaml"
REN = ROOT / "assemblies" / "ren2015_wind_turbine.yaml"
ENV = {**os.environ, "PYTHONPATH": str(ROOT)}


def run_cli(capsys, *argv):
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


# --- requirement 6: version, options, pipes, internal errors -----------------------------------

def test_version(capsys):
    code, out, err = run_cli(capsys, "--version")
    assert code == 0 and out.strip() == f"gearnet {gearnet.__version__}"


@pytest.mark.parametrize("where", ["before", "after"])
def test_internal_error_is_one_line_exit_3_and_debug_shows_the_traceback(capsys, monkeypatch, where):
    from gearnet.cli import info

    def broken(m, path):
        raise ZeroDivisionError("float division\nby zero")

    monkeypatch.setattr(info, "info_data", broken)
    code, out, err = run_cli(capsys, "info", HELICAL)
    assert code == 3
    assert err.strip().splitlines() == ["gearnet info: internal error: ZeroDivisionError: float division by zero "
                                        "(run with --debug for the traceback)"]
    argv = ["--debug", "info", HELICAL] if where == "before" else ["info", HELICAL, "--debug"]
    code, out, err = run_cli(capsys, *argv)
    assert code == 3
    assert "Traceback (most recent call last)" in err and "in broken" in err
    assert err.strip().splitlines()[-1] == "gearnet info: internal error: ZeroDivisionError: float division by zero"


def test_debug_after_the_command_on_a_bad_file(capsys, tmp_path):
    code, out, err = run_cli(capsys, "modes", tmp_path / "missing.yaml", "--debug")
    assert code == 2 and "Traceback" in err and "missing.yaml" in err.strip().splitlines()[-1]


def _closed_pipe(*argv):
    r, w = os.pipe()
    os.close(r)  # the reader is gone before the first write: every write meets a closed pipe
    try:
        p = subprocess.run([sys.executable, "-m", "gearnet.cli", *map(str, argv)], stdout=w,
                           stderr=subprocess.PIPE, text=True, env=ENV, timeout=120)
    finally:
        os.close(w)
    return p.returncode, p.stderr


@pytest.mark.parametrize("argv", [("info", HELICAL, "--json"), ("schema",)])
def test_a_closed_pipe_ends_quietly(argv):
    # Quiet however slow the machine (issue 15: a load over 2 s printed its "done in" line); the
    # one line allowed is the compile notice, printed when numba compiles (a cold cache), at any speed.
    from gearnet.cli.stages import COMPILE_MESSAGE
    code, err = _closed_pipe(*argv)
    assert code == 0 and err in ("", COMPILE_MESSAGE + "\n"), err


def test_head_of_info():
    shell = f"set -o pipefail; '{sys.executable}' -m gearnet.cli info '{REN}' | head -2"
    p = subprocess.run(["bash", "-c", shell], capture_output=True, text=True, env=ENV, timeout=120)
    assert p.returncode == 0, p.stderr
    assert len(p.stdout.splitlines()) == 2 and "ren2015_wind_turbine" in p.stdout
    assert "Traceback" not in p.stderr and "Broken pipe" not in p.stderr


def test_quiet_and_verbose(capsys, tmp_path):
    target = tmp_path / "r.npz"
    code, out, err = run_cli(capsys, "run", LIN_PARKER, "--t-end", "2 ms", "-o", target, "--quiet", "--method", "rk4")
    assert code == 0 and out == "" and err == "" and target.exists()
    code, out, err = run_cli(capsys, "-v", "run", LIN_PARKER, "--t-end", "2 ms", "-o", target, "--method", "rk4")
    assert code == 0 and "status:" in out
    for word in ("model file: ", "load ... done in", "compile ... done in", "kernels ready in", str(target),
                 "step check skipped"):
        assert word in err, word
    code, out, err = run_cli(capsys, "-q", "info", LIN_PARKER, "-v")
    assert code == 2 and err.strip().splitlines() == ["gearnet info: error: --quiet and --verbose exclude each other"]
    code, out, err = run_cli(capsys, "info", LIN_PARKER, "--quiet")
    assert code == 0 and err == "" and "Degrees of freedom" in out  # data still on stdout


# --- requirement 7: stages on stderr -------------------------------------------------------------

def test_run_prints_a_line_per_stage_on_stderr(capsys, tmp_path):
    code, out, err = run_cli(capsys, "run", LIN_PARKER, "--t-end", "2 ms", "-o", tmp_path / "r.rrd")
    assert code == 0, err
    stages = [ln.split(" ... ")[0] for ln in err.splitlines()]
    assert stages == ["load", "static solve", "integrate", "write recording"], err
    assert all(" ... done in " in ln for ln in err.splitlines())
    assert "done in" not in out and "status:" in out  # stdout keeps the summary only


def test_report_prints_its_stages(capsys, tmp_path):
    results = tmp_path / "ren.npz"
    code, _, err = run_cli(capsys, "run", REN, "--t-end", "0.3 s", "--output-dt", "1e-4", "-o", results)
    assert code == 0, err
    code, out, err = run_cli(capsys, "report", REN, "--results", results)
    assert code == 0, err
    assert [ln.split(" ... ")[0] for ln in err.splitlines()] == ["load", "report analysis"]
    assert "paper (Hz)" in out and "done in" not in out


# --- requirement 5: report refuses another model's results --------------------------------------

def test_report_refuses_results_of_another_model(capsys, tmp_path):
    other = tmp_path / "helical.npz"
    assert run_cli(capsys, "run", HELICAL, "--t-end", "2 ms", "-o", other)[0] == 0
    code, out, err = run_cli(capsys, "report", REN, "--results", other, "--quiet")
    assert code == 2 and out == ""
    assert err.strip().splitlines() == [
        f"gearnet report: error: --results {other}: results of model 'helical_pair', not of "
        f"'ren2015_wind_turbine' (8 DOFs, the model has 36)"]
    with pytest.raises(ValueError, match="helical_pair.*ren2015_wind_turbine"):
        from gearnet.report import main_report
        main_report(REN, results_path=other)


def test_report_refuses_results_with_other_dofs(capsys, tmp_path):
    model = gearnet.load(REN)
    res = model.simulate(1e-3, dt=1e-5, method="rk4", output_dt=1e-4)
    res.dof_names = list(reversed(res.dof_names))  # same model name, not its DOFs
    path = tmp_path / "shuffled.npz"
    write_results(res, path)
    code, out, err = run_cli(capsys, "report", REN, "--results", path, "-q")
    assert code == 2
    lines = err.strip().splitlines()
    assert len(lines) == 1 and str(path) in lines[0] and "other DOFs" in lines[0]
    assert "'ren2015_wind_turbine'" in lines[0]


def test_report_of_a_file_that_is_no_results(capsys, tmp_path):
    bad = tmp_path / "bad.npz"
    bad.write_text("not a zip")
    code, out, err = run_cli(capsys, "report", REN, "--results", bad)
    assert code == 2 and f"--results {bad}: not a gearnet results file" in err
    assert len(err.strip().splitlines()) == 1


# --- requirement 14: the step check --------------------------------------------------------------

def test_check_step_prints_the_estimate_and_does_not_run(capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    code, out, err = run_cli(capsys, "run", REN, "--dt", "5e-5", "--check-step")
    assert code == 0, err
    assert "estimated error at dt:" in out and "NOT met" in out
    assert "recommended dt:          2.5e-05 s (output_dt / 2" in out
    assert "observed order:" in out
    assert not list(tmp_path.iterdir())  # no run, no recording
    code, out, err = run_cli(capsys, "run", REN, "--check-step")  # the assembly's dt, 1e-5 s
    assert code == 0 and ": met" in out


def test_run_warns_of_a_coarse_step_with_the_step_to_use(capsys, tmp_path):
    target = tmp_path / "r.npz"
    code, out, err = run_cli(capsys, "run", REN, "--method", "rk4", "--dt", "5e-5", "--t-end", "1 s", "-o", target)
    assert code == 0 and target.exists()
    warning = [ln for ln in err.splitlines() if "warning" in ln]
    assert len(warning) == 1 and "step check ... done" in err
    assert warning[0].startswith("gearnet run: warning: the step is too coarse for this model: estimated error ")
    assert "use --dt 2.5e-05 s" in warning[0]
    code, out, err = run_cli(capsys, "run", REN, "--method", "rk4", "--dt", "5e-5", "--t-end", "1 s", "-o", target,
                             "--no-check-step")
    assert code == 0 and "step check" not in err and "warning" not in err
    code, out, err = run_cli(capsys, "run", REN, "--method", "rk4", "--t-end", "1 s", "-o", target)  # dt 1e-5 s: fine
    assert code == 0 and "step check ... done" in err and "warning" not in err


def test_run_warns_of_a_step_that_diverges(capsys, tmp_path):
    target = tmp_path / "r.npz"
    code, out, err = run_cli(capsys, "run", REN, "--method", "rk4", "--dt", "5e-4", "--output-dt", "5e-4",
                             "--t-end", "1 s", "-o", target)
    assert code == 1  # the run diverges too, and says so
    assert "warning: the step is too coarse for this model: dt 0.0005 s diverges" in err
    assert "RK4's stability limit" in err
    with np.load(target) as z:
        assert str(z["status"]).startswith("diverged")


def test_check_step_is_for_rk4(capsys):
    code, out, err = run_cli(capsys, "run", LIN_PARKER, "--method", "DOP853", "--check-step")
    assert code == 2 and "--check-step" in err
