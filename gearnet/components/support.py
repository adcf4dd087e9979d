"""Linear supports: `Bearing` (per-DOF spring-damper, body to ground or body to body) and
`Shaft` (torsional spring-damper between two bodies). Both are constant and linear, so they are
folded into the stiffness and damping matrices once (DESIGN.md lesson 4).

Bearing (MODEL.md section 3): d = inner minus outer displacement at the inner body's centre, in
the inner body's axes; the force on the inner body is F = -K d - C d', the reaction -F on the outer.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..assembly.layout import GROUND, Layout, combine, rot
from ..input.params import Param, nonnegative, positive, read_params


@dataclass
class Bearing:
    name: str
    body: str
    other: str = GROUND
    stiffness: dict = field(default_factory=dict)  # dof -> N/m (theta: N m/rad)
    damping: dict = field(default_factory=dict)  # dof -> N s/m (theta: N m s/rad)

    type_name = "Bearing"

    @property
    def ports(self):
        return (self.body, self.other)

    @property
    def dofs(self):
        return [d for d in ("x", "y", "z", "theta") if d in self.stiffness or d in self.damping]

    def rows(self, layout: Layout) -> dict:
        """{dof: row} of the relative displacement d, rows as {index: coefficient}."""
        inner = layout.bodies[self.body]
        offset = (0.0, 0.0)
        if self.other != GROUND:
            offset = tuple(np.subtract(inner.position, layout.bodies[self.other].position))
        ux_i, uy_i = layout.point_rows(self.body, (0.0, 0.0))
        ux_o, uy_o = layout.point_rows(self.other, offset)
        back = rot(-inner.axis_angle)  # frame -> inner body's axes
        dx = combine((1, ux_i), (-1, ux_o))
        dy = combine((1, uy_i), (-1, uy_o))
        out = {"x": combine((back[0, 0], dx), (back[0, 1], dy)),
               "y": combine((back[1, 0], dx), (back[1, 1], dy))}
        for d in ("z", "theta"):
            out[d] = combine((1, _single(layout, self.body, d)), (-1, _single(layout, self.other, d)))
        return {d: out[d] for d in self.dofs}

    def matrices(self, layout: Layout):
        """(B, Kb, Cb): d = B q; generalised force -B^T (Kb B q + Cb B v)."""
        rows = self.rows(layout)
        B = np.zeros((len(rows), layout.n))
        for r, d in enumerate(rows):
            for k, c in rows[d].items():
                B[r, k] = c
        Kb = np.diag([self.stiffness.get(d, 0.0) for d in rows])
        Cb = np.diag([self.damping.get(d, 0.0) for d in rows])
        return B, Kb, Cb

    def ground_frame_damping(self, layout: Layout):
        """Extra stiffness-like term c Omega J of a damper to ground seen from a rotating frame.

        The inertial relative velocity of a body held in a frame turning at Omega is
        R (u' + Omega J u), so the damper adds -c Omega J u to the rotating-frame equations.
        """
        w = layout.frame_speed(self.body)
        if self.other != GROUND or w == 0.0 or "x" not in self.damping:
            return None
        ix, iy = layout.dof(self.body, "x"), layout.dof(self.body, "y")
        c = self.damping["x"]
        return [(ix, iy, -c * w), (iy, ix, c * w)]


def _single(layout, body, d):
    i = layout.dof(body, d)
    return {} if i is None else {i: 1.0}


@dataclass
class Shaft:
    """Torsional spring-damper between two bodies turning at the same nominal speed."""

    name: str
    body_a: str
    body_b: str
    stiffness: float = 0.0  # N m/rad
    damping: float | None = None  # N m s/rad; None: from damping_ratio
    damping_ratio: float = 0.0

    type_name = "Shaft"

    @property
    def ports(self):
        return (self.body_a, self.body_b)

    def damping_coefficient(self, layout: Layout) -> float:
        if self.damping is not None:
            return self.damping
        ja, jb = layout.bodies[self.body_a].inertia, layout.bodies[self.body_b].inertia
        return 2 * self.damping_ratio * math.sqrt(self.stiffness * ja * jb / (ja + jb))

    def matrices(self, layout: Layout):
        B = np.zeros((1, layout.n))
        B[0, layout.dof(self.body_a, "theta")] = 1.0
        B[0, layout.dof(self.body_b, "theta")] = -1.0
        return B, np.array([[self.stiffness]]), np.array([[self.damping_coefficient(layout)]])


BEARING_PARAMS = {
    "body": Param(kind="str", default=None),
    "other": Param(kind="str", default=GROUND),
    "stiffness": Param("stiffness", None, kind="per_dof"),
    "damping": Param("damping", None, kind="per_dof"),
}
SHAFT_PARAMS = {
    "between": Param(kind="any"),
    "stiffness": Param("torsional_stiffness", check=positive),
    "damping": Param("torsional_damping", None, check=nonnegative),
    "damping_ratio": Param("dimensionless", 0.02, check=nonnegative),
}


def bearing_from_spec(name, spec, errors, body=None, other=None):
    """A Bearing; `body`/`other` given by a stage block (planet bearings, supports) override the spec."""
    n_err = len(errors)
    p = read_params(spec, BEARING_PARAMS, errors, ignore=("type",))
    if len(errors) > n_err:
        return None
    p["body"] = body or p["body"]
    p["other"] = other or p["other"]
    if p["body"] is None:
        errors.append(spec.error_here("missing key 'body'"))
        return None
    if not p["stiffness"] and not p["damping"]:
        errors.append(spec.error_here("a bearing needs stiffness (and damping) per DOF"))
        return None
    return Bearing(name=name, body=p["body"], other=p["other"], stiffness=dict(p["stiffness"] or {}),
                   damping=dict(p["damping"] or {}))


def shaft_from_spec(name, spec, errors, bodies: tuple):
    n_err = len(errors)
    p = read_params(spec, SHAFT_PARAMS, errors, ignore=("type",))
    if len(errors) > n_err:
        return None
    return Shaft(name=name, body_a=bodies[0], body_b=bodies[1], stiffness=p["stiffness"], damping=p["damping"],
                 damping_ratio=p["damping_ratio"])
