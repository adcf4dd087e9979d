"""Lowering: component objects -> flat arrays (the compiled model).

Everything linear and constant (masses, bearings, shafts, gyroscopic and centripetal terms of
rotating frames, constant loads) is folded into matrices once. What varies (mesh stiffness,
transmission error, backlash, forces in rotating frames) is lowered to per-type arrays that the
compiled kernel reads (DESIGN.md lessons 4-5).
"""
from __future__ import annotations

import math
from collections import namedtuple
from dataclasses import dataclass

import numpy as np

from ..components.loads import resolve_balance
from ..components.mesh import Mesh
from ..components.support import Bearing, Shaft
from .layout import Layout, rot

TABLE_POINTS = 2048
MESH_SLOTS = 8  # x, y, z, theta of two gears

KernelData = namedtuple("KernelData", [
    "n", "inv_mass", "f_const",
    "kc_ptr", "kc_idx", "kc_val",  # CSR of [K C] acting on [q; v]
    "rot_dof", "rot_f0", "rot_rate",  # forces fixed in the inertial frame, seen from rotating frames
    "mesh_dof", "mesh_w", "mesh_k", "mesh_c", "mesh_freq", "mesh_phase", "mesh_table",
    "mesh_e0", "mesh_er", "mesh_ephase", "mesh_backlash",
])


@dataclass(frozen=True)
class MeshArrays:
    names: list
    W: np.ndarray  # (nm, n): delta = W q - e(t)
    k_mean: np.ndarray
    c: np.ndarray
    freq: np.ndarray  # Hz
    sigma: np.ndarray


@dataclass(frozen=True)
class CompiledModel:
    """Immutable flat arrays of one drivetrain. One compiled model serves many runs."""

    dof_names: list
    M: np.ndarray
    K: np.ndarray  # constant stiffness incl. centripetal softening and rotating-frame damper terms
    C: np.ndarray  # damping of bearings and shafts
    G: np.ndarray  # gyroscopic (Coriolis) matrix of rotating frames
    f_const: np.ndarray
    meshes: MeshArrays
    supports: dict  # name -> (B, Kb, Cb) of each linear bearing or shaft, for the post-pass
    support_dofs: dict  # name -> DOF types of the rows of its B
    torques: dict  # load name -> signed torque, N m
    kernel: KernelData


def _lock(a):
    a = np.ascontiguousarray(a)
    a.setflags(write=False)
    return a


def lower(spec, layout: Layout, sigmas: dict) -> CompiledModel:
    n = layout.n
    M = np.zeros((n, n))
    K = np.zeros((n, n))
    C = np.zeros((n, n))
    G = np.zeros((n, n))
    f = np.zeros(n)
    rot_dof, rot_f0, rot_rate = [], [], []
    g = spec.gravity
    for name, b in layout.bodies.items():
        for d in b.dofs:
            i = layout.dof(name, d)
            M[i, i] = b.inertia if d == "theta" else b.mass
        if "x" not in b.dofs:
            continue
        ix, iy = layout.dof(name, "x"), layout.dof(name, "y")
        w = layout.frame_speed(name)
        back = rot(-b.axis_angle)
        if w:
            # m (q'' + 2 w J q' - w^2 q) = F in a frame turning at w, J = [[0, -1], [1, 0]]
            G[ix, iy] -= 2 * b.mass * w
            G[iy, ix] += 2 * b.mass * w
            K[ix, ix] -= b.mass * w * w
            K[iy, iy] -= b.mass * w * w
            f[[ix, iy]] += back @ (b.mass * w * w * np.asarray(b.position))  # steady centrifugal load
        if g:
            weight = back @ np.array([0.0, -b.mass * g])
            if w:
                rot_dof.append((ix, iy))
                rot_f0.append(weight)
                rot_rate.append(w)
            else:
                f[[ix, iy]] += weight

    supports, support_dofs = {}, {}
    for name, con in spec.connectors.items():
        if isinstance(con, (Bearing, Shaft)):
            B, Kb, Cb = con.matrices(layout)
            support_dofs[name] = con.dofs if isinstance(con, Bearing) else ["theta"]
            K += B.T @ Kb @ B
            C += B.T @ Cb @ B
            supports[name] = (B, Kb, Cb)
            if isinstance(con, Bearing):
                for i, j, v in con.ground_frame_damping(layout) or ():
                    K[i, j] += v

    torques = resolve_balance(list(spec.loads.values()), layout.speeds)
    for name, ld in spec.loads.items():
        f[layout.dof(ld.body, "theta")] += torques[name]

    mesh_names = [nm for nm, c in spec.connectors.items() if isinstance(c, Mesh)]
    nm = len(mesh_names)
    W = np.zeros((nm, n))
    dof = np.zeros((nm, MESH_SLOTS), dtype=np.int64)
    wts = np.zeros((nm, MESH_SLOTS))
    k_mean, c_mesh, freq, phase = np.zeros(nm), np.zeros(nm), np.zeros(nm), np.zeros(nm)
    table = np.ones((nm, TABLE_POINTS))
    e0, er, ephase, backlash, sig = np.zeros(nm), np.zeros(nm), np.zeros(nm), np.zeros(nm), np.zeros(nm)
    for m, name in enumerate(mesh_names):
        mesh = spec.connectors[name]
        sig[m] = sigmas[name]
        row = mesh.row(layout, int(sig[m]))
        for slot, (i, v) in enumerate(sorted(row.items())):
            dof[m, slot], wts[m, slot] = i, v
            W[m, i] = v
        k_mean[m] = mesh.mean_stiffness(layout)
        c_mesh[m] = mesh.damping_coefficient(layout)
        freq[m] = mesh.mesh_frequency(layout)
        phase[m] = mesh_phase(mesh, layout)
        table[m] = mesh.stiffness_table(layout, TABLE_POINTS)
        e0[m], er[m], ephase[m], backlash[m] = mesh.te_mean, mesh.te_amplitude, mesh.te_phase, mesh.backlash

    inv_mass = np.zeros(n)
    diag = np.diag(M)
    inv_mass[diag > 0] = 1.0 / diag[diag > 0]
    kc = np.hstack([K, C + G])
    ptr, idx, val = [0], [], []
    for i in range(n):
        nz = np.nonzero(kc[i])[0]
        idx.extend(nz)
        val.extend(kc[i, nz])
        ptr.append(len(idx))
    kernel = KernelData(
        n=n, inv_mass=_lock(inv_mass), f_const=_lock(f),
        kc_ptr=_lock(np.array(ptr, dtype=np.int64)), kc_idx=_lock(np.array(idx, dtype=np.int64)),
        kc_val=_lock(np.array(val, dtype=np.float64)),
        rot_dof=_lock(np.array(rot_dof, dtype=np.int64).reshape(-1, 2)),
        rot_f0=_lock(np.array(rot_f0, dtype=np.float64).reshape(-1, 2)),
        rot_rate=_lock(np.array(rot_rate, dtype=np.float64)),
        mesh_dof=_lock(dof), mesh_w=_lock(wts), mesh_k=_lock(k_mean), mesh_c=_lock(c_mesh),
        mesh_freq=_lock(freq), mesh_phase=_lock(phase), mesh_table=_lock(table),
        mesh_e0=_lock(e0), mesh_er=_lock(er), mesh_ephase=_lock(ephase), mesh_backlash=_lock(backlash),
    )
    meshes = MeshArrays(mesh_names, _lock(W), kernel.mesh_k, kernel.mesh_c, kernel.mesh_freq, _lock(sig))
    return CompiledModel(list(layout.dof_names), _lock(M), _lock(K), _lock(C), _lock(G), kernel.f_const,
                         meshes, supports, support_dofs, torques, kernel)


def mesh_phase(mesh: Mesh, layout: Layout) -> float:
    """Mesh-cycle lag: the mesh's own phase plus planet phasing (Parker & Lin 2004).

    Relative to planet 1, the mesh of planet n with the sun (or ring) lags frac(s z psi_n / 2 pi)
    cycles, s the sense of rotation of that gear relative to the carrier.
    """
    lag = mesh.phase
    if mesh.phasing is not None:
        gear, psi = mesh.phasing
        rel = layout.speed(gear) - (layout.speed(mesh.carrier) if mesh.carrier else 0.0)
        sense = -1.0 if rel < 0 else 1.0
        lag += sense * layout.bodies[gear].teeth * psi / (2 * math.pi)
    return lag - math.floor(lag)
