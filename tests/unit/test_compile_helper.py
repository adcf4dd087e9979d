"""The helper process that compiles a first run's post-pass kernels beside its loop (issue 18, the
first run; gearnet.cli.compile_helper): it compiles exactly the signatures a run of the bundled
gearbox calls, a first compile of a command that runs starts it (and only then), and a helper that
fails costs nothing but time. No test times anything."""
from __future__ import annotations

import io
import json
import subprocess
import sys

import numba
from conftest import ROOT

from gearnet.cli import compile_helper
from gearnet.cli.console import NORMAL, Console
from gearnet.cli.stages import announce_compiles

REN = ROOT / "assemblies" / "ren2015_wind_turbine.yaml"

# In a fresh process: the post-pass signatures after the helper's warm-up, then after a short run.
SIGNATURES = """
import json, sys
from gearnet import model
from gearnet.cli.compile_helper import warm_post_pass
from gearnet.kernel.mesh import mesh_channels_series
from gearnet.kernel.rolling import rolling_channels_series
from gearnet.physics import rainflow

kernels = [mesh_channels_series, rolling_channels_series] + [
    f for f in vars(rainflow).values() if hasattr(f, "signatures")]
def signatures():
    return {k.py_func.__qualname__: sorted(map(str, k.signatures)) for k in kernels}
warm_post_pass(sys.argv[1])
helper = signatures()
m = model.load(sys.argv[1])
m.simulate(t_end=0.002)
print(json.dumps([helper, signatures()]))
"""


def test_the_helper_compiles_what_a_run_calls():
    out = subprocess.run([sys.executable, "-c", SIGNATURES, str(REN)], capture_output=True, text=True,
                         check=True).stdout
    helper, after_run = json.loads(out.strip().splitlines()[-1])
    assert helper["mesh_channels_series"] and helper["rolling_channels_series"], helper
    assert after_run == helper  # the run called no post-pass kernel with a signature the helper missed


def test_a_first_compile_of_a_running_command_starts_the_helper(monkeypatch):
    started = []
    monkeypatch.setattr(compile_helper, "start", lambda *a: started.append(a))
    con = Console(NORMAL, io.StringIO(), tty=False)
    with announce_compiles(con):
        assert numba.njit(lambda x: x + 1)(1) == 2  # new: numba compiles, no command that runs
    assert started == []
    con.compile_helper = ("model.yaml", ("a=1",))
    with announce_compiles(con):
        assert numba.njit(lambda x: x + 2)(1) == 3
        assert numba.njit(lambda x: x + 3)(1) == 4  # the second compile starts nothing more
    assert started == [("model.yaml", ("a=1",))]


def test_a_failing_helper_costs_nothing(monkeypatch, tmp_path):
    monkeypatch.setattr(compile_helper, "_helper", None)
    compile_helper.start(tmp_path / "missing.yaml")
    helper = compile_helper._helper
    assert helper is not None
    compile_helper.wait()  # returns once the helper has failed
    assert helper.returncode not in (0, None)
    compile_helper.start(REN)  # once per process: a finished helper is not started again
    assert compile_helper._helper is helper


def test_the_helper_can_be_turned_off(monkeypatch, tmp_path):
    monkeypatch.setattr(compile_helper, "_helper", None)
    monkeypatch.setenv("GEARNET_COMPILE_HELPER", "off")
    compile_helper.start(REN)
    assert compile_helper._helper is None
    compile_helper.wait()
