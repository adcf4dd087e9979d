"""The kernel data of a batch: B cases of one model, every f8 array with the case as a last axis.

    bd = stack_kernel_data([cm.kernel for cm in models])

n and every i8 array (the structure: which DOFs, how many elements, slices, rows) must be equal in
every case and are shared; every f8 array (the values: stiffnesses, loads, speeds, phases) gets one
more trailing axis of length B, so that the batched kernel's inner loops run over the cases along
contiguous memory. Cases of different structure raise BatchMismatch, naming the array.
"""
from __future__ import annotations

from collections import namedtuple

import numpy as np

from ..schema import ARRAYS

BatchData = namedtuple("BatchData", ("n", "lanes") + tuple(ARRAYS))


class BatchMismatch(ValueError):
    """Cases that cannot share a batched kernel: `array_name` (a gearnet.kernel.schema array, or
    "n") differs between them as `detail` says."""

    def __init__(self, array_name: str, detail: str):
        self.array_name = array_name
        self.detail = detail
        super().__init__(f"kernel array {array_name}: {detail}")


def stack_kernel_data(kernels) -> BatchData:
    """One BatchData of the given KernelData (at least one), in their order: lane b is kernels[b]."""
    kernels = list(kernels)
    if not kernels:
        raise ValueError("a batch needs at least one case")
    first = kernels[0]
    for b, k in enumerate(kernels[1:], start=1):
        if k.n != first.n:
            raise BatchMismatch("n", f"case {b} has {k.n} DOFs, case 0 has {first.n}")
    out = {}
    for name, decl in ARRAYS.items():
        arrays = [getattr(k, name) for k in kernels]
        for b, a in enumerate(arrays[1:], start=1):
            if a.shape != arrays[0].shape:
                raise BatchMismatch(name, f"case {b} has shape {a.shape}, case 0 has {arrays[0].shape}")
        if decl.dtype == "i8":
            for b, a in enumerate(arrays[1:], start=1):
                if not np.array_equal(a, arrays[0]):
                    at = tuple(int(i) for i in np.argwhere(a != arrays[0])[0])
                    raise BatchMismatch(name, f"case {b} differs from case 0 at index {at} "
                                              f"({int(a[at])} against {int(arrays[0][at])})")
            stacked = np.ascontiguousarray(arrays[0], dtype=np.int64)
        else:
            stacked = np.ascontiguousarray(np.stack(arrays, axis=-1), dtype=np.float64)
        stacked.setflags(write=False)
        out[name] = stacked
    return BatchData(n=int(first.n), lanes=len(kernels), **out)

