"""A write that fails part-way for want of space leaves the older output in place, for every sink:
`gearnet run ... -o <target>` onto a nearly full file system exits 2 with one line that says "No
space left on device" and names the option and the path, and the older file or store at the
target survives byte for byte, with no temporary left beside it.

The file system is a real one: a tmpfs of DISK_BYTES mounted for the test (CI runs as root, as a
developer's machine here), filled up to FREE_BYTES (the 600 kB of the issue's report, less) with a
filler file after the older output is written. Skipped, saying why, where mounting is impossible
(not root, or no tmpfs in a container without the capability).
"""
from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

import gearnet as gearnet_api
from gearnet.sinks import SUFFIXES, write_results

ROOT = Path(__file__).resolve().parents[2]
MODEL = str(ROOT / "assemblies" / "helical_pair.yaml")
DISK_BYTES = 4 * 2**20
FREE_BYTES = 400 * 2**10  # the new output (5,001 samples: 1.1 MB as .npz) cannot fit
BIG_RUN = ["--t-end", "0.05", "--output-dt", "1e-5"]


@pytest.fixture(scope="module")
def disk(tmp_path_factory):
    if os.geteuid() != 0:
        pytest.skip("mounting a small tmpfs needs root (CI runs as root)")
    if shutil.which("mount") is None:
        pytest.skip("no mount command on this machine")
    where = tmp_path_factory.mktemp("disk")
    done = subprocess.run(["mount", "-t", "tmpfs", "-o", f"size={DISK_BYTES}", "tmpfs", str(where)],
                          capture_output=True, text=True)
    if done.returncode != 0:
        pytest.skip(f"cannot mount a tmpfs here: {done.stderr.strip()}")
    try:
        yield where
    finally:
        subprocess.run(["umount", str(where)], capture_output=True)


@pytest.fixture(scope="module")
def small_run():
    """The older output's results: 11 samples."""
    return gearnet_api.load(MODEL).simulate(0.001, dt=1e-5, output_dt=1e-4, method="rk4")


def gearnet(*args):
    return subprocess.run([sys.executable, "-m", "gearnet.cli", *map(str, args)], cwd=ROOT, capture_output=True,
                          text=True, timeout=600)


def snapshot(target: Path) -> dict:
    """{relative path: bytes} of a file or of every file of a store."""
    if target.is_file():
        return {".": target.read_bytes()}
    return {str(p.relative_to(target)): p.read_bytes() for p in sorted(target.rglob("*")) if p.is_file()}


def fill(disk: Path, leave: int) -> Path:
    filler = disk / "filler"
    st = os.statvfs(disk)
    with open(filler, "wb") as f:
        f.write(bytes(max(0, st.f_bavail * st.f_frsize - leave)))
    return filler


@pytest.mark.parametrize("suffix", SUFFIXES)
def test_a_full_disk_keeps_the_older_output(disk, small_run, suffix):
    for p in disk.iterdir():
        shutil.rmtree(p) if p.is_dir() else p.unlink()
    target = disk / f"run{suffix}"
    write_results(small_run, target)  # the older output, a real one
    before = snapshot(target)
    fill(disk, FREE_BYTES)
    done = gearnet("run", MODEL, *BIG_RUN, "-q", "-o", target)
    assert done.returncode == 2, done.stderr
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1, done.stderr
    assert "No space left on device" in lines[0] and f"-o {target}" in lines[0], lines[0]
    assert "Traceback" not in done.stderr and "internal error" not in done.stderr
    assert snapshot(target) == before  # the older output, byte for byte
    assert sorted(p.name for p in disk.iterdir()) == sorted(["filler", target.name])  # no temporary left


def test_a_full_disk_for_wind_is_one_line(disk):
    for p in disk.iterdir():
        shutil.rmtree(p) if p.is_dir() else p.unlink()
    target = disk / "wind.csv"
    target.write_bytes(b"time,speed\n0,1\n")
    fill(disk, 8 * 2**10)
    done = gearnet("wind", "--mean", "11 m/s", "--class", "A", "--hub-height", "90 m", "--duration", "600 s",
                   "--dt", "0.05 s", "--seed", "1", "-o", target)
    assert done.returncode == 2, done.stderr
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1 and "No space left on device" in lines[0] and f"-o {target}" in lines[0], done.stderr
    assert "Errno" not in lines[0]
    assert target.read_bytes() == b"time,speed\n0,1\n"
