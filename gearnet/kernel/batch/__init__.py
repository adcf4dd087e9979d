"""The batched kernel: B cases of one model integrated together (issue 18, requirement 6).

    bd = stack_kernel_data(pad_laws([cm.kernel for cm in models]))  # BatchMismatch if their structure differs
    count = rk4_batch_chunk(bd, y, t0, dt, n_steps, decimation, step0, out_y, out_count, limit, work,
                            status, bad)
    count = dopri_batch_chunk(bd, y, state, stats, tableau, atol, rtol, ...)  # one step size, the batch's error norm

State (2n, B), the case (lane) as the innermost, contiguous index.
"""
from __future__ import annotations

from .dopri import dopri_batch_chunk
from .pad import pad_laws
from .rk4 import rk4_batch_chunk
from .stack import BatchData, BatchMismatch, stack_kernel_data

__all__ = ["BatchData", "BatchMismatch", "dopri_batch_chunk", "pad_laws", "rk4_batch_chunk", "stack_kernel_data"]
