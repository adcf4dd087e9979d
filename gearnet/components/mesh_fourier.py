"""The `fourier` key of a Mesh: the harmonics [(a_l, b_l), ...] of its stiffness wave k(t) / k_mean,
read and checked (gearnet.physics.gear_geometry.stiffness_table builds the wave)."""
from __future__ import annotations

import math

from ..kernel.mesh import TABLE_POINTS
from ..physics import gear_geometry as geo

MAX_HARMONICS = 100  # Fourier terms of a stiffness wave (the kernel's table has 2048 points)


def fourier_pairs(raw, spec, errors):
    """[(a_l, b_l), ...] of a Fourier stiffness wave (finite numbers, a positive stiffness), or None
    with the problem in errors."""
    bad = "expected a list of [a_l, b_l] pairs of numbers"
    if not isinstance(raw, list) or not raw:
        errors.append(spec.error("fourier", bad))
        return None
    if len(raw) > MAX_HARMONICS:
        errors.append(spec.error("fourier", f"{len(raw)} harmonics, over the limit of {MAX_HARMONICS}"))
        return None
    pairs = []
    for pair in raw:
        if not (isinstance(pair, list) and len(pair) == 2 and all(
                isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x) and abs(x) <= 1e3
                for x in pair)):
            errors.append(spec.error("fourier", bad + " (each within +/-1000)"))
            return None
        pairs.append((float(pair[0]), float(pair[1])))
    try:
        geo.stiffness_table("fourier", TABLE_POINTS, fourier=pairs)
    except ValueError as exc:
        errors.append(spec.error("fourier", str(exc)))
        return None
    return pairs
