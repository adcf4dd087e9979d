"""The catalogue of a run's channels (gearnet/output/channels.py): one naming and unit for every output,
selection by patterns in order with "!" exclusions, and Results without velocities (v None)
through the catalogue, the table, the sinks, Results.load, gearnet.open and the sweep's
statistics."""
from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

import gearnet
from gearnet.output.channels import Layout, channel_unit, select
from gearnet.output.results import Results
from gearnet.output.sink import Chunks
from gearnet.output.table import columns
from gearnet.sinks import sink_for, write_results
from gearnet.sweep.channels import channel_series, window_stats

ROOT = Path(__file__).resolve().parents[2]
REN = ROOT / "assemblies" / "ren2015_wind_turbine.yaml"


@pytest.fixture(scope="module")
def run():
    """The wind turbine gearbox for 2 ms: DOFs, meshes, bearings, shafts, loads and the wind."""
    return gearnet.load(REN).simulate(2e-3, dt=1e-5, method="rk4", output_dt=1e-4)


@pytest.fixture(scope="module")
def no_velocities(run):
    return replace(run, v=None)


def test_the_catalogue_names_and_units(run):
    units = {c.name: c.unit for c in Layout.of(run).channels}
    assert list(units)[0] == "time" and units["time"] == "s"
    assert units["gear1.x"] == "m" and units["gear1.theta"] == "rad"
    assert units["gear1.x.velocity"] == "m/s" and units["gear1.theta.velocity"] == "rad/s"
    assert units["mesh12.force"] == "N" and units["mesh12.dte"] == "m"
    assert units["gear1_bearing.Fx"] == units["gear1_bearing.Fy"] == "N" and units["main_shaft.T"] == "N m"
    assert units["loads.rotor_torque"] == "N m" and units["wind.speed"] == "m/s"
    assert units["gear1_bearing.loaded_elements"] == "1"
    assert channel_unit("coupling.twist") == "rad" and channel_unit("something.else") == ""
    assert not [n for n in units if n.endswith((".v", ".fx", ".torque"))]


def test_every_output_uses_the_catalogue_names(run):
    catalogue = [c.name for c in Layout.of(run).channels]
    assert [name for name, _, _ in columns(run, velocities=True)] == catalogue
    assert [name for name, _, _ in columns(run)] == [n for n in catalogue if not n.endswith(".velocity")]
    series = channel_series(run)
    assert list(series) == catalogue[1:]
    assert {name: unit for name, (_, unit) in series.items()} == {c.name: c.unit for c in Layout.of(run).channels[1:]}


NAMES = ["time", "gear1.x", "gear1.theta", "gear1.x.velocity", "gear1.theta.velocity", "mesh12.force",
         "mesh12.dte", "mesh34.force", "wind.speed"]


@pytest.mark.parametrize("patterns, expected", [
    (["*"], NAMES),
    (["*", "!*.velocity"], [n for n in NAMES if not n.endswith(".velocity")]),
    (["!*.velocity"], [n for n in NAMES if not n.endswith(".velocity")]),  # an exclusion first: from all
    (["*.force", "!mesh12.*"], ["mesh34.force"]),
    (["*", "!mesh12.*", "mesh12.force"], [n for n in NAMES if n != "mesh12.dte"]),  # later ones override
    (["wind.speed", "gear1.*", "!gear1.theta*"], ["gear1.x", "gear1.x.velocity", "wind.speed"]),  # catalogue order
    ("mesh*.force", ["mesh12.force", "mesh34.force"]),
])
def test_select_in_order_with_exclusions(patterns, expected):
    assert select(NAMES, patterns) == expected


def test_a_pattern_that_matches_nothing_names_the_closest_channel():
    with pytest.raises(KeyError, match=r"no channel 'mesh12\.forc' \(did you mean 'mesh12\.force'\?\)"):
        select(NAMES, ["*", "mesh12.forc"])
    with pytest.raises(KeyError, match=r"no channel '!\*\.velocty'"):
        select(NAMES, ["*", "!*.velocty"])
    assert select(NAMES, ["mesh12.forc", "wind.*"], strict=False) == ["wind.speed"]


def test_layout_select_keeps_time_first(run):
    chosen = Layout.of(run).select(["*.force", "!mesh12.*"])
    assert chosen[0].name == "time" and "mesh12.force" not in [c.name for c in chosen]
    assert all(c.name == "time" or c.name.endswith(".force") for c in chosen)


# --- velocities not recorded (v None) ----------------------------------------------------------

def test_results_without_velocities(no_velocities):
    r = no_velocities
    assert r.samples(2, 5).v is None and len(r.samples(2, 5).time) == 3
    with pytest.raises(ValueError, match="no velocities"):
        r.velocity("gear1.x")
    with pytest.raises(KeyError, match="no DOF 'gear9.x'"):
        r.velocity("gear9.x")
    names = [c.name for c in Layout.of(r).channels]
    assert "gear1.x" in names and not [n for n in names if n.endswith(".velocity")]
    assert not [name for name, _, _ in columns(r, velocities=True) if name.endswith(".velocity")]
    assert not [n for n in channel_series(r) if n.endswith(".velocity")]
    stats, units, n, unmatched = window_stats(r, 0.0, ["*.theta", "*.velocity"])
    assert "gear1.theta.mean" in stats and not [k for k in stats if ".velocity." in k]
    assert n == len(r.time) and unmatched == [("*.velocity", "")]


def test_chunks_join_without_velocities(no_velocities):
    chunks = Chunks()
    for start in range(0, len(no_velocities.time), 6):
        chunks.add(no_velocities.samples(start, start + 6))
    joined = chunks.joined()
    assert joined.v is None and np.array_equal(joined.q, no_velocities.q)
    with pytest.raises(ValueError, match="channels differ"):
        chunks.add(replace(no_velocities.samples(0, 2), v=no_velocities.q[:2]))


def test_npz_without_velocities_round_trips(no_velocities, tmp_path):
    path = write_results(no_velocities, tmp_path / "r.npz")
    with np.load(path) as z:
        assert "v" not in z.files and "q" in z.files
    back = Results.load(path)
    assert back.v is None and np.array_equal(back.q, no_velocities.q)
    assert gearnet.open(path).v is None
    part = gearnet.open(path, channels=["*", "!*.dte"])
    assert part.v is None and np.array_equal(part.q, no_velocities.q) and np.isnan(part.mesh_dte).all()
    with pytest.raises(KeyError, match="no channel 'gear1.x.velocity'"):
        gearnet.open(path, channels=["gear1.x.velocity"])


def test_zarr_and_tables_without_velocities(no_velocities, tmp_path):
    pytest.importorskip("zarr")
    r = no_velocities
    sink = sink_for(tmp_path / "r.zarr", block_bytes=1, flush_seconds=0)
    sink.open(r.info, r.meta)
    for start in range(0, len(r.time), 7):
        sink.write(r.samples(start, start + 7))
    sink.close(r.status)
    back = gearnet.open(tmp_path / "r.zarr")
    assert back.v is None and np.array_equal(back.q, r.q) and np.array_equal(back.mesh_force, r.mesh_force)
    with pytest.raises(ValueError, match="channels differ"):
        with sink_for(tmp_path / "other.zarr") as other:
            other.open(r.info, r.meta)
            other.write(r.samples(0, 3))
            other.write(replace(r.samples(3, 6), v=r.q[3:6]))
    with pytest.raises(ValueError, match="time, q and v"):
        with sink_for(tmp_path / "bad.zarr") as bad:
            bad.open(r.info, r.meta)
            bad.write(replace(r.samples(0, 3), v=r.q[:2]))
    csv = write_results(r, tmp_path / "r.csv", velocities=True)
    assert "velocity" not in csv.read_text().splitlines()[0]
