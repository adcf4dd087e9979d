"""B cases of one structure integrated together by an error-controlled pair (dopri5, tsit5) with
one step size for the batch (gearnet.kernel.batch.dopri): each lane's blocks as DopriBlocks gives
its case alone, its samples at the same output times, each case within its own tolerance.

    blocks = BatchDopriBlocks([m.compiled for m in models], [m.initial_state() for m in models], t_end,
                              output_dt, rtol=1e-6, method="dopri5")

Iterate for {lane: (times, Y)} as gearnet.analysis.simulate_batch.BatchRK4Blocks; `status[b]` after
the last; `stats` (the batch's steps, rejected steps, smallest and largest step, breakpoint
steps), the same for every lane: the steps are shared. A case's samples are not bit-equal to its
run alone (the steps follow the batch's most demanding lane, so they are at most as long).
"""
from __future__ import annotations

import time as wallclock

import numpy as np

from ..kernel import dopri
from ..kernel.rk4 import OK
from .simulate import BLOCK_SAMPLES, DEFAULT_RTOL, DopriBlocks, pair_diverged, pair_stats
from .simulate_batch import LaneBlocks, lane_columns, padded_batch


class BatchDopriBlocks(LaneBlocks):
    """The compiled pair `method` of B cases (their compiled models `cms`, start states `y0s`) from
    t0 to the last output time, output every output_dt (module docstring)."""

    def __init__(self, cms, y0s, t_end, output_dt, rtol=DEFAULT_RTOL, atol=None, t0=0.0, progress=None,
                 block_samples=BLOCK_SAMPLES, h_max=None, method="dopri5"):
        cms = list(cms)
        self.data, self.y, self.padded = padded_batch(cms, y0s)
        # each case's run alone: its checks of the settings, its samples' times, the tableau
        alone = [DopriBlocks(cm, y, t_end, output_dt, rtol, atol, t0, h_max=h_max, method=method)
                 for cm, y in zip(cms, y0s)]
        first = alone[0]
        self.cms, self.lanes, self.progress = cms, len(cms), progress
        self.t0, self.output_dt, self.n_samples, self.t_stop = first.t0, first.output_dt, first.n_samples, first.t_stop
        self.rtol, self.h_max, self.tableau = first.rtol, first.h_max, first.tableau
        self.atol = lane_columns([a.atol for a in alone], self.padded)
        self.block_samples = max(2, int(block_samples))
        self.status = ["ok"] * self.lanes
        self.stats = dict(first.stats)

    def __iter__(self):
        from ..kernel.batch.dopri import dopri_batch_chunk
        P = self.padded
        width = self.y.shape[0]
        rows = min(self.block_samples, self.n_samples)
        out = np.empty((rows, width, P))
        work = np.zeros((self.tableau[0].shape[0] + 3, width, P))
        limit, code, bad, live = self._start_lanes()  # a padding lane: never in the error norm
        state, stats = dopri.start_state(self.t0)
        out[0], count, first = self.y, 1, 0
        span = self.t_stop - self.t0
        start = wallclock.perf_counter()
        try:
            while True:
                count = dopri_batch_chunk(self.data, self.y, state, stats, self.tableau, self.atol, self.rtol,
                                          self.t0, self.output_dt, self.n_samples, self.t_stop, self.h_max, out,
                                          count, limit, work, code, bad)
                stopped = np.flatnonzero(live & (code != OK))
                if len(stopped):
                    yield {int(b): self._lane_end(int(b), out, first, count, code, bad, state) for b in stopped}
                    live[stopped] = False
                    if not live.any():
                        return
                if self.progress is not None:
                    self.progress((state[dopri.S_T] - self.t0) / span, wallclock.perf_counter() - start)
                if state[dopri.S_NEXT_OUT] >= self.n_samples and state[dopri.S_PENDING] == 0.0:
                    break
                if count == rows:
                    yield self._blocks(out, first, count, live)
                    first, count = first + count, 0
            yield self._blocks(out, first, count, live)
        finally:
            self.stats = pair_stats(stats)

    _times = DopriBlocks._times  # the same output times as a case alone

    def _lane_end(self, b, out, first, count, code, bad, state):
        """Lane b's last block (the kernel returned as it stopped: its last sample the offending
        one, or, for a step too small, the last it reached) and its status, as DopriBlocks says it."""
        self.status[b] = pair_diverged(self.cms[b].dof_names, int(code[b]), int(bad[b]),
                                       self.t0 + (first + count - 1) * self.output_dt, state[dopri.S_T])
        return self._times(first, count), np.ascontiguousarray(out[:count, :, b])
