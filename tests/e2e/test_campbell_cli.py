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


OPERATING = ROOT / "assemblies" / "ren2015_wind_turbine_operating.yaml"


def test_mode_numbers_are_gearnet_modes(capsys):
    """The diagram's mode numbers (JSON, table) are `gearnet modes`' (its rigid-body mode is 1): at
    the file's 17 rpm each numbered mode has the frequency `gearnet modes` gives that number, to
    1e-6 relative (the same linearisation solved twice); the default range is the curve's 9 .. 17 rpm."""
    code, out, err = run_cli(capsys, "modes", OPERATING, "--json")
    assert code == 0, err
    listed = {m["index"]: m["frequency_hz"] for m in json.loads(out)["modes"]}
    code, out, err = run_cli(capsys, "campbell", OPERATING, "--speed", "9:17:8", "--json", "-")
    assert code == 0, err
    data = json.loads(out)
    assert data["operating_rpm"] == pytest.approx([9.0, 17.0], rel=1e-12)
    assert data["rigid_modes_left_out"] == 1 and listed[1] == 0.0
    for mode in data["modes"]:
        assert mode["frequency_hz"][1] == pytest.approx(listed[mode["mode"]], rel=1e-6)
    assert {c["mode"] for c in data["crossings"]} <= set(listed) - {1}
    code, out, err = run_cli(capsys, "campbell", OPERATING, "--speed", "9:17:8")
    assert code == 0, err
    rows = [ln.split() for ln in out.splitlines()[3:] if ln.split() and ln.split()[0][0].isdigit()]
    assert rows and {int(r[1]) for r in rows} == {c["mode"] for c in data["crossings"]}
    assert "operating range 9 .. 17 rpm" in out


def test_loads_speed_on_the_variable_speed_file(capsys):
    """--loads speed follows the operating curve within its 9 .. 17 rpm (exit 0), and a grid beyond it
    is one line naming --loads and the curve's range (exit 2)."""
    code, out, err = run_cli(capsys, "campbell", OPERATING, "--speed", "9:17:8", "--loads", "speed", "--json", "-")
    assert code == 0, err
    assert json.loads(out)["loads"] == "speed"
    code, out, err = run_cli(capsys, "campbell", OPERATING, "--speed", "0:25:5", "--loads", "speed")
    assert code == 2
    lines = [ln for ln in err.splitlines() if "error" in ln]
    assert len(lines) == 1 and "--loads" in lines[0] and "9 .. 17 rpm" in lines[0], err
    assert "value: operating_curve" not in err  # the old hint pointed at a key the file already has


@pytest.mark.parametrize("argv, option", [
    (["--speed", "0:1e10:1e9"], "--speed"),          # beyond an assembly's 954,930 rpm
    (["--speed", "0:1e6:1e5 rad/s"], "--speed"),
    (["--speed", "0:25:1e-6"], "--speed"),           # 25 million speeds
    (["--speed", "0:25:1e-300"], "--speed"),
    (["--speed", "0:25:0.01"], "--speed"),           # 2501 speeds x 36 DOFs over MAX_GRID_SIZE
    (["--speed", "0:25:5", "--harmonics", "1000000"], "--harmonics"),
    (["--speed", "0:25:5", "--harmonics", "51"], "--harmonics"),
    (["--speed", "0:25:5", "--operating", "0:1e7"], "--operating"),
])
def test_out_of_bounds_exit_2_before_any_work(capsys, argv, option):
    """Refused with one line naming the option, before any speed is solved (no progress of the speeds)."""
    code, out, err = run_cli(capsys, "campbell", OPERATING, *argv)
    assert code == 2
    lines = [ln for ln in err.splitlines() if "error" in ln]
    assert len(lines) == 1 and option in lines[0], err
    assert "speeds" not in err.replace(lines[0], "")  # no progress of the diagram's speeds


@pytest.mark.parametrize("option, target", [("-o", "/proc/campbell.rrd"), ("--json", "{tmp}/no/such/folder/c.json"),
                                            ("--json", "{tmp}")])
def test_unwritable_outputs_exit_2_before_any_work(capsys, tmp_path, turning_stage, option, target):
    """An output that cannot be written is refused before the model is loaded: one line naming
    the option and the path, exit 2, no progress of the diagram's speeds."""
    target = target.format(tmp=tmp_path)
    code, out, err = run_cli(capsys, "campbell", turning_stage, "--speed", "0:30000:2500 rpm", option, target)
    assert code == 2
    lines = [ln for ln in err.splitlines() if ln.strip()]
    assert len(lines) == 1 and lines[0].startswith(f"error: {option} ") or f"{option} " in lines[0], err
    assert "speeds" not in err and "Traceback" not in err
