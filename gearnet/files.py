"""Atomic file writes: every output appears whole at its path or not at all.

The data go to a uniquely named temporary file in the destination folder (so that two writers
of one path never share a temporary), which replaces the target once complete (os.replace is
atomic on one file system). On any exception, KeyboardInterrupt included, the temporary file is
removed and an older file at the target survives intact. A writer killed outright (kill -9, power
loss) cannot clean up: its temporary carries its process id, and the next write to the same path
removes the temporaries of writers that are no longer running (files, or directories such as a
Zarr store's, gearnet.sinks.zarr, or the .npz sink's folder of samples, gearnet.sinks.npz).

Before any work, `check_target` makes sure an output can be written (its folder exists and takes a
file, the target is not a folder where a file goes); `output_error` turns an OSError of a write
that failed part-way (a full disk, EFBIG) into one line naming the path (gearnet.errors.OutputError).
"""
from __future__ import annotations

import os
import re
import shutil
import uuid
from contextlib import contextmanager
from pathlib import Path

from .errors import OutputError

TMP_TAG = ".tmp"
PROBE_TAG = ".probe"  # check_target's one-byte file


def temporary_path(path) -> Path:
    """A fresh hidden temporary path beside `path`, `.<name>.<pid>.<hex>.tmp<suffix>` (numpy's
    savez appends `.npz` to a name without it). Stale temporaries of `path` are removed first."""
    path = Path(path)
    remove_stale_temporaries(path)
    return path.with_name(f".{path.name}.{os.getpid()}.{uuid.uuid4().hex[:12]}{TMP_TAG}{path.suffix}")


def remove_stale_temporaries(path) -> list:
    """Remove the temporaries of `path` (and check_target's probes) left by writers that no longer
    run; return their paths."""
    path = Path(path)
    pattern = re.compile(re.escape(f".{path.name}.") + r"(\d+)\.[0-9a-f]{12}"
                         + f"(?:{re.escape(TMP_TAG + path.suffix)}|{re.escape(PROBE_TAG)})$")
    removed = []
    try:
        siblings = list(path.parent.iterdir())
    except OSError:
        return removed
    for p in siblings:
        m = pattern.match(p.name)
        if m and not _running(int(m.group(1))):
            try:
                remove_path(p)
                removed.append(p)
            except OSError:
                pass
    return removed


def remove_path(path) -> None:
    """Remove a file, or a directory with its contents (a symbolic link itself, never its target)."""
    path = Path(path)
    if path.is_dir() and not path.is_symlink():
        shutil.rmtree(path)
    else:
        path.unlink()


def running(pid: int) -> bool:
    """Whether process `pid` runs on this machine (this process counts)."""
    return _running(pid)


def _running(pid: int) -> bool:
    if pid == os.getpid():
        return True
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True  # another user's process
    return True


@contextmanager
def atomic_path(path):
    """Yield a temporary path to write; on success it replaces `path`, on failure it is removed.

        with atomic_path("run.npz") as tmp:
            np.savez(tmp, ...)
    """
    path = Path(path)
    tmp = temporary_path(path)
    try:
        yield tmp
        os.replace(tmp, path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise


PATH_MAX_SHOWN = 160  # characters of a path quoted in a message


def shown(path) -> str:
    """A path for a one-line message: cut in the middle past PATH_MAX_SHOWN characters."""
    text = " ".join(str(path).split())
    half = PATH_MAX_SHOWN // 2 - 2
    return text if len(text) <= PATH_MAX_SHOWN else f"{text[:half]}...{text[-half:]}"


def os_reason(exc: BaseException) -> str:
    """The operating system's words for an OSError ("No space left on device"), one line (those
    of its errno where it has one: pyarrow's say more around them)."""
    code = getattr(exc, "errno", None)
    reason = os.strerror(code) if isinstance(code, int) and code > 0 else (
        getattr(exc, "strerror", None) or str(exc) or type(exc).__name__)
    return " ".join(str(reason).split())[:200]


def output_error(path, exc: BaseException, option=None) -> OutputError:
    """OutputError "[option ]path: <the OS's words>" for an OSError raised writing `path`."""
    if isinstance(exc, OutputError):
        return exc
    where = f"{option} {shown(path)}" if option else shown(path)
    err = OutputError(f"{where}: {os_reason(exc)}")
    err.errno, err.path = getattr(exc, "errno", None), Path(path)
    return err


def check_target(path, option=None, store: bool = False) -> Path:
    """Refuse (OutputError naming `option` and the path) an output that cannot be written, before
    any work: a missing folder, a path through a file, a folder that takes no new file (read-only,
    no permission, full: a one-byte file is created and removed beside the target), a folder at
    the target where a file goes. `store`: the target is a directory store (.zarr), which may
    replace an older store or file but not a folder of something else."""
    path = Path(path)
    try:
        return _check_target(path, option, store)
    except OutputError:
        raise
    except OSError as exc:  # a stat that fails: a name too long, a loop of links, ...
        raise output_error(path, exc, option) from None


def _check_target(path: Path, option, store: bool) -> Path:
    where = f"{option} {shown(path)}" if option else shown(path)
    folder = path.parent
    if not folder.exists():
        raise OutputError(f"{where}: folder {shown(folder)} does not exist")
    if not folder.is_dir():
        raise OutputError(f"{where}: {shown(folder)} is not a folder")
    if path.is_dir() and not path.is_symlink():
        if not store:
            raise OutputError(f"{where}: is a folder; name a file")
        if any(path.iterdir()) and not (path / "zarr.json").is_file():
            raise OutputError(f"{where}: is a folder but not a Zarr store; not replacing it")
    # Named unlike a writer's temporary, so that nothing watching for one (or cleaning up stale
    # ones) takes the probe for it.
    probe = path.with_name(f".{path.name}.{os.getpid()}.{uuid.uuid4().hex[:12]}{PROBE_TAG}")
    try:
        with open(probe, "xb") as f:
            f.write(b"\0")
            f.flush()
    except OSError as exc:
        err = output_error(path, exc, option)
        raise OutputError(f"{where}: cannot write a file in {shown(folder)}: {os_reason(exc)}") from err
    finally:
        try:
            probe.unlink()
        except OSError:
            pass
    return path
