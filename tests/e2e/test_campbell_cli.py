"""`gearnet campbell`, called in-process: the crossings table, exit codes, the JSON and the .rrd."""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from conftest import run_cli

ROOT = Path(__file__).resolve().parents[2]
LIN_PARKER = ROOT / "assemblies" / "lin_parker_1999.yaml"


@pytest.fixture
def turning_stage(tmp_path):
    """Lin & Parker's stage driven through its carrier at 1000 rpm (ring held); from about 8000 rpm
    the sun's shaft line reaches its lowest modes."""
    path = tmp_path / "lp_turning.yaml"
    path.write_text(LIN_PARKER.read_text() + "speed: {body: stage1.carrier, value: 1000 rpm}\n")
    return path


def test_table_json_and_recording(capsys, tmp_path, turning_stage):
    """Exit 0; the table on stdout; the JSON holds the grid, the tracked modes, the lines and the
    crossings (each crossing's frequency between its mode's values at the neighbouring speeds);
    the .rrd reads back with its entities, one blueprint, and the modes' samples at every speed."""
    rrd, js = tmp_path / "c.rrd", tmp_path / "c.json"
    code, out, err = run_cli(capsys, "campbell", turning_stage, "--speed", "0:30000:2500 rpm", "--harmonics", 2,
                             "--operating", "8000:12000", "-o", rrd, "--json", js)
    assert code == 0, err
    assert "crossings; operating range 8000 .. 12000 rpm" in out
    assert "margin %" in out.splitlines()[1]
    data = json.loads(js.read_text())
    assert data["speed_rpm"] == pytest.approx(list(np.arange(13) * 2500.0))
    assert len(data["modes"]) == 17 and data["rigid_modes_left_out"] == 1
    assert data["operating_rpm"] == pytest.approx([8000.0, 12000.0], rel=1e-12)  # via rad/s
    names = {ln["name"] for ln in data["excitations"]}
    assert "stage1.carrier.shaft" in names or any("stage1.carrier.shaft" in ln["same"] for ln in data["excitations"])
    assert not any(".mesh" in n for n in names)  # no teeth counts: mesh frequencies 0, no lines
    assert data["crossings"]
    speeds = np.array(data["speed_rpm"])
    by_number = {m["mode"]: m for m in data["modes"]}  # numbered as gearnet modes: the rigid-body mode is 1
    assert sorted(by_number) == list(range(2, 19))
    for c in data["crossings"]:
        f = np.array(by_number[c["mode"]]["frequency_hz"])
        i = min(np.searchsorted(speeds, c["speed_rpm"], side="right") - 1, len(speeds) - 2)
        lo, hi = sorted(f[i:i + 2])
        assert lo - 1e-9 * hi <= c["frequency_hz"] <= hi + 1e-9 * hi
        assert (c["margin_percent"] < 0) == (8000 < c["speed_rpm"] < 12000)

    from rerun.chunk import RrdReader
    reader = RrdReader(str(rrd))
    assert len(reader.recordings()) == 1 and len(reader.blueprints()) == 1
    store = reader.store()
    assert set(store.schema().entity_paths()) >= {"/campbell/modes", "/campbell/excitations",
                                                  "/campbell/crossings", "/info"}
    chunks = store.stream().filter(content="/campbell/modes", components="Scalars:scalars").to_chunks()
    batch = chunks[0].to_record_batch()
    assert "input speed (rpm)" in batch.schema.names
    assert sum(c.to_record_batch().num_rows for c in chunks) == 13


def test_json_to_stdout(capsys, turning_stage):
    """--json - prints the JSON alone on stdout."""
    code, out, err = run_cli(capsys, "campbell", turning_stage, "--speed", "0:1000:500", "--json", "-")
    assert code == 0, err
    assert json.loads(out)["speed_rpm"] == [0.0, 500.0, 1000.0]


@pytest.mark.parametrize("argv, option", [
    (["--speed", "0:100"], "--speed"),
    (["--speed", "0:100:0"], "--speed"),
    (["--speed", "100:0:5"], "--speed"),
    (["--speed", "0:100:5 kg"], "--speed"),
    (["--speed", "0:x:5"], "--speed"),
    (["--speed", "0:100:5", "--operating", "5"], "--operating"),
    (["--speed", "0:100:5", "--operating", "20:10"], "--operating"),
    (["--speed", "0:100:5", "--harmonics", "0"], "--harmonics"),
    (["--speed", "0:100:5", "-o", "c.npz"], "-o"),
])
def test_bad_options_exit_2_with_one_line(capsys, turning_stage, argv, option):
    code, out, err = run_cli(capsys, "campbell", turning_stage, *argv)
    assert code == 2
    lines = [ln for ln in err.splitlines() if "error" in ln]
    assert len(lines) == 1 and option in lines[0], err


def test_file_without_input_speed_exits_2(capsys):
    code, out, err = run_cli(capsys, "campbell", LIN_PARKER, "--speed", "0:100:50")
    assert code == 2
    lines = [ln for ln in err.splitlines() if "error" in ln]  # the rest is the load stage's progress line
    assert len(lines) == 1 and "no input speed" in lines[0]


def test_set_changes_the_model(capsys, turning_stage):
    """--set applies before the diagram: a stiffer planet bearing raises the lowest frequency at 0 rpm."""
    def lowest(*extra):
        code, out, err = run_cli(capsys, "campbell", turning_stage, "--speed", "0:500:500", "--json", "-", *extra)
        assert code == 0, err
        return min(m["frequency_hz"][0] for m in json.loads(out)["modes"])
    assert lowest("--set", "stages.stage1.planet_bearing.stiffness={x: 2e8 N/m, y: 2e8 N/m}") > lowest()
