"""B cases of one structure integrated together by fixed-step RK4 (the batched kernel,
gearnet.kernel.batch), or by an error-controlled pair (gearnet.analysis.batch_dopri), each case's
output handed to the same downstream as a single run.

    blocks = BatchRK4Blocks([m.compiled for m in models], [m.initial_state() for m in models], t_end, dt, output_dt)
    summaries = stream_batch(models, [[sink] for m in models], settings)  # per case: a RunSummary, or its exception

BatchRK4Blocks gives each lane the blocks RK4Blocks gives its case alone: the same chunking, the
same divergence limits (divergence_limits of its own model and start state), the same status
message. stream_batch runs each lane's Model.stream (post-pass, streamed analyses, sinks) on a
thread of its own in lock-step with the batch: one thread runs at a time, and a lane whose stream
fails (a sink, an analysis) ends alone while the others go on.
"""
from __future__ import annotations

import threading
import time as wallclock

import numpy as np

from ..input.overrides import plain
from ..kernel.rk4 import OK
from ..run_settings import BATCHED_METHODS  # rk4 here; the pairs: gearnet.analysis.batch_dopri
from .simulate import BLOCK_SAMPLES, check_steps, diverged_message, divergence_limits

# A batch is padded to a multiple of this many lanes with frozen copies of its first case: the
# batched kernel's vector loop takes 4 doubles at a time (AVX2) and its remainder loop rounds as the
# scalar one, so that padded every case takes the vector loop and its result is the same bit for
# bit in any batch (a sweep's table does not depend on how its cases were batched, or restarted).
LANE_PAD = 4
PADDING = 99  # the status of a padding lane: not OK, so never advanced


def padded_batch(cms, y0s) -> tuple:
    """(BatchData, start states (2n, P), P) of the cases, padded to P lanes (LANE_PAD) with copies of
    the first. ValueError without one start state per case; BatchMismatch if they cannot share a kernel."""
    from ..kernel.batch import pad_laws, stack_kernel_data
    if not cms or len(cms) != len(y0s):
        raise ValueError(f"a batch needs one start state per case, at least one ({len(cms)} models, "
                         f"{len(y0s)} start states)")
    kernels = pad_laws([cm.kernel for cm in cms])  # cases below and above rated: the laws of both
    stack_kernel_data(kernels)  # BatchMismatch before the padding lanes hide which case
    padded = -(-len(cms) // LANE_PAD) * LANE_PAD
    data = stack_kernel_data(kernels + [kernels[0]] * (padded - len(cms)))
    y = [np.asarray(y, dtype=float) for y in y0s]
    y = np.ascontiguousarray(np.stack(y + [y[0]] * (padded - len(cms)), axis=1))
    if y.shape != (2 * data.n, padded):
        raise ValueError(f"start states of {y.shape[0]} values, the models have {2 * data.n}")
    return data, y, padded


def lane_columns(per_lane, padded) -> np.ndarray:
    """(size, P): one column per case, the first case's again in the padding lanes."""
    return np.ascontiguousarray(np.stack(per_lane + [per_lane[0]] * (padded - len(per_lane)), axis=1))


class LaneBlocks:
    """What the batched loops' blocks share (BatchRK4Blocks, gearnet.analysis.batch_dopri): from
    self.cms, self.y, self.lanes, self.padded and self._times, each lane's start and blocks."""

    def _start_lanes(self) -> tuple:
        """(limit, code, bad, live) at the start: each case's divergence limits (its padding lanes
        the first case's), every case OK and live, every padding lane PADDING."""
        B, P = self.lanes, self.padded
        limit = lane_columns([divergence_limits(cm, self.y[:, b]) for b, cm in enumerate(self.cms)], P)
        code, bad = np.zeros(P, dtype=np.int64), np.full(P, -1, dtype=np.int64)
        code[B:] = PADDING  # never advanced: computed beside the others and masked
        return limit, code, bad, np.arange(P) < B

    def _blocks(self, out, first, count, live) -> dict:
        times = self._times(first, count)
        return {int(b): (times, np.ascontiguousarray(out[:count, :, b])) for b in np.flatnonzero(live)}


class BatchRK4Blocks(LaneBlocks):
    """Fixed-step RK4 of B cases (their compiled models `cms`, start states `y0s`) from t0 to t_end,
    output every output_dt. Iterate for {lane: (times, Y)}: the lanes that have a block this time,
    each (times, Y) the block RK4Blocks would yield for that case (a lane that stopped has no more).
    After the last, `status[b]` is "ok" or why lane b stopped. progress(fraction, elapsed_s) after
    each stretch of steps. BatchMismatch (gearnet.kernel.batch) if the cases cannot share a kernel."""

    def __init__(self, cms, y0s, t_end, dt, output_dt=None, t0=0.0, progress=None, block_samples=BLOCK_SAMPLES):
        cms = list(cms)
        self.data, self.y, self.padded = padded_batch(cms, y0s)
        width = 2 * self.data.n
        check_steps(t_end - t0, dt, output_dt or dt, width * len(cms), in_memory=False)
        self.cms, self.t0, self.dt, self.progress = cms, float(t0), float(dt), progress
        self.lanes = len(cms)
        self.n_steps = int(round((t_end - t0) / dt))
        if self.n_steps < 1:
            raise ValueError("t_end must exceed the start time by at least one step")
        self.decimation = max(1, int(round((output_dt or dt) / dt)))
        self.n_samples = self.n_steps // self.decimation + 1
        self.block_samples = max(2, int(block_samples))
        self.status = ["ok"] * self.lanes

    def __iter__(self):
        from ..kernel.batch import rk4_batch_chunk
        dt, dec, P = self.dt, self.decimation, self.padded
        width = self.y.shape[0]
        rows = min(self.block_samples, self.n_samples)
        out = np.empty((rows, width, P))
        work = np.zeros((5, width, P))
        limit, code, bad, live = self._start_lanes()
        out[0], count, first, done = self.y, 1, 0, 0  # as RK4Blocks: first is the run's sample index of out[0]
        last_step = (self.n_samples - 1) * dec
        stretch = max(dec, min(rows * dec, (self.n_steps // 200) // dec * dec))
        start = wallclock.perf_counter()
        while done < last_step:
            steps = min(stretch, (rows - count) * dec, last_step - done)
            before = count
            count = rk4_batch_chunk(self.data, self.y, self.t0, dt, steps, dec, done, out, count, limit, work,
                                    code, bad)
            done += steps
            stopped = np.flatnonzero(live & (code != OK))
            if len(stopped):
                yield {int(b): self._lane_end(int(b), out, before, count, first, limit, code, bad) for b in stopped}
                live[stopped] = False
                if not live.any():
                    return
            if self.progress is not None:
                self.progress(done / self.n_steps, wallclock.perf_counter() - start)
            if count == rows and done < last_step:
                yield self._blocks(out, first, count, live)
                first, count = first + count, 0
        if self.n_steps > last_step:  # the steps beyond the last output sample, as RK4Blocks takes them
            rk4_batch_chunk(self.data, self.y, self.t0, dt, self.n_steps - last_step, self.n_steps + 1, done, out,
                            rows, limit, work, code, bad)
            if self.progress is not None:
                self.progress(1.0, wallclock.perf_counter() - start)
        yield self._blocks(out, first, count, live)

    def _times(self, first, count):
        return self.t0 + np.arange(first, first + count) * self.decimation * self.dt

    def _lane_end(self, b, out, before, count, first, limit, code, bad):
        """Lane b's last block, ending with its offending sample (the first of this stretch beyond
        its limits, as the kernel checks them), and its status."""
        Y = out[before:count, :, b]
        with np.errstate(invalid="ignore"):
            beyond = ~np.isfinite(Y).all(axis=1) | (np.abs(Y) / limit[:, b] > 1.0).any(axis=1)
        end = before + int(np.argmax(beyond)) + 1 if beyond.any() else count
        t = self.t0 + (first + end - 1) * self.decimation * self.dt
        self.status[b] = diverged_message(self.cms[b].dof_names, t, int(code[b]), int(bad[b]))
        return self._times(first, end), np.ascontiguousarray(out[:end, :, b])


class CasesDiffer(ValueError):
    """Cases given as one batch that cannot share a kernel: the input `key` that differs between
    case 0 and case `lane` (None when no input tells), and the kernel array (BatchMismatch)."""

    def __init__(self, message, key, lane, mismatch):
        super().__init__(message)
        self.key, self.lane, self.mismatch = key, lane, mismatch
        self.array_name = mismatch.array_name


def cases_differ(models, mismatch, labels=None) -> CasesDiffer:
    """The BatchMismatch of `models` as one line naming the component key that differs between the
    case of the mismatch and case 0 (file:line: key: ... where the key was written in a file; a key
    of a component of the mismatched array's kind first), else the kernel array."""
    lane = _lane_of(models, mismatch.array_name)
    name = (lambda b: labels[b]) if labels else (lambda b: f"case {b}")
    keys = _differing_keys(models[0].spec, models[lane].spec)
    kind = _block_of(mismatch.array_name)
    keys.sort(key=lambda k: not (kind and (kind in k[4] or (kind == "load" and k[0].startswith("loads.")))))
    what = f"kernel array {mismatch.array_name}: {mismatch.detail}"
    if not keys:
        return CasesDiffer(f"{name(lane)} and {name(0)} cannot share a batched kernel ({what})", None, lane, mismatch)
    key, a, b, (file, line), _ = keys[0]
    head = f"{file}:{line}: {key}" if file and line else key
    return CasesDiffer(f"{head}: {_shown(b)} in {name(lane)}, {_shown(a)} in {name(0)}: they cannot share a batched "
                       f"kernel ({what})", key, lane, mismatch)


def _block_of(array_name) -> str:
    """The kind of component whose kernel block holds the array ("mesh", "rolling", "coupling",
    "load"), "" for the core arrays (masses, linear connectors)."""
    from ..kernel.schema import BLOCKS
    for block in BLOCKS:
        if any(a.name == array_name for a in block.ARRAYS):
            return block.__name__.rsplit(".", 1)[-1].split("_")[0]
    return ""


def _lane_of(models, array_name) -> int:
    """The first case whose kernel array `array_name` (or n) differs from case 0's."""
    first = models[0].compiled.kernel
    for b, m in enumerate(models[1:], start=1):
        a, ref = getattr(m.compiled.kernel, array_name), getattr(first, array_name)
        exact = array_name == "n" or np.asarray(a).dtype.kind == "i"  # the f8 arrays may differ in value
        if np.shape(a) != np.shape(ref) or (exact and not np.array_equal(a, ref)):
            return b
    return len(models) - 1


def _differing_keys(spec0, spec1) -> list:
    """[(key, value in spec0, value in spec1, (file, line) in spec1, component type in lower case)]:
    per component whose YAML (after overrides) differs between two specs, its first differing key."""
    out = []
    for name in dict.fromkeys([*spec0.where, *spec1.where]):
        a, b = spec0.where.get(name), spec1.where.get(name)
        if plain(a) == plain(b):
            continue
        obj = next((getattr(s, kind).get(name) for s in (spec1, spec0) for kind in ("connectors", "bodies", "loads")
                    if getattr(s, kind).get(name) is not None), None)
        kind = str(getattr(obj, "type_name", type(obj).__name__)).lower()
        if a is None or b is None:
            m = a if b is None else b
            out.append((getattr(m, "path", name), None if a is None else "present", None if b is None else "present",
                        (getattr(m, "file", None), getattr(m, "line", None)), kind))
        else:
            out.append((*_first_leaf(a, b), kind))
    return list({k[0]: k for k in out}.values())  # a stage's planets share their YAML: one key once


def _first_leaf(a, b, path=None):
    path = path if path is not None else getattr(b, "path", "")
    if isinstance(a, dict) and isinstance(b, dict):
        for k in dict.fromkeys([*a, *b]):
            if plain(a.get(k)) != plain(b.get(k)):
                if isinstance(a.get(k), dict) and isinstance(b.get(k), dict):
                    return _first_leaf(a[k], b[k], f"{path}.{k}")
                file, line, _ = b.where(k) if hasattr(b, "where") else (None, None, None)
                return f"{path}.{k}", plain(a.get(k)), plain(b.get(k)), (file, line)
    return path, plain(a), plain(b), (getattr(b, "file", None), getattr(b, "line", None))


def _shown(value) -> str:
    text = "absent" if value is None else str(value)
    return text if len(text) <= 60 else text[:57] + "..."


class _LaneFeed:
    """One lane's blocks, for a consumer (Model.stream) on a thread of its own, in lock-step with
    the batch: `hand` gives it a block and returns when the consumer is done with it (asks for the
    next, or has ended), so that one thread runs at a time. `status` is read by the consumer after
    the last block (stream_run reads blocks.status)."""

    def __init__(self):
        self.status, self.stats, self.result, self.error, self.ended = "ok", None, None, None, False
        self._item, self._over = None, False
        self._ready = threading.Semaphore(0)  # an item (a block, None for the end, an exception) is there
        self._idle = threading.Semaphore(0)  # the consumer waits for its next item, or has ended

    def __iter__(self):
        return self

    def __next__(self):
        if self._over:
            raise StopIteration
        self._idle.release()
        self._ready.acquire()
        item, self._item = self._item, None
        if item is None:
            self._over = True
            raise StopIteration
        if isinstance(item, BaseException):
            self._over = True
            raise item
        return item

    def start(self, consume) -> None:
        """Run consume(self) on its thread until it asks for its first block (or ends)."""
        threading.Thread(target=self._run, args=(consume,), daemon=True, name="gearnet-lane").start()
        self._idle.acquire()

    def hand(self, item) -> None:
        if self.ended:
            return
        self._item = item
        self._ready.release()
        self._idle.acquire()

    def _run(self, consume):
        try:
            self.result = consume(self)
        except BaseException as exc:  # noqa: BLE001 - the lane's own failure: the batch goes on
            self.error = exc
        finally:
            self.ended = True
            self._idle.release()


def stream_batch(models, sinks, settings, progress=None, block_samples=BLOCK_SAMPLES, channels="outputs",
                 labels=None, infos=None) -> list:
    """Integrate `models` (gearnet.Model, one structure) together with resolved `settings` of a
    batched method (BATCHED_METHODS; gearnet.run_settings.RunSettings, shared) from their static
    equilibria, each into its own sinks as Model.stream writes a single run (channels as there).
    Per case, in order: its RunSummary, or the exception its stream raised (the other cases go on).
    CasesDiffer (a ValueError) naming the key that differs when the models cannot share a kernel.
    `infos`: the models' ModelInfo made already (Model.stream's info), else each stream makes its own."""
    from ..kernel.batch import BatchMismatch
    if settings.method not in BATCHED_METHODS:
        raise ValueError(f"a batch runs one of the methods {', '.join(BATCHED_METHODS)}, not {settings.method}")
    if len(sinks) != len(models):
        raise ValueError(f"{len(models)} models and {len(sinks)} lists of sinks: one per case")
    cms, y0s = [m.compiled for m in models], [m.initial_state() for m in models]
    try:
        if settings.entry.loop == "rk4":
            batch = BatchRK4Blocks(cms, y0s, settings.t_end, settings.dt, settings.output_dt, progress=progress,
                                   block_samples=block_samples)
        else:
            from .batch_dopri import BatchDopriBlocks
            batch = BatchDopriBlocks(cms, y0s, settings.t_end, settings.output_dt, rtol=settings.rtol,
                                     atol=settings.atol, progress=progress, block_samples=block_samples,
                                     method=settings.method)
    except BatchMismatch as exc:
        raise cases_differ(models, exc, labels) from None
    feeds = [_LaneFeed() for _ in models]
    infos = [None] * len(models) if infos is None else infos
    for model, feed, own, info in zip(models, feeds, sinks, infos):
        feed.start(lambda blocks, model=model, own=own, info=info: model.stream(
            settings.t_end, own, channels=channels, settings=settings, blocks=blocks, info=info))
    try:
        for blocks in batch:
            for b, block in blocks.items():
                feeds[b].hand(block)
    except BaseException as exc:  # the batch itself failed: every lane's sinks are aborted by its stream
        for feed in feeds:
            feed.hand(exc)
        raise
    for b, feed in enumerate(feeds):
        feed.status = batch.status[b]
        feed.stats = getattr(batch, "stats", None)  # an error-controlled batch: its steps, every lane's
        feed.hand(None)
    return [feed.error if feed.error is not None else feed.result for feed in feeds]
