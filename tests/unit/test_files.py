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
