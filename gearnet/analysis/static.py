"""Static equilibrium under the mean load: the default initial state of a run.

Mean conditions: mean mesh stiffness, mean transmission error e0, loads at their mean values,
gravity as at t = 0. A drivetrain free to turn (rigid-body modes) is solved for the deformed
state orthogonal to its rigid-body motion; an unbalanced load's rigid-body acceleration is
reported rather than hidden. (In a rotating carrier frame the linearised centripetal terms
-m Omega^2 make a rigid rotation cost a little energy, about (m Omega^2 / k) of a planet: the
loads then look unbalanced by that much, ~1e-6 at 17 rpm; the centrifugal preload's geometric
stiffness that would cancel it is not modelled.)
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg

RIGID_TOL = 1e-12  # of the largest eigenvalue of M^-1/2 K M^-1/2 (omega^2)


@dataclass(frozen=True)
class StaticResult:
    q: np.ndarray
    dof_names: list
    mesh_force: dict  # mesh name -> N (compression along the line of action)
    support_force: dict  # bearing/shaft name -> force on its first body, per DOF of the connector
    rigid_acceleration: np.ndarray  # modal accelerations of the rigid-body modes (0 when balanced)
    load_imbalance: float  # |net rigid-body load| / sum of its parts: ~1e-6 is balanced, 1 is a free spin-up
    iterations: int

    def load_sharing(self, meshes: list) -> dict:
        """Each mesh's share of the mean of the given meshes (1.0 = equal sharing)."""
        f = np.array([self.mesh_force[m] for m in meshes])
        return dict(zip(meshes, f / f.mean()))


def mean_force_vector(cm) -> np.ndarray:
    """Constant generalised forces at mean conditions (t = 0 for forces turning with frames)."""
    d = cm.kernel
    f = np.array(cm.f_const, dtype=float)
    for r in range(d.rot_rate.shape[0]):
        f[d.rot_dof[r]] += d.rot_f0[r]
    return f


def mesh_mean_forces(cm, q):
    """(F, dF/ddelta) of each mesh at mean stiffness: F = k g(W q - e0)."""
    d = cm.kernel
    delta = cm.meshes.W @ q - d.mesh_e0
    b = d.mesh_backlash
    g = np.where(delta > b, delta - b, np.where(delta < -b, delta + b, 0.0))
    dg = ((np.abs(delta) > b) | (b == 0.0)).astype(float)
    return d.mesh_k * g, d.mesh_k * dg


def tangent_stiffness(cm, q) -> np.ndarray:
    """dF/dq at q, mean conditions: K + W^T diag(k g') W (+ nonlinear connector tangents)."""
    _, kt = mesh_mean_forces(cm, q)
    W = cm.meshes.W
    return cm.K + W.T @ (kt[:, None] * W)


def rigid_body_modes(M, K) -> np.ndarray:
    """M-orthonormal basis (n x r) of the motions that K does not resist."""
    s = 1.0 / np.sqrt(np.diag(M))
    Kt = s[:, None] * K * s[None, :]
    Ks = 0.5 * (Kt + Kt.T)
    w, v = np.linalg.eigh(Ks)
    scale = max(abs(w).max(), 1e-300)
    null = v[:, np.abs(w) < RIGID_TOL * scale]
    # Mass-normalise in the original coordinates (v is orthonormal in the scaled ones).
    return s[:, None] * null


def solve_static(cm, max_iter=50, tol=1e-10) -> StaticResult:
    M = cm.M
    f_ext = mean_force_vector(cm)
    Kt = tangent_stiffness(cm, np.zeros(len(f_ext)))
    phi = rigid_body_modes(M, Kt)
    rigid_acc = phi.T @ f_ext
    parts = np.abs(phi * f_ext[:, None]).sum(axis=0)
    imbalance = float(np.max(np.abs(rigid_acc) / np.maximum(parts, 1e-300))) if phi.shape[1] else 0.0
    # Remove the rigid-body part of the load: M phi a is what accelerates the free drivetrain.
    projector = M @ phi
    f_def = f_ext - projector @ rigid_acc
    shift = np.abs(np.diag(Kt)).max()
    q = np.zeros(len(f_ext))
    it = 0
    for it in range(1, max_iter + 1):
        F, _ = mesh_mean_forces(cm, q)
        residual = f_def - cm.K @ q - cm.meshes.W.T @ F
        residual -= projector @ (phi.T @ residual)
        Kt = tangent_stiffness(cm, q)
        A = Kt + shift * projector @ projector.T / max(np.abs(projector).max() ** 2, 1e-300)
        dq = scipy.linalg.solve(A, residual)
        dq -= phi @ (phi.T @ M @ dq)  # stay orthogonal to the rigid-body motion
        q += dq
        if np.linalg.norm(dq) <= tol * max(np.linalg.norm(q), 1e-30):
            break
    F, _ = mesh_mean_forces(cm, q)
    support = {name: -(Kb @ (B @ q)) for name, (B, Kb, Cb) in cm.supports.items()}
    return StaticResult(q=q, dof_names=cm.dof_names, mesh_force=dict(zip(cm.meshes.names, F)),
                        support_force=support, rigid_acceleration=rigid_acc,
                        load_imbalance=imbalance, iterations=it)
