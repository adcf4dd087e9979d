"""A sweep case's store is written in its assembly's outputs.precision (the base file's, or the
sweep's `set: outputs.precision`), as `gearnet run -o run.zarr` writes it; the time stays float64."""
from pathlib import Path

import numpy as np
import pytest
import yaml

from gearnet.sweep.case import resolve_cases
from gearnet.sweep.spec import load_sweep
from gearnet.sweep.task import run_case, zarr_sink_missing

ROOT = Path(__file__).resolve().parents[2]
SMOKE = ROOT / "sweeps" / "ren2015_smoke.yaml"


@pytest.mark.skipif(bool(zarr_sink_missing()), reason="no .zarr sink (gearnet[store])")
@pytest.mark.parametrize("precision", [None, "float32"])
def test_a_case_store_takes_the_assemblys_precision(tmp_path, precision):
    import zarr
    doc = yaml.safe_load(SMOKE.read_text())
    doc["base"] = str((SMOKE.parent / doc["base"]).resolve())
    doc["grid"] = {"loads.rotor_torque.wind.mean": ["8 m/s"], "loads.rotor_torque.wind.seed": [1]}
    doc.pop("cases")
    doc["run"]["t_end"] = "0.012 s"
    doc["set"]["loads.rotor_torque.wind.window_end"] = "0.012 s"
    if precision:
        doc["set"]["outputs.precision"] = precision
    path = tmp_path / "sweep.yaml"
    path.write_text(yaml.safe_dump(doc, sort_keys=False))
    spec = load_sweep(path)
    (case,) = resolve_cases(spec)
    row = run_case(case.payload(spec, str(tmp_path / "case.zarr")))
    assert row["status"] == "ok", row.get("traceback")
    assert row["store_error"] == ""
    root = zarr.open_group(str(tmp_path / "case.zarr"), mode="r")
    dtypes = {name: np.dtype(a.dtype) for name, a in root.arrays()}
    assert dtypes.pop("time") == np.float64
    assert dtypes and set(dtypes.values()) == {np.dtype(precision or "float64")}
