"""An output that cannot be written is refused before any work, for every sink and for `gearnet
wind`: exit 2, one line naming the option and the path, the model not even loaded, nothing written
and nothing removed."""
from __future__ import annotations

from pathlib import Path

import pytest
from conftest import run_cli

from gearnet.errors import OutputError
from gearnet.sinks import SUFFIXES, write_results

ROOT = Path(__file__).resolve().parents[2]
MODEL = ROOT / "assemblies" / "helical_pair.yaml"
WIND = ["wind", "--mean", "11 m/s", "--class", "A", "--hub-height", "90 m", "--duration", "10 s", "--dt", "0.05 s",
        "--seed", "1"]


@pytest.fixture
def no_load(monkeypatch):
    """The model must not be loaded: the output is checked first."""
    from gearnet.cli import stages

    def refuse(*args, **kw):
        raise AssertionError("the model was loaded before the output was checked")
    monkeypatch.setattr(stages, "load", refuse)


def refused(capsys, *argv):
    code, out, err = run_cli(capsys, *argv)
    assert code == 2, err
    lines = err.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in err and "Errno" not in err, err
    return lines[0]


def targets(tmp_path):
    """(target, what the message says) of the unwritable kinds, by suffix."""
    (tmp_path / "a_file").write_text("x")
    return [(lambda s: tmp_path / "missing" / f"x{s}", "folder"),
            (lambda s: tmp_path / "a_file" / f"x{s}", "is not a folder")] + (
        [(lambda s: Path("/proc") / f"x{s}", "cannot write a file in /proc")] if Path("/proc/self").exists() else [])


@pytest.mark.parametrize("suffix", SUFFIXES)
def test_an_unwritable_target_is_refused_before_the_run(tmp_path, capsys, no_load, suffix):
    for target, says in targets(tmp_path):
        line = refused(capsys, "run", MODEL, "-o", target(suffix))
        assert f"-o {target(suffix)}" in line and says in line, line


@pytest.mark.parametrize("suffix", [s for s in SUFFIXES if s != ".zarr"])
def test_a_folder_where_a_file_goes_is_refused(tmp_path, capsys, no_load, suffix):
    folder = tmp_path / f"out{suffix}"
    folder.mkdir()
    (folder / "keep.txt").write_text("mine")
    line = refused(capsys, "run", MODEL, "-o", folder)
    assert "is a folder" in line and (folder / "keep.txt").read_text() == "mine"


def test_a_folder_that_is_not_a_store_is_not_replaced_by_one(tmp_path, capsys, no_load):
    folder = tmp_path / "data.zarr"
    folder.mkdir()
    (folder / "notes.txt").write_text("mine")
    line = refused(capsys, "run", MODEL, "-o", folder)
    assert "not a Zarr store" in line and (folder / "notes.txt").read_text() == "mine"


def test_wind_refuses_an_unwritable_output_in_words(tmp_path, capsys):
    for target, says in targets(tmp_path):
        line = refused(capsys, *WIND, "-o", target(".csv"))
        assert f"-o {target('.csv')}" in line and says in line, line


def test_the_library_raises_one_line_output_errors(tmp_path):
    import numpy as np

    from gearnet.output.results import Results
    r = Results(time=np.arange(3.0), dof_names=["a.x"], q=np.zeros((3, 1)), v=None)
    with pytest.raises(OutputError, match=r"^.*missing/x.npz: folder .*missing does not exist$") as e:
        write_results(r, tmp_path / "missing" / "x.npz")
    assert "\n" not in str(e.value) and "Errno" not in str(e.value)
