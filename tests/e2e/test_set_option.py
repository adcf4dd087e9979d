"""`--set KEY=VALUE` on info, modes, run and report: the run equals that of the hand-edited file,
sample for sample; a wrong key is one `--set KEY: message` line and exit code 2."""
import json
from pathlib import Path

import numpy as np

from gearnet.cli import main

ROOT = Path(__file__).resolve().parents[2]
REN = ROOT / "assemblies" / "ren2015_wind_turbine.yaml"
SETS = ["loads.rotor_torque.wind.mean=9 m/s", "loads.rotor_torque.wind.seed=3",
        "stages.stage1.sun_mesh.damping_ratio=0.08"]


def run_cli(capsys, *argv):
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


def sets(*pairs):
    return [a for p in pairs for a in ("--set", p)]


def test_run_with_set_equals_the_edited_file(tmp_path, capsys):
    text = REN.read_text()
    for old, new in (("mean: 12 m/s", "mean: 9 m/s"), ("seed: 2015", "seed: 3"),
                     ("sun_mesh:  {varying_stiffness", "sun_mesh:  {damping_ratio: 0.08, varying_stiffness")):
        assert text.count(old) == 1
        text = text.replace(old, new)
    hand = tmp_path / "edited.yaml"
    hand.write_text(text)
    common = ["--t-end", "0.01", "--output-dt", "1e-4"]
    code, out, err = run_cli(capsys, "run", REN, *common, *sets(*SETS), "-o", tmp_path / "set.npz")
    assert code == 0, err
    code, out, err = run_cli(capsys, "run", hand, *common, "-o", tmp_path / "hand.npz")
    assert code == 0, err
    with np.load(tmp_path / "set.npz") as a, np.load(tmp_path / "hand.npz") as b:
        assert np.array_equal(a["q"], b["q"]) and np.array_equal(a["v"], b["v"])
        assert np.array_equal(a["channel/wind.speed"], b["channel/wind.speed"])


def test_info_and_modes_take_set(capsys):
    code, out, err = run_cli(capsys, "info", REN, "--json", "--set", "speed.value=8.5 rpm")
    assert code == 0, err
    assert json.loads(out)["input_speed"]["rpm"] == 8.5
    lp = ROOT / "assemblies" / "lin_parker_1999.yaml"
    code, out, err = run_cli(capsys, "modes", lp, "--json")
    base = json.loads(out)["modes"][-1]["frequency_hz"]
    code, out, err = run_cli(capsys, "modes", lp, "--json", "--set", "stages.stage1.sun.mass=2 * 0.4 kg")
    assert code == 0, err
    assert json.loads(out)["modes"][-1]["frequency_hz"] != base


def test_report_takes_set(capsys):
    code, out, err = run_cli(capsys, "report", REN, "--t-end", "0.2", "--set", "speed.value=15 rpm")
    assert code == 0, err
    assert "0.2500" in out  # hub.shaft: 15 rpm = 0.25 Hz


def test_wrong_keys_are_reported_like_yaml_errors(capsys):
    code, out, err = run_cli(capsys, "run", REN, *sets("connectors.main_shaft.stifness=1e8",
                                                       "loads.rotor_torque.wind.mean=9 kg"))
    assert code == 2
    assert err.splitlines() == ["--set connectors.main_shaft.stifness: unknown key (did you mean 'stiffness'?)",
                                "--set loads.rotor_torque.wind.mean: '9 kg' is a mass, expected speed (m/s)"]
    code, out, err = run_cli(capsys, "info", REN, "--set", "bodies.gaer1.mass=1 kg")
    assert code == 2 and err.startswith("--set bodies.gaer1: no body 'gaer1' in the file (did you mean 'gear1'?)")


def test_a_run_with_set_names_its_default_output_after_the_overrides(tmp_path, monkeypatch, capsys):
    """Without -o, a run with --set writes <stem>.set-<hash>.rrd, says which overrides it holds, and
    never replaces the run of the file as it is (<stem>.rrd) or of other overrides."""
    import hashlib
    monkeypatch.chdir(tmp_path)
    model = ROOT / "assemblies" / "helical_pair.yaml"
    common = ["--t-end", "0.001", "--output-dt", "1e-4"]
    assert run_cli(capsys, "run", model, *common)[0] == 0
    plain = (tmp_path / "helical_pair.rrd").read_bytes()
    one = ["loads.input.value=40 kN*m"]
    code, out, err = run_cli(capsys, "run", model, *common, *sets(*one))
    assert code == 0, err
    named = tmp_path / f"helical_pair.set-{hashlib.sha256(one[0].encode()).hexdigest()[:8]}.rrd"
    assert named.is_file() and (tmp_path / "helical_pair.rrd").read_bytes() == plain
    assert "overrides:        loads.input.value=40 kN*m" in out
    assert f"saved:            {named}\n" in out
    code, out, err = run_cli(capsys, "run", model, *common, *sets(*one))  # the same overrides: the same file
    assert code == 0 and f"saved:            {named} (replaced the older file)" in out, err
    code, out, err = run_cli(capsys, "run", model, *common, *sets("loads.input.value=30 kN*m"))
    assert code == 0, err
    assert len(list(tmp_path.glob("helical_pair.set-*.rrd"))) == 2
