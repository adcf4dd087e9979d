"""The notebooks run top to bottom in a fresh python3 kernel (nbclient), without errors:
notebooks/ren2015_wind_turbine.ipynb and notebooks/compose_a_drivetrain.ipynb.

Each is executed once per test session with the notebooks folder as its working folder, this
tree first on the kernel's PYTHONPATH and TMPDIR pointed at a pytest temporary folder, so the
YAML and .rrd files the notebooks write to `tempfile` folders land there, not in the repository;
the notebooks remove them in their last cell.
"""
from __future__ import annotations

import os
import re
import time
from pathlib import Path

import nbformat
import pytest
from nbclient import NotebookClient

ROOT = Path(__file__).resolve().parents[2]
NOTEBOOKS = ROOT / "notebooks"
REN = "ren2015_wind_turbine.ipynb"
COMPOSE = "compose_a_drivetrain.ipynb"
CELL_TIMEOUT = 300  # s per cell
def _stdout(cell) -> str:
    return "".join(o.get("text", "") for o in cell.get("outputs", [])
                   if o.get("output_type") == "stream" and o.get("name") == "stdout")


def _errors(nb) -> list:
    out = []
    for i, cell in enumerate(nb.cells):
        for o in cell.get("outputs", []):
            if o.get("output_type") == "error":
                out.append(f"cell {i}: {o.get('ename')}: {o.get('evalue')}")
    return out


@pytest.fixture(scope="session")
def executed(tmp_path_factory):
    """name -> (executed notebook, its TMPDIR, wall seconds); each notebook runs once."""
    runs = {}

    def run(name):
        if name in runs:
            return runs[name]
        tmp = tmp_path_factory.mktemp(Path(name).stem)
        nb = nbformat.read(NOTEBOOKS / name, as_version=4)
        before = sorted(p.name for p in NOTEBOOKS.iterdir())
        with pytest.MonkeyPatch.context() as mp:
            path = os.environ.get("PYTHONPATH")
            mp.setenv("PYTHONPATH", str(ROOT) + (os.pathsep + path if path else ""))
            mp.setenv("TMPDIR", str(tmp))
            client = NotebookClient(nb, timeout=CELL_TIMEOUT, kernel_name="python3",
                                    resources={"metadata": {"path": str(NOTEBOOKS)}})
            start = time.perf_counter()
            client.execute()  # raises CellExecutionError on the first failing cell
            wall = time.perf_counter() - start
        after = sorted(p.name for p in NOTEBOOKS.iterdir())
        assert after == before, f"{name} left files in notebooks/: {sorted(set(after) - set(before))}"
        runs[name] = (nb, tmp, wall)
        return runs[name]

    return run


@pytest.mark.parametrize("name", [REN, COMPOSE])
def test_notebook_runs_without_errors(executed, name):
    nb, tmp, wall = executed(name)
    assert not _errors(nb), _errors(nb)
    code = [c for c in nb.cells if c.cell_type == "code"]
    assert code and all(c.execution_count is not None for c in code), "a code cell did not run"
    text = "\n".join(_stdout(c) for c in code)
    assert re.search(r"wrote \S+\.rrd \([0-9.]+ MB\)", text), "no recording was written"
    assert re.search(r"removed \S+", text) and list(tmp.rglob("*")) == [], "the notebook left temporary files"


def test_ren2015_notebook_prints_tables_and_report(executed):
    nb, _, _ = executed(REN)
    text = "\n".join(_stdout(c) for c in nb.cells)
    assert "| frequency | kind | gearnet (Hz) | paper (Hz) |" in text  # characteristic frequencies
    assert "| frequency (Hz) | amplitude | label |" in text  # peak tables
    assert "f_mesh34.mesh" in text  # labelled peaks
    assert "gearnet report: ren2015_wind_turbine" in text
    assert re.search(r"open it with:  rerun \S+\.rrd", text)


def test_compose_notebook_bad_file_gives_one_line_per_problem(executed):
    nb, _, _ = executed(COMPOSE)
    [cell] = [c for c in nb.cells if "bad-file" in c.metadata.get("tags", [])]
    first = _stdout(cell).splitlines()[0]
    assert re.fullmatch(r"\S*my_two_stage_typo\.yaml:\d+: bodies\.gear3\.eccentricty: unknown key .*", first), first
    [cell] = [c for c in nb.cells if "bad-file-2" in c.metadata.get("tags", [])]
    lines = _stdout(cell).splitlines()
    assert len(lines) == 2, lines
    assert all(re.match(r"\S*my_two_stage_units\.yaml:\d+: \S+: ", line) for line in lines), lines


@pytest.mark.parametrize("name", [REN, COMPOSE])
def test_committed_notebook_has_no_outputs(name):
    nb = nbformat.read(NOTEBOOKS / name, as_version=4)
    nbformat.validate(nb)
    assert nb.metadata["kernelspec"]["name"] == "python3"
    for i, cell in enumerate(nb.cells):
        if cell.cell_type == "code":
            assert cell.outputs == [] and cell.execution_count is None, f"{name}: cell {i} has outputs"
