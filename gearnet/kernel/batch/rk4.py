"""Fixed-step RK4 of a batch of B cases (gearnet.kernel.rk4.rk4_chunk lane by lane, same arithmetic)."""
from __future__ import annotations

import numpy as np

from ..rk4 import OK, rk4_chunk
from .stack import lane


def rk4_batch_chunk(bd, y, t0, dt, n_steps, decimation, step0, out_y, out_count, limit, work, status, bad):
    """Advance the B states y (2n, B) in place as rk4_chunk advances one; out_y (n_out, 2n, B),
    limit (2n, B), work (5, 2n, B), status and bad (B,) int64. A lane that diverges gets its status
    and offending index and is frozen from then on (its later output samples repeat its last state);
    a lane entered with status != OK is not advanced. Returns the new out_count: that of n_steps
    steps, or of the step where the last live lane stopped."""
    B = y.shape[1]
    counts = np.full(B, out_count, dtype=np.int64)
    for b in range(B):
        if status[b] != OK:
            continue
        yb = np.ascontiguousarray(y[:, b])
        ob = np.ascontiguousarray(out_y[:, :, b])
        counts[b], code, worst = rk4_chunk(lane(bd, b), yb, t0, dt, n_steps, decimation, step0, ob, out_count,
                                           np.ascontiguousarray(limit[:, b]), np.zeros((5, y.shape[0])))
        y[:, b] = yb
        out_y[out_count:counts[b], :, b] = ob[out_count:counts[b]]
        if code != OK:
            status[b] = code
            bad[b] = worst
    live = status == OK
    new_count = int(counts.max()) if not live.any() else int(counts[live].max())
    for b in range(B):  # a stopped lane's later samples repeat its frozen state
        out_y[counts[b]:new_count, :, b] = y[:, b]
    return new_count
