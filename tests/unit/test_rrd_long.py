"""The .rrd sink's long-run path (gearnet.sinks.rrd.long_run), forced with few samples by lowering
its thresholds: envelopes that bound every bin's samples, Welch spectra averaged as the chunks
come (equal to scipy's Welch of the analysed window), a full-rate window of the last seconds, and
buffers that stay bounded while chunks keep coming. Read back with rerun.chunk.RrdReader."""
from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

import gearnet

ROOT = Path(__file__).resolve().parents[2]
HELICAL = ROOT / "assemblies" / "helical_pair.yaml"
T_END, OUTPUT_DT = 0.2, 1e-4
SHORT_MAX, MAX_BINS, DETAIL_S = 500, 100, 0.02


@pytest.fixture(scope="module")
def run():
    m = gearnet.load(HELICAL)
    return m, m.simulate(T_END, dt=1e-5, method="rk4", output_dt=OUTPUT_DT)


def _sink(path, **kw):
    from gearnet.sinks.rrd import RrdSink
    return RrdSink(path, short_max_samples=SHORT_MAX, max_bins=MAX_BINS, detail_seconds=DETAIL_S, **kw)


def _feed(sink, r, meta, sizes=(137, 61, 250)):
    sink.open(r.info, meta)
    a, k = 0, 0
    while a < len(r.time):
        n = sizes[k % len(sizes)]
        sink.write(replace(r.samples(a, a + n), v=None))  # the sink never needs v
        a, k = a + n, k + 1
    return sink.close(r.status)


@pytest.fixture(scope="module")
def long_rec(run, tmp_path_factory):
    from rerun.chunk import RrdReader
    m, r = run
    path = tmp_path_factory.mktemp("long") / "long.rrd"
    sink = _sink(path)
    _feed(sink, r, dict(r.meta, t_end=T_END, t0=0.0))
    return r, RrdReader(path).store()


def _scalars(store, entity):
    times, values = [], []
    for c in store.stream().filter(content=entity, components="Scalars:scalars").to_chunks():
        rb = c.to_record_batch()
        if "Scalars:scalars" in rb.schema.names:
            times.append(rb.column("time").cast("int64").to_numpy())
            values += rb.column("Scalars:scalars").to_pylist()
    t = np.concatenate(times)
    order = np.argsort(t, kind="stable")
    return t[order], np.array(values, dtype=float)[order]


def _static(store, entity, component):
    for c in store.stream().filter(content=entity).to_chunks():
        rb = c.to_record_batch()
        if component in rb.schema.names:
            return rb.column(component).to_pylist()[-1]
    raise AssertionError(f"no {component} on {entity}")


def test_envelopes_bound_each_bin(long_rec):
    r, store = long_rec
    k = math.ceil(len(r.time) / MAX_BINS)  # samples per bin
    name = r.mesh_names[0]
    checks = [(f"/meshes/force/parallel/{name}", (r.mesh(name) * 1e-3)[:, None])]
    cols = [j for j, d in enumerate(r.dof_names) if d.startswith("gear3.") and d.rsplit(".", 1)[1] in "xyz"]
    checks.append(("/dofs/shafts/gear3/translation", r.q[:, cols] * 1e6))
    for entity, x in checks:
        names = _static(store, entity, "SeriesLines:names")
        assert [n.split(" [")[0].rsplit(" ", 1)[1] for n in names[:3]] == ["min", "mean", "max"]
        t, v = _scalars(store, entity)
        bins = -(-len(r.time) // k)
        assert len(t) == bins
        for i in range(bins):
            s = slice(i * k, (i + 1) * k)
            lo, mean, hi = v[i].reshape(-1, 3).T
            assert np.array_equal(lo, x[s].min(axis=0)) and np.array_equal(hi, x[s].max(axis=0)), (entity, i)
            np.testing.assert_allclose(mean, x[s].mean(axis=0), rtol=1e-12, atol=1e-12 * np.abs(x).max())
            assert t[i] == int(np.rint(r.time[s].mean() * 1e9))
    assert not [e for e in store.schema().entity_paths() if e.startswith("/vibration/")]


def test_welch_spectra_as_the_run_streamed(long_rec):
    from gearnet.analysis.spectrum import welch_amplitude_spectrum
    from gearnet.analysis.window import first_sample, startup_skip
    r, store = long_rec
    paths = set(store.schema().entity_paths())
    for e in ("x", "y", "theta", "x_db", "x_db_full", "peaks"):
        assert f"/spectra/shafts/gear3/{e}" in paths
    skip, _ = startup_skip(r.info.run.get("spectrum_skip"), 0.0, T_END)
    x = r.dof("gear3.x")[first_sample(r.time, skip):] * 1e6
    doc = _static(store, "/spectra/shafts/gear3/peaks", "TextDocument:text")[0]
    nperseg = int(round(float(doc.split("Hann segments of ")[1].split(" s")[0]) / OUTPUT_DT))
    f, a, segments = welch_amplitude_spectrum(x, OUTPUT_DT, nperseg)
    assert f"Welch: {segments} Hann segments" in doc and "averaged as the run streamed" in doc
    bars = _static(store, "/spectra/shafts/gear3/x", "BarChart:values")
    abscissa = _static(store, "/spectra/shafts/gear3/x", "BarChart:abscissa")
    got, fx = np.asarray(bars[0]["buffer"], dtype=float), np.asarray(abscissa[0]["buffer"], dtype=float)
    idx = np.searchsorted(f, fx)
    assert np.allclose(f[idx], fx) and got.size > 3
    np.testing.assert_allclose(got, a[idx], rtol=1e-9)


def test_detail_window_is_the_last_seconds(long_rec):
    r, store = long_rec
    n = math.ceil(DETAIL_S / OUTPUT_DT - 1e-9) + 1
    name = r.mesh_names[0]
    t, v = _scalars(store, f"/detail/meshes/force/parallel/{name}")
    assert np.array_equal(t, np.rint(r.time[-n:] * 1e9).astype(np.int64))
    assert np.array_equal(v[:, 0], r.mesh(name)[-n:] * 1e-3)
    t, _ = _scalars(store, "/detail/vibration/shafts/gear3/translation")
    assert t[0] == int(np.rint(r.time[-n] * 1e9)) and len(t) == n
    info = _static(store, "/info", "TextDocument:text")[0]
    assert f"detail {r.time[-n]:.6g} - {r.time[-1]:.6g} s" in info
    assert "/orbits/shafts/gear3/path" in set(store.schema().entity_paths())


def test_unknown_length_switches_when_the_threshold_is_passed(run, tmp_path):
    from rerun.chunk import RrdReader
    r = run[1]
    meta = {k: v for k, v in r.meta.items() if k != "t_end"}
    path = _feed(_sink(tmp_path / "unknown.rrd"), r, meta)
    paths = set(RrdReader(path).store().schema().entity_paths())
    assert "/dofs/shafts/gear3/translation" in paths and "/detail/vibration/shafts/gear3/translation" in paths
    assert "/vibration/shafts/gear3/translation" not in paths


def test_buffers_stay_bounded_while_chunks_keep_coming(run, tmp_path, monkeypatch):
    from gearnet.sinks.rrd import series
    monkeypatch.setattr(series, "SEND_BINS", 16)
    r = run[1]
    chunk, repeats = 250, 40
    n_total = repeats * chunk * (len(r.time) // chunk)
    meta = dict(r.meta, t0=0.0, t_end=(n_total - 1) * OUTPUT_DT)
    sink = _sink(tmp_path / "bounded.rrd")
    sink.open(r.info, meta)
    done, seen = 0, []
    for _ in range(repeats):
        for a in range(0, len(r.time) - chunk + 1, chunk):
            part = r.samples(a, a + chunk)
            sink.write(replace(part, time=(done + np.arange(chunk)) * OUTPUT_DT, v=None))
            done += chunk
            seen.append(sink.buffered)
    long = sink.long
    entities = len(long.series.envelopes)
    detail = math.ceil(DETAIL_S / OUTPUT_DT - 1e-9) + 1
    for b in seen[len(seen) // 4:]:
        assert b["detail"] <= detail + chunk
        assert b["welch"] < long.spectra.nperseg
        assert b["series"] <= entities * (long.bin_samples + 16)
    assert seen[-1]["detail"] <= seen[len(seen) // 2]["detail"] + chunk
    assert sink.close(r.status).stat().st_size > 0
