"""Overrides (`--set KEY=VALUE`, gearnet.load(..., overrides=...)): the same model as the edited
file, bit for bit; and every wrong key or value reported like a YAML error, at `--set KEY`."""
from pathlib import Path

import numpy as np
import pytest

import gearnet
from gearnet.errors import SpecError, SpecErrors
from gearnet.input.overrides import Override, apply_overrides, parse_override, split_key
from gearnet.input.yamlio import load_yaml

ROOT = Path(__file__).resolve().parents[2]
REN = ROOT / "assemblies" / "ren2015_wind_turbine.yaml"

# (--set, the same change made by hand in the file: old text -> new text)
CHANGES = [
    ("loads.rotor_torque.wind.mean=9 m/s", "mean: 12 m/s", "mean: 9 m/s"),
    ("loads.rotor_torque.wind.seed=3", "seed: 2015", "seed: 3"),
    ("connectors.main_shaft.stiffness=2e8 N*m/rad", "stiffness: 1.5e8 N*m/rad", "stiffness: 2e8 N*m/rad"),
    ("stages.stage1.sun_mesh.damping_ratio=0.08", "sun_mesh:  {varying_stiffness: rectangular,",
     "sun_mesh:  {damping_ratio: 0.08, varying_stiffness: rectangular,"),
    # a key the file does not spell: the library part gives it
    ("bodies.gear1.face_width=210 mm", "gear1: {part: ren2015.gear1, eccentricity: 20 um}",
     "gear1: {part: ren2015.gear1, eccentricity: 20 um, face_width: 210 mm}"),
    ("stages.stage1.ring_support.stiffness.theta=2e10 N*m/rad", "theta: 1.0e10 N*m/rad}", "theta: 2e10 N*m/rad}"),
]


def edited(tmp_path) -> Path:
    text = REN.read_text()
    for _, old, new in CHANGES:
        assert text.count(old) == 1, old
        text = text.replace(old, new)
    path = tmp_path / REN.name
    path.write_text(text)
    return path


def short_run(model):
    return model.simulate(0.005, dt=1e-5, method="rk4", output_dt=1e-4)


def test_set_equals_the_edited_file_bit_for_bit(tmp_path):
    by_set = gearnet.load(REN, overrides=[c[0] for c in CHANGES])
    by_hand = gearnet.load(edited(tmp_path))
    plain = gearnet.load(REN)
    a, b, c = short_run(by_set), short_run(by_hand), short_run(plain)
    assert a.status == b.status == "ok"
    assert np.array_equal(a.q, b.q) and np.array_equal(a.v, b.v)
    assert np.array_equal(a.channels["wind.speed"], b.channels["wind.speed"])
    assert not np.array_equal(a.q, c.q)  # the overrides did change the model
    assert np.array_equal(by_set.compiled.K, by_hand.compiled.K)


def test_mapping_form_and_python_values():
    m = gearnet.load(REN, overrides={"loads.rotor_torque.wind.mean": "9 m/s", "loads.rotor_torque.wind.seed": 3})
    load = m.spec.loads["rotor_torque"]
    assert load.mean_speed == pytest.approx(9.0) and load.seed == 3


def test_values_are_read_as_yaml():
    assert parse_override("a.b=9 m/s").value == "9 m/s"
    assert parse_override("a.b=3").value == 3
    assert parse_override("a.b=on").value is True
    assert parse_override("a.b=[0, 120 deg]").value == [0, "120 deg"]
    assert parse_override("a.b={x: 1e8, y: 2}").value == {"x": "1e8", "y": 2}
    assert parse_override("a.b=x=y").value == "x=y"  # the first '=' splits
    assert split_key("stages.s.planet_angles[1]") == ["stages", "s", "planet_angles", "1"]


def test_the_file_tree_is_not_changed():
    doc = load_yaml(REN)
    errors = []
    out = apply_overrides(doc, ["loads.rotor_torque.wind.seed=3", "bodies.gear1.face_width=1 m"], errors)
    assert not errors
    assert doc["loads"]["rotor_torque"]["wind"]["seed"] == 2015 and "face_width" not in doc["bodies"]["gear1"]
    assert out["loads"]["rotor_torque"]["wind"]["seed"] == 3
    assert out["bodies"]["gear1"].where("face_width") == (None, None, "--set bodies.gear1.face_width")
    assert out["bodies"]["gear1"].where("part") == doc["bodies"]["gear1"].where("part")  # the file's keys keep theirs


def test_list_items(tmp_path):
    path = tmp_path / "lp.yaml"
    path.write_text((ROOT / "assemblies" / "lin_parker_1999.yaml").read_text().replace(
        "planets: 3", "planets: 3\n    planet_angles: [0 deg, 120 deg, 240 deg]"))
    m = gearnet.load(path, overrides=["stages.stage1.planet_angles.1=2.0944 rad"])
    assert m.spec.stages["stage1"].planet_angles[1] == pytest.approx(2.0944)
    with pytest.raises(SpecErrors) as exc:
        gearnet.load(path, overrides=["stages.stage1.planet_angles[5]=1"])
    assert str(exc.value) == "--set stages.stage1.planet_angles[5]: no item 5: the list has 3 items (0..2)"


def errors_of(*overrides):
    with pytest.raises(SpecErrors) as exc:
        gearnet.load(REN, overrides=list(overrides))
    return [str(e) for e in exc.value.errors]


def test_wrong_keys_and_values_are_located_at_the_set_key():
    assert errors_of("connectors.main_shaft.stifness=1e8") == [
        "--set connectors.main_shaft.stifness: unknown key (did you mean 'stiffness'?)"]
    (msg,) = errors_of("connectors.main_shft.stiffness=1e8")
    assert msg.startswith("--set connectors.main_shft: no connector 'main_shft' in the file "
                          "(did you mean 'main_shaft'?)")
    (msg,) = errors_of("conectors.main_shaft.stiffness=1e8")
    assert msg.startswith("--set conectors: unknown top-level key (did you mean 'connectors'?)")
    assert errors_of("loads.rotor_torque.wind.mean=9 kg") == [
        "--set loads.rotor_torque.wind.mean: '9 kg' is a mass, expected speed (m/s)"]
    assert errors_of("loads.rotor_torque.wnd.mean=9 m/s") == [
        "--set loads.rotor_torque.wnd: unknown key (did you mean 'wind'?)"]
    assert errors_of("stages.stage1.sun_mesh.damping_ratio=-1") == [
        "--set stages.stage1.sun_mesh.damping_ratio: must not be negative"]
    assert errors_of("bodies.gear1.teeth=10.5") == ["--set bodies.gear1.teeth: 10.5 is not an integer"]
    assert errors_of("speed.value.x=1") == ["--set speed.value: is '17 rpm', not a mapping: set speed.value whole"]
    assert errors_of("speed") == ["--set speed: expected KEY=VALUE (e.g. loads.rotor_torque.wind.seed=3)"]
    (msg,) = errors_of("speed.value=[1,")
    assert msg.startswith("--set speed.value: cannot read the value '[1,' as YAML")


def test_every_problem_at_once_with_the_files_own():
    errs = errors_of("connectors.main_shaft.stifness=1", "bodies.gaer1.mass=3 kg", "options.gravity=maybe")
    assert len(errs) == 3
    assert any(e.startswith("--set bodies.gaer1: no body 'gaer1'") for e in errs)
    assert "--set options.gravity: maybe is not true/false" in errs


def test_a_located_override_names_its_file_and_line():
    o = Override("loads.rotor_torque.wind.mean", "9 kg", file="s.yaml", line=7, prefix="grid.")
    with pytest.raises(SpecErrors) as exc:
        gearnet.load(REN, overrides=[o])
    assert str(exc.value) == "s.yaml:7: grid.loads.rotor_torque.wind.mean: '9 kg' is a mass, expected speed (m/s)"
    assert isinstance(exc.value.errors[0], SpecError)


# --- issue 15: a value is read as the file reader reads a file --------------------------------------

def _bomb(levels=9, width=9) -> str:
    """A flow-style "billion laughs" value: width**levels strings from a few hundred bytes."""
    parts = ["&a0 [" + ", ".join(["lol"] * width) + "]"]
    parts += [f"&a{i} [" + ", ".join([f"*a{i - 1}"] * width) + "]" for i in range(1, levels)]
    return "[" + ", ".join(parts) + "]"


def test_an_alias_bomb_in_a_value_is_refused_at_the_cap():
    # 9**9 = 387 million values from ~450 bytes: before the cap it reached 3.8 GB.
    value = _bomb()
    assert len(value) < 500
    (msg,) = errors_of(f"description={value}")
    assert msg.startswith("--set description: cannot read the value '[&a0 [lol, lol")
    assert "the value expands to more than 200000 values, the limit" in msg and len(msg) < 300


def test_a_value_at_the_cap_is_still_read():
    # 9**5 = 59,049 strings (plus the lists): under the cap of 200,000, read whole.
    assert len(parse_override(f"a={_bomb(levels=5)}").value) == 5


@pytest.mark.parametrize("value, fragment", [
    ("!!set {a, b}", "the YAML tag '!!set' has no place in a value"),
    ("!!binary aGVsbG8=", "the YAML tag '!!binary'"),
    ("!!python/object:os.system x", "the YAML tag '!!python/object:os.system'"),
    ("[1, !x 2]", "the YAML tag '!x'"),
    ("&a [*a]", "recursive alias is not supported"),  # was a RecursionError, exit 3
    ("&a {x: *a}", "recursive alias is not supported"),
    ("{a: 1, a: 2}", "duplicate key"),
])
def test_tags_recursive_aliases_and_duplicates_are_refused(value, fragment):
    with pytest.raises(SpecError) as exc:
        parse_override(f"stages.stage1.planet_angles={value}")
    assert exc.value.key == "--set stages.stage1.planet_angles"
    assert fragment in exc.value.message


@pytest.mark.parametrize("value, fragment", [
    ("nowhere", "the library folder 'nowhere' does not exist"),
    ("ren2015_wind_turbine.yaml", "the library folder 'ren2015_wind_turbine.yaml' is not a folder"),
    ("3", "'3' is not a folder name"),
])
def test_a_library_that_is_not_a_folder_is_refused(value, fragment):
    (msg,) = errors_of(f"library={value}")
    assert msg.startswith("--set library: ") and fragment in msg


def test_a_library_list_names_its_item(tmp_path):
    (tmp_path / "parts").mkdir()
    path = tmp_path / "model.yaml"
    path.write_text(REN.read_text() + "library: [parts, missing]\n")
    with pytest.raises(SpecErrors) as exc:
        gearnet.load(path)
    (err,) = exc.value.errors
    assert (err.file, err.key) == (str(path), "library[1]") and err.line == REN.read_text().count("\n") + 1
    assert "the library folder 'missing' does not exist" in err.message


def test_a_long_key_is_cut_in_its_message():
    for key in ("x" * 700, "connectors.main_shaft." + "x" * 700, "connectors." + "x" * 700 + ".stiffness"):
        (msg,) = errors_of(f"{key}=3")
        head = msg.split(": ", 1)[0]
        assert head.endswith("...") and len(head) <= 120 and key.startswith(head[len("--set "):-3]), msg
        assert len(msg) < 600
