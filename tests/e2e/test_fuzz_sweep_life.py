"""Fuzzing the sweep and life boundary (issue 15), with the rule of tests/e2e/test_fuzz.py: every
case ends with exit 0 or exit 2, a message located on one line (a sweep file's `file:line: key:
message`, a life table's `gearnet life: error: TABLE: row R (case C), column K: ...` or the option
it names), no traceback, no warning, no case over 10 s or 1 GB, and a physical range for every
number that gets through.

- Sweeps: sweep files (mutated: keys deleted, renamed, values extreme, NaN, huge, wrong units, base
  files that are not assemblies, lines cut) through `gearnet sweep` in-process, the cluster
  replaced by a stand-in that runs no case but checks what would run: each case's step count and
  step within the assembly's limits, its analysed window inside the run, its Woehler exponents
  from 1 to 30. Nothing is simulated, so a case's run size never makes the test slow.
- Life: a sweep table (mutated: cells NaN, inf, negative, huge, text; load durations broken;
  columns dropped or renamed) and `gearnet life` options (climate, years, cycles) in-process; what
  exits 0 has only finite, non-negative figures in its JSON.

Each test runs a fifth of GEARNET_FUZZ_CASES (150 by default, as tests/e2e/test_fuzz.py; CI sets 500:
100 cases each; 1000 took about 40 s in all); derandomized and without an example database, as the other fuzz
test.
"""
from __future__ import annotations

import contextlib
import copy
import io
import json
import math
import re
import tempfile
import warnings
from pathlib import Path

import pytest
import yaml

hypothesis = pytest.importorskip("hypothesis")
pytest.importorskip("pyarrow")
pytest.importorskip("distributed")
from fuzz_rules import (  # noqa: E402
    MESSAGE_MAX,
    bounded_cli,
    check_ending,
    check_lines,
    fuzz_cases,
    fuzz_settings,
    mutate_lines,
    pick_from,
)
from fuzz_rules import parent_of as _parent  # noqa: E402
from fuzz_rules import tree_paths as _paths  # noqa: E402
from hypothesis import given  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

from gearnet.cli import main  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
CASES = max(fuzz_cases(150) // 5, 10)  # of each test
# file:line: key: message; a case's key names it: `case 4 (its label): run`
LINE = re.compile(r"^([^:]+):\d+: (?:case \d+ \(.*?\): )?(?:[^\s']|'[^']*')+: .+")
WIND = "loads.rotor_torque.wind.mean"


# --- sweeps ---------------------------------------------------------------------------------------

HELICAL = """\
name: fuzz_helical
base: helical_pair
set: {run.t_end: 2 ms}
grid:
  speed.value: [1000 rpm, 1500 rpm]
  connectors.mesh34.damping_ratio: [0.02, 0.05]
cases:
  - {label: stiff, connectors.mesh34.damping_ratio: 0.2, run: {dt: 2e-5 s, output_dt: 4e-5 s}}
run: {dt: 1e-5 s, output_dt: 1e-4 s, method: rk4}
outputs: {store: false, channels: ["*.theta", "mesh*"]}
analysis: {skip: 0.5 ms, woehler_exponents: [3, 10]}
"""
SMOKE = (ROOT / "sweeps" / "ren2015_dlc12_smoke.yaml").read_text(encoding="utf-8").replace(
    "../assemblies/", f"{ROOT}/assemblies/").replace("[6 m/s, 12 m/s, 20 m/s]", "[12 m/s]").replace("[1, 2]", "[1]")
SOURCES = [("helical", HELICAL), ("helical", HELICAL), ("helical", HELICAL), ("ren2015 smoke", SMOKE)]
NOT_YAML, ONE_STRING = "not_an_assembly", "one_string.yaml"  # base files made in each case's folder
SWEEP_EXTREMES = [
    0, -1, 1e300, -1e300, 5e-324, math.nan, math.inf, -math.inf, 10 ** 400, 2 ** 63, 0.5, 1000, True, None, "",
    "x" * 300, "1e-12 s", "1e-9 s", "1e300 s", "1e5 s", "2 ms", "0 s", "-1 s", "nan s", "5 kg", "1e400 rpm", "12 m/s",
    "rk4", "euler", "DOP853", [], {}, [1e-9], [1000], [3, 31], [0.5], [3, 10], ["*"], ["nothing*"], [[1, 2]],
    {"dt": "1e-12 s"}, {"skip": "10 s"}, {"woehler_exponents": [1e-9]}, list(range(30)), "/etc/passwd",
    NOT_YAML, ONE_STRING, "helical_pair", "ren2015_wind_turbine", "../missing.yaml", "/dev/zero", "/proc",
]


def mutate_sweep(tree, op, pick):
    """One mutation of the sweep's tree in place."""
    nodes = [(p, v) for p, v in _paths(tree) if p]
    if not nodes:
        return
    path, value = nodes[pick(len(nodes))]
    parent, last = _parent(tree, path), path[-1]
    if op == "delete":
        parent.pop(last)
    elif op == "extreme":
        parent[last] = copy.deepcopy(SWEEP_EXTREMES[pick(len(SWEEP_EXTREMES))])
    elif op == "rename" and isinstance(parent, dict):
        parent[str(last)[:-1] or "k"] = parent.pop(last)
    elif op == "scale" and isinstance(value, str) and re.match(r"\s*[-+.\d]", value):
        factor = (0.0, -1.0, 1e-12, 1e-6, 1e6, 1e12, 1e300)[pick(7)]
        parent[last] = re.sub(r"[-+]?\d[\d.]*(e[-+]?\d+)?", lambda m: f"{float(m.group(0)) * factor:g}", value,
                              count=1)
    elif op == "null":
        parent[last] = None
    elif op == "wrap":
        parent[last] = [value] if pick(2) else {"value": value}
    elif op == "base":
        tree["base"] = copy.deepcopy(SWEEP_EXTREMES[-9 + pick(9)])


SWEEP_OPS = st.lists(st.one_of(
    st.tuples(st.just("tree"), st.sampled_from(("delete", "extreme", "extreme", "extreme", "rename", "scale", "scale",
                                                "null", "wrap", "base"))),
    st.tuples(st.just("text"), st.sampled_from(("delete_line", "duplicate_line", "swap_lines", "cut", "bomb")))),
    min_size=1, max_size=4)


class NoCluster:
    """Stands in for the Dask client: the fuzz test runs no case."""

    def __init__(self, *args):
        pass

    def __enter__(self):
        return None, "no cluster (the fuzz test)"

    def __exit__(self, *exc):
        return False


SUBMITTED: list = []


def check_instead_of_running(client, spec, pending, *rest):
    """What `gearnet sweep` would submit: every case within the limits a run has."""
    from gearnet.physics.rainflow import WOEHLER_RANGE
    for c in pending:
        run = c.run
        assert 0 < run["t_end"] <= 1e5, run  # gearnet.run_settings.RANGES and MAX_STEPS
        if run["dt"] is None:  # an error-controlled method: it chooses its steps within its tolerances
            assert 1e-12 <= run["rtol"] <= 1e-2 and (run["atol"] is None or 1e-20 <= run["atol"] <= 1e-7), run
        else:
            assert 1e-9 <= run["dt"] <= 0.1 and run["t_end"] / run["dt"] <= 1e12, run
        assert run["t_end"] / run["output_dt"] <= 1e12, run
        assert c.skip is None or 0 <= c.skip < 0.9 * run["t_end"], (c.skip, run)
        assert all(WOEHLER_RANGE[0] <= m <= WOEHLER_RANGE[1] for m in c.exponents), c.exponents
    SUBMITTED.append(len(pending))


@pytest.fixture(scope="module", autouse=True)
def no_cluster():
    import gearnet.sweep.run as sweep_run
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(sweep_run, "_client", NoCluster)
        mp.setattr(sweep_run, "_collect", check_instead_of_running)
        with contextlib.redirect_stdout(io.StringIO()), tempfile.TemporaryDirectory() as tmp:
            # load the kernels' modules and the bundled assemblies once, outside the timed cases
            (Path(tmp) / "s.yaml").write_text(HELICAL)
            assert main(["sweep", str(Path(tmp) / "s.yaml"), "-o", str(Path(tmp) / "t.parquet")]) == 0
        yield


def _sweep_text(source, ops, pick):
    tree = yaml.safe_load(source)
    for kind, op in ops:
        if kind == "tree":
            mutate_sweep(tree, op, pick)
    text = yaml.safe_dump(tree, sort_keys=False, width=200) if isinstance(tree, (dict, list)) else str(tree)
    for kind, op in ops:
        if kind == "text":
            text = mutate_lines(text, op, pick)
    return text


@fuzz_settings(CASES)
@given(source=st.sampled_from(SOURCES), ops=SWEEP_OPS, data=st.data())
def test_mutated_sweeps_are_reported_never_crash(source, ops, data):
    text = _sweep_text(source[1], ops, pick_from(data))
    with tempfile.TemporaryDirectory(prefix="gearnet-fuzz-sweep-") as tmp:
        folder = Path(tmp)
        (folder / NOT_YAML).write_text("root:x:0:0:root:/root:/bin/bash\nsecret: hunter2\n")
        (folder / ONE_STRING).write_text("helical_pair\n")
        sweep = folder / "fuzz.yaml"
        sweep.write_text(text, encoding="utf-8")
        case = bounded_cli("sweep", sweep, "-o", folder / "t.parquet")
    check_ending(case)
    assert "root:x" not in case.err and "hunter2" not in case.err, f"a file that is not an assembly quoted: {case.err}"
    if case.code == 2:
        check_lines(case.lines, lambda line: LINE.match(line) or line.startswith(f"gearnet sweep: error: {sweep}: "))


# --- life ---------------------------------------------------------------------------------------------

def good_rows() -> list:
    """A sweep table's rows as `gearnet life` reads them: 6, 12 and 20 m/s, two seeds, one diverged."""
    rows = []
    for i, (wind, seed) in enumerate((w, s) for w in (6.0, 12.0, 20.0) for s in (1, 2)):
        f = 1.0 + i / 10
        ldd = {"bin_width": 2.0 ** (i % 2), "edges": [0.0, 2.0 ** (i % 2), 2.0 ** (1 + i % 2)],
               "time": [0.4 * f, 0.6], "revolutions": [2.0 * f, 3.0]}
        rows.append({"case": i, "label": f"mean={wind:g} m/s, seed={seed}", "status": "ok", "error": "", WIND: wind,
                     "loads.rotor_torque.wind.seed": seed, "fatigue.window": 1.0, "fatigue.n_ref": 1.0,
                     "main_shaft.T.DEL_m3": 1e5 * f, "main_shaft.T.DEL_m10": 8e4 * f, "mesh34.force.DEL_m3": 2e4 * f,
                     "mesh34.force.DEL_m10": 1.5e4 * f, "main_shaft.LDD": json.dumps(ldd),
                     "gear4_bearing.P_eq": 3e4 * f, "gear4_bearing.revolutions": 20.0 * f,
                     "gear4_bearing.speed": 1200.0, "gear4_bearing.C": 4e5, "gear4_bearing.p": 10 / 3,
                     "gear4_bearing.L10h": 5e3, "hash": f"h{i}"})
    rows[-1].update(status="diverged", error="diverged at t = 0.5 s", **{"fatigue.window": math.nan})
    return rows


NUMBER_COLUMNS = ["fatigue.window", "fatigue.n_ref", "main_shaft.T.DEL_m3", "main_shaft.T.DEL_m10",
                  "mesh34.force.DEL_m3", "gear4_bearing.P_eq", "gear4_bearing.revolutions", "gear4_bearing.C",
                  "gear4_bearing.p", WIND]
CELL_EXTREMES = [math.nan, math.inf, -math.inf, -1.0, 0.0, 1e300, -1e300, 5e-324, 1e12, 1e13, 100.0, 101.0]
LDD_EXTREMES = [0, -1, 0.0, 1e300, math.nan, math.inf, 5e-324, "x", None, [], [0.0], [1e9, 1e9 + 1, 1e9 + 2],
                [3.0, 2.0, 1.0], list(range(200_001)), {"a": 1}]
STATUS_EXTREMES = ["ok", "failed", "diverged", "done", ""]
RENAMES = ["main_shaft.T.DEL_m1000", "main_shaft.T.DEL_m0", "main_shaft.T.DEL_mx", "main_shaft.T.DEL_m1e-9",
           "x.LDD", "x.P_eq"]
OPTIONS = [[], ["--class", "I"], ["--annual-mean", "8.5 m/s"], ["--annual-mean", "inf"], ["--annual-mean", "1e400"],
           ["--annual-mean", "8 kg"], ["--annual-mean", "-3 m/s"], ["--weibull", "2.1:9.5 m/s"], ["--weibull", "0:9"],
           ["--weibull", "nan:9"], ["--weibull", "2:1e300"], ["--weibull", "2"], ["--weibull", ":"],
           ["--weibull", "1e-300:5 m/s"], ["--years", "inf"], ["--years", "1e-300"], ["--years", "-20"],
           ["--years", "25"], ["--n-life", "inf"], ["--n-life", "0"], ["--n-life", "2e6"], ["--n-life", "1e300"],
           ["--wind-key", "label"], ["--wind-key", "loads.rotor_torque.wind.seed"], ["--wind-key", "nothing"]]


def _json_object(cell) -> dict:
    """The cell's JSON object, or {} where an earlier mutation left text that is not one."""
    try:
        value = json.loads(cell) if isinstance(cell, str) else None
    except ValueError:
        return {}
    return value if isinstance(value, dict) else {}


def mutate_rows(rows, op, pick):
    """One mutation of the table's rows in place; the columns keep one type each (Parquet's rule)."""
    i = pick(len(rows))
    if op == "cell":
        column, value = NUMBER_COLUMNS[pick(len(NUMBER_COLUMNS))], CELL_EXTREMES[pick(len(CELL_EXTREMES))]
        rows[i][column] = str(value) if isinstance(rows[0].get(column), str) else value  # a text column stays text
    elif op == "text column":
        column = NUMBER_COLUMNS[pick(len(NUMBER_COLUMNS))]
        for r in rows:
            r[column] = ("eight", "1e3", "")[pick(3)]
    elif op == "status":
        rows[i]["status"] = STATUS_EXTREMES[pick(len(STATUS_EXTREMES))]
    elif op == "ldd" and "main_shaft.LDD" in rows[i]:  # (an earlier "drop" may have taken the column)
        ldd = _json_object(rows[i]["main_shaft.LDD"])  # an earlier mutation may have left it damaged
        key = ("bin_width", "edges", "time", "revolutions")[pick(4)]
        ldd[key] = copy.deepcopy(LDD_EXTREMES[pick(len(LDD_EXTREMES))])
        rows[i]["main_shaft.LDD"] = json.dumps(ldd) if pick(8) else ("not json", "[1, 2]", "")[pick(3)]
    elif op == "drop":
        column = sorted(rows[0])[pick(len(rows[0]))]
        for r in rows:
            r.pop(column, None)
    elif op == "rename":
        old = sorted(rows[0])[pick(len(rows[0]))]
        new = RENAMES[pick(len(RENAMES))]
        for r in rows:
            if old in r:
                r[new] = r.pop(old)
    elif op == "delete row" and len(rows) > 1:
        del rows[i]


LIFE_OPS = st.lists(st.sampled_from(("cell", "cell", "cell", "text column", "status", "ldd", "ldd", "drop",
                                     "rename", "delete row")), min_size=1, max_size=4)


def _life_numbers(node, path=""):
    """(path, value) of every number of the life's JSON."""
    if isinstance(node, dict):
        for k, v in node.items():
            yield from _life_numbers(v, f"{path}.{k}")
    elif isinstance(node, list):
        for i, v in enumerate(node):
            yield from _life_numbers(v, f"{path}[{i}]")
    elif isinstance(node, (int, float)) and not isinstance(node, bool):
        yield path, node


@fuzz_settings(CASES)
@given(ops=LIFE_OPS, options=st.sampled_from(OPTIONS), data=st.data())
def test_mutated_life_tables_and_options_are_reported_never_crash(ops, options, data):
    from gearnet.sweep.table import write_table
    pick = pick_from(data)
    rows = good_rows()
    for op in ops:
        mutate_rows(rows, op, pick)
    with tempfile.TemporaryDirectory(prefix="gearnet-fuzz-life-") as tmp:
        table, js = Path(tmp) / "sweep.parquet", Path(tmp) / "life.json"
        with warnings.catch_warnings():  # the table itself is written without a warning, too
            warnings.simplefilter("error")
            write_table(table, rows, [WIND], [], {"name": "fuzz", "units": {}})
        case = bounded_cli("life", table, *options, "--json", js)
        life = json.loads(js.read_text()) if case.code == 0 else None
    check_ending(case)
    if case.code == 2:
        lines = case.lines
        assert len(lines) == 1, f"not one line: {case.err!r}"
        named = [str(table)] + [o for o in options if o.startswith("--")]
        assert lines[0].startswith("gearnet life: error: ") and any(n in lines[0] for n in named), lines[0]
        assert len(lines[0]) < MESSAGE_MAX, lines[0][:200]
    else:
        for path, value in _life_numbers(life):
            assert math.isfinite(value), f"{path} = {value} in a life that exits 0"
            if not path.startswith(".load_duration") or not path.split(".")[-1].startswith("edges"):
                assert value >= 0, f"{path} = {value} in a life that exits 0"
        assert all(b["L10h"] > 0 for b in life["bearings"]), life["bearings"]
