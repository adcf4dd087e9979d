import textwrap

import pytest

from gearnet.errors import SpecError, SpecErrors
from gearnet.input.yamlio import LocatedList, LocatedMap, deep_merge, load_yaml, located_from_python, parse_yaml

MODEL = """\
# gearbox
name: demo
stages:
  stage1:
    sun:
      teeth: 20
      module: 2 mm
    planets:
      - teeth: 31
      - teeth: 32
    phases: [0, 120,
      240]
"""


def write(tmp_path, text, name="a.yaml"):
    path = tmp_path / name
    path.write_text(textwrap.dedent(text))
    return path


def spec_error(tmp_path, text):
    with pytest.raises(SpecError) as info:
        load_yaml(write(tmp_path, text))
    return info.value


def test_spec_error_str():
    err = SpecError("must be a positive integer", "a.yaml", 12, "stage1.sun.teeth")
    assert str(err) == "a.yaml:12: stage1.sun.teeth: must be a positive integer"
    assert (err.message, err.file, err.line, err.key) == (
        "must be a positive integer", "a.yaml", 12, "stage1.sun.teeth")
    assert str(SpecError("bad", file="a.yaml")) == "a.yaml: bad"
    assert str(SpecError("bad", key="x.y")) == "x.y: bad"
    assert str(SpecError("bad", line=3)) == "3: bad"
    assert str(SpecError("bad")) == "bad"


def test_spec_errors_joins_lines():
    errors = [SpecError("one", "a.yaml", 1, "x"), SpecError("two", "a.yaml", 2)]
    collected = SpecErrors(errors)
    assert collected.errors == errors
    assert str(collected) == "a.yaml:1: x: one\na.yaml:2: two"


def test_types_and_values(tmp_path):
    doc = load_yaml(write(tmp_path, MODEL))
    assert isinstance(doc, LocatedMap) and isinstance(doc, dict)
    planets = doc["stages"]["stage1"]["planets"]
    assert isinstance(planets, LocatedList) and isinstance(planets, list)
    assert doc == {"name": "demo", "stages": {"stage1": {
        "sun": {"teeth": 20, "module": "2 mm"},
        "planets": [{"teeth": 31}, {"teeth": 32}],
        "phases": [0, 120, 240]}}}


def test_key_lines_and_paths(tmp_path):
    path = write(tmp_path, MODEL)
    doc = load_yaml(path)
    assert (doc.file, doc.line, doc.path) == (str(path), 2, "")
    assert doc.key_line("name") == 2
    assert doc.key_line("stages") == 3
    stage1 = doc["stages"]["stage1"]
    assert stage1.path == "stages.stage1"
    sun = stage1["sun"]
    assert (sun.path, sun.line) == ("stages.stage1.sun", 6)
    assert sun.key_line("teeth") == 6
    assert sun.key_line("module") == 7
    planets = stage1["planets"]
    assert (planets.path, planets.line) == ("stages.stage1.planets", 9)
    assert [planets.item_line(0), planets.item_line(1)] == [9, 10]
    assert planets[1].path == "stages.stage1.planets[1]"
    assert planets[1].key_line("teeth") == 10
    phases = stage1["phases"]
    assert [phases.item_line(i) for i in range(3)] == [11, 11, 12]
    assert phases.item_line(-1) == 12


def test_where_and_error(tmp_path):
    path = write(tmp_path, MODEL)
    doc = load_yaml(path)
    sun = doc["stages"]["stage1"]["sun"]
    assert sun.where("teeth") == (str(path), 6, "stages.stage1.sun.teeth")
    assert doc.where("name") == (str(path), 2, "name")
    err = sun.error("teeth", "must be a positive integer")
    assert isinstance(err, SpecError)
    assert str(err) == f"{path}:6: stages.stage1.sun.teeth: must be a positive integer"
    assert str(sun.error_here("missing ratio")) == f"{path}:6: stages.stage1.sun: missing ratio"
    assert str(doc.error_here("empty")) == f"{path}:2: empty"
    planets = doc["stages"]["stage1"]["planets"]
    assert str(planets.error(1, "too many")) == f"{path}:10: stages.stage1.planets[1]: too many"
    assert planets.where(1) == (str(path), 10, "stages.stage1.planets[1]")
    assert str(planets.error_here("bad")) == f"{path}:9: stages.stage1.planets: bad"


def test_missing_key_is_located_at_its_map(tmp_path):
    doc = load_yaml(write(tmp_path, MODEL))
    sun = doc["stages"]["stage1"]["sun"]
    assert sun.where("ratio")[1:] == (6, "stages.stage1.sun.ratio")


def test_root_list_paths(tmp_path):
    doc = load_yaml(write(tmp_path, "- a: 1\n- [x, y]\n"))
    assert doc.path == "" and doc[0].path == "[0]" and doc[1].path == "[1]"
    assert doc[0].where("a")[1:] == (1, "[0].a")
    assert doc[1].where(1)[1:] == (2, "[1][1]")


def test_scalars_follow_safe_loader(tmp_path):
    doc = load_yaml(write(tmp_path, "a: 5e8\nb: 5.0e+8\nc: yes\nd: ~\ne: '12'\nf: 1_000\n"))
    assert doc == {"a": "5e8", "b": 5e8, "c": True, "d": None, "e": "12", "f": 1000}


def test_empty_file(tmp_path):
    assert load_yaml(write(tmp_path, "# nothing\n")) is None


def test_duplicate_key(tmp_path):
    err = spec_error(tmp_path, """\
        stage1:
          sun:
            teeth: 20
            module: 2 mm
            teeth: 21
        """)
    assert (err.line, err.key) == (5, "stage1.sun.teeth")
    assert err.file.endswith("a.yaml")
    assert "duplicate key" in err.message and "line 3" in err.message


def test_duplicate_key_in_flow_mapping(tmp_path):
    err = spec_error(tmp_path, "a: 1\nb: {x: 1,\n  x: 2}\n")
    assert (err.line, err.key) == (3, "b.x")


def test_duplicate_top_level_key(tmp_path):
    err = spec_error(tmp_path, "a: 1\nb: 2\na: 3\n")
    assert (err.line, err.key) == (3, "a")


@pytest.mark.parametrize("text, line", [
    ("a: 1\nb:\n  c: 1\n d: 2\n", 4),
    ("a: 1\nb: 'open\nc: 3\n", 4),
    ("a: [1, 2\nb: 3\n", 2),
    ("a:\n\t- 1\n", 2),
    ("a: *nowhere\n", 1),
    ("a: 1\n---\nb: 2\n", 2),
    ("a: !python/object 1\n", 1),
])
def test_syntax_error_line(tmp_path, text, line):
    err = spec_error(tmp_path, text)
    assert err.line == line
    assert err.file.endswith("a.yaml")
    assert err.message and "\n" not in err.message and "\n" not in str(err)


def test_missing_file(tmp_path):
    path = tmp_path / "nope.yaml"
    with pytest.raises(SpecError) as info:
        load_yaml(path)
    assert (info.value.file, info.value.message) == (str(path), "file not found")
    assert str(info.value) == f"{path}: file not found"


def test_anchors_and_merge_keys(tmp_path):
    path = write(tmp_path, """\
        base: &gear
          module: 2 mm
          teeth: 20
        stages:
          s1:
            sun:
              <<: *gear
              teeth: 21
          s2:
            sun: *gear
        """)
    doc = load_yaml(path)
    sun1 = doc["stages"]["s1"]["sun"]
    assert sun1 == {"module": "2 mm", "teeth": 21}
    assert list(sun1) == ["module", "teeth"]
    # merged keys are located where they are written, under the path where they are used
    assert sun1.where("module") == (str(path), 2, "stages.s1.sun.module")
    assert sun1.key_line("teeth") == 8
    sun2 = doc["stages"]["s2"]["sun"]
    assert sun2 == {"module": "2 mm", "teeth": 20}
    assert sun2.path == "stages.s2.sun"
    assert sun2.where("teeth") == (str(path), 3, "stages.s2.sun.teeth")
    assert sun2 is not doc["base"]


def test_merge_of_several_maps_earlier_wins(tmp_path):
    doc = load_yaml(write(tmp_path, """\
        a: &a {x: 1, y: 1}
        b: &b {y: 2, z: 2}
        c:
          <<: [*a, *b]
          z: 3
        """))
    assert doc["c"] == {"x": 1, "y": 1, "z": 3}
    assert doc["c"].key_line("y") == 1


def test_merged_key_overridden_is_not_a_duplicate(tmp_path):
    doc = load_yaml(write(tmp_path, "a: &a {x: 1}\nb: {<<: *a, x: 2}\n"))
    assert doc["b"] == {"x": 2}


def test_bad_merge_value(tmp_path):
    err = spec_error(tmp_path, "a: 1\nb:\n  <<: 5\n")
    assert (err.line, err.key) == (3, "b.<<")


def test_recursive_alias_rejected(tmp_path):
    err = spec_error(tmp_path, "a: &x\n  b: *x\n")
    assert err.line is not None and "recursive" in err.message


def test_located_from_python():
    spec = located_from_python({"stage": {"sun": {"teeth": 20}}, "phases": [0, (1, 2)]})
    assert isinstance(spec, LocatedMap)
    sun = spec["stage"]["sun"]
    assert isinstance(sun, LocatedMap)
    assert (sun.file, sun.line, sun.path) == ("<dict>", None, "stage.sun")
    assert sun.where("teeth") == ("<dict>", None, "stage.sun.teeth")
    assert str(sun.error("teeth", "odd")) == "<dict>: stage.sun.teeth: odd"
    phases = spec["phases"]
    assert isinstance(phases, LocatedList) and isinstance(phases[1], LocatedList)
    assert phases[1].path == "phases[1]" and phases.item_line(0) is None
    assert located_from_python(5) == 5
    assert located_from_python({}, file="model.py").file == "model.py"


def test_deep_merge_keeps_lines(tmp_path):
    lib = write(tmp_path, """\
        sun_a:
          teeth: 20
          module: 2 mm
          profile:
            pressure_angle: 20 deg
            shift: 0.1
          phases: [0, 90]
        """, "lib.yaml")
    model = write(tmp_path, """\
        stage1:
          sun:
            teeth: 21
            profile:
              shift: 0.2
            phases: [0]
            width: 30 mm
        """, "model.yaml")
    base = load_yaml(lib)["sun_a"]
    override = load_yaml(model)["stage1"]["sun"]
    merged = deep_merge(base, override)
    assert merged == {"teeth": 21, "module": "2 mm", "width": "30 mm", "phases": [0],
                      "profile": {"pressure_angle": "20 deg", "shift": 0.2}}
    assert isinstance(merged, LocatedMap) and isinstance(merged["profile"], LocatedMap)
    assert (merged.file, merged.line, merged.path) == (str(model), 3, "stage1.sun")
    assert merged.where("teeth") == (str(model), 3, "stage1.sun.teeth")
    assert merged.where("module") == (str(lib), 3, "sun_a.module")
    assert merged.where("width") == (str(model), 7, "stage1.sun.width")
    assert merged.where("phases")[:2] == (str(model), 6)
    profile = merged["profile"]
    assert profile.where("shift") == (str(model), 5, "stage1.sun.profile.shift")
    assert profile.where("pressure_angle") == (str(lib), 5, "sun_a.profile.pressure_angle")
    assert merged["phases"].item_line(0) == 6
    # inputs untouched
    assert base["teeth"] == 20 and base["profile"]["shift"] == 0.1
    assert merged["profile"] is not base["profile"]


def test_deep_merge_accepts_plain_dicts():
    merged = deep_merge({"a": {"x": 1, "y": 2}, "l": [1, 2]}, {"a": {"y": 3}, "l": [9]})
    assert merged == {"a": {"x": 1, "y": 3}, "l": [9]}
    assert merged.where("a") == ("<dict>", None, "a")


def test_deep_merge_map_replaced_by_scalar():
    merged = deep_merge({"a": {"x": 1}}, {"a": None})
    assert merged == {"a": None}


def test_parse_yaml_text_and_bytes():
    doc = parse_yaml("a:\n  b: 1\n", "inline.yaml")
    assert (doc["a"].file, doc["a"].key_line("b")) == ("inline.yaml", 2)
    assert parse_yaml(b"x: [1]\n")["x"].file == "<string>"
    with pytest.raises(SpecError) as info:
        parse_yaml("a: 1\na: 2\n")
    assert str(info.value) == "<string>:2: a: duplicate key (first at line 1)"
