"""`gearnet sweep` end to end on the bundled smoke sweep (sweeps/ren2015_smoke.yaml: four 50 ms
cases of the wind turbine gearbox and one that diverges on purpose): on a local cluster, and on a
cluster started separately (`dask scheduler` and `dask worker` processes) reached through
`--scheduler`, the same table; the diverging case is reported and the others complete; a rerun
skips the finished cases and runs only those missing or failed. The sweep exits 0 with the failed
cases counted (--strict: 1)."""
import os
import shutil
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

import gearnet
from gearnet.cli import main

ROOT = Path(__file__).resolve().parents[2]
SMOKE = ROOT / "sweeps" / "ren2015_smoke.yaml"
# what differs between two runs of one case: where and how fast it ran
MACHINE = {"wall_time", "cpu_time", "rtf", "worker", "load_time", "warmup_time", "total_time", "finished", "traceback"}


def run_cli(capsys, *argv):
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


@pytest.fixture(scope="module")
def cluster(tmp_path_factory):
    """A Dask cluster of its own: a scheduler and a single-thread worker, separate processes."""
    from distributed import Client
    where = tmp_path_factory.mktemp("cluster")
    info = where / "scheduler.json"
    env = {**os.environ, "DASK_DISTRIBUTED__WORKER__DAEMON": "False"}
    procs = [subprocess.Popen([sys.executable, "-m", "distributed.cli.dask_scheduler", "--host", "127.0.0.1",
                               "--port", "0", "--no-dashboard", "--scheduler-file", str(info)],
                              cwd=where, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)]
    try:
        deadline = time.monotonic() + 60
        while not info.is_file() and time.monotonic() < deadline:
            time.sleep(0.1)
        procs.append(subprocess.Popen([sys.executable, "-m", "distributed.cli.dask_worker", "--scheduler-file",
                                       str(info), "--nworkers", "1", "--nthreads", "1", "--no-dashboard"],
                                      cwd=where, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL))
        with Client(scheduler_file=str(info), timeout="60s") as client:
            client.wait_for_workers(1, timeout=120)
            address = client.scheduler.address
        assert address.startswith("tcp://127.0.0.1:")
        yield address
    finally:
        try:
            with Client(scheduler_file=str(info), timeout="10s") as client:
                client.shutdown()  # the scheduler and its workers close at once
        except Exception:  # noqa: BLE001 - not started, or gone already: the processes are ended below
            pass
        for p in reversed(procs):
            try:
                p.wait(timeout=20)
            except subprocess.TimeoutExpired:
                p.terminate()
                p.wait(timeout=20)


@pytest.fixture(scope="module")
def local_table(tmp_path_factory):
    """The smoke sweep on a local cluster of two worker processes: (exit code, stdout, stderr, table)."""
    out = tmp_path_factory.mktemp("local") / "smoke.parquet"
    code = main(["sweep", str(SMOKE), "--workers", "2", "-o", str(out)])
    return code, out


@pytest.fixture(autouse=True, scope="module")
def _dask_config_restored():
    """A dask Client makes itself dask's default scheduler and does not always undo it on close:
    leave dask's configuration as it was for the tests that follow (xarray reads with dask)."""
    import dask
    before = dask.config.get("scheduler", None)
    yield
    dask.config.set(scheduler=before)


def comparable(df):
    """The table without what depends on the machine and the run: timings, and where the stores are
    (their file names, from the case hashes, are compared)."""
    out = df[[c for c in df.columns if c not in MACHINE]].reset_index(drop=True)
    if "store" in out:
        out["store"] = [None if p is None or p != p else Path(p).name for p in out["store"]]
    return out


def test_local_cluster_the_diverging_case_is_reported_and_the_rest_complete(local_table):
    code, path = local_table
    assert code == 0  # a case diverged: its row says why; the sweep ran (--strict: exit 1)
    df = gearnet.open_sweep(path)
    assert list(df["case"]) == [0, 1, 2, 3, 4]
    assert list(df["status"]) == ["ok", "ok", "ok", "ok", "diverged"]
    bad = df.iloc[4]
    assert bad["label"] == "step too large (diverges on purpose)"
    assert bad["error"].startswith("diverged at t = 0.001 s: ") and "ran away" in bad["error"]
    assert np.isnan(bad["gear4.theta.rms"])
    ok = df[df["status"] == "ok"]
    assert (ok["error"] == "").all()
    # the case's values, its timing, and per channel the statistics over the analysed window
    assert list(df["loads.rotor_torque.wind.mean"]) == [8.0, 8.0, 12.0, 12.0, 12.0]
    assert list(df["loads.rotor_torque.wind.seed"]) == [1, 2, 1, 2, 1]
    assert (ok["wall_time"] > 0).all() and (ok["rtf"] > 0).all()
    assert np.allclose(ok["simulated_time"], 0.05) and (ok["skip"] == 0.01).all()
    assert (ok["samples"] == 801).all()  # 10 ms to 50 ms every 50 us
    for channel in ("gear4.theta", "mesh34.force", "stage1.sun_planet1.dte", "gear1_bearing.Fy", "main_shaft.T",
                    "loads.rotor_torque", "wind.speed"):
        for stat in ("mean", "std", "min", "max", "rms"):
            assert ok[f"{channel}.{stat}"].notna().all(), (channel, stat)
    assert (ok["mesh34.force.min"] <= ok["mesh34.force.mean"]).all()
    assert (ok["mesh34.force.mean"] <= ok["mesh34.force.max"]).all()
    rms, mean, std = ok["wind.speed.rms"], ok["wind.speed.mean"], ok["wind.speed.std"]
    assert np.allclose(rms ** 2, mean ** 2 + std ** 2, rtol=1e-9)
    assert (ok.groupby("loads.rotor_torque.wind.mean")["mesh34.force.mean"].mean().diff().dropna() > 0).all()
    meta = df.attrs["gearnet"]
    assert meta["name"] == "ren2015_smoke" and meta["units"]["mesh34.force"] == "N"
    assert meta["value_units"] == {"loads.rotor_torque.wind.mean": "m/s"}
    # each case's store, written by the .zarr sink where there is one
    from gearnet.sweep.task import zarr_sink_missing
    if zarr_sink_missing():
        assert (df["store_error"] == zarr_sink_missing()).all()
    else:
        assert all(Path(p).exists() for p in df["store"])


def test_a_cluster_reached_through_scheduler_gives_the_same_table(local_table, cluster, tmp_path, capsys):
    _, local = local_table
    out = tmp_path / "remote.parquet"
    code, stdout, err = run_cli(capsys, "sweep", SMOKE, "--scheduler", cluster, "-o", out)
    assert code == 0, err
    assert f"5 cases to run on the cluster at {cluster}" in err
    assert "[5/5]" in err and "diverged at t = 0.001 s" in err
    a, b = gearnet.open_sweep(local), gearnet.open_sweep(out)
    assert set(b["worker"]) != set(a["worker"])  # other processes
    pd.testing.assert_frame_equal(comparable(a), comparable(b))


def test_a_rerun_skips_the_finished_cases(local_table, cluster, tmp_path, capsys):
    _, local = local_table
    table = tmp_path / "smoke.parquet"
    shutil.copy(local, table)
    code, stdout, err = run_cli(capsys, "sweep", SMOKE, "--scheduler", cluster, "-o", table)
    assert code == 0  # the diverged case is still in the table, counted
    assert "5 of 5 cases are in" in err and "0 run now" in stdout and "to run on" not in err
    pd.testing.assert_frame_equal(gearnet.open_sweep(table), gearnet.open_sweep(local))  # untouched
    # a sweep stopped after three cases, one of which failed: the failed one and the missing two run
    df = gearnet.open_sweep(local)
    stopped = df.iloc[[0, 2, 4]].copy()
    stopped.loc[stopped.index[1], "status"] = "failed"
    stopped.to_parquet(table, index=False)
    code, stdout, err = run_cli(capsys, "sweep", SMOKE, "--scheduler", cluster, "-o", table)
    assert "2 of 5 cases are in" in err and "3 cases to run" in err
    again = gearnet.open_sweep(table)
    assert list(again["case"]) == [0, 1, 2, 3, 4]
    pd.testing.assert_frame_equal(comparable(again), comparable(df))


def test_failed_cases_are_counted_exit_0_and_1_with_strict(local_table, tmp_path, capsys):
    # issue 15: `gearnet sweep ... && gearnet life ...` stopped at a sweep whose failures are rows
    _, local = local_table
    table = tmp_path / "smoke.parquet"
    shutil.copy(local, table)  # every case done: nothing runs, no cluster starts
    said = "1 of 5 cases failed (1 diverged, 0 failed); their rows say why (status, error)\n"
    code, stdout, err = run_cli(capsys, "sweep", SMOKE, "-o", table)
    assert code == 0 and "0 run now)\n" + said in stdout, stdout
    code, stdout, err = run_cli(capsys, "sweep", SMOKE, "-o", table, "--strict")
    assert code == 1 and "0 run now)\n" + said in stdout, stdout


def test_a_table_that_cannot_be_written_is_refused_before_the_cluster_starts(tmp_path, capsys):
    code, out, err = run_cli(capsys, "sweep", SMOKE, "-o", "/proc/smoke.parquet")
    assert code == 2 and err.startswith("gearnet sweep: error: -o /proc/smoke.parquet: cannot write a file in /proc: ")
    assert "Errno" not in err and len(err.splitlines()) == 1 and out == ""


def test_sweep_usage_errors(tmp_path, capsys):
    bad = tmp_path / "bad.yaml"
    bad.write_text(f"base: {ROOT / 'assemblies' / 'ren2015_wind_turbine.yaml'}\n"
                   "grid: {loads.rotor_torque.wind.mena: [8 m/s]}\n")
    code, out, err = run_cli(capsys, "sweep", bad, "-o", tmp_path / "t.parquet")
    assert code == 2
    assert err == f"{bad}:2: grid.loads.rotor_torque.wind.mena: unknown key (did you mean 'mean'?)\n"
    assert not (tmp_path / "t.parquet").exists()
    code, out, err = run_cli(capsys, "sweep", SMOKE, "--workers", "2", "--scheduler", "tcp://127.0.0.1:1")
    assert code == 2 and "--workers sets the local cluster's size" in err
    code, out, err = run_cli(capsys, "sweep", SMOKE, "-o", tmp_path / "t.csv")
    assert code == 2 and "Parquet" in err
