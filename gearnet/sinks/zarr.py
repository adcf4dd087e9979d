"""The .zarr sink: a chunked, compressed Zarr store of full-rate data, written while the run goes.

    gearnet run assemblies/ren2015_wind_turbine.yaml -o run.zarr
    xarray.open_zarr("run.zarr")["stage1.sun.x"]        # named channels on a `time` coordinate
    gearnet.open("run.zarr", channels=["*.force"])      # back as Results, only those channels read

Layout (Zarr format 3): one 1-D float64 array per channel of the run's catalogue, gearnet.output.channels
(`time`, `<dof>`, `<dof>.velocity` when recorded, `<mesh>.force`, `<mesh>.dte`, `<connector>.Fx`,
`.T`, `loads.<name>`, `wind.speed`, ...), each with `dimension_names: ["time"]` and the attributes `units` (SI) and
`long_name` (float32 with `precision="float32"`, the assembly's outputs.precision: half the size, the
samples rounded to 7 digits; `time` stays float64), compressed by Blosc (lz4, byte shuffle) with a
CRC-32C checksum (compressors()), so that a damaged chunk is an error and not other numbers, in
chunks of one block (below), every chunk written (also one
all NaN), so that a missing chunk file is a damaged store (gearnet.sinks.zarr_read). The root's
attributes: `complete` (false until close), `status` ("running", then the run's status: "ok" or
why it stopped), `model_info` (the ModelInfo as JSON), `meta` (the run's metadata as JSON),
`layout` (the channels as JSON) and `chunk_samples` (both written with the first samples),
`title`, `source`, and the writer's `writer_host` and `writer_pid`. JSON strings, not nested
attributes, so that a Dataset opened by xarray can be written to netCDF as it is.

Format 3, not 2: xarray (2025+, with zarr 3) reads the dimension from format 3's own
`dimension_names`, and takes no array's fill value for a missing-value marker there; with format
2 (the `_ARRAY_DIMENSIONS` attribute) xarray masks the default fill value 0.0, so that t = 0 and
every exact zero read back as NaN.

Streaming: the samples of `write()` are copied into a buffer of one block (about `block_bytes`
over all channels; by default 16 MiB, or CHUNK_SAMPLES samples where that is more, up to 64 MiB)
that goes to the store when it is full, aligned with the
store's chunks, or when `flush_seconds` (10 s) have passed since the last write to the store.
After each such write the store's metadata are consolidated into its root (one atomic file
write; zarr writes every file atomically), so that a reader of the consolidated metadata, as
zarr, xarray and gearnet.open are by default, sees every array at the same length: the samples
up to the last block written (a reader of each array's own metadata may see some arrays one
block longer after a kill in the middle of a block). A run killed part-way (SIGKILL, SIGTERM,
an out-of-memory kill) leaves at the path a store that says `complete: false, status: running`
and holds the samples up to its last block, at most `flush_seconds` of computing behind. Files
reach the operating system, not the disk (no fsync): a power loss can lose more.

The path, unlike other sinks' (written whole at close): at open the store's skeleton is made in
a temporary directory beside the path (gearnet.files) and moved there; an older file or store at
the path is first renamed aside, to a temporary name of this process, and removed at close.
`abort()` (an exception in the run, Ctrl-C, a full disk) renames the new store aside, puts the
older one back, then removes the new one (renames need no space: the older store is back whatever
the disk holds; a new store that cannot be removed stays as a temporary, removed by the next write).
After a kill, the older store stays aside as a temporary until the next write to the path
removes it (it can be renamed back by hand until then); a kill between the two renames of open
leaves no store at the path and both temporaries beside it. Opening a path that an unfinished
store of a running process on this machine is being written to is refused.
"""
from __future__ import annotations

import asyncio
import dataclasses
import json
import os
import socket
import threading
import time as clock
import warnings
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np

try:
    import zarr.api.asynchronous as zarr_async
    from zarr.codecs import BloscCodec, Crc32cCodec
    from zarr.core.group import ConsolidatedMetadata
    from zarr.storage import LocalStore
except ImportError as exc:  # the optional extra
    raise ImportError(f"install gearnet[store] for .zarr output ({exc})") from None

from ..errors import OutputError
from ..files import remove_path, running, temporary_path
from ..output.channels import TIME, Layout, long_name
from ..output.results import Results
from ..output.sink import Sink, check_shapes
from ..version import __version__

FORMAT = 3
DIMENSION = TIME
BLOCK_BYTES = 16 * 2**20
# With the default block, a chunk holds at least CHUNK_SAMPLES samples (within MAX_BLOCK_BYTES): zarr's
# cost is per array and block stored (the array's metadata and its chunk's file: 3 to 4 ms of CPU
# each here, whatever the chunk's size), so the 121 channels of the bundled gearbox in 16 MiB blocks
# (17,331 samples, 0.87 simulated s) cost about 0.5 CPU s per simulated s (a run's CPU 1.26 times
# the same run's without output); chunks of 65,536 samples (3.3 s, a 61 MiB block) store a
# quarter as often.
CHUNK_SAMPLES = 2**16
MAX_BLOCK_BYTES = 64 * 2**20
FLUSH_SECONDS = 10.0
MIN_CHUNK, MAX_CHUNK = 256, 2**20  # samples per chunk (and block)
PRECISIONS = ("float64", "float32")  # of the stored samples; the time channel is float64 always


def compressors() -> list:
    """Each chunk's codecs: Blosc (lz4, level 5, byte shuffle), then a CRC-32C of the compressed
    bytes, so that a damaged chunk is an error and not other numbers. Chosen by measurement
    (1 s of the bundled gearbox's 121 channels, numcodecs on one core): zstd level 3 (zarr's default,
    used before) 0.050 CPU s per simulated s, 14.6 MB; zstd 1: 0.042 s, 14.6 MB; Blosc zstd 1 with
    shuffle 0.059 s, 12.6 MB; Blosc lz4 5 with shuffle 0.018 s, 12.7 MB (levels 1 and 9: 0.016 and
    0.020 s, 12.8 and 12.6 MB); without shuffle 0.009 s but 15.8 MB. float32: lz4 5 0.007 s, 5.7 MB."""
    return [BloscCodec(cname="lz4", clevel=5, shuffle="shuffle"), Crc32cCodec()]


class ZarrSink(Sink):
    suffix = ".zarr"
    store = True

    def __init__(self, path, block_bytes: int | None = None, flush_seconds: float = FLUSH_SECONDS,
                 precision: str = "float64", **options):
        super().__init__(path, **options)
        if precision not in PRECISIONS:
            raise ValueError(f"zarr sink: precision must be one of {', '.join(PRECISIONS)}, got {precision!r}")
        self.block_bytes = None if block_bytes is None else int(block_bytes)  # None: the default block
        self.flush_seconds, self.precision = float(flush_seconds), precision
        self.group = None  # the open store; None before open and after close or abort
        self.older = None  # where an older file or store at the path waits for close

    # --- the contract -----------------------------------------------------------------------
    def check(self, option=None) -> None:
        super().check(option)
        option = option or self.option
        try:
            _refuse_a_live_writer(self.path)
        except ValueError as exc:
            raise OutputError(f"{option} {exc}" if option else str(exc)) from None

    def open(self, info, meta: dict) -> None:
        self.info, self.meta = info, dict(meta or {})
        self.only = self.meta.get("channels")  # the run's selected outputs (gearnet.output.selection); None: all
        self.layout, self.arrays, self.buffer, self.same_layout = None, [], None, None
        self.base = self.filled = self.stored = 0  # buffer start, samples in it, of them in the store
        self.last_store = clock.monotonic()
        Sink.check(self)  # the folder takes a store; the path is no folder of something else
        _refuse_a_live_writer(self.path)
        building = self.temporary()  # removes the temporaries of dead writers first
        _run(zarr_async.open_group(LocalStore(building), mode="w-", zarr_format=FORMAT,
                                   attributes=self._root_attributes()))
        _run(zarr_async.consolidate_metadata(LocalStore(building)))  # readers find no array yet, and say nothing
        try:
            if self.path.exists() or self.path.is_symlink():
                self.older = temporary_path(self.path)
                os.replace(self.path, self.older)
            os.replace(building, self.path)
        except BaseException:
            remove_path(building)
            self._put_older_back()
            raise
        self.group = _run(zarr_async.open_group(LocalStore(self.path), mode="r+"))

    def write(self, chunk: Results) -> None:
        if self.group is None:
            raise ValueError("zarr sink: write() before open() or after close()")
        n = len(chunk.time)
        check_shapes(chunk)
        # Chunks cut from one run share their name lists: the layout is compared only when they do not.
        same = (id(chunk.dof_names), id(chunk.mesh_names), chunk.mesh_force is None, chunk.v is None,
                tuple(chunk.support_force), tuple(chunk.channels), id(chunk.info))
        if same != self.same_layout:
            layout = Layout.of(chunk)
            if self.layout is None:
                self._create_arrays(layout)
            elif layout != self.layout:
                raise ValueError("sink: a chunk's channels differ from the first chunk's")
            self.same_layout = same
        sources = [(rows, read(chunk)) for rows, read in self.readers]
        done = 0
        while done < n:  # copied now: the chunk's arrays may be reused by the caller
            take = min(n - done, self.buffer.shape[1] - self.filled)
            for rows, values in sources:
                self.buffer[rows, self.filled:self.filled + take] = values[done:done + take].T
            self.filled += take
            done += take
            if self.filled == self.buffer.shape[1]:
                self._store()
        if self.filled > self.stored and clock.monotonic() - self.last_store >= self.flush_seconds:
            self._store()

    def close(self, status: str) -> Path:
        if self.group is None:
            raise ValueError("zarr sink: close() before open(), or twice")
        if self.layout is None:
            raise ValueError("sink: no samples were written")
        if self.filled > self.stored:
            self._store()
        _run(self.group.update_attributes({"complete": True, "status": str(status)}))  # one write of the root
        self.group = None
        if self.older is not None:
            remove_path(self.older)
            self.older = None
        return self.path

    def abort(self) -> None:
        if self.group is None and self.older is None:
            return
        self.group = None
        failed = None
        if self.path.exists() or self.path.is_symlink():
            failed = temporary_path(self.path)
            os.replace(self.path, failed)  # a rename: the path is free for the older store at once
        self._put_older_back()
        if failed is not None:
            try:
                remove_path(failed)
            except OSError:
                pass  # a temporary of this process: the next write to the path removes it

    # --- inside -----------------------------------------------------------------------------
    def _root_attributes(self) -> dict:
        info = self.info
        return {"complete": False, "status": "running",
                "title": f"gearnet run of {info.name}" if info is not None else "gearnet run",
                "source": f"gearnet {__version__}",
                "model_info": json.dumps(info.to_dict()) if info is not None else "",
                "meta": json.dumps(self.meta), "writer_host": socket.gethostname(), "writer_pid": os.getpid()}

    def _create_arrays(self, layout: Layout) -> None:
        channels = layout.channels  # ValueError on a name two channels would share
        if self.only is not None:
            keep = {*self.only, TIME}
            channels = tuple(c for c in channels if c.name in keep)
        row = 8 * len(channels)  # bytes of one sample of every channel
        if self.block_bytes is None:
            samples = max(BLOCK_BYTES // row, min(CHUNK_SAMPLES, MAX_BLOCK_BYTES // row))
        else:
            samples = self.block_bytes // row
        samples = max(MIN_CHUNK, min(MAX_CHUNK, samples))
        self.buffer = np.empty((len(channels), samples))

        async def create():
            return await _all(*(self.group.create_array(
                c.name, shape=(0,), dtype="float64" if c.name == TIME else self.precision, chunks=(samples,),
                fill_value=np.nan, config={"write_empty_chunks": True},  # every chunk a file: a missing one is damage
                compressors=compressors(),
                dimension_names=[DIMENSION], attributes={"units": c.unit, "long_name": long_name(c, self.info)})
                for c in channels))

        self.arrays = _run(create())  # zarr.AsyncArray, in layout order
        self.readers = _readers(channels)
        self.layout = layout
        _run(self.group.update_attributes({"layout": json.dumps(layout.to_dict()), "chunk_samples": samples,
                                           "channels": json.dumps([c.name for c in channels])}))
        self._consolidate()

    def _store(self) -> None:
        """The buffer's samples into the store, from the start of its chunk, every array at once,
        then the consolidated metadata that make them visible together."""
        stop, region = self.base + self.filled, slice(self.base, self.base + self.filled)

        async def store():
            await _all(*(a.resize((stop,)) for a in self.arrays))
            await _all(*(a.setitem(region, self.buffer[i, :self.filled]) for i, a in enumerate(self.arrays)))

        _run(store())
        self._consolidate_held()
        self.stored = self.filled
        self.last_store = clock.monotonic()
        if self.filled == self.buffer.shape[1]:
            self.base, self.filled, self.stored = stop, 0, 0

    def _consolidate(self) -> None:
        with warnings.catch_warnings():  # "not part of the Zarr format 3 specification" (yet)
            warnings.filterwarnings("ignore", message="Consolidated metadata", category=UserWarning)
            self.group = _run(zarr_async.consolidate_metadata(self.group.store))

    def _consolidate_held(self) -> None:
        """The consolidated metadata of the arrays as this sink holds them (what zarr's
        consolidate_metadata would read back from each array's file), written into the root."""
        members = {a.basename: a.metadata for a in self.arrays}
        consolidated = ConsolidatedMetadata(metadata=members)
        metadata = dataclasses.replace(self.group.metadata, consolidated_metadata=consolidated)
        group = dataclasses.replace(self.group, metadata=metadata)
        _run(group._save_metadata())
        self.group = group

    def _put_older_back(self) -> None:
        if self.older is not None and not self.path.exists():
            os.replace(self.older, self.path)
        self.older = None


_loop = None
_loop_lock = threading.Lock()


def _run(coroutine):
    """Run a coroutine of zarr's asynchronous API to its end, on an event loop of this module's
    own thread (so that the arrays of a block are written concurrently, also from a caller that
    runs an event loop itself, such as a notebook)."""
    global _loop
    with _loop_lock:
        if _loop is None:
            _loop = asyncio.new_event_loop()
            # zarr compresses each chunk in the loop's executor (asyncio.to_thread): one thread, so that a
            # run's writing takes one core beside the integration, never a burst of threads on its core
            _loop.set_default_executor(ThreadPoolExecutor(max_workers=1, thread_name_prefix="gearnet-zarr-codec"))
            threading.Thread(target=_loop.run_forever, name="gearnet-zarr", daemon=True).start()
    return asyncio.run_coroutine_threadsafe(coroutine, _loop).result()


async def _all(*awaitables) -> list:
    """asyncio.gather that lets every write end before it raises the first failure (a full disk):
    no write of the store is still running when abort() moves it."""
    done = await asyncio.gather(*awaitables, return_exceptions=True)
    for d in done:
        if isinstance(d, BaseException):
            raise d
    return done


def _readers(channels) -> list:
    """[(buffer rows, chunk -> (n, k) samples)] covering each of `channels` once, in their order
    (buffer row i is channels[i]): one reader per Results field (and per connector or channel)."""
    rows = {}
    for i, c in enumerate(channels):
        rows.setdefault((c.field, c.key if c.field in ("support_force", "channels") else ""), []).append((i, c.column))
    out = []
    for (field, key), items in rows.items():
        index, cols = [i for i, _ in items], [j for _, j in items]
        span = slice(index[0], index[-1] + 1)  # consecutive: the channels are in catalogue order
        if field == "time":
            read = lambda r: np.asarray(r.time).reshape(-1, 1)  # noqa: E731
        elif field == "support_force":
            read = lambda r, key=key: np.asarray(r.support_force[key]).reshape(len(r.time), -1)  # noqa: E731
        elif field == "channels":
            read = lambda r, key=key: np.asarray(r.channels[key]).reshape(-1, 1)  # noqa: E731
        else:
            read = lambda r, field=field: np.asarray(getattr(r, field))  # noqa: E731
        if field not in ("time", "channels"):
            read = lambda r, read=read, cols=cols: read(r)[:, cols]  # noqa: E731
        out.append((span, read))
    return out


def _refuse_a_live_writer(path: Path) -> None:
    """ValueError when `path` is an unfinished store of another process running on this machine."""
    try:
        attrs = json.loads((path / "zarr.json").read_text()).get("attributes", {})
    except (OSError, ValueError):
        return
    pid = attrs.get("writer_pid")
    if (attrs.get("complete") is False and attrs.get("writer_host") == socket.gethostname()
            and isinstance(pid, int) and pid != os.getpid() and running(pid)):
        raise ValueError(f"{path} is being written by process {pid}; stop it or write to another path")


# --- reading: gearnet.sinks.zarr_read --------------------------------------------------------
from .zarr_read import read_store  # noqa: E402,F401 - gearnet.open's reader of these stores
