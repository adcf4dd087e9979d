"""`gearnet warmup` and what a run compiles (issue 18, the first run): the warm-up covers every
kernel a run of the bundled gearbox uses, a run warms up only its own method's loop, and the
compile timings list what numba compiled. No test times anything: the figures' form only."""
from __future__ import annotations

import re

import numba as nb
from conftest import ROOT, run_cli

from gearnet.analysis.warmup import compile_timings
from gearnet.run_settings import WARM_UP, warm_up_runs

REN = ROOT / "assemblies" / "ren2015_wind_turbine.yaml"
LINE = re.compile(r"^compiled \S+ +\d+(\.\d+)? (s|min)$")
SUMMARY = re.compile(r"^\d+ kernels compiled in \d+(\.\d+)? (s|min), cached for the next runs$")
NOTHING = "nothing to compile: every kernel was in numba's cache already"


def test_a_run_warms_up_only_its_methods_loop():
    assert warm_up_runs("rk4") == {"rk4": WARM_UP["rk4"]}
    assert warm_up_runs("dopri5") == warm_up_runs("tsit5") == {"dopri5": WARM_UP["dopri5"]}  # one loop, two pairs
    assert warm_up_runs("RK45") == {}  # scipy's: no compiled loop
    assert warm_up_runs(None) == WARM_UP


def test_compile_timings_lists_the_outer_compile_only():
    @nb.njit(cache=False)
    def inner(x):
        return 2.0 * x

    @nb.njit(cache=False)
    def outer(x):
        return inner(x) + 1.0

    with compile_timings() as compiled:
        assert outer(1.0) == 3.0
    assert [name.rsplit(".", 1)[-1] for name, _ in compiled] == ["outer"]  # inner compiled within it
    assert compiled[0][1] >= 0.0
    with compile_timings() as again:
        outer(2.0)
    assert again == []  # compiled already: nothing


def test_warmup_covers_what_runs_compile(capsys, tmp_path):
    code, out, err = run_cli(capsys, "warmup")
    assert code == 0, err
    lines = out.strip().splitlines()
    assert lines == [NOTHING] or (all(LINE.match(x) for x in lines[:-1]) and SUMMARY.match(lines[-1])), lines
    with compile_timings() as compiled:  # then no method's run nor its recording compiles anything
        for method, t_end in (("rk4", "0.002"), ("dopri5", "0.002"), ("RK45", "0.0003")):
            code, _, err = run_cli(capsys, "run", REN, "--method", method, "--t-end", t_end,
                                   "-o", tmp_path / f"{method}.rrd")
            assert code == 0, err
    assert compiled == []
    code, out, _ = run_cli(capsys, "warmup", REN)
    assert code == 0 and out == NOTHING + "\n"


def test_warmup_of_a_missing_file_is_a_usage_error(capsys, tmp_path):
    code, out, err = run_cli(capsys, "warmup", tmp_path / "none.yaml")
    assert code == 2 and out == "" and "none.yaml" in err and "Traceback" not in err


def test_a_stale_kernel_cache_is_dropped_in_numba_cache_dir_too(monkeypatch, tmp_path):
    """numba caches in NUMBA_CACHE_DIR when it is set: the stale-cache check must look there too,
    in the folder numba's own locator names for gearnet/kernel."""
    from numba.core import caching, config

    import gearnet.kernel as kernel
    from gearnet.kernel.rk4 import rk4_chunk
    monkeypatch.setenv("NUMBA_CACHE_DIR", str(tmp_path))
    monkeypatch.setattr(config, "CACHE_DIR", str(tmp_path))
    locator = getattr(caching, "UserProvidedCacheLocator", None) or caching._UserProvidedCacheLocator
    numbas = locator(rk4_chunk.py_func, rk4_chunk.py_func.__code__.co_filename).get_cache_path()
    folder = kernel._cache_folders(kernel._HERE)[-1]
    assert str(folder) == numbas
    from gearnet.kernel.batch import rhs as batch_rhs
    batch_forces = batch_rhs.forces.py_func
    assert str(kernel._cache_folders(kernel._HERE / "batch")[-1]) == locator(
        batch_forces, batch_forces.__code__.co_filename).get_cache_path()
    folder.mkdir(parents=True)
    (folder / "gearnet_kernel.sha256").write_text("an older source")
    (folder / "rhs.forces-1.py311.nbi").write_bytes(b"stale")
    kernel._drop_stale_cache()
    assert not (folder / "rhs.forces-1.py311.nbi").exists()
    assert (folder / "gearnet_kernel.sha256").read_text() != "an older source"
    (folder / "rhs.forces-1.py311.nbi").write_bytes(b"current")
    kernel._drop_stale_cache()  # the same sources: kept
    assert (folder / "rhs.forces-1.py311.nbi").exists()
