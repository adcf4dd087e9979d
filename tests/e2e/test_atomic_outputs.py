"""Outputs are atomic for every sink whose file appears whole at close: a `gearnet run` killed with
SIGKILL while it computes and streams its output leaves the older file at the target intact and no
partial file there; its temporary (which a killed process cannot remove) is removed by the next
write to the same path.
The .zarr store is the exception by design: a killed run leaves it at the target, saying it is
incomplete (tests/e2e/test_zarr_store.py)."""
from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from gearnet.sinks import SUFFIXES

ROOT = Path(__file__).resolve().parents[2]
MODEL = str(ROOT / "assemblies" / "helical_pair.yaml")
OLDER = b"an older file that must survive"
WHOLE_AT_CLOSE = [s for s in SUFFIXES if s != ".zarr"]


def gearnet(*args, **kw):
    return subprocess.Popen([sys.executable, "-m", "gearnet.cli", *args], cwd=ROOT, stdout=subprocess.DEVNULL,
                            stderr=subprocess.PIPE, **kw)


def temporaries(target: Path) -> list:
    """A writer's temporaries of the target (gearnet.files.temporary_path), not check_target's probe."""
    return [p for p in target.parent.iterdir() if p.name.startswith(f".{target.name}.") and ".tmp" in p.name]


def test_a_run_killed_while_loading_leaves_nothing(tmp_path):
    target = tmp_path / "run.npz"
    target.write_bytes(OLDER)
    proc = gearnet("run", MODEL, "--t-end", "60", "-o", str(target))
    time.sleep(0.2)  # importing: before the output is opened
    proc.send_signal(signal.SIGKILL)
    proc.wait(timeout=30)
    assert target.read_bytes() == OLDER and temporaries(target) == []


@pytest.mark.parametrize("suffix", WHOLE_AT_CLOSE)
def test_a_run_killed_while_writing_leaves_the_older_file(tmp_path, suffix):
    target = tmp_path / f"run{suffix}"
    target.write_bytes(OLDER)
    # 50,001 output samples, streamed as they are computed: caught in the act.
    proc = gearnet("run", MODEL, "--t-end", "0.5", "--output-dt", "1e-5", "-o", str(target))
    deadline = time.monotonic() + 240
    while not temporaries(target):
        assert proc.poll() is None, f"the run ended before its write was seen: {proc.stderr.read().decode()}"
        assert time.monotonic() < deadline, "no temporary file appeared"
        time.sleep(0.001)
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait(timeout=30)
    assert proc.returncode == -signal.SIGKILL
    assert target.read_bytes() == OLDER  # untouched: the partial data are in the temporary only
    left = temporaries(target)
    assert left, "a killed writer cannot remove its temporary"
    # The next write to the path replaces the file whole and removes the dead writer's temporary.
    done = gearnet("run", MODEL, "--t-end", "0.001", "-o", str(target))
    assert done.wait(timeout=240) == 0, done.stderr.read().decode()
    assert target.read_bytes() != OLDER and temporaries(target) == []
