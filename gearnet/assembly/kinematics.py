"""Nominal speeds of every body from the input speed through the gear graph (docs/model.md section 5).

Each connector states its own linear constraint on the nominal speeds (`speed_constraint`): a mesh
of gears a, b on carrier c (ground for fixed axes) z_a (Omega_a - Omega_c) = -s z_b (Omega_b - Omega_c),
s = +1 external, -1 internal; shafts and body-to-body torsional bearings tie speeds together; a
torsional support to ground holds a body's nominal speed at 0 (a fixed ring, a fixed carrier).
"""
from __future__ import annotations

import numpy as np

from ..errors import SpecErrors
from ..layout import GROUND


def nominal_speeds(spec) -> dict:
    """{body: Omega, rad/s}. All zero when no input speed is given (the drivetrain at rest)."""
    names = list(spec.bodies)
    col = {n: i for i, n in enumerate(names)}
    rows, rhs = [], []

    def add(coefs: dict, value=0.0):
        row = np.zeros(len(names))
        for body, c in coefs.items():
            if body != GROUND:
                row[col[body]] += c
        rows.append(row)
        rhs.append(value)

    for con in spec.connectors.values():
        coefs = con.speed_constraint(spec.bodies)
        if coefs:
            add(coefs)
    if spec.input_speed is None:
        return {n: 0.0 for n in names}
    body, value = spec.input_speed
    add({body: 1.0}, value)
    A, b = np.array(rows), np.array(rhs)
    with np.errstate(all="ignore"):  # values are in range (input.params): no overflow to report
        omega, *_ = np.linalg.lstsq(A, b, rcond=None)
    where = spec.where["<speed>"]
    if np.linalg.norm(A @ omega - b) > 1e-9 * max(1.0, abs(value)):
        raise SpecErrors([where.error("value", "the gear train locks: its speed constraints are inconsistent "
                                               "(a loop of meshes and shafts with different ratios, "
                                               "or two fixed members)")])
    null = _null_space(A)
    if null.size:
        meshed = {p for c in spec.connectors.values() if c.speed_constraint(spec.bodies) for p in c.ports}
        loose = [names[i] for i in np.nonzero(np.abs(null).max(axis=1) > 1e-9)[0]
                 if "theta" in spec.bodies[names[i]].dofs or names[i] in meshed]
        if loose:
            raise SpecErrors([where.error("body", f"the input speed does not determine the speed of "
                                                  f"{', '.join(loose[:5])}{' ...' if len(loose) > 5 else ''}: "
                                                  "fix a member (torsional support to ground) or connect it")])
    # Least squares leaves held members at ~1e-14 rad/s: snap them to exactly 0 (a spurious speed
    # would switch on gyroscopic terms and flip phasing signs).
    scale = np.abs(omega).max(initial=0.0)
    omega[np.abs(omega) <= 1e-12 * scale] = 0.0
    return {n: float(omega[col[n]]) for n in names}


def _null_space(A: np.ndarray) -> np.ndarray:
    """An orthonormal basis of A's null space, as scipy.linalg.null_space (numpy's SVD: gearnet's
    start-up path imports numpy.linalg only; tests/unit/test_kinematics.py compares the two)."""
    _, s, vh = np.linalg.svd(A, full_matrices=True)
    tol = s.max(initial=0.0) * np.finfo(float).eps * max(A.shape)
    return vh[int(np.sum(s > tol)):].T
