"""The table outputs: .csv and .parquet sinks (gearnet.sinks.csv, gearnet.sinks.parquet) and
Results.to_pandas(), all with the column layout of gearnet.output.table."""
from __future__ import annotations

import csv
import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import gearnet
from gearnet.output.channels import channel_unit
from gearnet.output.model_info import ModelInfo
from gearnet.output.table import ExportUnavailable, columns
from gearnet.sinks import sink_for, write_results

ROOT = Path(__file__).resolve().parents[2]
HELICAL = ROOT / "assemblies" / "helical_pair.yaml"
REN = ROOT / "assemblies" / "ren2015_wind_turbine.yaml"


@pytest.fixture(scope="module")
def results():
    """The wind turbine gearbox for 5 ms: DOFs, meshes, linear and rolling supports, shafts,
    load and wind channels."""
    return gearnet.load(REN).simulate(5e-3, dt=1e-5, method="rk4", output_dt=1e-4)


def expected(results, velocities=False) -> dict:
    return {name: (unit, values) for name, unit, values in columns(results, velocities)}


def test_columns_cover_every_channel_with_its_unit(results):
    cols = expected(results)
    n = len(results.time)
    assert list(cols)[0] == "time" and cols["time"][0] == "s"
    assert cols["gear1.x"][0] == "m" and cols["gear1.theta"][0] == "rad"
    assert cols["mesh12.force"][0] == "N" and cols["mesh12.dte"][0] == "m"
    assert cols["gear1_bearing.Fx"][0] == "N" and cols["main_shaft.T"][0] == "N m"
    assert cols["loads.rotor_torque"][0] == "N m" and cols["wind.speed"][0] == "m/s"
    assert cols["gear1_bearing.loaded_elements"][0] == "1"
    assert not any(k.endswith(".velocity") for k in cols)
    assert all(v.shape == (n,) for _, v in cols.values())
    width = (1 + len(results.dof_names) + 2 * len(results.mesh_names)
             + sum(np.asarray(f).reshape(n, -1).shape[1] for f in results.support_force.values())
             + len(results.channels))
    assert len(cols) == width
    assert np.array_equal(cols["stage1.sun.theta"][1], results.dof("stage1.sun.theta"))
    with_v = expected(results, velocities=True)
    assert with_v["gear1.theta.velocity"][0] == "rad/s" and with_v["gear1.x.velocity"][0] == "m/s"
    assert np.array_equal(with_v["gear1.x.velocity"][1], results.velocity("gear1.x"))
    assert channel_unit("coupling1.twist") == "rad"


def test_csv_round_trip(results, tmp_path):
    path = write_results(results, tmp_path / "run.csv")
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    cols = expected(results)
    assert rows[0] == [f"{name} [{unit}]" for name, (unit, _) in cols.items()]
    data = np.array(rows[1:], dtype=float)
    assert data.shape == (len(results.time), len(cols))
    for k, (name, (_, values)) in enumerate(cols.items()):
        assert np.array_equal(data[:, k], values), name  # shortest round-trip text: equal, not close
    assert not list(tmp_path.glob(".*.tmp*"))


def test_csv_streams_chunks_and_reads_back_with_pandas(results, tmp_path):
    pd = pytest.importorskip("pandas")
    sink = sink_for(tmp_path / "run.csv", velocities=True)
    sink.open(results.info, results.meta)
    for start in range(0, len(results.time), 7):
        sink.write(results.samples(start, start + 7))
    sink.close(results.status)
    df = pd.read_csv(tmp_path / "run.csv")
    cols = expected(results, velocities=True)
    assert list(df.columns) == [f"{name} [{unit}]" for name, (unit, _) in cols.items()]
    assert np.array_equal(df["gear4.theta.velocity [rad/s]"].to_numpy(), results.velocity("gear4.theta"))
    assert np.array_equal(df["time [s]"].to_numpy(), results.time)


def test_parquet_round_trip_units_and_model_info(results, tmp_path):
    pq = pytest.importorskip("pyarrow.parquet")
    path = write_results(results, tmp_path / "run.parquet")
    table = pq.read_table(path)
    cols = expected(results)
    assert table.column_names == list(cols)
    assert table.num_rows == len(results.time)
    for name, (unit, values) in cols.items():
        assert table.schema.field(name).metadata == {b"unit": unit.encode()}
        assert np.array_equal(table.column(name).to_numpy(), values), name
    meta = table.schema.metadata
    assert json.loads(meta[b"gearnet.units"]) == {name: unit for name, (unit, _) in cols.items()}
    assert ModelInfo.from_dict(json.loads(meta[b"gearnet.info"])) == results.info
    assert json.loads(meta[b"gearnet.meta"])["model"] == "ren2015_wind_turbine"
    assert pq.ParquetFile(path).metadata.metadata[b"gearnet.status"] == b"ok"
    assert not list(tmp_path.glob(".*.tmp*"))


def test_to_pandas_same_columns_time_index(results):
    pd = pytest.importorskip("pandas")
    df = results.to_pandas()
    cols = expected(results)
    assert isinstance(df, pd.DataFrame)
    assert df.index.name == "time" and np.array_equal(df.index.to_numpy(), results.time)
    assert list(df.columns) == list(cols)[1:]
    assert df.attrs["units"] == {name: unit for name, (unit, _) in cols.items()}
    for name, (_, values) in list(cols.items())[1:]:
        assert np.array_equal(df[name].to_numpy(), values), name
    assert "gear1.x.velocity" in results.to_pandas(velocities=True).columns
    assert df.attrs["model"] == "ren2015_wind_turbine" and df.attrs["status"] == "ok"


def test_abort_leaves_an_older_file_intact(results, tmp_path):
    pytest.importorskip("pyarrow")
    for suffix in (".csv", ".parquet"):
        target = tmp_path / f"run{suffix}"
        target.write_text("older")
        sink = sink_for(target)
        sink.open(results.info, results.meta)
        sink.write(results.samples(0, 3))
        sink.abort()
        assert target.read_text() == "older"
        assert not [p for p in tmp_path.iterdir() if p.name.startswith(".")]


def test_a_missing_library_names_the_extra(results, tmp_path, monkeypatch):
    monkeypatch.setitem(sys.modules, "pyarrow", None)  # import pyarrow raises ImportError
    monkeypatch.setitem(sys.modules, "pyarrow.parquet", None)
    monkeypatch.setitem(sys.modules, "pandas", None)
    with pytest.raises(ExportUnavailable, match=r"install gearnet\[export\] for \.parquet"):
        sink_for(tmp_path / "run.parquet")
    with pytest.raises(ImportError, match=r"install gearnet\[export\] for Results.to_pandas\(\)"):
        results.to_pandas()
    write_results(results, tmp_path / "run.csv")  # the CSV needs neither


def test_import_gearnet_does_not_import_pandas_or_pyarrow():
    code = ("import sys, gearnet, gearnet.sinks; from gearnet.sinks import sink_class; "
            "sink_class('.csv'); sink_class('.parquet'); import gearnet.output.table; "
            "print(sorted(m for m in ('pandas', 'pyarrow') if m in sys.modules))")
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True, env=env)
    assert out.stdout.strip() == "[]"
