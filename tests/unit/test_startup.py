"""Start-up (issue 18, requirement 1): `gearnet --version` and `gearnet --help` load none of the
heavy modules; the commands import them when they run, `gearnet info` only those it computes
with. Checked by the modules loaded, never by a time (the machine's speed varies), in a fresh
interpreter."""
from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]

# may not load at start-up: each takes 0.2-3 s to import on this machine (python -X importtime)
HEAVY = ("numpy", "numba", "llvmlite", "scipy", "pint", "networkx", "yaml", "rerun", "pandas", "pyarrow", "zarr",
         "dask", "matplotlib")


def loaded_after(code: str) -> list:
    script = f"import sys\n{code}\nimport json; print(json.dumps(sorted(m for m in sys.modules)))"
    out = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, check=True).stdout
    return json.loads(out.splitlines()[-1])


def heavy(modules) -> list:
    return sorted({m.split(".")[0] for m in modules} & set(HEAVY))


def test_the_command_line_parser_loads_no_heavy_module():
    assert heavy(loaded_after("import gearnet.cli; gearnet.cli.build_parser()")) == []


def test_version_and_help_load_no_heavy_module():
    for argv in (["--version"], ["--help"], ["run", "--help"], ["campbell", "--help"]):
        code = (f"import gearnet.cli\ntry:\n    gearnet.cli.main({argv!r})\nexcept SystemExit:\n    pass")
        assert heavy(loaded_after(code)) == [], argv


def test_the_package_names_its_api_when_first_used():
    """`import gearnet` is light; gearnet.load, gearnet.Model, gearnet.open come with their modules."""
    assert heavy(loaded_after("import gearnet")) == []
    assert "numpy" in loaded_after("import gearnet; gearnet.load")
    import gearnet
    assert gearnet.open is gearnet.open_results and callable(gearnet.load)
    assert {"Model", "load", "Results", "open_results"} <= set(dir(gearnet))


def imported(code: str) -> dict:
    """{module: its cumulative import time, us, or None} of the modules `python -X importtime -c
    code` loads beyond those of a bare interpreter: sys.modules at the end (importlib.import_module's
    imports are not in importtime's table; a failed import, as the standard library's try of
    Jython's `org`, is in the table only), the table's time where it has one (for the messages)."""
    def run(source):
        script = f"{source}\nimport sys, json\nprint(json.dumps(sorted(sys.modules)))"
        done = subprocess.run([sys.executable, "-X", "importtime", "-c", script], capture_output=True, text=True,
                              check=True, cwd=ROOT)
        table = {}
        for line in done.stderr.splitlines():
            if line.startswith("import time:") and line.split("|")[1].strip().isdigit():
                table[line.split("|")[-1].strip()] = int(line.split("|")[1])
        return {m: table.get(m) for m in json.loads(done.stdout.splitlines()[-1])}
    bare = run("pass")
    return {m: t for m, t in run(code).items() if m not in bare}


def _over(modules: dict, names) -> list:
    """(module, us) of the modules that are, or are inside, one of `names`."""
    return sorted((m, t) for m, t in modules.items() if any(m == n or m.startswith(n + ".") for n in names))


def test_import_time_of_the_command_line_is_the_standard_library_and_gearnet():
    """The start-up budget: `import gearnet.cli` (all of --version and --help) imports no package
    from outside the standard library: none of HEAVY, nor any other."""
    modules = imported("import gearnet.cli")
    assert "gearnet.cli" in modules
    outside = {m.split(".")[0] for m in modules} - set(sys.stdlib_module_names) - {"gearnet"}
    assert _over(modules, sorted(outside)) == []


# What `gearnet info` may never load (measured: python -X importtime): the unit registry (the bundled
# files' units are in gearnet.input.units._FAST), the graph library (Model.graph is built when asked
# for), the outputs' libraries and scipy.signal (its import alone took 1.4 s: the wind's filters are
# gearnet.physics.linear_filter), and scipy.sparse (its import, with the array-API layer, took
# 0.1-0.14 s: a beam's consistent mass orders its factor with it, and neither bundled gearbox has one).
INFO_NEVER = ("pint", "networkx", "rerun", "pandas", "pyarrow", "zarr", "numcodecs", "dask", "distributed",
              "matplotlib", "scipy.signal", "scipy.stats")
SPARSE = ("scipy.sparse",)  # never, but for the derived data's scipy.optimize, which imports it
# What it needs for what it prints: the static solve (numpy; the compiled kernel's numba, whose first
# call imports scipy.linalg for its BLAS: gearnet's own start-up path uses numpy.linalg), the YAML; and
# per file: the AR wind's Kaimal autocovariance (scipy.integrate.quad) and the
# ball bearings' Hertz contact (scipy.optimize.brentq, scipy.special) for the Ren et al. gearbox, not
# for the NREL 5 MW one (Kaimal wind, roller bearings). Both are kept on disk (gearnet.disk_cache):
# with the cache filled, the Ren et al. gearbox needs none of the three either.
INFO_NEEDS = ("numpy", "numba", "scipy.linalg", "yaml")
DERIVED = ("scipy.integrate", "scipy.optimize", "scipy.special")


@pytest.mark.parametrize("path, needs_cold", [
    ("ren2015_wind_turbine", DERIVED),
    ("assemblies/nrel5mw_reference_gearbox.yaml", ()),
])
def test_info_loads_only_what_it_computes_with(path, needs_cold, monkeypatch, tmp_path):
    monkeypatch.setenv("GEARNET_CACHE_DIR", str(tmp_path / "cache"))
    code = f"from gearnet.cli import main\nmain(['info', {path!r}])"
    cold = imported(code)
    assert set(INFO_NEEDS + needs_cold) <= set(cold)  # the command ran (and the budget below means something)
    assert _over(cold, INFO_NEVER + tuple(set(DERIVED) - set(needs_cold)) + (() if needs_cold else SPARSE)) == []
    warm = imported(code)  # the derived data from the disk cache
    assert set(INFO_NEEDS) <= set(warm)
    assert _over(warm, INFO_NEVER + DERIVED + SPARSE) == []
