"""The Mesh connector's lowering to its kernel block (gearnet.kernel.mesh) and its static and
linearised forces: the class methods of the connector contract, over all meshes of a model.

Each mesh lowers to its centre row W (the `Group`'s rows, one per mesh) and, for a mesh in slices
(gearnet.components.mesh_slices), its misalignment row D and slice offsets z_s; the static solve,
the tangent and the damping act on the slice rows W + z_s D, each with k/n and c/n (one row, the
centre, for a mesh of one slice: today's single row).
"""
from __future__ import annotations

import math

import numpy as np

from ..kernel.laws import dead_band, in_contact
from ..kernel.mesh import TABLE_POINTS, face_load_series, mesh_channels_series
from .base import Group, PostPass, pack_rows
from .mesh_slices import face_load_factor, slice_offsets


class MeshBlock:
    """Mixin of Mesh: lower_block, mean_arrays and the static, tangent and post-pass methods."""

    @classmethod
    def lower_block(cls, items, layout, choices):
        """Deflection rows, stiffness tables, transmission error, runout, backlash, slices."""
        names = [m.name for m in items]
        nm = len(items)
        sig = np.array([choices[m.name] for m in items], dtype=float)
        dof, wts, W = pack_rows([m.row(layout, int(s)) for m, s in zip(items, sig)], layout.n)
        ro_amp, ro_w, ro_phase = np.zeros((nm, 2)), np.zeros((nm, 2)), np.zeros((nm, 2))
        for m, mesh in enumerate(items):
            n_vec = mesh.vectors(layout, int(sig[m]))[0]
            for side, (gear, sign) in enumerate(((mesh.gear_i, 1.0), (mesh.gear_j, -1.0))):
                body = layout.bodies[gear]
                if body.runout:
                    # the pitch-circle centre offset e_g (cos, sin)(Omega t + phase) displaces the gear along n
                    ro_amp[m, side] = sign * body.runout
                    ro_w[m, side] = layout.speed(gear) - layout.frame_speed(gear)
                    ro_phase[m, side] = body.runout_phase + body.axis_angle - math.atan2(n_vec[1], n_vec[0])
        slices = np.array([m.slices for m in items], dtype=np.int64)
        tilt_rows = [m.misalignment_row(layout, int(s)) if m.slices > 1 else {} for m, s in zip(items, sig)]
        tdof, tw, D = pack_rows(tilt_rows, layout.n)
        z = np.zeros((nm, max(slices, default=1)))
        for m, mesh in enumerate(items):
            z[m, :mesh.slices] = slice_offsets(mesh.face_width(layout) if mesh.slices > 1 else 0.0, mesh.slices)
        # the slice rows W + z_s D (the centre row itself for a mesh of one slice)
        slice_rows = np.vstack([W[m] if mesh.slices == 1 else W[m] + z[m, s] * D[m]
                                for m, mesh in enumerate(items) for s in range(mesh.slices)]).reshape(-1, layout.n)
        arrays = dict(
            mesh_dof=dof, mesh_w=wts,
            mesh_k=np.array([m.mean_stiffness(layout) for m in items], dtype=float),
            mesh_c=np.array([m.damping_coefficient(layout) for m in items], dtype=float),
            mesh_freq=np.array([m.mesh_frequency(layout) for m in items], dtype=float),
            mesh_phase=np.array([m.cycle_lag(layout) for m in items], dtype=float),
            mesh_table=np.array([m.stiffness_table(layout, TABLE_POINTS) for m in items], dtype=float).reshape(
                nm, TABLE_POINTS),
            mesh_rect=np.array([m.sharp_wave(layout) for m in items], dtype=float).reshape(nm, 4),
            mesh_e0=np.array([m.te_mean for m in items], dtype=float),
            mesh_er=np.array([m.te_amplitude for m in items], dtype=float),
            mesh_ephase=np.array([m.te_phase for m in items], dtype=float),
            mesh_backlash=np.array([m.backlash for m in items], dtype=float),
            mesh_ro_amp=ro_amp, mesh_ro_w=ro_w, mesh_ro_phase=ro_phase,
            mesh_slices=slices, mesh_slice_z=z, mesh_tilt_dof=tdof, mesh_tilt_w=tw)
        data = {"sigma": sig, "slice_rows": slice_rows, "slice_mesh": np.repeat(np.arange(nm), slices),
                "slice_share": np.repeat(1.0 / slices, slices)}
        return arrays, Group(cls, names, list(items), W, data)

    @classmethod
    def mean_arrays(cls, kernel) -> dict:
        """Mean stiffness, no oscillating transmission error or runout (e0 kept)."""
        return {"mesh_table": np.ones_like(kernel.mesh_table), "mesh_rect": np.zeros_like(kernel.mesh_rect),
                "mesh_er": np.zeros_like(kernel.mesh_er),
                "mesh_ro_amp": np.zeros_like(kernel.mesh_ro_amp)}

    @classmethod
    def slice_forces(cls, cm, group, q):
        """(F_s, dF_s/ddelta_s) of each slice row at mean stiffness: F_s = (k / n) g(W_s q - e0) (the kernel's law)."""
        d, of = cm.kernel, group.data["slice_mesh"]
        delta = group.data["slice_rows"] @ q - d.mesh_e0[of]
        b = d.mesh_backlash[of]
        g = np.array([dead_band(x, bb) for x, bb in zip(delta, b)])
        slope = np.array([in_contact(x, bb) for x, bb in zip(delta, b)])
        k = d.mesh_k[of] * group.data["slice_share"]
        return k * g, k * slope

    @classmethod
    def tangent(cls, cm, group, q, t=0.0):
        _, kt = cls.slice_forces(cm, group, q)
        S = group.data["slice_rows"]
        return S.T @ (kt[:, None] * S)

    @classmethod
    def slice_damping(cls, cm, group):
        """sum_s (c / n) W_s^T W_s: the meshes' damping with every slice in contact."""
        S, of = group.data["slice_rows"], group.data["slice_mesh"]
        return S.T @ ((cm.kernel.mesh_c[of] * group.data["slice_share"])[:, None] * S)

    @classmethod
    def contact_stiffness(cls, cm, group):
        S, of = group.data["slice_rows"], group.data["slice_mesh"]
        return S.T @ ((cm.kernel.mesh_k[of] * group.data["slice_share"])[:, None] * S)

    @classmethod
    def open_floor(cls, cm, group, q, floor):
        _, kt = cls.slice_forces(cm, group, q)
        open_ = kt == 0.0
        S, of = group.data["slice_rows"][open_], group.data["slice_mesh"][open_]
        return S.T @ (1e-3 * (cm.kernel.mesh_k[of] * group.data["slice_share"][open_])[:, None] * S)

    @classmethod
    def static_loads(cls, cm, group, q) -> dict:
        """Each mesh's force (the sum of its slices) and, for a mesh in slices, its K_Hbeta."""
        F, _ = cls.slice_forces(cm, group, q)
        of = group.data["slice_mesh"]
        total = np.bincount(of, weights=F, minlength=len(group.names))
        factors = {m.name: float(face_load_factor(F[of == k])) for k, m in enumerate(group.items) if m.slices > 1}
        return {"mesh_force": dict(zip(group.names, total)), "face_load_factor": factors}

    @classmethod
    def post_pass(cls, cm, group, times, Y, recorded=None) -> PostPass:
        nm = len(group.names)
        times, Y = np.ascontiguousarray(times), np.ascontiguousarray(Y)
        force, dte = np.zeros((len(times), nm)), np.zeros((len(times), nm))
        mesh_channels_series(times, Y, cm.kernel, force, dte)
        channels = {}
        if any(m.slices > 1 for m in group.items):
            factor = np.full((len(times), nm), np.nan)
            face_load_series(times, Y, cm.kernel, factor)
            channels = {f"{m.name}.K_Hbeta": factor[:, k].copy() for k, m in enumerate(group.items) if m.slices > 1}
        return PostPass(meshes=(list(group.names), force, dte), channels=channels)
