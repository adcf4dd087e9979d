"""Atomic writes (gearnet/files.py): whole or nothing, unique temporaries, stale ones removed."""
from __future__ import annotations

import subprocess
import sys

import pytest

from gearnet.files import atomic_path, remove_stale_temporaries, temporary_path


def test_whole_or_nothing(tmp_path):
    target = tmp_path / "out.npz"
    target.write_text("old")
    with pytest.raises(RuntimeError):
        with atomic_path(target) as tmp:
            tmp.write_text("half")
            raise RuntimeError("killed")
    assert target.read_text() == "old" and sorted(p.name for p in tmp_path.iterdir()) == ["out.npz"]
    with atomic_path(target) as tmp:
        tmp.write_text("new")
    assert target.read_text() == "new" and sorted(p.name for p in tmp_path.iterdir()) == ["out.npz"]


def test_two_writers_of_one_path_never_share_a_temporary(tmp_path):
    a, b = temporary_path(tmp_path / "r.npz"), temporary_path(tmp_path / "r.npz")
    assert a != b and a.suffix == b.suffix == ".npz" and a.name.startswith(".r.npz.")


def test_temporaries_of_dead_writers_are_removed(tmp_path):
    dead = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"], capture_output=True,
                          text=True, check=True).stdout.strip()
    mine = temporary_path(tmp_path / "run.rrd")  # a live writer's (this process) stays
    mine.write_text("being written")
    stale = tmp_path / f".run.rrd.{dead}.0123456789ab.tmp.rrd"
    stale.write_text("left by a killed run")
    other = tmp_path / f".other.rrd.{dead}.0123456789ab.tmp.rrd"  # another path's: not ours to judge
    other.write_text("x")
    assert remove_stale_temporaries(tmp_path / "run.rrd") == [stale]
    assert mine.exists() and other.exists() and not stale.exists()


def test_stale_temporary_directories_are_removed(tmp_path):
    dead = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"], capture_output=True,
                          text=True, check=True).stdout.strip()
    stale = tmp_path / f".run.zarr.{dead}.0123456789ab.tmp.zarr"  # a store left by a killed writer
    (stale / "time" / "c").mkdir(parents=True)
    (stale / "time" / "c" / "0").write_bytes(b"chunk")
    (stale / "zarr.json").write_text("{}")
    assert remove_stale_temporaries(tmp_path / "run.zarr") == [stale]
    assert list(tmp_path.iterdir()) == []


def test_check_target_refuses_what_cannot_be_written_and_leaves_nothing(tmp_path):
    from gearnet.errors import OutputError
    from gearnet.files import check_target
    (tmp_path / "a_file").write_text("x")
    (tmp_path / "a_folder").mkdir()
    (tmp_path / "store.zarr").mkdir()
    (tmp_path / "store.zarr" / "zarr.json").write_text("{}")
    (tmp_path / "other.zarr").mkdir()
    (tmp_path / "other.zarr" / "notes.txt").write_text("mine")
    for target, store, says in [(tmp_path / "no" / "x.npz", False, "folder .* does not exist"),
                                (tmp_path / "a_file" / "x.npz", False, ".*a_file is not a folder"),
                                (tmp_path / "a_folder", False, "is a folder; name a file"),
                                (tmp_path / "other.zarr", True, "is a folder but not a Zarr store; not replacing it"),
                                (tmp_path / ("n" * 300 + ".npz"), False, "File name too long")]:
        with pytest.raises(OutputError, match=f"^-o .*: {says}$"):
            check_target(target, "-o", store=store)
    assert check_target(tmp_path / "store.zarr", "-o", store=True) == tmp_path / "store.zarr"  # an older store
    assert check_target(tmp_path / "a_file", "-o") == tmp_path / "a_file"  # an older file
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a_file", "a_folder", "other.zarr", "store.zarr"]


def test_output_error_is_the_os_words_on_one_line():
    from gearnet.files import PATH_MAX_SHOWN, output_error
    err = output_error("/data/run.npz", OSError(28, "No space left on device"), "-o")
    assert str(err) == "-o /data/run.npz: No space left on device" and err.errno == 28
    pyarrow_like = OSError(28, "Error writing bytes to file. Detail: [errno 28] No space left on device")
    assert str(output_error("/d/x.parquet", pyarrow_like)) == "/d/x.parquet: No space left on device"
    long = "/" + "d" * 1000 + "/x.npz"
    assert len(str(output_error(long, OSError(27, "File too large")))) < PATH_MAX_SHOWN + 40
