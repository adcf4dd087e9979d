"""Fuzzing the input boundary (issue 8, requirement 19): every bundled assembly and library file,
mutated (keys deleted, renamed and duplicated, values swapped, numbers made extreme, NaN, negative,
booleans, strings with wrong units, nulls, wrong types, aliases and alias bombs, lines cut), goes
through `gearnet info` in-process. Every case ends with exit 0 or exit 2, every line on stderr is
`file:line: key: message` naming a file of the case, and there is no traceback, no warning, no
case over 10 s and none that takes 1 GB.

The number of cases is GEARNET_FUZZ_CASES (150 by default; CI sets 500). The cases are
derandomized and the example database is off, so a failure in CI is the same failure here: its
mutations are printed with the failing case (hypothesis' "Falsifying example").
"""
from __future__ import annotations

import contextlib
import copy
import io
import math
import re
import tempfile
from pathlib import Path

import pytest
import yaml

hypothesis = pytest.importorskip("hypothesis")
from fuzz_rules import BOMB, FILE_LINE, bounded_cli, check_rule, fuzz_cases, fuzz_settings, mutate_lines, pick_from  # noqa: E402
from fuzz_rules import parent_of as _parent  # noqa: E402
from fuzz_rules import tree_paths as _paths  # noqa: E402
from hypothesis import given  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

from gearnet.assembly.planetary import STAGE_PARAMS  # noqa: E402
from gearnet.cli import main  # noqa: E402
from gearnet.components import registry  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
ASSEMBLIES = sorted((ROOT / "assemblies").glob("*.yaml"))
LIBRARIES = sorted((ROOT / "library").glob("*.yaml"))
# A library file is fuzzed as the library of an assembly that uses it (`library: lib` beside it).
USERS = {"bearings": "ren2015_wind_turbine", "ren2015": "three_stage_linear", "supports": "helical_pair",
         "nrel5mw": "nrel5mw_reference_gearbox"}
CASES = fuzz_cases(150)

EXTREMES = [
    0, -1, 1e300, -1e300, 5e-324, 1e-300, math.nan, math.inf, -math.inf, 10 ** 30, 2 ** 63, 0.5, 64, 65, 1000,
    10_000_000, True, False, None, "", "ground", "x" * 300, "5 kg", "3 mm", "12 rpm", "1e300 rpm", "1e-300 s",
    "9**9**9 kg*m^2", "(38.7 mm)**2000", "1,2 mm", "(-1)**0.5 m", "1/0 m", "nan", ".nan", "balance", "auto",
    "[0, 0, 0] deg", "1e8 s", [], {}, [[1, 2]], [0, 0, 0], list(range(40)), {"x": 1}, {"type": "Mesh"},
    "stage1.sun", "stage1.carrier", "ren2015.sun", "supports.radial_stiff", {"part": "ren2015.gear1"},
    {"part": "bearings.deep_groove_6205"}, ["ground", "ground"], ["gear3", "gear3"], ["x", "y"], ["theta"],
    "1e-9 kg", "right", "roller", 2, 3, -25, "25 deg", "370 deg",
]
# Keys a mutation may add: every key of every component, stage and section.
VOCABULARY = sorted({key for role in ("body", "connector", "load") for cls in registry(role).values()
                     for key in cls.schema} | set(STAGE_PARAMS) | {"type", "part", "dofs", "between", "other",
                                                                   "planet_angles", "library", "sun_mesh"})
SCALES = [0.0, -1.0, 1e-12, 1e-6, 1e6, 1e12, 1e300]


# --- mutations of a YAML tree -----------------------------------------------------------------------

def _inside(tree, path, value) -> bool:
    """Whether `value` is the node at `path` or one above it (an alias there would be a cycle)."""
    node = tree
    for step in path:
        if node is value:
            return True
        node = node[step]
    return node is value


def _typo(key, pick):
    key = str(key)
    how = pick(4)
    i = pick(max(len(key), 1))
    if how == 0:
        return key[:i] + key[i + 1:] or "k"
    if how == 1:
        return key[:i] + "z" + key[i:]
    if how == 2 and len(key) > 1:
        j = min(i + 1, len(key) - 1)
        return key[:i] + key[j] + key[i] + key[j + 1:]
    return key + "z"


def _extreme(pick):
    """A copy of one of EXTREMES: a later mutation must not change the list itself (hypothesis
    replays its examples and needs the same draws each time)."""
    return copy.deepcopy(EXTREMES[pick(len(EXTREMES))])


def mutate_tree(tree, op, pick):
    """One mutation of `tree` in place; `pick(n)` draws an integer in [0, n)."""
    nodes = [(p, v) for p, v in _paths(tree) if p]
    if not nodes:
        return tree
    path, value = nodes[pick(len(nodes))]
    parent, last = _parent(tree, path), path[-1]
    if op == "delete":
        parent.pop(last)
    elif op == "insert" and isinstance(value, dict):
        value[VOCABULARY[pick(len(VOCABULARY))]] = _extreme(pick)
    elif op == "rename" and isinstance(parent, dict):
        parent[_typo(last, pick)] = parent.pop(last)
    elif op == "extreme":
        parent[last] = _extreme(pick)
    elif op == "scale" and isinstance(value, (int, float)) and not isinstance(value, bool):
        parent[last] = value * SCALES[pick(len(SCALES))]
    elif op == "scale" and isinstance(value, str) and re.match(r"\s*[-+.\d]", value):
        parent[last] = re.sub(r"[-+]?\d[\d.]*(e[-+]?\d+)?", lambda m: f"{float(m.group(0)) * SCALES[pick(7)]:g}",
                              value, count=1)
    elif op == "swap":
        other_path, other = nodes[pick(len(nodes))]
        if not (_inside(tree, other_path, value) or _inside(tree, path, other)):
            _parent(tree, other_path)[other_path[-1]], parent[last] = value, other
    elif op == "alias":  # the same object twice: safe_dump writes an anchor and an alias
        other_path, _ = nodes[pick(len(nodes))]
        if not _inside(tree, other_path, value):
            _parent(tree, other_path)[other_path[-1]] = value
    elif op == "reference" and isinstance(value, str):
        names = [str(k) for p, v in _paths(tree) if len(p) == 2 and p[0] in ("bodies", "stages") for k in [p[1]]]
        parent[last] = (names + ["ground", "stage1.planet9", "stage1.sun"])[pick(len(names) + 3)]
    elif op == "null":
        parent[last] = None
    elif op == "wrap":
        parent[last] = [value] if pick(2) else {"value": value}
    return tree


# --- mutations of a YAML text --------------------------------------------------------------------

def _bomb(lines, pick):
    key = f"bomb{pick(1000)}"
    lines.append(BOMB.replace("l0:", f"{key}:") if pick(2) else "")
    lines.insert(0, BOMB)


def mutate_text(text, op, pick):
    return mutate_lines(text, op, pick, bomb=_bomb)


TREE_OPS = ("delete", "rename", "extreme", "extreme", "scale", "swap", "alias", "reference", "null", "wrap",
            "insert", "insert")
TEXT_OPS = ("delete_line", "duplicate_line", "swap_lines", "indent", "cut", "bomb")


def mutated(source: Path, ops, draw):
    """The text of `source` after `ops` [(kind, op)], drawing choices from `draw`."""
    text = source.read_text(encoding="utf-8")
    tree_ops = [op for kind, op in ops if kind == "tree"]
    if tree_ops:
        tree = yaml.safe_load(text)
        for op in tree_ops:
            tree = mutate_tree(tree, op, draw)
        text = yaml.safe_dump(tree, sort_keys=False, allow_unicode=True, width=200)
    for kind, op in ops:
        if kind == "text":
            text = mutate_text(text, op, draw)
    return text


# --- the property ---------------------------------------------------------------------------------

SOURCES = [("assembly", p) for p in ASSEMBLIES] + [("library", p) for p in LIBRARIES]
OPS = st.lists(st.one_of(st.tuples(st.just("tree"), st.sampled_from(TREE_OPS)),
                         st.tuples(st.just("text"), st.sampled_from(TEXT_OPS))), min_size=1, max_size=4)


def run_case(kind, source, text, folder: Path):
    """(the Case of `gearnet info` on the mutated file, the files of the case)."""
    if kind == "assembly":
        target = folder / source.name
        target.write_text(text, encoding="utf-8")
        files = {str(target)}
    else:
        (folder / "lib").mkdir()
        lib = folder / "lib" / source.name
        lib.write_text(text, encoding="utf-8")
        user = ROOT / "assemblies" / f"{USERS[source.stem]}.yaml"
        target = folder / user.name
        target.write_text(user.read_text(encoding="utf-8") + "library: lib\n", encoding="utf-8")
        files = {str(target), str(lib)}
    return bounded_cli("info", target), files


@pytest.fixture(scope="module", autouse=True)
def warm_kernels():
    """Compile (or load) the kernels once, outside the timed cases."""
    with contextlib.redirect_stdout(io.StringIO()):
        for path in ASSEMBLIES:
            assert main(["info", str(path)]) == 0


@fuzz_settings(CASES)
@given(source=st.sampled_from(SOURCES), ops=OPS, data=st.data())
def test_mutated_input_is_reported_never_crashes(source, ops, data):
    kind, path = source

    text = mutated(path, ops, pick_from(data))
    with tempfile.TemporaryDirectory(prefix="gearnet-fuzz-") as tmp:
        case, files = run_case(kind, path, text, Path(tmp))

    def located(line):
        m = FILE_LINE.match(line)
        return bool(m) and (m.group(1) in files or Path(m.group(1)).parent == ROOT / "library")

    check_rule(case, located, "not file:line: key: message in a file of the case")
