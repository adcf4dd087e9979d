"""Static equilibrium under the mean load: the default initial state of a run.

Mean conditions: mean mesh stiffness, mean transmission error e0, loads at their mean values,
gravity as at t = 0. A drivetrain free to turn (rigid-body modes) is solved for the deformed
state orthogonal to its rigid-body motion; an unbalanced load's rigid-body acceleration is
reported rather than hidden (`load_imbalance`, relative).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg

from ..kernel.rhs import forces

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


def mean_kernel(cm):
    """The kernel data at mean conditions: mean mesh stiffness, no oscillating transmission error
    or runout (e0 kept). Evaluated at t = 0: loads, gravity in turning frames and the cage angles
    as at the start of a run, so that a run from this state starts without a transient."""
    d = cm.kernel
    return d._replace(mesh_table=np.ones_like(d.mesh_table), mesh_er=np.zeros_like(d.mesh_er),
                      mesh_ro_amp=np.zeros_like(d.mesh_ro_amp))


def static_forces(cm, q, d=None) -> np.ndarray:
    """Generalised force at rest (q' = 0) and t = 0, mean conditions."""
    f = np.zeros(len(q))
    forces(0.0, np.ascontiguousarray(q, dtype=float), np.zeros(len(q)), d or mean_kernel(cm), f)
    return f


def mesh_mean_forces(cm, q):
    """(F, dF/ddelta) of each mesh at mean stiffness: F = k g(W q - e0)."""
    d = cm.kernel
    delta = cm.meshes.W @ q - d.mesh_e0
    b = d.mesh_backlash
    g = np.where(b == 0.0, delta, np.where(delta > b, delta - b, np.where(delta < -b, delta + b, 0.0)))
    dg = ((np.abs(delta) > b) | (b == 0.0)).astype(float)
    return d.mesh_k * g, d.mesh_k * dg


def rolling_contacts(cm, q, t=0.0) -> dict:
    """{bearing: (force on the inner race, 3x3 tangent -dF/dd)} of each rolling bearing at q, the
    cage as at time t (analytic, gearnet.physics.rolling_contact)."""
    d = cm.kernel
    out = {}
    for b, (name, (B, rb)) in enumerate(cm.rolling.items()):
        out[name] = rb.contact(*(B @ q), d.rb_par[b, 6] + d.rb_par[b, 5] * t)
    return out


def rolling_tangents(cm, q, t=0.0) -> dict:
    return {name: tangent for name, (_, tangent) in rolling_contacts(cm, q, t).items()}


def tangent_stiffness(cm, q, t=0.0) -> np.ndarray:
    """-df/dq at q, mean conditions: K + W' diag(k g') W + sum B' K_b B of the rolling bearings."""
    _, kt = mesh_mean_forces(cm, q)
    W = cm.meshes.W
    K = cm.K + W.T @ (kt[:, None] * W)
    for name, Kb in rolling_tangents(cm, q, t).items():
        B = cm.rolling[name][0]
        K = K + B.T @ Kb @ B
    return K


def rigid_body_modes(M, K, left=False):
    """Basis (n x r) of the motions that K does not resist (K V = 0), M-orthonormal when K is
    symmetric; with left=True also the left null space U (U' K = 0) that decides solvability."""
    s = 1.0 / np.sqrt(np.diag(M))
    Kt = s[:, None] * K * s[None, :]
    W, sig, Zt = np.linalg.svd(Kt)
    null = sig < RIGID_TOL * max(sig.max(initial=0.0), 1e-300)
    V = s[:, None] * Zt[null].T
    if left:
        return V, s[:, None] * W[:, null]
    return V


def solve_static(cm, max_iter=60, tol=1e-10) -> StaticResult:
    """Newton iteration on the compiled force law at rest, the rigid-body part projected out.

    Nonlinear connectors (rolling bearings with clearance, backlash) are handled by a damped
    Newton step with a stiffness floor while the tangent is singular.
    """
    M = cm.M
    n = len(cm.dof_names)
    d = mean_kernel(cm)
    q = np.zeros(n)
    f_ext = static_forces(cm, q, d)
    # A floor of stiffness where contacts are still open (clearance): 1e-3 of the typical stiffness.
    floor = 1e-3 * np.abs(np.diag(cm.K + cm.meshes.W.T @ (cm.meshes.k_mean[:, None] * cm.meshes.W))).max(initial=1.0)
    Kt = tangent_stiffness(cm, q)
    # The rigid-body motions of the loaded drivetrain: every mesh in contact.
    W = cm.meshes.W
    phi, psi = rigid_body_modes(M, cm.K + W.T @ (cm.meshes.k_mean[:, None] * W) + _open_floor(cm, floor),
                                left=True)
    Mphi = M @ phi
    has_rigid = phi.shape[1] > 0
    rigid_acc = np.linalg.solve(psi.T @ Mphi, psi.T @ f_ext) if has_rigid else np.zeros(0)
    parts = np.abs(psi * f_ext[:, None]).sum(axis=0)
    imbalance = float(np.max(np.abs(psi.T @ f_ext) / np.maximum(parts, 1e-300))) if has_rigid else 0.0
    shift = np.abs(np.diag(Kt)).max(initial=1.0)
    scale = max(np.abs(Mphi).max(initial=0.0) ** 2, 1e-300)

    def residual(q):
        r = static_forces(cm, q, d)
        if has_rigid:
            r -= Mphi @ np.linalg.solve(psi.T @ Mphi, psi.T @ r)
        return r

    r = residual(q)
    r0 = max(np.linalg.norm(f_ext), 1e-30)
    it = 0
    for it in range(1, max_iter + 1):
        A = tangent_stiffness(cm, q) + _open_floor(cm, floor, q) + shift * Mphi @ Mphi.T / scale
        dq = scipy.linalg.solve(A, r)
        if has_rigid:
            dq -= phi @ np.linalg.solve(phi.T @ Mphi, Mphi.T @ dq)  # stay M-orthogonal to the rigid motion
        step, r_norm = 1.0, np.linalg.norm(r)
        while True:  # backtracking: accept the first step that reduces the residual
            q_new = q + step * dq
            r_new = residual(q_new)
            if np.linalg.norm(r_new) < r_norm or step < 1e-4:
                break
            step *= 0.5
        q, r = q_new, r_new
        if np.linalg.norm(step * dq) <= tol * max(np.linalg.norm(q), 1e-30) or np.linalg.norm(r) <= 1e-12 * r0:
            break
    F, _ = mesh_mean_forces(cm, q)
    support = {name: -(Kb @ (B @ q)) for name, (B, Kb, Cb) in cm.supports.items()}
    for name, (force, _) in rolling_contacts(cm, q).items():
        support[name] = force
    return StaticResult(q=q, dof_names=cm.dof_names, mesh_force=dict(zip(cm.meshes.names, F)),
                        support_force=support, rigid_acceleration=rigid_acc,
                        load_imbalance=imbalance, iterations=it)


def _open_floor(cm, floor, q=None):
    """A small stiffness on the relative coordinates of contacts that are open (rolling bearings
    inside their clearance, meshes inside their backlash), so that Newton can start from the
    unloaded state."""
    n = len(cm.dof_names)
    out = np.zeros((n, n))
    if q is None:
        q = np.zeros(n)
    _, kt = mesh_mean_forces(cm, q)
    W = cm.meshes.W
    open_mesh = kt == 0.0
    if open_mesh.any():
        out += W[open_mesh].T @ (1e-3 * cm.meshes.k_mean[open_mesh][:, None] * W[open_mesh])
    for name, Kb in rolling_tangents(cm, q).items():
        B = cm.rolling[name][0]
        weak = np.diag(Kb) < floor
        if weak.any():
            out += B[weak].T @ B[weak] * floor
    return out
