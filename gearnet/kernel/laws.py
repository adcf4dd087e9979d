"""Force laws shared by several kernel blocks (compiled; callable from Python on scalars too)."""
from __future__ import annotations

import numba as nb


@nb.njit(cache=True, inline="always", _nrt=False)
def dead_band(x, b):
    """Backlash / dead-band law g(x) = x - b (x > b), 0 (|x| <= b), x + b (x < -b); g(x) = x for b = 0.

    docs/model.md section 2 (the mesh's backlash) and section 8 (the torsional coupling's free play).
    """
    if b == 0.0:
        return x
    if x > b:
        return x - b
    if x < -b:
        return x + b
    return 0.0


@nb.njit(cache=True, inline="always", _nrt=False)
def in_contact(x, b):
    """1.0 where the dead band is closed (g'(x) = 1), 0.0 inside it: the law's slope, and the factor
    on its damping (no damping while apart)."""
    if b == 0.0 or x > b or x < -b:
        return 1.0
    return 0.0


@nb.njit(cache=True, _nrt=False)
def apart_fraction(x, b):
    """Fraction of the samples x that lie inside the dead band of half-width b (no contact)."""
    apart = 0
    for i in range(x.shape[0]):
        if in_contact(x[i], b) == 0.0:
            apart += 1
    return apart / max(x.shape[0], 1)
