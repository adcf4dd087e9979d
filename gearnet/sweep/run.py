"""Run a sweep on Dask distributed: one task per batch of cases (gearnet.sweep.batch; a case alone
is a task of its own), a row per case, the rows collected as they complete.

    from gearnet.sweep import run_sweep
    outcome = run_sweep("sweeps/ren2015_smoke.yaml")                        # a local cluster
    outcome = run_sweep("sweep.yaml", scheduler="tcp://10.0.0.5:8786")       # an existing one
    outcome.frame()                                                          # the table

The local cluster is `LocalCluster(n_workers=<cores>, threads_per_worker=1, processes=True)`;
with `scheduler` the cluster's own scheduler and workers run the cases (an address, or the path
of a scheduler file). gearnet keeps no scheduler, pool or queue of its own: Dask schedules, and a
worker that dies has its task retried elsewhere by Dask (the case fails after Dask gives up).

The table is rewritten (atomically) as cases finish, at most every SAVE_INTERVAL seconds (or 50
times the last rewrite, for a wide table) and once more at the end or on an interruption: a sweep
killed outright loses at most the rows of its last few seconds.

Restarting: a case whose hash is in the table with status `ok` or `diverged` is done (the same
inputs diverge again); `failed` cases are run again (a failure may be the machine's: a worker
lost, memory), their old row kept until the new one comes. Rows of cases that are no longer in
the sweep stay in the table, `in_sweep` False.
"""
from __future__ import annotations

import os
import sys
import time
import uuid
from dataclasses import dataclass, field
from pathlib import Path

from ..files import check_target, output_error
from .batch import DEFAULT_BATCH, describe, form_batches
from .case import resolve_cases, value_columns
from .deps import require
from .progress import Progress
from .spec import SweepSpec, load_sweep
from .table import read_rows, write_table

DONE = ("ok", "diverged")  # statuses a restart does not run again
SAVE_INTERVAL = 2.0  # s: the table is rewritten when a case finishes, at most this often (and at the end),
SAVE_SHARE = 50  # and at most every 50 times the last rewrite took (the driver shares the cores)


@dataclass
class SweepOutcome:
    table: Path
    cases: int  # in the sweep
    skipped: int  # already in the table
    ran: int
    counts: dict  # status -> cases of this run
    totals: dict  # status -> cases of the sweep in the table (those done before included)
    cluster: str  # where the cases ran
    seconds: dict = field(default_factory=dict)  # "cluster" (start), "cases" (first submit to last row), "total"

    @property
    def complete(self) -> bool:
        """Every case of the sweep is in the table with status ok."""
        return self.totals.get("ok", 0) == self.cases

    def frame(self):
        from .table import open_sweep
        return open_sweep(self.table)


def run_sweep(sweep, output=None, scheduler=None, workers=None, stream=None, tty=None, batch=None) -> SweepOutcome:
    """Run the cases of a sweep file (or SweepSpec) not yet in its table; the table is `output`,
    default `<sweep file stem>.parquet` in the current folder. `batch`: at most this many cases
    integrated together (gearnet.sweep.batch; default the sweep file's `batch:`, else DEFAULT_BATCH;
    1: every case alone)."""
    require("distributed", "pandas", "pyarrow")
    start = time.perf_counter()
    stream = sys.stderr if stream is None else stream
    spec = sweep if isinstance(sweep, SweepSpec) else load_sweep(resolve_sweep(sweep))
    cases = resolve_cases(spec)
    table = Path(output) if output else Path.cwd() / f"{Path(spec.file).stem}.parquet"
    check_target(table, "-o" if output else None)  # the folder takes the table (OutputError), before any case
    old, old_meta = read_rows(table)
    values = value_columns(cases, spec.varied)
    integers = [k for k, (v, _) in values.items() if all(isinstance(x, int) for x in v.values() if x is not None)]
    current = {c.hash for c in cases}
    rows, units = {}, {}
    for c in cases:  # the rows of this sweep's cases (a failed one stays until its case runs again)
        if c.hash in old:
            rows[c.hash] = {**old[c.hash], **_case_columns(c, values)}
    stale = [{**r, "in_sweep": False} for h, r in old.items() if h not in current]
    pending = [c for c in cases if rows.get(c.hash, {}).get("status") not in DONE]
    stores = table.parent / f"{table.stem}.stores"
    meta = {"name": spec.name, "sweep": str(Path(spec.file).resolve()), "base": str(Path(spec.base).resolve()),
            "description": spec.description, "units": units,
            "value_units": {k: u for k, (_, u) in values.items() if u}, "assumed": _assumed(spec.base)}
    units.update(old_meta.get("units", {}))

    def save():
        ordered = [rows[c.hash] for c in cases if c.hash in rows]
        write_table(table, ordered + stale, spec.varied, list(units), meta, integers)

    skipped = len(cases) - len(pending)
    counts = {"ok": 0, "diverged": 0, "failed": 0}
    seconds = {}
    where = "nowhere (every case is in the table)"
    if skipped:
        stream.write(f"{len(cases) - len(pending)} of {len(cases)} cases are in {table} already: skipped\n")
    if pending:
        from .task import zarr_sink_missing
        if any(c.store for c in pending) and zarr_sink_missing():
            stream.write(f"outputs.store: {zarr_sink_missing().split(':')[0]}: the cases' stores are skipped\n")
        elif any(c.store for c in pending):
            try:
                stores.mkdir(exist_ok=True)
            except OSError as exc:  # before any case runs
                raise output_error(stores, exc) from None
        size = batch_size(batch, spec)
        t = time.perf_counter()
        with _client(scheduler, workers, pending, spec, stream, size) as (client, where):
            seconds["cluster"] = time.perf_counter() - t
            stream.write(f"sweep {spec.name}: {len(pending)} cases to run on {where}\n")
            batches = form_batches(pending, size)
            for line in describe(batches, size):
                stream.write(line + "\n")
            stream.flush()
            t = time.perf_counter()
            _collect(client, spec, pending, rows, units, values, stores, counts, save, stream, tty, batches)
            seconds["cases"] = time.perf_counter() - t
    else:
        save()  # the rows done before, with this sweep's case numbers and labels
    seconds["total"] = time.perf_counter() - start
    totals = {k: sum(1 for c in cases if rows.get(c.hash, {}).get("status") == k) for k in counts}
    return SweepOutcome(table, len(cases), skipped, len(pending), counts, totals, where, seconds)


def _collect(client, spec, pending, rows, units, values, stores, counts, save, stream, tty, batches):
    """Submit one task per batch of the pending cases (a case alone: run_case) and write each row as
    it arrives."""
    from distributed import as_completed

    from .batch import run_batch
    from .task import run_case
    token = uuid.uuid4().hex[:8]
    futures = {}
    for cases in batches:
        payloads = [c.payload(spec, str(stores / f"case{c.index:03d}-{c.hash[:8]}.zarr") if c.store else None)
                    for c in cases]
        c = cases[0]
        key = f"gearnet-case{c.index}-{c.hash[:10]}-{token}" if len(cases) == 1 else \
            f"gearnet-batch{c.index}-{len(cases)}-{c.hash[:10]}-{token}"
        f = client.submit(run_case, payloads[0], key=key, retries=0) if len(cases) == 1 else \
            client.submit(run_batch, payloads, key=key, retries=0)
        futures[f] = cases
    progress = Progress(len(pending), stream, tty)
    ac = as_completed(futures)
    keys = {f.key: len(cases) for f, cases in futures.items()}  # the cases of each task
    polled = saved = took = 0.0
    unsaved, checked = 0, False
    try:
        while not ac.is_empty():
            if ac.has_ready():
                for f in ac.next_batch(block=False):
                    for case, row in zip(futures[f], _rows(f, futures[f])):
                        own = row.pop("_units", None)
                        unmatched = row.pop("_unmatched", [])
                        if own is not None and not checked:
                            _say_unmatched(unmatched, row, stream)
                            checked = True
                        units.update(own or {})
                        rows[row["hash"]] = {**row, **_case_columns(case, values)}
                        counts[row["status"]] += 1
                        unsaved += 1
                        progress.finished(row)
                    f.release()
            else:
                if progress.tty and time.perf_counter() - polled > 0.5:
                    progress.set_running(_running(client, keys))
                    polled = time.perf_counter()
                time.sleep(0.05)
            if unsaved and time.perf_counter() - saved > max(SAVE_INTERVAL, SAVE_SHARE * took):
                t = time.perf_counter()
                save()
                unsaved, saved, took = 0, time.perf_counter(), time.perf_counter() - t
    except BaseException:
        client.cancel(list(futures))
        raise
    finally:
        progress.close()
        if unsaved:
            save()


def _assumed(base) -> list:
    """The assumed inputs of the sweep's assembly (gearnet.input.assumed), for the table's metadata
    and `gearnet life`: [] when the file does not parse (its cases then fail with the reason)."""
    from ..assembly.parse import load_spec
    from ..errors import SpecErrors
    try:
        return [a.to_dict() for a in load_spec(str(base)).assumed]
    except (SpecErrors, OSError, ValueError):
        return []


def _rows(future, cases) -> list:
    """The task's rows, one per case (a batch's task returns a list); a task that never returned
    (its workers died) is a failed row for each of its cases."""
    if future.status == "finished":
        result = future.result()
        got = result if isinstance(result, list) else [result]
    else:
        try:
            exc = future.exception()
            why = f"{type(exc).__name__}: {' '.join(str(exc).split())}"
        except Exception as err:  # noqa: BLE001 - cancelled, or the scheduler lost it
            why = f"{type(err).__name__}: {err}"
        got = [{"case": c.index, "label": c.label, "hash": c.hash, "status": "failed",
                "error": f"the task did not complete ({why})", **c.run} for c in cases]
    for row in got:
        row["status"] = row.get("status") if row.get("status") in ("ok", "diverged", "failed") else "failed"
    return got


def _say_unmatched(hints, row, stream) -> None:
    """Say once which `outputs.channels` patterns match no channel of the first finished case."""
    for pattern, hint in hints:
        stream.write(f"outputs.channels: {pattern!r} matches no channel of case {row['case']}{hint}\n")


def _case_columns(case, values) -> dict:
    out = {"case": case.index, "label": case.label, "in_sweep": True}
    for key, (per_case, _) in values.items():
        out[key] = per_case.get(case.index)
    return out


def _running(client, keys) -> int:
    try:
        processing = client.processing()
    except Exception:  # noqa: BLE001 - the count is cosmetic
        return 0
    return sum(keys.get(k, 0) for tasks in processing.values() for k in tasks)


class _client:
    """A Client on the given scheduler, or on a local cluster of `workers` processes (one thread
    each); (client, description) inside the `with`. Says each step on `stream`:
    the kernels loaded, the cluster starting, each worker up."""

    def __init__(self, scheduler, workers, pending, spec, stream, batch=1):
        self.scheduler, self.workers, self.pending, self.spec = scheduler, workers, pending, spec
        self.stream, self.batch = stream, batch
        self.cluster = self.client = None

    def _say(self, line):
        self.stream.write(line + "\n")
        self.stream.flush()

    def __enter__(self):
        import logging

        import dask
        from distributed import Client, LocalCluster
        self._dask_scheduler = dask.config.get("scheduler", None)
        if self.scheduler:
            target = str(self.scheduler)
            self._say(f"connecting to the Dask scheduler {target}")
            if Path(target).is_file():
                self.client = Client(scheduler_file=target, timeout="30s")
            else:
                self.client = Client(target, timeout="30s")
            n = sum(w.get("nthreads", 1) for w in self.client.scheduler_info().get("workers", {}).values())
            return self.client, f"the cluster at {self.client.scheduler.address} ({n} worker threads)"
        n = self.workers or available_cores()
        self._say("loading the kernels in this process (compiled on a first run), for every worker's cache")
        _warm_here(self.spec, self.pending[0], self.batch > 1)  # compiled once here, not by every worker at once
        self._say(f"starting a local cluster of {n} worker process{'es' if n > 1 else ''} (Dask)")
        self.cluster = LocalCluster(n_workers=0, threads_per_worker=1, processes=True, dashboard_address=":0",
                                    silence_logs=logging.ERROR)
        self.client = Client(self.cluster)
        self._say(f"scheduler up at {self.cluster.scheduler_address}")
        self.cluster.scale(n)
        _await_workers(self.client, n, self._say)
        return self.client, f"a local cluster of {n} worker process{'es' if n > 1 else ''}"

    def __exit__(self, *exc):
        import dask
        if self.client is not None:
            self.client.close()
        if self.cluster is not None:
            self.cluster.close()
        # A client makes itself dask's default scheduler; leave the caller's dask as it was.
        dask.config.set(scheduler=self._dask_scheduler)
        return False


WORKER_START_LIMIT = 600.0  # s: a local worker not up by then has failed to start


def _await_workers(client, n, say) -> None:
    """Wait for the local cluster's n workers, saying each one as it comes up."""
    seen: list = []
    deadline = time.monotonic() + WORKER_START_LIMIT
    while len(seen) < n:
        for address in client.scheduler_info(n_workers=-1).get("workers", {}):
            if address not in seen:
                seen.append(address)
                say(f"worker {len(seen)} of {n} up ({address})")
        if len(seen) < n:
            if time.monotonic() > deadline:
                raise RuntimeError(f"{n - len(seen)} of the local cluster's {n} workers did not start in "
                                   f"{WORKER_START_LIMIT:.0f} s")
            time.sleep(0.05)


def batch_size(batch, spec) -> int:
    """The sweep's cases per batch, at most: `batch` (the --batch option), else the sweep file's
    `batch:`, else DEFAULT_BATCH."""
    if batch is not None:
        if isinstance(batch, bool) or not isinstance(batch, int) or batch < 1:
            raise ValueError(f"batch must be a whole number of cases, at least 1, got {batch!r}")
        return batch
    return spec.batch if getattr(spec, "batch", None) else DEFAULT_BATCH


def available_cores() -> int:
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # not on Linux
        return os.cpu_count() or 1


def _warm_here(spec, case, batched=False) -> None:
    """Build the first case's model and take ten steps in this process (and of the batched kernel,
    `batched`): a cold kernel cache is compiled once here, not by every worker at the same time."""
    from .batch import warm_batch
    from .task import _warm, load_case_model
    try:
        model = load_case_model(case.payload(spec, None))
        _warm(model)
        if batched:
            warm_batch(model, case.run["method"])  # nothing for a method without a batched loop
    except Exception:  # noqa: BLE001 - the case fails on its worker too, and its row says why
        pass


def resolve_sweep(path) -> str:
    """`path` when it exists, else the bundled sweep of that name (gearnet.sweeps)."""
    from ..assembly.bundled import resolve_sweep as bundled
    return bundled(path)
