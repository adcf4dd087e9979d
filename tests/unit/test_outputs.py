"""What a run writes (gearnet/output/selection.py): channel patterns from the command line, the assembly's
`outputs` section or the defaults by run length, and the cut of every chunk (issue 9, req. 2)."""
from __future__ import annotations

import numpy as np
import pytest
from conftest import ROOT, write_yaml

import gearnet
from gearnet.cli import main
from gearnet.output.selection import LONG_RUN, LONG_RUN_CHANNELS, run_channels

HELICAL = ROOT / "assemblies" / "helical_pair.yaml"


@pytest.fixture(scope="module")
def model():
    return gearnet.load(HELICAL)


def test_the_patterns_come_from_the_command_line_then_the_assembly_then_the_run_length():
    assert run_channels(["*.force"], {"channels": ["loads.*"]}, 1.0) == ["*.force"]
    assert run_channels(None, {"channels": ["loads.*"]}, 1e4) == ["loads.*"]
    assert run_channels(None, {}, LONG_RUN) is None  # up to 60 s: everything
    assert run_channels(None, {}, LONG_RUN + 1) == list(LONG_RUN_CHANNELS)


def test_a_cut_keeps_the_selected_channels_and_their_bodies_alone(model):
    whole = model.simulate(0.01, dt=1e-5, method="rk4", output_dt=1e-4)
    cut = model.simulate(0.01, dt=1e-5, method="rk4", output_dt=1e-4, channels=["*.force", "gear4.theta", "bearing3.Fx",
                                                                    "loads.input"])
    assert cut.dof_names == ["gear4.theta"] and cut.v is None
    assert np.array_equal(cut.q[:, 0], whole.dof("gear4.theta"))
    assert cut.mesh_names == ["mesh34"] and np.array_equal(cut.mesh_force, whole.mesh_force)
    assert np.isnan(cut.mesh_dte).all()  # the mesh's channel not selected
    assert list(cut.support_force) == ["bearing3"] and cut.support_dofs["bearing3"] == ["x"]
    assert np.array_equal(cut.support_force["bearing3"][:, 0], whole.support_force["bearing3"][:, 0])
    assert list(cut.channels) == ["loads.input"]
    assert cut.meta["channels"] == ["time", "gear4.theta", "mesh34.force", "bearing3.Fx", "loads.input"]


def test_everything_but_the_velocities(model):
    cut = model.simulate(0.01, dt=1e-5, method="rk4", output_dt=1e-4, channels=list(LONG_RUN_CHANNELS))
    whole = model.simulate(0.01, dt=1e-5, method="rk4", output_dt=1e-4)
    assert cut.v is None and cut.dof_names == whole.dof_names and np.array_equal(cut.q, whole.q)
    assert "channels" in cut.meta and not any(n.endswith(".velocity") for n in cut.meta["channels"])


def test_a_pattern_that_matches_nothing_is_named_before_any_work(model):
    with pytest.raises(KeyError, match=r"no channel '\*\.forse'"):
        model.simulate(0.01, channels=["*.forse"])


@pytest.mark.parametrize("suffix", [".zarr", ".csv", ".parquet"])
def test_channel_outputs_hold_the_selected_channels_alone(model, tmp_path, suffix):
    from gearnet.sinks import sink_for
    path = tmp_path / f"run{suffix}"
    model.stream(0.01, [sink_for(path)], dt=1e-5, method="rk4", output_dt=1e-4, channels=["mesh34.force", "loads.*"])
    if suffix == ".zarr":
        import zarr
        names = sorted(zarr.open_group(str(path), mode="r").array_keys())
        back = gearnet.open(path)
        assert back.mesh_names == ["mesh34"] and sorted(back.channels) == ["loads.generator", "loads.input"]
    elif suffix == ".csv":
        names = sorted(h.split(" [")[0] for h in path.read_text().splitlines()[0].split(","))
    else:
        import pyarrow.parquet as pq
        names = sorted(pq.read_schema(path).names)
    assert names == ["loads.generator", "loads.input", "mesh34.force", "time"]


def test_the_outputs_section_and_the_command_line(tmp_path, capsys):
    text = HELICAL.read_text() + "outputs:\n  channels: ['*.force']\n  interval: 0.5 ms\n"
    path = write_yaml(tmp_path, "helical.yaml", text)
    assert gearnet.load(path).spec.run["output_dt"] == pytest.approx(5e-4)
    out = tmp_path / "r.csv"
    assert main(["run", str(path), "--t-end", "0.01", "-o", str(out), "--quiet"]) == 0
    header = out.read_text().splitlines()[0]
    assert header == "time [s],mesh34.force [N]" and len(out.read_text().splitlines()) == 1 + 21
    assert main(["run", str(path), "--t-end", "0.01", "-o", str(out), "--quiet",
                 "--channels", "loads.*,!loads.input"]) == 0
    assert out.read_text().splitlines()[0] == "time [s],loads.generator [N m]"
    capsys.readouterr()
    assert main(["run", str(path), "--t-end", "0.01", "-o", str(out), "--channels", "gear9.*"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err[-1].startswith("gearnet run: error: --channels: no channel 'gear9.*'"), err
    assert not any("integrate" in line for line in err)  # refused before the run
