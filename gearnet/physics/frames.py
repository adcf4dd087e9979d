"""Plane rotations about +z (docs/model.md section 1)."""
from __future__ import annotations

import math

import numpy as np

J = np.array([[0.0, -1.0], [1.0, 0.0]])  # z x (.) in the plane; also the generator of rot


def rot(a: float) -> np.ndarray:
    """The rotation by angle a (rad) about +z, counter-clockwise positive."""
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s], [s, c]])


def cross_z(offset) -> np.ndarray:
    """z x offset."""
    return np.array([-offset[1], offset[0]])


def moment_z(offset, force) -> float:
    """z component of offset x force."""
    return offset[0] * force[1] - offset[1] * force[0]
