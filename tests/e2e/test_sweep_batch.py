"""`gearnet sweep` in batches (issue 18, requirements 5, 6 and 8): a small sweep of the helical pair
run batched and one case a task gives the same table (to the rounding of the batched kernel's
sums); the case that diverges in a batch is its own row and the others
complete; a case of another structure (a sliced mesh) or another method runs apart; the sweep says
what it does in order from the start; bad --batch values and `batch:` keys are located errors."""
from __future__ import annotations

import io
import types
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

import gearnet
from gearnet.sweep.batch import DEFAULT_BATCH, describe, form_batches
from gearnet.sweep.run import run_sweep

ROOT = Path(__file__).resolve().parents[2]
# what differs between two runs of one case: where and how fast it ran
MACHINE = {"wall_time", "cpu_time", "rtf", "worker", "load_time", "warmup_time", "total_time", "finished", "traceback"}
SWEEP = f"""\
name: pair_batches
base: {ROOT / 'assemblies' / 'helical_pair.yaml'}
set: {{run.method: rk4, run.dt: 2e-5 s}}          # the assembly's run: below the error-controlled case's
grid:
  loads.input.value: [40 kN*m, 50 kN*m, 60 kN*m]
  connectors.mesh34.damping_ratio: [0.05, 0.08]
cases:
  - label: light gear 4 (diverges at this step)
    bodies.gear4.mass: 0.2 kg
  - label: sliced mesh (another structure)
    connectors.mesh34.slices: 3
  - label: error-controlled
    run: {{method: dopri5}}
  - label: error-controlled, heavier
    run: {{method: dopri5}}
    loads.input.value: 60 kN*m
run: {{t_end: 4 ms, output_dt: 4e-5 s}}
outputs: {{channels: ["*.theta", "*.force", "*.F[xyz]", "loads.*"]}}
analysis: {{skip: 1 ms}}
"""


@pytest.fixture(autouse=True, scope="module")
def _dask_config_restored():
    import dask
    before = dask.config.get("scheduler", None)
    yield
    dask.config.set(scheduler=before)


@pytest.fixture(scope="module")
def sweep_file(tmp_path_factory):
    path = tmp_path_factory.mktemp("batches") / "pair.yaml"
    path.write_text(SWEEP)
    return path


@pytest.fixture(scope="module")
def batched(sweep_file):
    said = io.StringIO()
    outcome = run_sweep(sweep_file, output=sweep_file.with_name("batched.parquet"), workers=1, stream=said, tty=False,
                        batch=4)
    return outcome, said.getvalue()


# Of a column's largest value: the rounding of the batched kernel's reassociated sums (the states
# agree to ~1e-13 of their range, tests/unit/test_simulate_batch.py), with room for the statistics.
ROUNDING = 1e-9


def comparable(df):
    return df[[c for c in df.columns if c not in MACHINE]].reset_index(drop=True)


def assert_same_table(a, b):
    """The same columns and rows: text equal, numbers within ROUNDING of their column's scale."""
    from pandas.api.types import is_bool_dtype, is_numeric_dtype
    assert list(a.columns) == list(b.columns) and len(a) == len(b)
    for c in b.columns:
        if is_numeric_dtype(b[c]) and not is_bool_dtype(b[c]):
            x, y = a[c].to_numpy(float, na_value=np.nan), b[c].to_numpy(float, na_value=np.nan)
            assert (np.isnan(x) == np.isnan(y)).all(), c
            scale = np.nanmax(np.abs(y)) if not np.isnan(y).all() else 0.0
            assert (np.nan_to_num(np.abs(x - y)) <= ROUNDING * scale).all(), (c, x, y)
        else:
            for x, y in zip(a[c], b[c]):
                assert same_text(x, y), (c, x, y)


def same_text(x, y) -> bool:
    """Equal text; JSON text (a rainflow matrix's cells) equal to ROUNDING of each number."""
    if x == y or (pd.isna(x) and pd.isna(y)):
        return True
    import json
    try:
        return _close(json.loads(x), json.loads(y))
    except (TypeError, ValueError):
        return False


def _close(x, y) -> bool:
    if isinstance(x, dict) and isinstance(y, dict):
        return x.keys() == y.keys() and all(_close(x[k], y[k]) for k in x)
    if isinstance(x, list) and isinstance(y, list):
        return len(x) == len(y) and all(_close(u, v) for u, v in zip(x, y))
    if isinstance(x, (int, float)) and isinstance(y, (int, float)):
        return abs(x - y) <= ROUNDING * max(abs(x), abs(y))
    return x == y


def test_batched_and_unbatched_tables_are_the_same(batched, sweep_file):
    outcome, _ = batched
    alone = run_sweep(sweep_file, output=sweep_file.with_name("alone.parquet"), workers=1, stream=io.StringIO(),
                      batch=1)
    a, b = outcome.frame(), alone.frame()
    assert list(a.columns) == list(b.columns)
    fixed = ~a["label"].astype(str).str.startswith("error-controlled")  # rk4: to the rounding of its sums
    assert fixed.sum() == 8
    assert_same_table(comparable(a[fixed]), comparable(b[fixed]))
    # the error-controlled pair, batched: each case within its tolerance of its run alone (the steps
    # are its batch's: tests/unit/test_batch_dopri.py), its statistics to 1e-3 of their column's scale
    stats = [c for c in a.columns if c.rsplit(".", 1)[-1] in ("mean", "std", "min", "max", "rms")]
    assert len(stats) > 10
    for c in stats:
        x, y = a.loc[~fixed, c].to_numpy(float), b.loc[~fixed, c].to_numpy(float)
        scale = np.nanmax(np.abs(b[c].to_numpy(float)))
        assert (np.abs(x - y) <= 1e-3 * scale).all(), (c, x, y)
    assert list(a["status"]) == ["ok"] * 6 + ["diverged", "ok", "ok", "ok"]
    bad = a.iloc[6]
    assert bad["error"] == "diverged at t = 0.00036 s: gear4.y ran away (beyond 1 m or 1e4 rad)"
    assert bad["label"] == "light gear 4 (diverges at this step)"
    ok = a[a["status"] == "ok"]
    assert (ok["error"] == "").all() and ok["mesh34.force.mean"].notna().all() and (ok["wall_time"] > 0).all()
    # the mesh force grows with the input torque: the rows are their own cases' (not another lane's)
    assert (a.iloc[:6].groupby("loads.input.value")["mesh34.force.mean"].mean().diff().dropna() > 0).all()


def test_the_sweep_says_what_it_does_in_order(batched):
    outcome, said = batched
    lines = said.splitlines()
    order = ["loading the kernels in this process", "starting a local cluster of 1 worker process (Dask)",
             "scheduler up at tcp://", "worker 1 of 1 up (tcp://",
             "sweep pair_batches: 10 cases to run on a local cluster of 1 worker process",
             "queued: 10 cases in 3 batches of 2 or 4 (the batched dopri5 and rk4 kernel, at most 4 cases a batch: "
             "--batch)", "[1/10] case "]
    at = [next((i for i, line in enumerate(lines) if line.startswith(text)), None) for text in order]
    assert None not in at, (order[at.index(None)], lines)
    assert at == sorted(at), lines
    assert sum(line.startswith("[") for line in lines) == 10 and outcome.counts == {"ok": 9, "diverged": 1, "failed": 0}


def case(index, method="rk4", dt=2e-5):
    return types.SimpleNamespace(index=index, run={"t_end": 1.0, "dt": dt, "output_dt": 1e-3, "method": method})


def test_batches_group_cases_of_the_same_run_settings_evenly():
    cases = [case(i) for i in range(6)] + [case(6, dt=1e-5), case(7, method="RK45", dt=None)] + \
        [case(i) for i in range(8, 12)] + [case(12, method="dopri5", dt=None), case(13, method="dopri5", dt=None)]
    sizes = lambda batches: [[c.index for c in b] for b in batches]  # noqa: E731
    assert sizes(form_batches(cases, 8)) == [[0, 1, 2, 3, 4], [5, 8, 9, 10, 11], [6], [7], [12, 13]]
    assert sizes(form_batches(cases, 4)) == [[0, 1, 2, 3], [4, 5, 8], [6], [7], [9, 10, 11], [12, 13]]
    assert sizes(form_batches(cases, 1)) == [[i] for i in range(14)]
    assert describe(form_batches(cases, 4), 4) == [
        "queued: 12 cases in 4 batches of 2 or 3 or 4 (the batched dopri5 and rk4 kernel, at most 4 cases a batch: "
        "--batch)",
        "queued: 1 case one by one: method RK45 (batches are dopri5, tsit5, rk4 only)",
        "queued: 1 case one by one (no other case has the same run settings)"]
    assert describe(form_batches(cases, 1), 1)[-1] == "queued: 13 cases one by one (--batch 1)"
    assert DEFAULT_BATCH > 1


@pytest.mark.parametrize("value, why", [("0", "must be at least 1 (1: every case alone), got 0"),
                                        ("-3", "must be at least 1 (1: every case alone), got -3"),
                                        ("2.5", "expected a whole number of cases, got '2.5'")])
def test_a_bad_batch_option_is_a_usage_error(value, why, sweep_file, capsys):
    from conftest import run_cli
    code, out, err = run_cli(capsys, "sweep", sweep_file, "--batch", value, "-o", sweep_file.with_name("no.parquet"))
    assert code == 2 and out == ""
    assert err.strip().splitlines()[-1] == f"gearnet sweep: error: argument --batch: {why}"
    assert not sweep_file.with_name("no.parquet").exists()


@pytest.mark.parametrize("value", ["four", "2.5", "0", "true", "[4]"])
def test_a_bad_batch_key_is_located_in_the_sweep_file(value, sweep_file, tmp_path, capsys):
    from conftest import run_cli
    bad = tmp_path / "bad.yaml"
    bad.write_text(SWEEP + f"batch: {value}\n")
    line = len(SWEEP.splitlines()) + 1
    code, out, err = run_cli(capsys, "sweep", bad, "-o", tmp_path / "t.parquet")
    assert code == 2 and out == ""
    assert err.startswith(f"{bad}:{line}: batch: expected a whole number of cases, at least 1 (1: every case alone), "
                          f"got "), err
    assert len(err.splitlines()) == 1 and not (tmp_path / "t.parquet").exists()
    good = tmp_path / "good.yaml"
    good.write_text(SWEEP + "batch: 3\n")
    assert gearnet.sweep.load_sweep(good).batch == 3
