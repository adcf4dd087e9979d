"""RollingBearing: a nonlinear rolling-element bearing connector (docs/model.md section 3,
Ren et al. (2015) eqs. 20-31): Z balls (exponent 3/2, contact angle alpha_0) or rollers (10/9), radial clearance,
cage rotation from the speeds of both races, contact only in compression, axial force for
angular contact. The bearing types (`kind`: ball, CRB, TRB, SRB, CARB) are
gearnet.components.rolling_types. The force law itself is gearnet.physics.rolling_contact
(reference; with ring tilt gearnet.physics.rolling_tilt) and gearnet.kernel.rolling (the kernel block).

d = (inner race point) - (outer race point) in the common frame of the two bodies; the cage angle
is measured in that frame, so a bearing in a rotating carrier frame uses the cage speed
relative to the carrier.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..input.units import UnitError, shown, to_si
from ..kernel.rolling import RB_NINT, RB_NPAR, RB_REC, RB_ROWS, RB_Z, cage_angle, pack_rb_par, rolling_channels_series
from ..kernel.rolling_tilt import RB_AXIAL, RB_C0, RB_NC, RB_TILT, RC_NCOL
from ..layout import GROUND, Layout, combine
from ..output.channel_spec import ChannelSpec, support_specs
from ..physics import rolling_contact as rolling
from ..physics import rolling_tilt
from ..physics.frames import J
from .base import Connector, Group, PostPass, SinkHint, pack_rows
from .bearing import located_problems
from .rolling_rating import RatedBearing
from .rolling_schema import MAX_LOAD_CONSTANT, ROLLING_PARAMS
from .rolling_types import TYPES, damping_problem, row_clearance, row_layout, slices_of, type_errors


@dataclass
class RollingBearing(RatedBearing, Connector):
    name: str
    body: str
    other: str = GROUND
    kind: str = "ball"  # ball | roller
    elements: int = 9
    element_diameter: float = 0.01
    pitch_diameter: float = 0.05
    contact_angle: float = 0.0
    clearance: float = 0.0  # radial clearance c_r, m
    load_constant: float | None = None  # K_c, N/m^n; None: Hertz from geometry
    inner_conformity: float = 0.52
    outer_conformity: float = 0.52
    roller_length: float | None = None
    youngs_modulus: float = rolling.E_STEEL
    poisson_ratio: float = rolling.NU_STEEL
    damping_radial: float = 0.0
    damping_axial: float = 0.0
    inner_race: str = "body"  # which port carries the inner race: body | other
    cage_phase: float = 0.0
    n_rows: int = 1  # YAML `rows`; 2: two rows at +/- contact_angle (double-row angular contact, a paired mounting)
    row_spacing: float = 0.0  # axial distance between the two rows, m
    arrangement: str | None = None  # back_to_back (None) | face_to_face
    axial_clearance: float | None = None  # the pair's axial play, m (negative: preload)
    slices: int = 1  # slices per roller
    damping_tilt: float = 0.0  # N m s/rad, rx = ry
    at: float = 0.0  # m along the body's axis from its reference plane
    other_at: float | None = None  # m along the other's axis; None: at
    tilt_rows: bool = False  # set when lowered: five rows (its bodies tilt and it is not self-aligning)
    dynamic_load_rating: float | None = None  # C, N (a catalogue value); None: ISO 281 from the geometry
    static_load_rating: float | None = None  # C0r, N
    rating_factor: float | None = None  # b_m; None: ISO 281 Table 1 by kind

    type_name = "RollingBearing"
    summary = ("rolling-element bearing: Z balls or rollers (CRB, TRB, SRB, CARB), Hertzian contact, clearance, "
               "cage, one or two rows")
    schema = ROLLING_PARAMS
    port_keys = ("body", "other")
    grounded = (False, True)
    kernel_block = "rolling"
    sink = SinkHint(group="bearings", unit="N", schematic="none", display={"count": "elements"})
    channels = support_specs(("x", "y", "z", "rx", "ry"), radial=True) + (
        ChannelSpec("{name}.loaded_elements", "1", "count", "{name} loaded rolling elements"),)

    def channel_specs(self) -> tuple:
        """Fx, Fy, Fz (and Mx, My where it is lowered with five rows), loaded elements."""
        return tuple(c for c in self.channels if c.dof not in ("rx", "ry") or self.tilt_rows)

    @property
    def ports(self):
        return (self.body, self.other)

    @property
    def support_dofs(self):
        return ["x", "y", "z"]

    def check(self, bodies) -> list:
        inner = bodies[self.body]
        out = []
        if "x" not in inner.dofs:
            out.append(("body", f"a rolling bearing needs x and y DOFs, {self.body!r} has none"))
        if self.contact_angle and "z" not in inner.dofs:
            out.append(("contact_angle", f"an angular-contact bearing needs a z DOF on {self.body!r}"))
        if self.other != GROUND and bodies[self.other].frame != inner.frame:
            out.append(("other", f"{self.body!r} and {self.other!r} are in different frames"))
        out += located_problems(bodies, self.body, self.at, "at")
        if self.other != GROUND:
            out += located_problems(bodies, self.other, self.axial_other, "other_at")
        if self.row_spacing and "rx" in inner.dofs and not out:  # its rows sit on the tilting body
            out += located_problems(bodies, self.body, abs(self.at) + self.row_spacing / 2, "row_spacing")[:1]
        return out

    @property
    def axial_other(self) -> float:
        return self.at if self.other_at is None else self.other_at

    def couples_tilt(self, bodies, body) -> bool:
        """Its elements hold the ring tilt (not self-aligning), or its force acts off the reference plane."""
        return TYPES[self.kind].tilt or (self.at if body == self.body else self.axial_other) != 0.0

    def sees_tilt(self, layout: Layout) -> bool:
        """Five rows: one of its bodies tilts and its elements see the tilt (not self-aligning)."""
        return TYPES[self.kind].tilt and any(p != GROUND and layout.dof(p, "rx") is not None for p in self.ports)

    def couples_axially(self, bodies) -> bool:
        """An angular-contact bearing takes axial load; a radial one (contact angle 0) has no axial
        stiffness at rest, unless it is damped axially."""
        return bool(self.contact_angle) or self.damping_axial > 0

    def radial_stiffness(self) -> float:
        return math.inf  # a Hertzian contact holds any centrifugal load (its preload factor is 1)

    @property
    def exponent(self) -> float:
        return TYPES[self.kind].exponent

    @property
    def law_clearance(self) -> float:
        """Each row's clearance in the contact law (from the pair's axial play where given)."""
        return row_clearance(self.clearance, self.axial_clearance, self.contact_angle)

    @property
    def dofs(self):
        return ["x", "y", "z"]

    def hertz_constant(self) -> float:
        if self.load_constant is not None:
            return self.load_constant
        if not TYPES[self.kind].roller:
            return rolling.hertz_constant_ball(self.element_diameter, self.pitch_diameter, self.inner_conformity,
                                               self.outer_conformity, self.contact_angle, self.youngs_modulus,
                                               self.poisson_ratio)
        return rolling.hertz_constant_roller(self.roller_length, E=self.youngs_modulus, nu=self.poisson_ratio)

    def row_angles(self) -> tuple:
        return (self.contact_angle, -self.contact_angle) if self.n_rows == 2 else (self.contact_angle,)

    def contact(self, x, y, z, cage_angle):
        """(force on the inner race (Fx, Fy, Fz), tangent -dF/dd 3x3) at d = (x, y, z), summed over
        the rows (the reference law gearnet.physics.rolling_contact; the kernel evaluates the same)."""
        force, tangent = np.zeros(3), np.zeros((3, 3))
        args = (self.elements, self.hertz_constant(), self.exponent, self.law_clearance)
        for a0 in self.row_angles():
            force += rolling.bearing_force(x, y, z, cage_angle, *args, a0, self.curvature_centre_distance())
            tangent += rolling.bearing_stiffness(x, y, z, cage_angle, *args, a0, self.curvature_centre_distance())
        return force, tangent

    def contact5(self, q, cage_angle):
        """(force and moments on the inner race (Fx, Fy, Fz, Mx, My), tangent -dF/dq 5x5) at the ring
        displacement and tilt q = (x, y, z, rx, ry), summed over the rows (gearnet.physics.rolling_tilt)."""
        t = TYPES[self.kind]
        force, tangent = np.zeros(5), np.zeros((5, 5))
        for a0, contacts in self.row_contacts():
            F, K = rolling_tilt.bearing_load(q, cage_angle, self.elements, self.hertz_constant(), self.exponent,
                                             self.law_clearance, a0, self.curvature_centre_distance(), contacts,
                                             tilt=t.tilt, axial=t.axial)
            force += F
            tangent += K
        return force, tangent

    def row_contacts(self) -> list:
        """[(contact angle of the row, its rolling_tilt.Contacts)] per row."""
        return [(a0, rolling_tilt.row_contacts(0.5 * self.pitch_diameter, axial, a0, self.roller_length or 0.0,
                                               self.slices))
                for a0, axial in row_layout(self.contact_angle, self.n_rows, self.row_spacing, self.arrangement)]

    def contact_table(self) -> list:
        """The kernel's rb_contact rows of this bearing: (axial, radius, share, row sign) per contact."""
        return [(a, r, w, 1.0 if a0 == self.contact_angle else -1.0)
                for a0, c in self.row_contacts() for a, r, w in zip(c.axial, c.radius, c.share)]

    def curvature_centre_distance(self) -> float:
        if not TYPES[self.kind].roller:
            return rolling.curvature_centre_distance(self.element_diameter, self.inner_conformity,
                                                     self.outer_conformity)
        return self.element_diameter  # line contact, alpha_0 = 0: A only scales the geometry

    def cage_speed(self, layout: Layout) -> float:
        """Absolute cage speed, rad/s."""
        w_body, w_other = layout.speed(self.body), layout.speed(self.other)
        w_in, w_out = (w_body, w_other) if self.inner_race == "body" else (w_other, w_body)
        return rolling.cage_speed(w_in, w_out, self.element_diameter, self.pitch_diameter, self.contact_angle)

    def load_direction_speed(self, layout: Layout) -> float:
        """Speed of the load direction: the carrier's for a bearing inside a rotating frame (a planet
        bearing), 0 for a support to ground or in fixed axes (gravity, fixed meshes)."""
        return layout.frame_speed(self.body) if self.other != GROUND else 0.0

    def frequencies(self, layout) -> dict:
        """{'cage': Hz, 'vc': Hz}: the cage speed and the varying-compliance frequency Z |f_cage - f_load|."""
        f_cage = self.cage_speed(layout) / (2 * math.pi)
        f_load = self.load_direction_speed(layout) / (2 * math.pi)
        return {"cage": abs(f_cage), "vc": rolling.vc_frequency(self.elements, f_cage, f_load)}

    def rows(self, layout: Layout) -> list:
        """Rows of d = inner - outer at the bearing's point (frame x, y and z; with tilt, then rx, ry)
        as {index: coefficient}. No axial location: the z row is empty (the elements never see z)."""
        inner = layout.bodies[self.body]
        offset = (0.0, 0.0)
        if self.other != GROUND:
            offset = (inner.position[0] - layout.bodies[self.other].position[0],
                      inner.position[1] - layout.bodies[self.other].position[1])
        bx, by, bz = layout.point_rows3(self.body, (0.0, 0.0), self.at)
        ox, oy, oz = layout.point_rows3(self.other, offset, self.axial_other)
        sign = 1.0 if self.inner_race == "body" else -1.0
        rows = [combine((sign, bx), (-sign, ox)), combine((sign, by), (-sign, oy)),
                combine((sign, bz), (-sign, oz)) if TYPES[self.kind].axial else {}]
        if self.sees_tilt(layout):
            (tx, ty), (sx, sy) = layout.tilt_rows(self.body), layout.tilt_rows(self.other)
            rows += [combine((sign, tx), (-sign, sx)), combine((sign, ty), (-sign, sy))]
        return rows

    # --- lowering and the kernel block gearnet.kernel.rolling -------------------------------------
    @classmethod
    def lower_block(cls, items, layout, choices):
        """Rows of d = inner - outer (3 per bearing, 5 where it sees tilt), the contact parameters and
        the five-row bearings' contacts. Group.data["rows"]: each bearing's slice of the dense rows."""
        names = [rb.name for rb in items]
        for rb in items:
            rb.tilt_rows = rb.sees_tilt(layout)
        rows = [rb.rows(layout) for rb in items]
        dof, w, dense = pack_rows([row for r in rows for row in r], layout.n)
        nrb, slots = len(items), dof.shape[1]
        row_dof, row_w = np.zeros((nrb, 5, slots), dtype=np.int64), np.zeros((nrb, 5, slots))
        rb_par = np.zeros((nrb, RB_NPAR))
        rb_int = np.zeros((nrb, RB_NINT), dtype=np.int64)
        spans, contacts, start = [], [], 0
        for b, rb in enumerate(items):
            k = len(rows[b])
            row_dof[b, :k], row_w[b, :k] = dof[start:start + k], w[start:start + k]
            spans.append(slice(start, start + k))
            start += k
            rb_par[b] = pack_rb_par(rb.hertz_constant(), rb.exponent, rb.law_clearance, rb.contact_angle,
                                    rb.curvature_centre_distance(), rb.cage_speed(layout) - layout.frame_speed(rb.body),
                                    rb.cage_phase, rb.damping_radial, rb.damping_axial, rb.damping_tilt, Z=rb.elements)
            rb_int[b, RB_Z], rb_int[b, RB_ROWS] = rb.elements, rb.n_rows
            if rb.tilt_rows:
                table = rb.contact_table()
                rb_int[b, RB_TILT], rb_int[b, RB_AXIAL] = 1, int(TYPES[rb.kind].axial)
                rb_int[b, RB_C0], rb_int[b, RB_NC] = len(contacts), len(table)
                contacts += table
        arrays = dict(rb_row_dof=row_dof, rb_row_w=row_w, rb_par=rb_par, rb_int=rb_int,
                      rb_contact=np.array(contacts, dtype=float).reshape(-1, RC_NCOL))
        return arrays, Group(cls, names, list(items), dense, {"rows": spans})

    def frame_stiffness(self, layout) -> list:
        """A radial (and tilt) damper to ground of a body in a turning frame acts on the inertial
        relative velocity R (d' + w J d): -c w J d in the frame (folded into K like a linear bearing's)."""
        w_frame = layout.frame_speed(self.body)
        if not (w_frame and self.other == GROUND):
            return []
        rows = self.rows(layout)
        dense = pack_rows(rows, layout.n)[2]
        K = dense[:2].T @ (self.damping_radial * w_frame * J) @ dense[:2]
        if len(rows) == 5:  # the tilt damper sees the frame turn as the radial one (a linear Bearing's)
            K += dense[3:].T @ (self.damping_tilt * w_frame * J) @ dense[3:]
        i, j = np.nonzero(K)
        return list(zip(i, j, K[i, j]))

    @staticmethod
    def block_rows(group, b) -> np.ndarray:
        """The dense rows (3 or 5 x n) of bearing b of a lowered group."""
        return group.rows[group.data["rows"][b]]

    @classmethod
    def contacts(cls, cm, group, q, t=0.0) -> dict:
        """{bearing: (force on the inner race, 3x3 or 5x5 tangent -dF/dd)} at q, the cage as at time t
        (the reference laws gearnet.physics.rolling_contact and rolling_tilt, analytic tangents)."""
        rb_par, tilt = cm.kernel.rb_par, cm.kernel.rb_int[:, RB_TILT]
        out = {}
        for b, rb in enumerate(group.items):
            d, ang = cls.block_rows(group, b) @ q, cage_angle(rb_par, b, t)
            out[rb.name] = rb.contact5(d, ang) if tilt[b] else rb.contact(*d, ang)
        return out

    @classmethod
    def tangent(cls, cm, group, q, t=0.0):
        K = np.zeros((len(q), len(q)))
        for b, (_, Kb) in enumerate(cls.contacts(cm, group, q, t).values()):
            B = cls.block_rows(group, b)
            K += B.T @ Kb @ B
        return K

    @classmethod
    def damping(cls, cm, group):
        c = np.concatenate([[rb.damping_radial, rb.damping_radial, rb.damping_axial, rb.damping_tilt,
                             rb.damping_tilt][:span.stop - span.start]
                            for rb, span in zip(group.items, group.data["rows"])])
        return group.rows.T @ (c[:, None] * group.rows)

    @classmethod
    def open_floor(cls, cm, group, q, floor):
        out = np.zeros((len(q), len(q)))
        for b, (_, Kb) in enumerate(cls.contacts(cm, group, q).values()):
            B = cls.block_rows(group, b)
            weak = np.diag(Kb) < floor
            out += B[weak].T @ B[weak] * floor
        return out

    @classmethod
    def static_loads(cls, cm, group, q) -> dict:
        return {"support_force": {name: force for name, (force, _) in cls.contacts(cm, group, q).items()}}

    @classmethod
    def post_pass(cls, cm, group, times, Y, recorded=None) -> PostPass:
        if recorded is not None:  # kept by the integrator, at the samples' first stages (gearnet.kernel.rk4)
            rb = recorded
        else:
            rb = np.zeros((len(times), len(group.names), RB_REC))
            rolling_channels_series(np.ascontiguousarray(times), np.ascontiguousarray(Y), cm.kernel, rb)
        tilt = cm.kernel.rb_int[:, RB_TILT]
        return PostPass(supports={name: (rb[:, b, :5], ["x", "y", "z", "rx", "ry"]) if tilt[b] else
                                  (rb[:, b, :3], ["x", "y", "z"]) for b, name in enumerate(group.names)},
                        channels={f"{name}.loaded_elements": rb[:, b, 5] for b, name in enumerate(group.names)})

    @classmethod
    def from_spec(cls, name, spec, errors, body=None, other=None, inner_race=None):
        """The bearing; `body`, `other`, `inner_race` given by a stage block override the spec
        (a planet's inner race is on the carrier pin, its outer race in the planet)."""
        p = cls.read(spec, errors)
        if p is None:
            return None
        body = body or p["body"]
        if body is None:
            errors.append(spec.error_here("missing key 'body'"))
            return None
        kc = raw = p["load_constant"]
        if kc is not None:
            try:
                kc = to_si(kc, "dimensionless")  # a number (SI): no bool, no NaN, no unit
            except UnitError:
                kc = math.nan
            if not 0 < kc <= MAX_LOAD_CONSTANT:
                got = str(raw).lower() if isinstance(raw, (bool, float)) else shown(raw)
                errors.append(spec.error("load_constant", f"{got} is not a positive number in SI (N/m^1.5 or "
                                                          f"N/m^(10/9)) of at most {MAX_LOAD_CONSTANT:g}"))
                return None
        kind = TYPES[p["kind"]]
        if kind.roller and kc is None and p["roller_length"] is None:
            errors.append(spec.error_here("a roller bearing needs load_constant or roller_length"))
            return None
        for key, message in type_errors(p):
            errors.append(spec.error(key, message))
            return None
        if p["element_diameter"] >= p["pitch_diameter"]:
            errors.append(spec.error("element_diameter", "must be smaller than the pitch diameter"))
            return None
        damping = p["damping"] or {}
        problem = damping_problem(p["kind"], damping)
        if problem:
            errors.append(spec.error("damping", problem))
            return None
        bearing = cls(name=name, body=body, other=other or p["other"], kind=p["kind"], elements=p["elements"],
                              element_diameter=p["element_diameter"], pitch_diameter=p["pitch_diameter"],
                              contact_angle=p["contact_angle"], clearance=p["clearance"], load_constant=kc,
                              inner_conformity=p["inner_conformity"], outer_conformity=p["outer_conformity"],
                              roller_length=p["roller_length"], youngs_modulus=p["youngs_modulus"],
                              poisson_ratio=p["poisson_ratio"], damping_radial=damping.get("x", damping.get("y", 0.0)),
                              damping_axial=damping.get("z", 0.0), inner_race=inner_race or p["inner_race"],
                              cage_phase=p["cage_phase"], n_rows=p["rows"], row_spacing=p["row_spacing"],
                              arrangement=p["arrangement"], axial_clearance=p["axial_clearance"],
                              slices=slices_of(p["kind"], p["slices"]), at=p["at"], other_at=p["other_at"],
                              damping_tilt=damping.get("rx", damping.get("ry", 0.0)),
                              dynamic_load_rating=p["dynamic_load_rating"],
                              static_load_rating=p["static_load_rating"], rating_factor=p["rating_factor"])
        return bearing if bearing._check_contact(spec, errors) else None

    def _check_contact(self, spec, errors) -> bool:
        """The Hertz load constant exists for this geometry (a located error otherwise)."""
        try:
            with np.errstate(all="ignore"):
                kc = self.hertz_constant()
        except (ValueError, ArithmeticError) as exc:
            kc, why = math.nan, f": {exc}"
        else:
            why = ""
        if not (math.isfinite(kc) and kc > 0):
            errors.append(spec.error_here(f"no Hertz load constant from this geometry{why}; give load_constant"))
            return False
        return True
