"""Declarations of the compiled model's flat arrays: a name, a dtype and a shape for each.

Shapes name their dimensions: a string is a count known only when a model is lowered (the number
of meshes, of rolling bearings, the longest row...), an int is fixed by the kernel (a number of
parameter columns). A model without any item of a kind gets the empty array of that shape.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

PADDED = {"slots": 1}  # dimensions that are padded to at least one column even when empty


@dataclass(frozen=True)
class Array:
    name: str
    dtype: str  # "f8" or "i8"
    shape: tuple  # dimension names (str) or fixed sizes (int)
    doc: str

    def empty(self) -> np.ndarray:
        return np.zeros(tuple(d if isinstance(d, int) else PADDED.get(d, 0) for d in self.shape), dtype=self.dtype)

    def check(self, a: np.ndarray) -> None:
        """Raise if `a` does not have this declaration's dtype and fixed dimensions."""
        if a.dtype != np.dtype(self.dtype) or a.ndim != len(self.shape):
            raise TypeError(f"kernel array {self.name}: expected {self.dtype} of rank {len(self.shape)}, "
                            f"got {a.dtype} of rank {a.ndim}")
        for size, dim in zip(a.shape, self.shape):
            if isinstance(dim, int) and size != dim:
                raise TypeError(f"kernel array {self.name}: dimension {dim} expected, got shape {a.shape}")
