"""Batches of a sweep: cases with the same run settings (method rk4, dopri5 or tsit5) run as one Dask
task, integrated together by the batched kernel (gearnet.analysis.simulate_batch), each case still
its own row.

    batches = form_batches(pending, size=8)               # lists of cases: one task each
    rows = run_batch([c.payload(spec, store) for c in batch])   # on a worker: a row per case, in order

The driver groups by run settings only (building every case's model there would cost seconds a
case); on the worker, cases whose kernels differ in structure (another number of DOFs, of bearing
elements, ...) are split into batches of one structure each; load laws that differ (a speed law
below rated, constant power above) do not split them (gearnet.kernel.batch.pad). A case that fails or diverges in a
batch is its own row, as unbatched: the other lanes go on.
"""
from __future__ import annotations

import hashlib
import json
import math
import time
from datetime import datetime, timezone

from ..run_settings import BATCHED_METHODS  # rk4, and the error-controlled pairs with the batch's error norm

# Cases per batch, at most. benchmarks/bench_sweep.py --batch 8 16 --seeds 8 (the NREL 5 MW DLC smoke
# sweep with 24 cases of 1.5 s, one worker, best of 2 alternated; 2026-12-24, this 2-core AVX2
# machine, load 3.6-3.9): cases per core-hour 2145 alone, 3797 (1.77x) at 8, 3298 (1.54x) at 16; the
# kernel alone (CPU s per case, BatchRK4Blocks against RK4Blocks): 0.84x at 4 lanes, 1.7x at 8,
# 2.3x at 16. 8 measured best for the sweep, and keeps twice the batches of 16 for the workers.
DEFAULT_BATCH = 8


def batch_key(case) -> str | None:
    """What cases of one batch share: their run settings (t_end, dt, output_dt, method, rtol, atol);
    None for a case that runs alone (a method without a batched loop: scipy's)."""
    if case.run.get("method") not in BATCHED_METHODS:
        return None
    return json.dumps(case.run, sort_keys=True, default=str)


def form_batches(cases, size: int) -> list:
    """The cases as batches (lists, in case order; a case alone is a batch of one): cases of one
    run settings together, at most `size` a batch, the batches of a group as even as can be (10
    cases, size 8: two of 5). Not the cluster's size: a case's lane arithmetic depends on its batch
    (the kernel's vector and remainder loops round differently), and a sweep gives the same table
    on any cluster."""
    groups: dict = {}
    alone = []
    for c in cases:
        key = batch_key(c) if size > 1 else None
        if key is None:
            alone.append([c])
        else:
            groups.setdefault(key, []).append(c)
    batches = []
    for members in groups.values():
        n = len(members)
        k = math.ceil(n / size)
        sizes = [n // k + (1 if i < n % k else 0) for i in range(k)]
        at = 0
        for s in sizes:
            batches.append(members[at:at + s])
            at += s
    return sorted(batches + alone, key=lambda b: b[0].index)


def describe(batches, size) -> list:
    """The lines the sweep says about its batches once they are formed."""
    together = [b for b in batches if len(b) > 1]
    alone = [b[0] for b in batches if len(b) == 1]
    lines = []
    if together:
        n = sum(len(b) for b in together)
        sizes = sorted({len(b) for b in together})
        shown = " or ".join(str(s) for s in sizes)
        methods = " and ".join(m for m in BATCHED_METHODS if any(c.run.get("method") == m for b in together for c in b))
        lines.append(f"queued: {n} cases in {len(together)} batch{'es' if len(together) > 1 else ''} of {shown} "
                     f"(the batched {methods} kernel, at most {size} cases a batch: --batch)")
    by_method = [c for c in alone if c.run.get("method") not in BATCHED_METHODS]
    single = [c for c in alone if c.run.get("method") in BATCHED_METHODS]
    if by_method:
        methods = ", ".join(sorted({str(c.run.get("method")) for c in by_method}))
        lines.append(f"queued: {len(by_method)} case{'s' if len(by_method) > 1 else ''} one by one: method {methods} "
                     f"(batches are {', '.join(BATCHED_METHODS)} only)")
    if single:
        why = "--batch 1" if size <= 1 else "no other case has the same run settings"
        lines.append(f"queued: {len(single)} case{'s' if len(single) > 1 else ''} one by one ({why})")
    return lines


def run_batch(payloads: list) -> list:
    """On a worker: the rows of a batch of cases (gearnet.sweep.task's rows, in order). Never
    raises: a case that cannot load, diverges or fails is its own row. A case's wall_time,
    cpu_time and total_time are its share of the batch's (the batch's over its cases)."""
    from .task import case_row, failed, prepare_case
    started = time.perf_counter()
    rows = [case_row(p) for p in payloads]
    prepared = {}
    for i, (p, row) in enumerate(zip(payloads, rows)):
        try:
            prepared[i] = prepare_case(p, row)
        except Exception as exc:  # noqa: BLE001 - the row says why; the other cases go on
            failed(rows[i], exc)
    for lanes in _by_structure(prepared):
        _run_lanes([payloads[i] for i in lanes], [rows[i] for i in lanes], [prepared[i] for i in lanes])
    each = (time.perf_counter() - started) / max(len(rows), 1)
    finished = datetime.now(timezone.utc).isoformat(timespec="seconds")
    for row in rows:
        row["total_time"], row["finished"] = each, finished
    return rows


def _run_lanes(payloads, rows, cases) -> None:
    from ..analysis.simulate_batch import stream_batch
    from ..run_settings import resolve_run_settings
    from .task import failed, finish_case
    settings = resolve_run_settings(None, payloads[0]["run"])
    try:
        if len(cases) > 1:
            rows[0]["warmup_time"] = rows[0].get("warmup_time", 0.0) + warm_batch(cases[0].model, settings.method)
        t, cpu = time.perf_counter(), time.process_time()
        if len(cases) == 1:  # alone in its structure: the single run
            outcomes = [cases[0].model.stream(settings.t_end, cases[0].sinks, channels=None, settings=settings,
                                              info=cases[0].info)]
        else:
            outcomes = stream_batch([c.model for c in cases], [c.sinks for c in cases], settings, channels=None,
                                    infos=[c.info for c in cases])
        wall, cpu = (time.perf_counter() - t) / len(cases), (time.process_time() - cpu) / len(cases)
    except Exception as exc:  # noqa: BLE001 - the batch itself failed: every case of it says why
        for row in rows:
            failed(row, exc)
        return
    for case, row, outcome in zip(cases, rows, outcomes):
        if isinstance(outcome, BaseException):
            failed(row, outcome)
            continue
        try:
            finish_case(case, outcome, row, wall, cpu)
        except Exception as exc:  # noqa: BLE001
            failed(row, exc)


def _by_structure(prepared: dict) -> list:
    """The indices of `prepared` grouped by the structure of their kernels (n, every i8 array, every
    array's shape): each group can share one batched kernel."""
    groups: dict = {}
    for i, case in prepared.items():
        groups.setdefault(structure_digest(case.model.compiled.kernel), []).append(i)
    return list(groups.values())


def structure_digest(kernel) -> str:
    """sha256 of what cases of one batch must share (gearnet.kernel.batch.stack_kernel_data): not
    the load-law entries that gearnet.kernel.batch.pad_laws gives every case of a batch."""
    import numpy as np

    from ..kernel.batch.pad import NULL_ENTRIES, paddable
    padded = {name for dof, values in NULL_ENTRIES.items() if paddable(kernel, dof) for name in (dof, *values)}
    h = hashlib.sha256(str(kernel.n).encode())
    for name, a in zip(kernel._fields[1:], kernel[1:]):
        if name in padded:
            continue
        a = np.asarray(a)
        h.update(f"{name}{a.shape}{a.dtype.kind}".encode())
        if a.dtype.kind == "i":
            h.update(np.ascontiguousarray(a).tobytes())
    return h.hexdigest()


_WARM: set = set()  # the loops warmed in this process


def warm_batch(model, method="rk4") -> float:
    """Load (or compile) the batched loop of `method` once per process: a few steps of two lanes of
    `model`; the seconds it took (0 after the first, and for a method without one)."""
    from ..analysis.simulate_batch import BatchRK4Blocks
    from ..run_settings import METHODS
    loop = METHODS[method].loop
    if loop in _WARM or method not in BATCHED_METHODS:
        return 0.0
    t = time.perf_counter()
    cm, y0 = model.compiled, model.initial_state()
    dt = 1e-6
    if loop == "pair":
        from ..analysis.batch_dopri import BatchDopriBlocks
        blocks = BatchDopriBlocks([cm, cm], [y0, y0], 2 * dt, dt, method=method)
    else:
        blocks = BatchRK4Blocks([cm, cm], [y0, y0], 10 * dt, dt)
    for _ in blocks:
        pass
    _WARM.add(loop)
    return time.perf_counter() - t
