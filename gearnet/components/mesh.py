"""The gear mesh: one law for spur and helical, external and internal meshes (MODEL.md section 2).

    delta = n . [(u_i + theta_i z x rho_i) - (u_j + theta_j z x rho_j)] + s_h tan(beta_b) (z_i - z_j) - e(t)
    F = k(t) g(delta) + c delta'   along (n, s_h tan beta_b) on gear j, opposite on gear i.

Gear i is the external gear of an internal mesh (the planet of a ring-planet mesh). The loaded
flank sigma = +/-1 picks one of the two lines of action; sigma = +1 is the flank on which a
counter-clockwise torque on gear i drives gear j. The helix sign is s_h = -sigma h_i (h_i = +1 for
a right-hand gear i): a right-hand driver turning counter-clockwise is pushed towards +z.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..physics import gear_geometry as geo
from ..assembly.layout import Layout, combine, rot
from ..input.params import Param, nonnegative, positive, read_params


@dataclass
class Mesh:
    name: str
    gear_i: str
    gear_j: str
    stiffness: float | None = None  # mean, along the transverse line of action, N/m; None: ISO 6336
    damping: float | None = None  # N s/m; None: from damping_ratio
    damping_ratio: float = 0.05
    center_line_angle: float = 0.0  # direction of the line from gear i to gear j (ring to planet if internal)
    flank: int = 0  # +1/-1; 0: from the transmitted torque (static solution); unloaded +1 external, -1 internal
    varying: str = "constant"  # constant | rectangular | fourier
    fourier: list | None = None
    double_to_single: float = 2.0
    edge_width: float = 0.02
    te_mean: float = 0.0  # e0, m
    te_amplitude: float = 0.0  # e_r, m
    te_phase: float = 0.0  # phi_e, rad
    backlash: float = 0.0  # b of g(x), m
    phase: float = 0.0  # mesh-cycle lag, cycles (planet phasing)
    carrier: str | None = None  # carrier whose speed the mesh cycle is relative to
    phasing: tuple | None = None  # (sun or ring body, planet angle from planet 1): planet mesh phasing

    type_name = "Mesh"

    @property
    def ports(self):
        return (self.gear_i, self.gear_j)

    # --- geometry -----------------------------------------------------------------------
    def transverse_angle(self, layout: Layout) -> float:
        return layout.bodies[self.gear_i].transverse_pressure_angle

    def vectors(self, layout: Layout, sigma: int | None = None):
        """(n, rho_i, rho_j, axial) in the common frame: axial = s_h tan(beta_b)."""
        sigma = sigma if sigma is not None else (self.flank or 1)
        gi, gj = layout.bodies[self.gear_i], layout.bodies[self.gear_j]
        a = self.transverse_angle(layout)
        e = np.array([math.cos(self.center_line_angle), math.sin(self.center_line_angle)])
        n = rot(sigma * (math.pi / 2 - a)) @ e
        tangent_pt = rot(-sigma * a) @ e
        rho_i = gi.base_radius * tangent_pt
        rho_j = (1.0 if gj.internal else -1.0) * gj.base_radius * tangent_pt
        axial = -sigma * gi.hand_sign * math.tan(gi.base_helix_angle)
        return n, rho_i, rho_j, axial

    def row(self, layout: Layout, sigma: int | None = None) -> dict:
        """delta = row . q - e(t), as {dof index: coefficient}."""
        n, rho_i, rho_j, axial = self.vectors(layout, sigma)
        terms = []
        for sign, body, rho in ((1.0, self.gear_i, rho_i), (-1.0, self.gear_j, rho_j)):
            rx, ry = layout.point_rows(body, (0.0, 0.0))
            terms += [(sign * n[0], rx), (sign * n[1], ry)]
            it, iz = layout.dof(body, "theta"), layout.dof(body, "z")
            if it is not None:
                terms.append((sign * (rho[0] * n[1] - rho[1] * n[0]), {it: 1.0}))
            if iz is not None and axial:
                terms.append((sign * axial, {iz: 1.0}))
        return combine(*terms)

    # --- kinematics ----------------------------------------------------------------------
    def mesh_frequency(self, layout: Layout) -> float:
        """f_m = z_i |Omega_i - Omega_c| / 2 pi, Hz."""
        gi = layout.bodies[self.gear_i]
        wc = layout.speed(self.carrier) if self.carrier else 0.0
        return gi.teeth * abs(layout.speed(self.gear_i) - wc) / (2 * math.pi) if gi.teeth else 0.0

    def contact_ratio(self, layout: Layout) -> float | None:
        gi, gj = layout.bodies[self.gear_i], layout.bodies[self.gear_j]
        if not (gi.teeth and gj.teeth):
            return None
        return geo.transverse_contact_ratio(gi.teeth, gj.teeth, gi.module, gi.pressure_angle, gi.helix_angle,
                                            internal=gj.internal)

    def mean_stiffness(self, layout: Layout) -> float:
        if self.stiffness is not None:
            return self.stiffness
        gi, gj = layout.bodies[self.gear_i], layout.bodies[self.gear_j]
        return geo.iso6336_mesh_stiffness(min(gi.face_width, gj.face_width), self.contact_ratio(layout))

    def damping_coefficient(self, layout: Layout) -> float:
        if self.damping is not None:
            return self.damping
        gi, gj = layout.bodies[self.gear_i], layout.bodies[self.gear_j]
        ji = gi.inertia if "theta" in gi.dofs else math.inf
        jj = gj.inertia if "theta" in gj.dofs else math.inf
        if math.isinf(ji) and math.isinf(jj):
            return 0.0
        return geo.mesh_damping(self.mean_stiffness(layout), ji, gi.base_radius, jj, gj.base_radius,
                                self.damping_ratio)

    def stiffness_table(self, layout: Layout, n_points: int) -> np.ndarray:
        if self.varying == "constant":
            return geo.stiffness_table("constant", n_points)
        if self.varying == "fourier":
            return geo.stiffness_table("fourier", n_points, fourier=self.fourier)
        return geo.stiffness_table("rectangular", n_points, eps_alpha=self.contact_ratio(layout),
                                   double_to_single=self.double_to_single, edge_width=self.edge_width)


MESH_PARAMS = {
    "between": Param(kind="any", default=None),
    "stiffness": Param("stiffness", None, check=positive, doc="mean; default ISO 6336-1 from face width"),
    "damping": Param("damping", None, check=nonnegative),
    "damping_ratio": Param("dimensionless", 0.05, check=nonnegative),
    "center_line_angle": Param("angle", 0.0),
    "flank": Param(kind="choice", default="auto", choices=("auto", 1, -1)),
    "varying_stiffness": Param(kind="choice", default="constant", choices=("constant", "rectangular", "fourier")),
    "fourier": Param(kind="any", default=None, doc="[[a1, b1], [a2, b2], ...] of k/k_mean"),
    "double_to_single": Param("dimensionless", 2.0, check=positive),
    "edge_width": Param("dimensionless", 0.02, check=positive),
    "transmission_error": Param(kind="map", default=None, doc="{mean, amplitude, phase}"),
    "backlash": Param("length", 0.0, check=nonnegative),
    "phase": Param("dimensionless", 0.0, doc="mesh-cycle lag, cycles"),
}
TE_PARAMS = {
    "mean": Param("length", 0.0),
    "amplitude": Param("length", 0.0, check=nonnegative),
    "phase": Param("angle", 0.0),
}


def mesh_from_spec(name, spec, errors, gears: tuple):
    n_err = len(errors)
    p = read_params(spec, MESH_PARAMS, errors, ignore=("type",))
    te = {"mean": 0.0, "amplitude": 0.0, "phase": 0.0}
    if p.get("transmission_error") is not None:
        if not hasattr(p["transmission_error"], "items"):
            errors.append(spec.error("transmission_error", "expected a mapping {mean, amplitude, phase}"))
        else:
            te = read_params(p["transmission_error"], TE_PARAMS, errors)
    fourier = None
    if p.get("varying_stiffness") == "fourier":
        try:
            fourier = [(float(a), float(b)) for a, b in (p["fourier"] or [])]
            if not fourier:
                raise ValueError
        except (TypeError, ValueError):
            errors.append(spec.error("fourier", "expected a list of [a_l, b_l] pairs"))
    if len(errors) > n_err:
        return None
    return Mesh(name=name, gear_i=gears[0], gear_j=gears[1], stiffness=p["stiffness"], damping=p["damping"],
                damping_ratio=p["damping_ratio"], center_line_angle=p["center_line_angle"],
                flank=0 if p["flank"] == "auto" else p["flank"], varying=p["varying_stiffness"], fourier=fourier,
                double_to_single=p["double_to_single"], edge_width=p["edge_width"], te_mean=te["mean"],
                te_amplitude=te["amplitude"], te_phase=te["phase"], backlash=p["backlash"], phase=p["phase"])
