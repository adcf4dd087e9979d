"""Rotor aerodynamics: the power a rotor takes from the wind, the rotor's and the generator's torque."""
from __future__ import annotations

import math

import numpy as np

from .checks import positive

#: Betz limit on the power coefficient.
BETZ_LIMIT = 16.0 / 27.0


def aerodynamic_power(v, rotor_radius, cp, air_density=1.225):
    """Rotor power P = 1/2 rho pi R^2 v^3 C_p (W) for wind speed v (m/s; scalar or array).

    docs/model.md section 4 (Ren et al. (2015) eq. 18 prints R^3 v^2, a typo).  ``cp`` may be an array (e.g.
    C_p at each instant's tip-speed ratio); it must lie in [0, 16/27] (Betz limit).  Negative v
    gives negative P.
    """
    r = positive("rotor_radius", rotor_radius)
    rho = positive("air_density", air_density)
    cp_arr = np.asarray(cp, dtype=float)
    if not np.all((cp_arr >= 0.0) & (cp_arr <= BETZ_LIMIT)):
        raise ValueError(f"cp must lie in [0, 16/27] (Betz limit), got {cp!r}")
    v = np.asarray(v, dtype=float)
    p = 0.5 * rho * math.pi * r ** 2 * v ** 3 * cp_arr
    return p if p.ndim else float(p)


def rotor_torque(v, omega, rotor_radius, cp, air_density=1.225):
    """Rotor (gearbox input) torque T_in = P / omega (N m), omega the rotor speed (rad/s, > 0)."""
    omega = np.asarray(omega, dtype=float)
    if np.any(~(omega > 0)) or not np.all(np.isfinite(omega)):
        raise ValueError("omega must be positive and finite")
    t = aerodynamic_power(v, rotor_radius, cp, air_density) / omega
    return t if np.ndim(t) else float(t)


def generator_torque(t_in, ratio):
    """Generator torque T_out = T_in / i (N m), i the gearbox speed-up ratio (Ren et al. (2015) eq. 19, lossless)."""
    ratio = positive("ratio", ratio)
    t = np.asarray(t_in, dtype=float) / ratio
    return t if t.ndim else float(t)
