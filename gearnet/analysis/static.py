"""Static equilibrium under the mean load: the default initial state of a run.

Mean conditions: each connector type's mean kernel arrays (mean mesh stiffness, no oscillating
transmission error or runout), loads and gravity as at t = 0 (the first sample of a varying load).
A drivetrain free to turn (rigid-body modes) is solved for the deformed state orthogonal to its
rigid-body motion; an unbalanced load's rigid-body acceleration is reported rather than hidden
(`load_imbalance`, relative). Unbalance (a mass-matrix coupling) is left out.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..components.load_laws import LAWS
from ..kernel.rhs import forces
from ..kernel.schema import kernel_data
from . import power_flow

RIGID_TOL = 1e-12  # of the largest eigenvalue of M^-1/2 K M^-1/2 (omega^2)


@dataclass(frozen=True)
class StaticResult:
    q: np.ndarray
    dof_names: list
    mesh_force: dict  # mesh name -> N (compression along the line of action)
    support_force: dict  # bearing/shaft name -> force on its first body, per DOF of the connector; a
    # shaft's (coupling's) torque in the direction of power flow instead (gearnet.analysis.power_flow)
    rigid_acceleration: np.ndarray  # modal accelerations of the rigid-body modes (0 when balanced)
    load_imbalance: float  # |net rigid-body load| / sum of its parts: ~1e-6 is balanced, 1 is a free spin-up
    iterations: int
    # mesh name -> K_Hbeta (largest slice load over the mean) of each mesh in slices; NaN unloaded
    face_load_factor: dict = field(default_factory=dict)

    def load_sharing(self, meshes: list) -> dict:
        """Each mesh's share of the mean of the given meshes (1.0 = equal sharing)."""
        f = np.array([self.mesh_force[m] for m in meshes])
        return dict(zip(meshes, f / f.mean()))


def mean_kernel(cm):
    """The kernel data at mean conditions (each connector type's `mean_arrays`, each load at its
    static torque: loads_at_rest). Evaluated at t = 0: loads, gravity in turning frames and the cage
    angles as at the start of a run, so that a run from this state starts without a transient.
    Its arrays are read-only like the run's (kernel_data), so that the compiled right-hand side
    serves both with one specialisation instead of compiling a second one for writable arrays."""
    d = cm.kernel
    for group in cm.groups.values():
        d = d._replace(**group.cls.mean_arrays(d))
    d = d._replace(**loads_at_rest(cm, d))
    return kernel_data(d.n, {name: a for name, a in d._asdict().items() if name != "n"})


def loads_at_rest(cm, d) -> dict:
    """Kernel arrays that hold every load at its static torque (LoweredLoads.static_torque, t = 0,
    theta' = 0) and the located loads' forces at t = 0 (LoweredLoads.static_forces: a rotor's weight
    and thrust) in f_const, the load laws' kernel blocks left empty: the static solve's loads are
    the ones the Campbell diagram holds (gearnet.design.campbell)."""
    f = d.f_const.copy()
    index = {name: i for i, name in enumerate(cm.dof_names)}
    def theta(body):
        return index.get(f"{body}.theta")
    for i, torque in cm.loads.folded(theta).items():
        f[i] -= torque
    for body, torque in cm.loads.static_torque.values():
        if theta(body) is not None:  # a forces-only load's body need not turn
            f[theta(body)] += torque
    for i, force in cm.loads.static_forces().items():
        f[i] += force
    empty = {name: a for law in LAWS.values() for name, a in law.empty_block().items()}
    return dict(f_const=f, **empty)


def static_forces(cm, q, d=None) -> np.ndarray:
    """Generalised force at rest (q' = 0) and t = 0, mean conditions."""
    f = np.zeros(len(q))
    forces(0.0, np.ascontiguousarray(q, dtype=float), np.zeros(len(q)), d or mean_kernel(cm), f)
    return f


def tangent_stiffness(cm, q, t=0.0) -> np.ndarray:
    """-df/dq at q, mean conditions: K plus each nonlinear connector type's tangent."""
    K = cm.K.copy()
    for group in cm.groups.values():
        K += group.cls.tangent(cm, group, q, t)
    return K


def damping_matrix(cm) -> np.ndarray:
    """The viscous damping of every connector (n x n): C of the linear ones plus each nonlinear
    type's, linearised with its contacts closed."""
    C = cm.C.copy()
    for group in cm.groups.values():
        C += group.cls.damping(cm, group)
    return C


def static_loads(cm, q) -> dict:
    """{'mesh_force': {...}, 'support_force': {...}, 'face_load_factor': {...}} of every connector at
    the static state q (the face load factors of the meshes in slices)."""
    out = {"mesh_force": {}, "support_force": {name: -(Kb @ (B @ q)) for name, (B, Kb, Cb) in cm.supports.items()},
           "face_load_factor": {}}
    for group in cm.groups.values():
        for key, values in group.cls.static_loads(cm, group, q).items():
            out[key].update(values)
    return out


def rigid_body_modes(M, K, left=False):
    """Basis (n x r) of the motions that K does not resist (K V = 0), M-orthonormal when K is
    symmetric; with left=True also the left null space U (U' K = 0) that decides solvability."""
    with np.errstate(all="ignore"):
        s = 1.0 / np.sqrt(np.diag(M))
        Kt = s[:, None] * K * s[None, :]
    if not np.all(np.isfinite(Kt)):  # LAPACK's SVD may never return on infinities or NaN
        raise ValueError("the mass and stiffness matrices are not finite (a mass or inertia of 0, or values "
                         "out of range): no static solution")
    W, sig, Zt = np.linalg.svd(Kt)
    null = sig < RIGID_TOL * max(sig.max(initial=0.0), 1e-300)
    V = s[:, None] * Zt[null].T
    if left:
        return V, s[:, None] * W[:, null]
    return V


def solve_static(cm, max_iter=60, tol=1e-10) -> StaticResult:
    """Newton iteration on the compiled force law at rest, the rigid-body part projected out.

    Nonlinear connectors (rolling bearings with clearance, backlash) are handled by a damped
    Newton step with a stiffness floor while the tangent is singular. Floating-point warnings of
    an ill-conditioned model are not printed: a state that is not finite is an error.
    """
    with np.errstate(all="ignore"):
        result = _solve_static(cm, max_iter, tol)
    if not np.all(np.isfinite(result.q)):
        raise ValueError("the static solve diverged (the state is not finite): check the stiffnesses and loads")
    return result


def _solve_static(cm, max_iter, tol) -> StaticResult:
    M = cm.M
    n = len(cm.dof_names)
    d = mean_kernel(cm)
    q = np.zeros(n)
    f_ext = static_forces(cm, q, d)
    # A floor of stiffness where contacts are still open (clearance): 1e-3 of the typical stiffness.
    closed = cm.K + sum((g.cls.contact_stiffness(cm, g) for g in cm.groups.values()), np.zeros((n, n)))
    floor = 1e-3 * np.abs(np.diag(closed)).max(initial=1.0)
    Kt = tangent_stiffness(cm, q)
    # The rigid-body motions of the loaded drivetrain: every contact closed.
    phi, psi = rigid_body_modes(M, closed + _open_floor(cm, floor, q), left=True)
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
    for it in range(1, max_iter + 1):  # noqa: B007 - the count is returned (iterations=it)
        A = tangent_stiffness(cm, q) + _open_floor(cm, floor, q) + shift * Mphi @ Mphi.T / scale
        dq = np.linalg.solve(A, r)  # LAPACK gesv, as scipy.linalg.solve: start-up imports numpy.linalg only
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
    loads = static_loads(cm, q)
    signs = power_flow.remember(cm, loads["support_force"])  # decided here, once per compiled model
    return StaticResult(q=q, dof_names=cm.dof_names, mesh_force=loads["mesh_force"],
                        support_force=power_flow.present(cm, loads["support_force"], signs),
                        rigid_acceleration=rigid_acc,
                        load_imbalance=imbalance, iterations=it, face_load_factor=loads["face_load_factor"])


def _open_floor(cm, floor, q):
    """A small stiffness on the relative coordinates of contacts that are open (rolling bearings
    inside their clearance, meshes inside their backlash), so that Newton can start from the
    unloaded state."""
    n = len(cm.dof_names)
    return sum((g.cls.open_floor(cm, g, q, floor) for g in cm.groups.values()), np.zeros((n, n)))
