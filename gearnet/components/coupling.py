"""`TorsionalCoupling`: a flexible coupling between the theta of two bodies, for example the
gearbox output shaft and the generator rotor (docs/model.md section 8.6).

    phi = theta_a - theta_b,  T = k g_b(phi) + c phi'  on b, -T on a

g_b is the dead-band law of the mesh backlash (gearnet.kernel.laws): a free play of half-width b
transmits nothing, damping included. Without free play it is a linear shaft; with it, its own
kernel block (gearnet.kernel.coupling). Both bodies turn at one nominal speed (as a Shaft's: it is one
with free play, and shares the shaft's ports, checks, speed constraint and damping law).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..input.params import Param, within
from ..kernel.coupling import CP_NPAR, CP_PLAY, coupling_channels_series
from ..kernel.laws import dead_band, in_contact
from ..output.channel_spec import ChannelSpec
from .base import Group, PostPass, SinkHint
from .shaft import SHAFT_PARAMS, Shaft

COUPLING_PARAMS = {
    **SHAFT_PARAMS,
    "dead_band": Param("angle", 0.0, check=within(0, math.pi, "rad"),
                       doc="half-width b of the free play (total 2 b), at most half a turn"),
}


@dataclass
class TorsionalCoupling(Shaft):
    """A Shaft with free play, evaluated by its own kernel block instead of being folded into K."""

    dead_band: float = 0.0  # rad

    type_name = "TorsionalCoupling"
    summary = "torsional flexible coupling: stiffness, damping and an optional free play (dead band)"
    schema = COUPLING_PARAMS
    kernel_block = "coupling"
    sink = SinkHint(group="shafts", unit="N m", schematic="link", staged=False)
    channels = Shaft.channels + (ChannelSpec("{name}.twist", "rad", "rotation", "{name} twist"),)

    def matrices(self, layout):
        return None  # nonlinear: its kernel block, not K and C

    # --- lowering and the kernel block ----------------------------------------------------------
    @classmethod
    def lower_block(cls, items, layout, choices):
        dof = np.array([[layout.dof(c.body_a, "theta"), layout.dof(c.body_b, "theta")] for c in items], np.int64)
        par = np.zeros((len(items), CP_NPAR))
        par[:] = [[c.stiffness, c.damping_coefficient(layout), c.dead_band] for c in items]
        rows = np.zeros((len(items), layout.n))
        rows[np.arange(len(items)), dof[:, 0]] = 1.0
        rows[np.arange(len(items)), dof[:, 1]] = -1.0
        return {"cp_dof": dof, "cp_par": par}, Group(cls, [c.name for c in items], list(items), rows)

    @classmethod
    def _slopes(cls, cm, group, q):
        """(twist, k g(twist), k g'(twist)) of each coupling at q."""
        par = cm.kernel.cp_par
        twist = group.rows @ q
        k = np.array([c.stiffness for c in group.items])
        g = np.array([dead_band(x, b) for x, b in zip(twist, par[:, CP_PLAY])])
        slope = np.array([in_contact(x, b) for x, b in zip(twist, par[:, CP_PLAY])])
        return twist, k * g, k * slope

    @classmethod
    def tangent(cls, cm, group, q, t=0.0):
        _, _, kt = cls._slopes(cm, group, q)
        return group.rows.T @ (kt[:, None] * group.rows)

    @classmethod
    def damping(cls, cm, group):
        c = cm.kernel.cp_par[:, 1]
        return group.rows.T @ (c[:, None] * group.rows)

    @classmethod
    def contact_stiffness(cls, cm, group):
        k = np.array([c.stiffness for c in group.items])
        return group.rows.T @ (k[:, None] * group.rows)

    @classmethod
    def open_floor(cls, cm, group, q, floor):
        _, _, kt = cls._slopes(cm, group, q)
        k = np.array([c.stiffness for c in group.items])
        open_ = kt == 0.0
        R = group.rows[open_]
        return R.T @ (1e-3 * k[open_][:, None] * R)

    @classmethod
    def static_loads(cls, cm, group, q) -> dict:
        _, T, _ = cls._slopes(cm, group, q)
        return {"support_force": {name: np.array([-T[c]]) for c, name in enumerate(group.names)}}

    @classmethod
    def post_pass(cls, cm, group, times, Y, recorded=None) -> PostPass:
        torque, twist = np.zeros((len(times), len(group.names))), np.zeros((len(times), len(group.names)))
        coupling_channels_series(np.ascontiguousarray(Y), cm.kernel, torque, twist)
        return PostPass(supports={name: (torque[:, [c]], ["theta"]) for c, name in enumerate(group.names)},
                        channels={f"{name}.twist": twist[:, c] for c, name in enumerate(group.names)})
