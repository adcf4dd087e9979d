"""The .zarr store's float32 option (outputs.precision, gearnet/sinks/zarr.py) and what the sink
writes beside it: float32 arrays holding the float64 run's values rounded to float32, the time in
float64; the consolidated metadata the sink writes from what it holds equal to zarr's own
consolidation of the store; `gearnet run` takes the key from the assembly (or --set) and says
when an output other than a store ignores it; a bad value is a located error, exit 2."""
from __future__ import annotations

import json
import shutil
import warnings
from pathlib import Path

import numpy as np
import pytest

zarr = pytest.importorskip("zarr")

from conftest import run_cli  # noqa: E402

import gearnet  # noqa: E402
from gearnet.sinks.zarr import ZarrSink  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
THREE_STAGE = ROOT / "assemblies" / "three_stage_linear.yaml"
RUN = ["--t-end", "0.02 s", "--method", "rk4", "--dt", "1e-5 s", "--output-dt", "1e-4 s", "--no-check-step"]


@pytest.fixture(scope="module")
def run():
    return gearnet.load(THREE_STAGE).simulate(0.05, dt=1e-5, method="rk4", output_dt=1e-4)


def write(r, path, block_bytes=2**14, **options) -> Path:
    sink = ZarrSink(path, block_bytes=block_bytes, flush_seconds=0, **options)  # several chunks, each flushed
    sink.open(r.info, r.meta)
    for a in range(0, len(r.time), 97):
        sink.write(r.samples(a, a + 97))
    return sink.close(r.status)


def test_float32_stores_the_float64_values_rounded(run, tmp_path):
    wide, narrow = write(run, tmp_path / "wide.zarr"), write(run, tmp_path / "narrow.zarr", precision="float32")
    g64, g32 = zarr.open_group(wide, mode="r"), zarr.open_group(narrow, mode="r")
    names = sorted(name for name, _ in g64.arrays())
    assert names == sorted(name for name, _ in g32.arrays()) and len(names) > 100
    for name in names:
        a64, a32 = g64[name], g32[name]
        assert a64.dtype == np.float64
        if name == "time":  # 0.05 s in steps of 1e-4 s: float32 would not keep every sample's time
            assert a32.dtype == np.float64 and np.array_equal(a32[:], a64[:])
            continue
        assert a32.dtype == np.float32, name
        assert np.array_equal(a32[:], a64[:].astype(np.float32), equal_nan=True), name
    back = gearnet.open(narrow)
    assert np.array_equal(back.q, run.q.astype(np.float32).astype(np.float64))
    assert np.array_equal(back.time, run.time)
    chunk_bytes = lambda store: sum(f.stat().st_size for f in store.glob("*/c/*"))  # noqa: E731
    assert chunk_bytes(narrow) < 0.75 * chunk_bytes(wide)


def test_a_precision_the_sink_does_not_know_is_refused(tmp_path):
    with pytest.raises(ValueError, match="precision must be one of float64, float32"):
        ZarrSink(tmp_path / "x.zarr", precision="float16")


def test_the_consolidated_metadata_are_zarrs_own(run, tmp_path):
    """The sink writes the consolidated metadata from the arrays it holds (no read back per block):
    they equal what zarr's consolidate_metadata reads from the arrays' own files."""
    path = write(run, tmp_path / "run.zarr")
    again = tmp_path / "again.zarr"
    shutil.copytree(path, again)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        zarr.consolidate_metadata(str(again))
    ours = json.loads((path / "zarr.json").read_text())["consolidated_metadata"]["metadata"]
    theirs = json.loads((again / "zarr.json").read_text())["consolidated_metadata"]["metadata"]
    assert ours == theirs and ours["time"]["shape"] == [len(run.time)]


def test_gearnet_run_takes_the_precision_from_the_assembly(capsys, tmp_path):
    wide, narrow = tmp_path / "wide.zarr", tmp_path / "narrow.zarr"
    assert run_cli(capsys, "run", THREE_STAGE, *RUN, "-o", wide, "--quiet")[0] == 0
    code, out, err = run_cli(capsys, "run", THREE_STAGE, *RUN, "-o", narrow, "--quiet",
                             "--set", "outputs.precision=float32")
    assert code == 0, err
    a64, a32 = zarr.open_group(wide, mode="r"), zarr.open_group(narrow, mode="r")
    assert a32["mesh12.force"].dtype == np.float32 and a32["time"].dtype == np.float64
    assert np.array_equal(a32["mesh12.force"][:], a64["mesh12.force"][:].astype(np.float32))


def test_an_output_that_is_no_store_says_it_is_written_in_float64(capsys, tmp_path):
    code, out, err = run_cli(capsys, "run", THREE_STAGE, *RUN, "-o", tmp_path / "run.npz", "--quiet",
                             "--set", "outputs.precision=float32")
    assert code == 0, err
    assert "warning: outputs.precision float32: for .zarr stores; -o run.npz is written in float64" in err
    assert np.load(tmp_path / "run.npz")["q"].dtype == np.float64


def test_a_bad_precision_is_a_located_error(capsys, tmp_path):
    code, out, err = run_cli(capsys, "run", THREE_STAGE, *RUN, "-o", tmp_path / "run.zarr",
                             "--set", "outputs.precision=float16")
    assert code == 2, (out, err)
    assert "outputs.precision" in err and "float16" in err and "Traceback" not in err
    assert not (tmp_path / "run.zarr").exists()
