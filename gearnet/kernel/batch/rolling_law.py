"""The rolling contacts' power law f = delta^n of the batched kernel, with the scalar kernel's
special cases (n = 1.5: delta sqrt(delta); n = 10/9: exp(log(delta) / 9) where the scalar law does
so), chosen once for a bearing whose lanes share n, else lane by lane."""
from __future__ import annotations

import math

import numba as nb

LAW_15, LAW_109, LAW_POW, LAW_MIXED = 0, 1, 2, 3


@nb.njit(cache=True, inline="always", _nrt=False)
def law_mode(n, exp_log):
    """The law of exponent n: LAW_15, LAW_109 (if the scalar path takes exp-log for 10/9), LAW_POW."""
    if n == 1.5:
        return LAW_15
    if exp_log and n == 10.0 / 9.0:
        return LAW_109
    return LAW_POW


@nb.njit(cache=True, inline="always", _nrt=False)
def uniform_law(n, exp_log):
    """law_mode of the exponents n (one per lane) if they all have the same, else LAW_MIXED."""
    mode = law_mode(n[0], exp_log)
    for b in range(1, n.shape[0]):
        if law_mode(n[b], exp_log) != mode:
            return LAW_MIXED
    return mode


@nb.njit(cache=True, inline="always", _nrt=False)
def power_law(Kc, d, n, mode):
    """Kc d^n (d >= 0) by the law `mode`, in the scalar kernel's operations and order (the same bits)."""
    if mode == LAW_15:
        return Kc * d * math.sqrt(d)
    if mode == LAW_109:
        return Kc * d * math.exp(math.log(d) * (1.0 / 9.0))
    return Kc * d ** n
