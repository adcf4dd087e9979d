"""The sink contract: how a run's output reaches a file, in chunks.

    sink = sink_for("run.rrd")              # gearnet.sinks: the registered class of the suffix
    sink.open(results.info, results.meta)   # the run's model metadata (ModelInfo) and run metadata
    sink.write(chunk)                       # Results of consecutive output samples, as many times as needed
    sink.close(results.status)              # the file appears at its path, whole (atomically)

`abort()` instead of `close()` removes whatever was written and leaves an older file at the path
untouched; so does a `close()` that fails. Every chunk holds the same channels (DOFs, meshes,
supports, other channels) as the first one.

One sink shows its output while it is written, by design: the .zarr store (gearnet.sinks.zarr)
is at its path from `open()` on with `complete: false`, so that a killed run leaves what it
wrote; it keeps an older file at the path aside until close, and `abort()` puts that back.

A sink class registers itself for its file suffix when it is defined (`suffix = ".rrd"`).

`check(option)` refuses a target that cannot be written (gearnet.files.check_target): the command
line calls it before any work, and every sink's open() again;
an OSError of a sink's write (a full disk) reaches the caller as gearnet.errors.OutputError, one
line naming the path (`raise_output_error`), after the sink was aborted.
"""
from __future__ import annotations

import os
from abc import ABC, abstractmethod
from dataclasses import replace
from pathlib import Path

import numpy as np

from ..files import check_target, output_error, temporary_path
from .results import Results

REGISTRY: dict = {}  # suffix (".rrd") -> Sink subclass


class Sink(ABC):
    """Write one run to one file: open, write chunks, close (or abort)."""

    suffix: str | None = None  # file suffix the class registers for, lower case with the dot
    store = False  # the output is a directory store (.zarr), not a file
    option = None  # the command-line option that names the output ("-o"), for its error messages

    def __init_subclass__(cls, **kwargs):
        super().__init_subclass__(**kwargs)
        suffix = cls.__dict__.get("suffix")
        if suffix:
            REGISTRY[suffix.lower()] = cls

    def __init__(self, path, **options):
        self.path = Path(path)
        if options:
            raise TypeError(f"{type(self).__name__}: unknown option(s) {', '.join(sorted(options))}")

    @abstractmethod
    def open(self, info, meta: dict) -> None:
        """Start the output for a run of the model `info` (gearnet.output.model_info.ModelInfo)."""

    @abstractmethod
    def write(self, chunk: Results) -> None:
        """Add consecutive output samples (the first chunk fixes the channels)."""

    @abstractmethod
    def close(self, status: str) -> Path:
        """Finish the file and move it to `path` atomically; return the path."""

    @abstractmethod
    def abort(self) -> None:
        """Drop the output: remove the temporary file; `path` stays as it was. Safe to repeat."""

    def __enter__(self):
        return self

    def __exit__(self, exc_type, exc, tb):
        if exc_type is not None:
            self.abort()
        return False

    def check(self, option=None) -> None:
        """OutputError (naming `option` or self.option, "-o", and the path) unless the target can be written."""
        check_target(self.path, option or self.option, store=self.store)

    def temporary(self) -> Path:
        """A fresh temporary path beside `path` (gearnet.files), for a sink that streams into it."""
        return temporary_path(self.path)

    def commit(self, finish) -> Path:
        """End a sink that streams into `self.tmp`: finish() closes its stream, then the temporary
        replaces `path`; on any failure the output is aborted and the error raised."""
        try:
            finish()
            os.replace(self.tmp, self.path)
            self.tmp = None
        except BaseException:
            self.abort()
            raise
        return self.path

    def discard(self, release) -> None:
        """Abort a sink that streams into `self.tmp`: release() closes its stream (if open), and the
        temporary is removed whatever happens. An OSError of the close (the flush of a file on a
        full disk) is dropped: the data go with the temporary, and the caller raises its own error."""
        tmp, self.tmp = self.tmp, None
        try:
            release()
        except OSError:
            pass
        finally:
            if tmp is not None:
                Path(tmp).unlink(missing_ok=True)


class Chunks:
    """The chunks written so far, checked for consistent channels, joined on demand."""

    def __init__(self):
        self.items: list = []
        self.n = 0

    def add(self, chunk: Results) -> None:
        check_shapes(chunk)
        if self.items:
            check_same_channels(chunk, channel_signature(self.items[0]))
        self.items.append(chunk)
        self.n += len(chunk.time)

    def joined(self, info=None, meta=None, status="ok") -> Results:
        """One Results of every sample written (the chunk itself when there was one)."""
        if not self.items:
            raise ValueError("sink: no samples were written")
        first = self.items[0]
        extra = {"status": status, "meta": dict(first.meta if meta is None else meta),
                 "info": first.info if info is None else info}
        if len(self.items) == 1:
            return replace(first, **extra)
        cat = lambda key: np.concatenate([getattr(c, key) for c in self.items])  # noqa: E731
        return replace(
            first, time=cat("time"), q=cat("q"), v=None if first.v is None else cat("v"),
            mesh_force=None if first.mesh_force is None else cat("mesh_force"),
            mesh_dte=None if first.mesh_dte is None else cat("mesh_dte"),
            support_force={k: np.concatenate([c.support_force[k] for c in self.items]) for k in first.support_force},
            channels={k: np.concatenate([c.channels[k] for c in self.items]) for k in first.channels},
            **extra)


class LastChunks(Chunks):
    """The last `samples` samples written (a sink's bounded window of a long run): copies of the
    chunks, without v, dropped from the front once the rest covers `samples`; joined() gives
    exactly the last `samples` (or all, if fewer came). Holds at most samples + one chunk."""

    def __init__(self, samples: int):
        super().__init__()
        self.samples = int(samples)

    def add(self, chunk: Results) -> None:
        copy = lambda a: None if a is None else np.array(a)  # noqa: E731 - the caller may reuse its buffers
        super().add(replace(chunk, time=copy(chunk.time), q=copy(chunk.q), v=None,
                            mesh_force=copy(chunk.mesh_force), mesh_dte=copy(chunk.mesh_dte),
                            support_force={k: copy(f) for k, f in chunk.support_force.items()},
                            channels={k: copy(c) for k, c in chunk.channels.items()}))
        while len(self.items) > 1 and self.n - len(self.items[0].time) >= self.samples:
            self.n -= len(self.items.pop(0).time)

    def joined(self, info=None, meta=None, status="ok") -> Results:
        r = super().joined(info, meta, status)
        return r.samples(max(0, self.n - self.samples)) if self.n > self.samples else r


def check_shapes(chunk: Results) -> None:
    """ValueError unless the chunk's time is 1-D and q (and v, when recorded) are (samples, DOFs)."""
    t = np.asarray(chunk.time)
    if t.ndim != 1 or np.shape(chunk.q) != (t.size, len(chunk.dof_names)) or (
            chunk.v is not None and np.shape(chunk.v) != np.shape(chunk.q)):
        raise ValueError("sink: a chunk's time, q and v do not match")


def check_same_channels(chunk: Results, signature: tuple) -> None:
    """ValueError unless the chunk holds the channels of `signature` (the first chunk's)."""
    if channel_signature(chunk) != signature:
        raise ValueError("sink: a chunk's channels differ from the first chunk's")


def channel_signature(r: Results) -> tuple:
    """The names and kinds of the arrays a chunk holds: equal for chunks of one run."""
    return (list(r.dof_names), r.v is None, list(r.mesh_names), r.mesh_force is None, r.mesh_dte is None,
            {k: list(v) for k, v in r.support_dofs.items()}, list(r.support_force), list(r.channels))


def write_all(sink: Sink, results: Results) -> Path:
    """Whole Results through one sink: open, write, close; abort on any failure (an OSError
    raised as OutputError naming the path)."""
    try:
        sink.open(results.info, results.meta)
        sink.write(results)
        return sink.close(results.status)
    except BaseException as exc:
        sink.abort()
        raise_output_error(sink, exc)
        raise


def raise_output_error(sink, exc: BaseException) -> None:
    """Raise OutputError naming the sink's path for an OSError that is not one yet; else return."""
    if isinstance(exc, OSError) and getattr(sink, "path", None) is not None:
        err = output_error(sink.path, exc, getattr(sink, "option", None))
        if err is not exc:
            raise err from exc
