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

from ..physics import gear_geometry as geo
from ..components.loads import lower_loads
from ..components.mesh import Mesh
from ..components.rolling_bearing import RollingBearing
from ..components.support import Bearing, Shaft
from ..kernel.rolling import RB_NPAR, pack_rb_par
from .layout import GROUND, Layout, rot

TABLE_POINTS = 2048
# Rows (mesh deflection, rolling-bearing displacement) are stored padded to the longest row of
# the model (at most x, y, z, theta of two bodies): the kernel's loops are that long.

KernelData = namedtuple("KernelData", [
    "n", "inv_mass", "f_const",
    "kc_ptr", "kc_idx", "kc_val",  # CSR of [K C] acting on [q; v]
    "rot_dof", "rot_f0", "rot_rate",  # forces fixed in the inertial frame, seen from rotating frames
    "mesh_dof", "mesh_w", "mesh_k", "mesh_c", "mesh_freq", "mesh_phase", "mesh_table",
    "mesh_e0", "mesh_er", "mesh_ephase", "mesh_backlash",
    "mesh_ro_amp", "mesh_ro_w", "mesh_ro_phase",  # runout of gears i, j: delta += a cos(w t + p)
    "rb_row_dof", "rb_row_w", "rb_par", "rb_int",  # rolling bearings: rows of d = inner - outer
    "ts_dof", "ts_t0", "ts_dt", "ts_len", "ts_val",  # torque series on uniform grids
    "sp_dof", "sp_k", "sp_w",  # speed-law torques -k w |w|, w = Omega + theta'
    "ub_dof", "ub_par",  # unbalanced bodies: (x, y, theta) and (m, J, m rho, Omega, phase, g)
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
    torques: dict  # load name -> mean signed torque, N m
    rolling: dict  # name -> (B (3 x n) rows of d = inner - outer, RollingBearing)
    loads: object  # LoweredLoads: series and laws, for the post-pass channels
    kernel: KernelData


def _lock(a):
    a = np.ascontiguousarray(a)
    a.setflags(write=False)
    return a


def lower(spec, layout: Layout, sigmas: dict) -> CompiledModel:
    """The compiled model of `spec` placed in `layout`, meshes on the flanks `sigmas` (+/-1)."""
    n = layout.n
    M, K, G, f, rotating = _bodies(layout, spec.gravity)
    C = np.zeros((n, n))
    supports, support_dofs = _supports(spec, layout, K, C)
    _planet_preload(spec, layout, K)
    loads = lower_loads(list(spec.loads.values()), layout.speeds)
    for body, T in loads.constant.items():
        f[layout.dof(body, "theta")] += T
    rolling, rb_arrays = _rolling(spec, layout, K)
    mesh_names, W, sig, mesh_arrays = _meshes(spec, layout, sigmas)
    inv_mass = np.zeros(n)
    diag = np.diag(M)
    inv_mass[diag > 0] = 1.0 / diag[diag > 0]
    arrays = dict(n=n, inv_mass=inv_mass, f_const=f, **_csr(np.hstack([K, C + G])), **rotating, **mesh_arrays,
                  **rb_arrays, **_series(loads, layout), **_unbalance(layout, spec.gravity))
    kernel = KernelData(**{k: (v if k == "n" else _lock(v)) for k, v in arrays.items()})
    meshes = MeshArrays(mesh_names, _lock(W), kernel.mesh_k, kernel.mesh_c, kernel.mesh_freq, _lock(sig))
    return CompiledModel(list(layout.dof_names), _lock(M), _lock(K), _lock(C), _lock(G), kernel.f_const,
                         meshes, supports, support_dofs, dict(loads.mean_torque), rolling, loads, kernel)


def _bodies(layout, g):
    """Mass, the rotating frames' centripetal stiffness and gyroscopic matrix, constant forces
    (centrifugal load, gravity in fixed frames) and gravity seen from turning frames."""
    n = layout.n
    M, K, G, f = np.zeros((n, n)), np.zeros((n, n)), np.zeros((n, n)), np.zeros(n)
    rot_dof, rot_f0, rot_rate = [], [], []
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
    rotating = dict(rot_dof=np.array(rot_dof, dtype=np.int64).reshape(-1, 2),
                    rot_f0=np.array(rot_f0, dtype=np.float64).reshape(-1, 2),
                    rot_rate=np.array(rot_rate, dtype=np.float64))
    return M, K, G, f, rotating


def _supports(spec, layout, K, C):
    """Linear bearings and shafts folded into K and C; their (B, Kb, Cb) kept for the post-pass."""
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
    return supports, support_dofs


def _pack_rows(rows: list, n: int):
    """Rows {index: coefficient} -> (indices, weights) padded to the longest row, and the dense rows."""
    slots = max((len(r) for r in rows), default=1) or 1
    dof = np.zeros((len(rows), slots), dtype=np.int64)
    w = np.zeros((len(rows), slots))
    dense = np.zeros((len(rows), n))
    for r, row in enumerate(rows):
        for slot, (i, v) in enumerate(sorted(row.items())):
            dof[r, slot], w[r, slot] = i, v
            dense[r, i] = v
    return dof, w, dense


def _rolling(spec, layout, K):
    """Rolling bearings: rows of d = inner - outer (3 per bearing) and their parameters."""
    names = [nm for nm, c in spec.connectors.items() if isinstance(c, RollingBearing)]
    dof, w, dense = _pack_rows([row for nm in names for row in spec.connectors[nm].rows(layout)], layout.n)
    rb_par = np.zeros((len(names), RB_NPAR))
    rb_int = np.zeros((len(names), 2), dtype=np.int64)  # elements per row, rows
    rolling = {}
    for b, name in enumerate(names):
        rb = spec.connectors[name]
        B = dense[3 * b:3 * b + 3]
        rolling[name] = (B, rb)
        w_frame = layout.frame_speed(rb.body)
        if w_frame and rb.other == GROUND and rb.damping_radial:
            # the damper acts on the inertial relative velocity R (d' + w J d): -c w J d in the frame
            J = np.array([[0.0, -1.0], [1.0, 0.0]])
            K += B[:2].T @ (rb.damping_radial * w_frame * J) @ B[:2]
        rb_par[b] = pack_rb_par(rb.hertz_constant(), rb.exponent, rb.clearance, rb.contact_angle,
                                rb.curvature_centre_distance(), rb.cage_speed(layout) - w_frame, rb.cage_phase,
                                rb.damping_radial, rb.damping_axial, Z=rb.elements)
        rb_int[b] = rb.elements, rb.n_rows
    slots = dof.shape[1]
    return rolling, dict(rb_row_dof=dof.reshape(len(names), 3, slots), rb_row_w=w.reshape(len(names), 3, slots),
                         rb_par=rb_par, rb_int=rb_int)


def _meshes(spec, layout, sigmas):
    """Meshes: deflection rows, stiffness tables, transmission error, runout, backlash."""
    names = [nm for nm, c in spec.connectors.items() if isinstance(c, Mesh)]
    meshes = [spec.connectors[nm] for nm in names]
    nm = len(names)
    dof, wts, W = _pack_rows([m.row(layout, int(sigmas[m.name])) for m in meshes], layout.n)
    ro_amp, ro_w, ro_phase = np.zeros((nm, 2)), np.zeros((nm, 2)), np.zeros((nm, 2))
    for m, mesh in enumerate(meshes):
        n_vec = mesh.vectors(layout, int(sigmas[mesh.name]))[0]
        for side, (gear, sign) in enumerate(((mesh.gear_i, 1.0), (mesh.gear_j, -1.0))):
            body = layout.bodies[gear]
            if body.runout:
                # the pitch-circle centre offset e_g (cos, sin)(Omega t + phase) displaces the gear along n
                ro_amp[m, side] = sign * body.runout
                ro_w[m, side] = layout.speed(gear) - layout.frame_speed(gear)
                ro_phase[m, side] = body.runout_phase + body.axis_angle - math.atan2(n_vec[1], n_vec[0])
    arrays = dict(
        mesh_dof=dof, mesh_w=wts,
        mesh_k=np.array([m.mean_stiffness(layout) for m in meshes], dtype=float),
        mesh_c=np.array([m.damping_coefficient(layout) for m in meshes], dtype=float),
        mesh_freq=np.array([m.mesh_frequency(layout) for m in meshes], dtype=float),
        mesh_phase=np.array([mesh_phase(m, layout) for m in meshes], dtype=float),
        mesh_table=np.array([m.stiffness_table(layout, TABLE_POINTS) for m in meshes], dtype=float).reshape(
            nm, TABLE_POINTS),
        mesh_e0=np.array([m.te_mean for m in meshes], dtype=float),
        mesh_er=np.array([m.te_amplitude for m in meshes], dtype=float),
        mesh_ephase=np.array([m.te_phase for m in meshes], dtype=float),
        mesh_backlash=np.array([m.backlash for m in meshes], dtype=float),
        mesh_ro_amp=ro_amp, mesh_ro_w=ro_w, mesh_ro_phase=ro_phase)
    return names, W, np.array([sigmas[nm_] for nm_ in names], dtype=float), arrays


def _series(loads, layout):
    """Torque series (uniform grids, padded to the longest) and speed laws."""
    ts_len = np.array([len(v) for _, _, _, v in loads.series], dtype=np.int64)
    ts_val = np.zeros((len(loads.series), max(ts_len, default=1)))
    for k, (_, _, _, vals) in enumerate(loads.series):
        ts_val[k, :len(vals)] = vals
    return dict(
        ts_dof=np.array([layout.dof(b, "theta") for b, _, _, _ in loads.series], dtype=np.int64),
        ts_t0=np.array([t0 for _, t0, _, _ in loads.series], dtype=np.float64),
        ts_dt=np.array([dt for _, _, dt, _ in loads.series], dtype=np.float64),
        ts_len=ts_len, ts_val=ts_val,
        sp_dof=np.array([layout.dof(b, "theta") for b, _, _ in loads.speed], dtype=np.int64),
        sp_k=np.array([k for _, k, _ in loads.speed], dtype=np.float64),
        sp_w=np.array([w for _, _, w in loads.speed], dtype=np.float64))


def _unbalance(layout, g):
    """Unbalanced bodies: (x, y, theta or -1) and (m, J, m rho, Omega, phase, g)."""
    bodies = [b for b in layout.bodies.values() if b.eccentricity]
    ub_dof = np.full((len(bodies), 3), -1, dtype=np.int64)
    ub_par = np.zeros((len(bodies), 6))
    for k, b in enumerate(bodies):
        it = layout.dof(b.name, "theta")
        ub_dof[k] = [layout.dof(b.name, "x"), layout.dof(b.name, "y"), -1 if it is None else it]
        ub_par[k] = [b.mass, b.inertia, b.mass * b.eccentricity, layout.speed(b.name), b.eccentricity_phase, g]
    return dict(ub_dof=ub_dof, ub_par=ub_par)


def _csr(KC):
    """CSR of [K, C] acting on [q; v]."""
    ptr, idx, val = [0], [], []
    for i in range(KC.shape[0]):
        nz = np.nonzero(KC[i])[0]
        idx.extend(nz)
        val.extend(KC[i, nz])
        ptr.append(len(idx))
    return dict(kc_ptr=np.array(ptr, dtype=np.int64), kc_idx=np.array(idx, dtype=np.int64),
                kc_val=np.array(val, dtype=np.float64))


def _planet_preload(spec, layout, K):
    """Geometric stiffness of the steady centrifugal preload of a planet's bearing.

    In the carrier frame the bearing of a planet at p carries P = m Omega^2 p k / (k - m Omega^2)
    (the planet sits out by P / k). The pin's position R(theta_c) p turns with the carrier, so the
    bearing's potential 1/2 k |r - s|^2 has the second derivative k |p|^2 + P . p in theta_c: the
    second term, K[theta_c, theta_c] += P . p, is what keeps a rigid rotation of a spinning stage
    neutral against the -m Omega^2 softening (the Hessian of the potential; no cross terms).
    """
    for con in spec.connectors.values():
        if not isinstance(con, (Bearing, RollingBearing)) or con.other == GROUND:
            continue
        planet = layout.bodies[con.body]
        w = layout.frame_speed(con.body)
        it_c = layout.dof(con.other, "theta")
        if not w or it_c is None or planet.frame != con.other or not any(planet.position):
            continue
        p = np.asarray(planet.position, float)
        m_w2 = planet.mass * w * w
        k = con.stiffness.get("x", 0.0) if isinstance(con, Bearing) else math.inf
        if isinstance(con, Bearing) and not k > m_w2:
            continue  # no radial stiffness to hold the planet: no preload to speak of
        factor = 1.0 if math.isinf(k) else k / (k - m_w2)
        K[it_c, it_c] += m_w2 * factor * float(p @ p)


def mesh_phase(mesh: Mesh, layout: Layout) -> float:
    """Mesh-cycle lag: the mesh's own phase plus planet phasing (geometry.planet_mesh_lag, with
    the sense in which the sun or ring turns relative to the carrier)."""
    lag = mesh.phase
    if mesh.phasing is not None:
        gear, psi = mesh.phasing
        rel = layout.speed(gear) - (layout.speed(mesh.carrier) if mesh.carrier else 0.0)
        lag += float(geo.planet_mesh_lag(layout.bodies[gear].teeth, psi, -1.0 if rel < 0 else 1.0))
    return lag - math.floor(lag)
