"""The package stands on its own: a wheel built from the repository, installed into a fresh venv
outside it, runs `gearnet info` and `gearnet run` on a bundled assembly (the parts library and the
assemblies ship inside the package)."""
from __future__ import annotations

import os
import site
import subprocess
import sys
import sysconfig
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]


def run(cmd, **kw):
    out = subprocess.run(cmd, capture_output=True, text=True, timeout=600, **kw)
    assert out.returncode == 0, f"{' '.join(map(str, cmd))}\n{out.stdout}\n{out.stderr}"
    return out


def test_wheel_installs_and_runs_a_bundled_assembly(tmp_path):
    wheels, venv, work = tmp_path / "wheels", tmp_path / "venv", tmp_path / "elsewhere"
    work.mkdir()
    run([sys.executable, "-m", "pip", "wheel", "--no-deps", "-q", "-w", wheels, ROOT])
    wheel = next(wheels.glob("gearnet-*.whl"))
    run([sys.executable, "-m", "venv", venv])
    py = venv / "bin" / "python"
    # The dependencies come from this test's environment (a path entry, not a site dir: its .pth
    # files, the editable gearnet's among them, are not read); gearnet itself from the wheel.
    purelib = Path(run([py, "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"]).stdout.strip())
    (purelib / "deps.pth").write_text("\n".join(site.getsitepackages() + [sysconfig.get_paths()["purelib"]]) + "\n")
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH",)}
    # (without PYTHONPATH for pip too: a source tree on it, with its egg-info, reads as installed)
    run([py, "-m", "pip", "install", "-q", "--no-deps", "--no-index", wheel], env=env)
    where = run([py, "-c", "import gearnet; print(gearnet.__file__)"], cwd=work, env=env).stdout.strip()
    assert Path(where).is_relative_to(purelib), where  # the wheel's copy, not the repository's
    gearnet = venv / "bin" / "gearnet"
    info = run([gearnet, "info", "helical_pair"], cwd=work, env=env).stdout
    assert "Degrees of freedom" in info and "Mesh frequencies" in info
    run([gearnet, "info", "ren2015_wind_turbine"], cwd=work, env=env)  # its parts come from the bundled library
    run([gearnet, "run", "helical_pair", "--t-end", "0.002", "-o", "out.npz"], cwd=work, env=env)
    sweep = "from gearnet.sweep.run import resolve_sweep; from gearnet.sweep.spec import load_sweep; " \
            "print(load_sweep(resolve_sweep('ren2015_smoke')).base)"  # the bundled sweeps ship, with their base
    assert Path(run([py, "-c", sweep], cwd=work, env=env).stdout.strip()).resolve().is_relative_to(purelib)
    with np.load(work / "out.npz") as z:
        assert z["q"].shape[0] > 1 and str(z["status"]) == "ok"
