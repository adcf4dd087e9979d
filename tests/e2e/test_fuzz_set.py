"""Fuzzing `--set KEY=VALUE` (issue 15, item 11): keys of the bundled assemblies (real, mistyped,
new, list items) and values of every kind (numbers out of any physical range with and without
units, NaN, text, lists, mappings, YAML tags, aliases, alias bombs, recursive aliases, deep
nesting, duplicate keys, documents and directives, control characters) go through `gearnet info`
in-process. The rule of tests/e2e/test_fuzz.py: every case ends with exit 0 or exit 2, every line
on stderr is located (`--set KEY: message` at a head of the key given, or `file:line: key:
message` in the assembly or its library), no traceback, no Python warning, no case over 10 s and
none that takes 1 GB.

The number of cases is three quarters of GEARNET_FUZZ_CASES (150 by default; CI sets 500),
derandomized, without the example database: a case costs 30-50 ms of `info` on the small
assemblies used here, and 1000 took 49 s of CPU on this project's 2-core machine; CI's 500 give
375 cases, about 20 s. Their keys cover every section, a planetary stage and rolling
bearings.
"""
from __future__ import annotations

import contextlib
import io
import re
from pathlib import Path

import pytest
import yaml

hypothesis = pytest.importorskip("hypothesis")
from fuzz_rules import FILE_LINE, MEMORY_LIMIT, bounded_cli, check_rule, fuzz_cases, fuzz_settings, tree_paths  # noqa: E402
from hypothesis import given  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

from gearnet.cli import main  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
ASSEMBLIES = [ROOT / "assemblies" / f"{name}.yaml" for name in
              ("helical_pair", "lin_parker_1999", "rotor_ball_bearings", "two_stage_parallel")]
CASES = max(1, fuzz_cases(150) * 3 // 4)
SET_LINE = re.compile(r"^--set (\S+?): .+")  # --set KEY: message

BOMB = "[&a0 [lol, lol, lol, lol, lol, lol, lol, lol, lol], " + ", ".join(
    f"&a{i} [{', '.join([f'*a{i - 1}'] * 9)}]" for i in range(1, 9)) + "]"
NASTY = [
    BOMB, "&a [*a]", "&a {x: *a}", "[&a [1], *a, *a]", "*undefined", "!!set {a, b}", "!!binary aGVsbG8=",
    "!!python/object/apply:os.system [echo]", "!!str 3", "!x 2", "[1, !!float 2]", "!!timestamp 2001-01-01",
    "2001-01-01", "{a: 1, a: 2}", "[" * 2000 + "]" * 2000, "[" * 200 + "1" + "]" * 200, "{a: " * 300 + "1" + "}" * 300,
    "[1, 2", "{a: 1", "a: b: c", "? a", "- 1\n- 2", "1\n---\n2", "%YAML 1.1\n--- 3", "---", "...", "", " ", "=",
    "'unclosed", '"\\x00"', "\x00", "\x1b[2J", "\t", "~", "null", "[~, ~]", "{}", "[]", "[[]]", "{x: {}}",
    "<<: {a: 1}", "{<<: [1]}", "x" * 5000, "[" + ", ".join(["1"] * 5000) + "]", "1e999", "-.inf", ".nan",
    "0x1F", "0o17", "1_000", "0b101", "+12", "1:30", "on", "no", "yes", "ground", "balance", "auto",
    "operating_curve", "9**9**9 kg*m^2", "(38.7 mm)**2000", "(-1)**0.5 m", "1/0 m", "1,2 mm", "[0, 120, 240] deg",
    "{x: 1e8 N/m, y: 1e8 N/m}", "{type: Mesh}", "{part: ren2015.gear1}", "{part: nowhere.x}",
]
UNITS = ["", " kg", " mm", " m", " um", " N/m", " N*m", " kN*m", " N*m/rad", " kg*m^2", " rpm", " rad/s",
         " deg", " rad", " s", " ms", " Hz", " m/s", " N", " furlong", " kg/s", " %"]
NUMBERS = st.one_of(st.floats(allow_nan=True, allow_infinity=True), st.integers(-10 ** 30, 10 ** 30),
                    st.sampled_from([0, -1, 1, 0.5, 5e-324, 1e-300, 1e300, 2 ** 63, 64, 65, 1000, 10_000_000]))
KEY_ALPHABET = "abcdefghijklmnopqrstuvwxyz_0123456789."


def _paths(node):
    """Every dotted key path of a plain YAML tree (list items as .N)."""
    return {".".join(map(str, path)) for path, _ in tree_paths(node) if path}


KEYS = {p: sorted(set(_paths(yaml.safe_load(p.read_text(encoding="utf-8"))))) for p in ASSEMBLIES}
NEW_KEYS = ["type", "part", "mass", "inertia", "stiffness", "damping", "damping_ratio", "teeth", "module",
            "planets", "planet_angles", "library", "dofs", "between", "body", "other", "value", "sense", "speed",
            "x", "y", "theta", "0", "-1", "99", "wind", "seed", "dead_band", "elements", "clearance"]


def _typo(key: str, how: int, i: int) -> str:
    i %= max(len(key), 1)
    if how == 0:
        return key[:i] + key[i + 1:] or "k"
    if how == 1:
        return key[:i] + "z" + key[i:]
    return key + "z"


@st.composite
def set_keys(draw, source):
    keys = KEYS[source]
    base = draw(st.sampled_from(keys))
    how = draw(st.integers(0, 4))
    if how == 0:
        return base
    if how == 1:
        return _typo(base, draw(st.integers(0, 2)), draw(st.integers(0, 200)))
    if how == 2:
        return f"{base}.{draw(st.sampled_from(NEW_KEYS))}"
    if how == 3:
        return draw(st.sampled_from(["name", "description", "library", "options.gravity", "options.dofs", "run.dt",
                                     "run.t_end", "outputs.channels", "speed.value", "loads", "bodies"]))
    return draw(st.text(KEY_ALPHABET, min_size=1, max_size=300).filter(lambda k: k.strip(".")))


def _flow(value) -> str:
    return yaml.safe_dump(value, default_flow_style=True, width=10 ** 6).strip().removesuffix("...").strip()


VALUES = st.one_of(
    st.sampled_from(NASTY),
    st.builds(lambda x, unit: f"{x}{unit}", NUMBERS, st.sampled_from(UNITS)),
    st.builds(lambda x, unit: f"[{x}{unit}, {x}{unit}, 0{unit}]", NUMBERS, st.sampled_from(UNITS)),
    st.builds(_flow, st.recursive(st.one_of(st.none(), st.booleans(), NUMBERS, st.text(max_size=12)),
                                  lambda inner: st.one_of(st.lists(inner, max_size=4),
                                                          st.dictionaries(st.text(KEY_ALPHABET, max_size=8), inner,
                                                                          max_size=4)), max_leaves=12)),
    st.text(max_size=60),
)


def run_case(source: Path, key: str, value: str):
    """The Case of `gearnet info SOURCE --set KEY=VALUE`."""
    return bounded_cli("info", source, f"--set={key}={value}")


@pytest.fixture(scope="module", autouse=True)
def warm_kernels():
    """Compile (or load) the kernels once, outside the timed cases."""
    with contextlib.redirect_stdout(io.StringIO()):
        for path in ASSEMBLIES:
            assert main(["info", str(path)]) == 0


def _located(line: str, key: str, source: Path) -> bool:
    """The line names a head of the key given (or the key with more after it: a value's own key),
    or a place in the assembly or in a library file."""
    m = SET_LINE.match(line)
    if m:
        label = m.group(1).removesuffix("...")  # a long key is cut
        return key.startswith(label) or label.startswith(key) or f"{key}=".startswith(label)
    m = FILE_LINE.match(line)
    return bool(m) and (m.group(1) == str(source) or Path(m.group(1)).parent == ROOT / "library")


@fuzz_settings(CASES)
@given(data=st.data())
def test_set_values_are_reported_never_crash(data):
    source = data.draw(st.sampled_from(ASSEMBLIES), label="assembly")
    key = data.draw(set_keys(source), label="key")
    value = data.draw(VALUES, label="value")
    case = run_case(source, key, value)
    check_rule(case, lambda line: _located(line, key, source), f"not located at --set {key} or in the file")


@pytest.mark.parametrize("value", [BOMB, "&a [*a]", "!!set {a}", "[" * 2000 + "]" * 2000])
def test_the_cases_of_issue_15_are_refused_in_one_line(value):
    """The alias bomb (was 3.8 GB), a recursive alias and a tag (were RecursionError, exit 3) and
    nesting deeper than the stack, each with exit 2 and one `--set KEY:` line."""
    case = run_case(ASSEMBLIES[0], "description", value)
    assert case.code == 2 and len(case.lines) == 1 and case.err.startswith("--set description: "), case.err
    assert case.peak < MEMORY_LIMIT
