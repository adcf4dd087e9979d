"""Checks of the physics functions' numeric arguments: a clear ValueError naming the argument."""
from __future__ import annotations

import math
import numbers


def positive(name, value):
    """`value` as a float, which must be real, finite and positive."""
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise ValueError(f"{name} must be a real number, got {value!r}")
    value = float(value)
    if not math.isfinite(value) or value <= 0.0:
        raise ValueError(f"{name} must be positive and finite, got {value!r}")
    return value
