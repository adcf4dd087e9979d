"""The sink contract (gearnet.sinks): Results carry the model's metadata (ModelInfo), sinks are
found by suffix, take Results alone, accept the samples in chunks and write atomically."""
from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import gearnet
from gearnet.output.model_info import ModelInfo
from gearnet.output.results import Results
from gearnet.output.sink import Chunks
from gearnet.sinks import SUFFIXES, sink_for, write_results
from gearnet.sinks.npz import NpzSink, npz_arrays

ROOT = Path(__file__).resolve().parents[2]
HELICAL = ROOT / "assemblies" / "helical_pair.yaml"
THREE_STAGE = ROOT / "assemblies" / "three_stage_linear.yaml"


@pytest.fixture(scope="module")
def three_stage():
    m = gearnet.load(THREE_STAGE)
    return m, m.simulate(0.01, dt=1e-5, method="rk4", output_dt=1e-4)


@pytest.fixture(scope="module")
def helical():
    m = gearnet.load(HELICAL)
    return m, m.simulate(0.02, dt=1e-5, method="rk4", output_dt=1e-4)


# --- ModelInfo -------------------------------------------------------------------------------

def test_model_info_from_the_model(three_stage):
    m, r = three_stage
    info = r.info
    assert isinstance(info, ModelInfo) and info.name == m.name
    assert [b.name for b in info.bodies] == list(m.spec.bodies)
    assert info.dof_names == r.dof_names
    positions = m.body_positions()
    for name, body in m.spec.bodies.items():
        b = info.body(name)
        assert b.kind == body.kind and b.stage == body.stage and b.frame == body.frame
        assert b.position == pytest.approx(positions[name])
        assert b.speed == pytest.approx(m.speeds[name])
        assert b.group == (body.stage or "shafts")
        assert b.dofs == tuple(d for d in r.dof_names if d.rsplit(".", 1)[0] == name)
        if body.kind in ("Gear", "Sun", "Planet", "Ring"):
            assert b.is_gear and b.pitch_radius == pytest.approx(body.pitch_radius)
            assert b.internal == (body.kind == "Ring")
    assert {d.unit for d in info.dofs if d.type == "theta"} == {"rad"}
    assert {d.unit for d in info.dofs if d.type != "theta"} == {"m"}
    assert info.body("stage1.planet2").short == "planet2"
    assert info.connector("mesh12").group == "parallel"
    assert info.connector("stage1.sun_planet2").group == "stage1"
    assert info.connector("intermediate_shaft").group == "shafts"
    assert info.connector("bearing1").group == "bearings"
    assert info.characteristic_frequencies == pytest.approx(m.characteristic_frequencies())
    assert set(info.run) == {"t_end", "dt", "output_dt", "spectrum_skip", "method", "rtol", "atol"}
    assert len(info.graph_edges) == m.graph.number_of_edges()


def test_model_info_natural_frequencies(three_stage, monkeypatch):
    m, r = three_stage
    freq = m.modes().frequency_hz
    info = r.info
    assert info.rigid_body_modes == int(np.sum(freq == 0)) >= 1
    assert info.natural_frequencies == pytest.approx([f for f in freq if f > 0])
    assert list(info.natural_frequencies) == sorted(info.natural_frequencies) and not info.natural_frequencies_note

    def fail():
        raise np.linalg.LinAlgError("singular")

    monkeypatch.setattr(m, "modes", fail)
    info = ModelInfo.from_model(m)  # the metadata survives a failing modal analysis, and says so
    assert info.natural_frequencies == () and "LinAlgError: singular" in info.natural_frequencies_note
    assert ModelInfo.from_dict(json.loads(json.dumps(info.to_dict()))) == info


def test_model_info_json_round_trip(three_stage):
    info = three_stage[1].info
    assert ModelInfo.from_dict(json.loads(json.dumps(info.to_dict()))) == info


def test_npz_keeps_info_and_older_files_load(three_stage, tmp_path):
    r = three_stage[1]
    path = tmp_path / "r.npz"
    write_results(r, path)
    back = Results.load(path)
    assert back.info == r.info
    assert np.array_equal(back.q, r.q) and back.meta == r.meta
    with np.load(path) as z:  # an .npz of before the metadata: no "info"
        arrays = {k: z[k] for k in z.files if k != "info"}
    old = tmp_path / "old.npz"
    np.savez(old, **arrays)
    assert Results.load(old).info is None


# --- registry --------------------------------------------------------------------------------

def test_registry_by_suffix(tmp_path):
    assert set(SUFFIXES) >= {".rrd", ".npz", ".csv", ".parquet"}
    assert isinstance(sink_for(tmp_path / "a.npz"), NpzSink)
    assert type(sink_for(tmp_path / "a.RRD")).__name__ == "RrdSink"
    assert type(sink_for(tmp_path / "a.csv")).__name__ == "CsvSink"
    with pytest.raises(ValueError, match=r"'\.xlsx'.*\.rrd.*\.npz.*\.csv"):
        sink_for(tmp_path / "a.xlsx")


def test_import_gearnet_does_not_import_rerun():
    code = "import sys, gearnet, gearnet.sinks, gearnet.sinks.npz; assert 'rerun' not in sys.modules"
    subprocess.run([sys.executable, "-c", code], check=True, cwd=ROOT)


# --- chunks ----------------------------------------------------------------------------------

def _chunks(r, *cuts):
    edges = [0, *cuts, len(r.time)]
    return [r.samples(a, b) for a, b in zip(edges, edges[1:])]


def test_npz_sink_in_chunks_equals_a_whole_write(three_stage, tmp_path):
    r = three_stage[1]
    whole, parts = tmp_path / "whole.npz", tmp_path / "parts.npz"
    write_results(r, whole)
    sink = sink_for(parts)
    sink.open(r.info, r.meta)
    for chunk in _chunks(r, 7, 50):
        sink.write(chunk)
    assert sink.close(r.status) == parts
    with np.load(whole) as a, np.load(parts) as b:
        assert a.files == b.files
        for k in a.files:
            assert np.array_equal(a[k], b[k]), k


def test_a_chunk_with_other_channels_is_refused(three_stage, tmp_path):
    r = three_stage[1]
    sink = sink_for(tmp_path / "x.npz")
    sink.open(r.info, r.meta)
    sink.write(r.samples(0, 10))
    other = r.samples(10, 20)
    other.channels = {}
    with pytest.raises(ValueError, match="channels"):
        sink.write(other)
    sink.abort()
    assert list(tmp_path.iterdir()) == []


def test_failed_close_keeps_the_older_file(three_stage, tmp_path, monkeypatch):
    import gearnet.sinks.npz as npz
    r = three_stage[1]
    path = tmp_path / "keep.npz"
    path.write_bytes(b"previous")

    def interrupt(*args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr(npz.SampleFile, "copy_into", interrupt)
    with pytest.raises(KeyboardInterrupt):
        write_results(r, path)
    assert path.read_bytes() == b"previous"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["keep.npz"]


# --- the .npz sink streams to disk -------------------------------------------------------------

def test_npz_sink_writes_what_np_savez_writes(three_stage, tmp_path):
    import zipfile
    r = three_stage[1]
    old, new = tmp_path / "old.npz", tmp_path / "new.npz"
    np.savez(old, **npz_arrays(r))  # the sink of before: every sample in memory, one write
    sink = sink_for(new)
    sink.open(r.info, r.meta)
    for chunk in _chunks(r, 1, 7, 50, 51):
        sink.write(chunk)
    sink.close(r.status)
    with np.load(old) as a, np.load(new) as b:
        assert a.files == b.files
        for k in a.files:
            assert a[k].dtype == b[k].dtype and np.array_equal(a[k], b[k]), k
    with zipfile.ZipFile(old) as a, zipfile.ZipFile(new) as b:
        assert [i.filename for i in a.infolist()] == [i.filename for i in b.infolist()]
        assert all(a.read(name) == b.read(name) for name in a.namelist())  # the same .npy bytes
    back = Results.load(new)
    assert back.info == r.info and back.meta == r.meta and back.status == r.status
    for key in ("time", "q", "v", "mesh_force", "mesh_dte"):
        assert np.array_equal(getattr(back, key), getattr(r, key)), key
    assert all(np.array_equal(back.support_force[k], f) for k, f in r.support_force.items())
    assert all(np.array_equal(back.channels[k], c) for k, c in r.channels.items())
    assert back.support_dofs == r.support_dofs and back.mesh_names == r.mesh_names
    assert sorted(p.name for p in tmp_path.iterdir()) == ["new.npz", "old.npz"]


def test_npz_sink_memory_stays_bounded(tmp_path):
    import tracemalloc
    samples, dofs, chunks = 5000, 100, 200
    rng = np.random.default_rng(0)
    chunk = Results(time=np.arange(samples, dtype=float), dof_names=[f"b{i}.x" for i in range(dofs)],
                    q=rng.normal(size=(samples, dofs)), v=None)
    sink = NpzSink(tmp_path / "long.npz")
    tracemalloc.start()
    try:
        sink.open(None, {})
        for _ in range(chunks):
            sink.write(chunk)
        assert not [v for v in vars(sink).values() if isinstance(v, (list, Chunks))]
        sink.close("ok")
        _, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    assert peak < 24 * 2**20, f"{peak / 2**20:.1f} MiB for {chunks * chunk.q.nbytes / 2**20:.0f} MiB of samples"
    with np.load(tmp_path / "long.npz") as z:
        assert z["time"].shape == (samples * chunks,) and "v" not in z.files
        assert np.array_equal(z["time"][-samples:], chunk.time)
    assert [p.name for p in tmp_path.iterdir()] == ["long.npz"]


def test_npz_sink_refuses_a_chunk_of_other_widths(three_stage, tmp_path):
    r = three_stage[1]
    with pytest.raises(ValueError, match=r"support_force/bearing1 has rows of shape \(2,\)"):
        with sink_for(tmp_path / "x.npz") as sink:
            sink.open(r.info, r.meta)
            sink.write(r.samples(0, 5))
            odd = r.samples(5, 9)
            odd.support_force = {**odd.support_force, "bearing1": odd.support_force["bearing1"][:, :2]}
            sink.write(odd)
    assert list(tmp_path.iterdir()) == []


def test_npz_sink_abort_and_a_dead_writers_folder(three_stage, tmp_path):
    r = three_stage[1]
    target = tmp_path / "run.npz"
    target.write_bytes(b"older")
    sink = sink_for(target)
    sink.open(r.info, r.meta)
    sink.write(r.samples(0, 10))
    assert [p for p in tmp_path.iterdir() if p.is_dir()]  # the samples wait in a temporary folder
    sink.abort()
    sink.abort()  # safe to repeat
    assert target.read_bytes() == b"older" and [p.name for p in tmp_path.iterdir()] == ["run.npz"]
    dead = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"], capture_output=True, text=True)
    stale = tmp_path / f".run.npz.{int(dead.stdout)}.0123456789ab.tmp.npz"
    stale.mkdir()
    (stale / "0.raw").write_bytes(b"samples of a killed writer")
    write_results(r, target)
    assert [p.name for p in tmp_path.iterdir()] == ["run.npz"] and np.array_equal(Results.load(target).q, r.q)


def test_rrd_sink_in_chunks(helical, tmp_path):
    from rerun.chunk import RrdReader

    from gearnet.analysis.vibration import split_motion
    from gearnet.sinks.rrd import unit_factor
    m, r = helical
    path = tmp_path / "parts.rrd"
    sink = sink_for(path)
    sink.open(r.info, r.meta)
    for chunk in _chunks(r, 1, 80, 150):
        sink.write(chunk)
    sink.close(r.status)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["parts.rrd"]
    store = RrdReader(path).store()
    body = r.dof_names[0].rsplit(".", 1)[0]
    entity = f"/vibration/shafts/{body}/translation"  # logged at close, from every chunk
    times, values, names = [], [], None
    for c in store.stream().filter(content=entity).to_chunks():
        rb = c.to_record_batch()
        if "SeriesLines:names" in rb.schema.names:
            names = rb.column("SeriesLines:names").to_pylist()[-1]
        if "Scalars:scalars" in rb.schema.names:
            times.append(rb.column("time").cast("int64").to_numpy())
            values += rb.column("Scalars:scalars").to_pylist()
    t = np.concatenate(times)
    order = np.argsort(t, kind="stable")
    v = np.array(values)[order]
    assert np.array_equal(t[order], np.rint(r.time * 1e9).astype(np.int64))
    for k, label in enumerate(names):
        j = r.dof_names.index(label.split(" vibration [")[0])
        assert np.array_equal(v[:, k], split_motion(r.q[:, j], 1e-4)[1] * unit_factor(label)), label
    # the streamed series of every chunk: a mesh force
    name = r.mesh_names[0]
    times = [c.to_record_batch() for c in store.stream().filter(
        content=f"/meshes/force/parallel/{name}").to_chunks()]
    got = np.concatenate([np.asarray(rb.column("Scalars:scalars").to_pylist()).ravel() for rb in times
                          if "Scalars:scalars" in rb.schema.names])
    assert np.array_equal(np.sort(got), np.sort(r.mesh(name) * 1e-3))
    assert "/spectra/shafts/" + body + "/x" in set(store.schema().entity_paths())


def test_recording_from_a_saved_npz(helical, tmp_path):
    from gearnet.sinks.rrd import write_recording
    r = helical[1]
    write_results(r, tmp_path / "r.npz")
    out = write_recording(Results.load(tmp_path / "r.npz"), tmp_path / "r.rrd")
    assert out.stat().st_size > 0


def test_recording_needs_the_model_info(helical, tmp_path):
    from dataclasses import replace
    r = replace(helical[1], info=None)
    with pytest.raises(ValueError, match="info"):
        write_results(r, tmp_path / "r.rrd")
    assert list(tmp_path.iterdir()) == []


def test_recording_skips_the_window_the_report_uses(tmp_path):
    from rerun.chunk import RrdReader

    from gearnet.analysis.window import startup_skip
    from gearnet.sinks.rrd import write_recording
    path = tmp_path / "skip.yaml"
    path.write_text(HELICAL.read_text() + "run: {spectrum_skip: 5 ms}\n")
    m = gearnet.load(path)
    r = m.simulate(0.02, dt=1e-5, method="rk4", output_dt=1e-4)
    assert startup_skip(0.005, r.time[0], r.time[-1]) == (0.005, "spec.run.spectrum_skip")
    out = write_recording(r, tmp_path / "skip.rrd")
    store = RrdReader(out).store()
    docs = [c.to_record_batch() for c in store.stream().filter(content="/spectra/shafts/gear3/peaks").to_chunks()]
    text = next(rb.column("TextDocument:text").to_pylist()[-1][0] for rb in docs
                if "TextDocument:text" in rb.schema.names)
    assert "the first 0.005 s skipped" in text
