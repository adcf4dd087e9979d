"""gearnet.open refuses what is not a whole gearnet output in one line (gearnet.output.results_file), and
channel patterns mean the same everywhere: surrounding spaces are no part of them, a pattern that
is not a string is refused, and a message quotes at most ~80 characters of one. The .zarr sink puts
an older store back even when the failed new store cannot be removed."""
from __future__ import annotations

import json
import zipfile

import numpy as np
import pytest

import gearnet
from gearnet.errors import PatternError, ResultsFileError, UnknownChannel
from gearnet.output.results import Results
from gearnet.sinks import write_results

zarr = pytest.importorskip("zarr")


@pytest.fixture
def run():
    n = 600
    return Results(time=np.arange(n) * 1e-3, dof_names=["gear1.x", "gear1.theta"],
                   q=np.column_stack([np.sin(np.arange(n)), np.cos(np.arange(n))]), v=None,
                   channels={"loads.input": np.full(n, 5.0)}, meta={"t_end": 0.6})


def store(run, path):
    from gearnet.output.sink import write_all
    from gearnet.sinks.zarr import ZarrSink
    write_all(ZarrSink(path, block_bytes=8 * 256 * 4), run)  # chunks of 256 samples: 3 per array
    return path


def test_complete_as_a_string_is_refused(run, tmp_path):
    path = store(run, tmp_path / "r.zarr")
    root = json.loads((path / "zarr.json").read_text())
    root["attributes"]["complete"] = "false"
    (path / "zarr.json").write_text(json.dumps(root))
    with pytest.raises(ResultsFileError, match=r"r\.zarr: metadata 'complete' is 'false', not true or false$"):
        gearnet.open(path)


def test_a_deleted_chunk_is_refused_not_read_as_nan(run, tmp_path):
    path = store(run, tmp_path / "r.zarr")
    assert np.array_equal(gearnet.open(path).q, run.q)
    (path / "gear1.x" / "c" / "1").unlink()
    with pytest.raises(ResultsFileError, match=r"array 'gear1.x' declares 600 samples, 3 chunks, but holds 2"):
        gearnet.open(path)
    assert len(gearnet.open(path, channels=["gear1.theta"]).time) == 600  # the channels not damaged still read


def test_a_flipped_byte_in_a_chunk_is_an_error_not_other_numbers(run, tmp_path):
    path = store(run, tmp_path / "r.zarr")
    chunk = path / "gear1.x" / "c" / "0"
    data = bytearray(chunk.read_bytes())
    data[len(data) // 2] ^= 0x10
    chunk.write_bytes(bytes(data))
    with pytest.raises(ResultsFileError, match="r.zarr: not a readable gearnet store"):
        gearnet.open(path)


def test_nan_times_are_refused(run, tmp_path):
    path = store(run, tmp_path / "r.zarr")
    zarr.open_array(path / "time", mode="r+")[7] = np.nan
    with pytest.raises(ResultsFileError, match="'time' holds 1 NaN"):
        gearnet.open(path)
    bad = run.samples(0)
    bad.time = bad.time.copy()
    bad.time[3] = np.nan
    write_results(bad, tmp_path / "r.npz")
    with pytest.raises(ResultsFileError, match=r"r\.npz: 'time' holds 1 NaN"):
        gearnet.open(tmp_path / "r.npz")


def test_a_truncated_or_huge_npz_is_refused(run, tmp_path):
    path = write_results(run, tmp_path / "r.npz")
    whole = path.read_bytes()
    path.write_bytes(whole[: len(whole) // 2])
    with pytest.raises(ResultsFileError, match=r"r\.npz: not a readable gearnet \.npz"):
        gearnet.open(path)
    members = {}
    with zipfile.ZipFile(tmp_path / "r2.npz", "w") as z:  # q declares 10^12 rows, holds 4
        np.save(tmp_path / "small.npy", np.zeros((4, 2)))
        raw = (tmp_path / "small.npy").read_bytes().replace(b"(4, 2)", b"(1000000000000, 2)")
        members.update({"time.npy": np.arange(4.0), "dof_names.npy": np.array(["a.x", "a.y"])})
        for name, a in members.items():
            np.save(tmp_path / "m.npy", a)
            z.writestr(name, (tmp_path / "m.npy").read_bytes())
        z.writestr("q.npy", raw)
    with pytest.raises(ResultsFileError, match=r"member 'q.npy' declares shape \(1000000000000, 2\)"):
        gearnet.open(tmp_path / "r2.npz")


def test_meta_of_the_wrong_type_is_refused(run, tmp_path):
    for meta, says in (("[1]", "'meta' is list, not a JSON object"),
                       ('{"complete": "false"}', "'complete' is 'false', not true or false")):
        path = write_results(run, tmp_path / "r.npz")
        with zipfile.ZipFile(path) as z:
            members = {n: z.read(n) for n in z.namelist()}
        np.save(tmp_path / "m.npy", np.array(meta))
        members["meta.npy"] = (tmp_path / "m.npy").read_bytes()
        with zipfile.ZipFile(path, "w") as z:
            for n, b in members.items():
                z.writestr(n, b)
        with pytest.raises(ResultsFileError, match=says):
            gearnet.open(path)


def test_patterns_are_stripped_and_checked(run, tmp_path):
    path = write_results(run, tmp_path / "r.npz")
    assert gearnet.open(path, channels=["gear1.x "]).dof_names == ["gear1.x"]
    assert gearnet.open(path, channels=[" ! gear1.x"]).dof_names == ["gear1.theta"]
    with pytest.raises(PatternError, match="channel pattern 5: a string"):
        gearnet.open(path, channels=[5])
    with pytest.raises(PatternError, match="empty"):
        gearnet.open(path, channels=["  "])
    with pytest.raises(UnknownChannel) as e:
        gearnet.open(path, channels=["y" * 100_000])
    assert len(str(e.value)) < 120 and isinstance(e.value, KeyError)


def test_an_older_store_comes_back_when_the_new_one_cannot_be_removed(run, tmp_path, monkeypatch):
    from gearnet.sinks import zarr as zarr_sink
    target = store(run.samples(0, 10), tmp_path / "r.zarr")
    sink = zarr_sink.ZarrSink(target)
    sink.open(None, {})
    sink.write(run)

    def fails(path):
        raise OSError(39, "Directory not empty")
    monkeypatch.setattr(zarr_sink, "remove_path", fails)
    sink.abort()
    assert len(gearnet.open(target).time) == 10  # the older store, back at its path
