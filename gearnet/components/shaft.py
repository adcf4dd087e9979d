"""`Shaft`: a torsional spring-damper between two bodies turning at the same nominal speed.
Constant and linear, so it is folded into the stiffness and damping matrices once."""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..input.params import Param, nonnegative, positive
from ..layout import Layout
from ..output.channel_spec import ChannelSpec
from .base import Connector, SinkHint, between_ports

SHAFT_PARAMS = {
    "between": Param(kind="any", doc="[body_a, body_b], both with a theta DOF"),
    "stiffness": Param("torsional_stiffness", check=positive, doc="torsional stiffness k, N m/rad"),
    "damping": Param("torsional_damping", None, check=nonnegative, doc="N m s/rad; default from damping_ratio"),
    "damping_ratio": Param("dimensionless", 0.02, check=nonnegative,
                           doc="zeta of the two-inertia mode: c = 2 zeta sqrt(k J_a J_b / (J_a + J_b))"),
}


def torsional_damping(stiffness, damping_ratio, ja, jb) -> float:
    """c = 2 zeta sqrt(k J_a J_b / (J_a + J_b)): the ratio zeta of the two-inertia mode."""
    return 2 * damping_ratio * math.sqrt(stiffness * ja * jb / (ja + jb))


@dataclass
class Shaft(Connector):
    name: str
    body_a: str
    body_b: str
    stiffness: float = 0.0  # N m/rad
    damping: float | None = None  # N m s/rad; None: from damping_ratio
    damping_ratio: float = 0.0

    type_name = "Shaft"
    summary = "torsional shaft: spring-damper between the theta of two bodies at one nominal speed"
    schema = SHAFT_PARAMS
    port_dofs = ("theta",)
    transmits_torque = True  # its .T: the torque transmitted, positive in the direction of power flow
    sink = SinkHint(group="shafts", unit="N m", schematic="link", staged=False)
    channels = (ChannelSpec("{name}.T", "N m", "torque",
                            "{name} torque transmitted (positive in the direction of power flow)", "support_force",
                            "theta", fatigue="shaft torque", load_duration=True),)

    @classmethod
    def from_spec(cls, name, spec, errors):
        """The shaft (or a subclass: every schema key but `between` is a field of the same name)."""
        pair = between_ports(spec, errors)
        p = cls.read(spec, errors)
        if pair is None or p is None:
            return None
        return cls(name=name, body_a=pair[0], body_b=pair[1], **{k: v for k, v in p.items() if k != "between"})

    @property
    def ports(self):
        return (self.body_a, self.body_b)

    @property
    def support_dofs(self):
        return ["theta"]

    def check(self, bodies) -> list:
        return [("between", f"{b!r} has no theta DOF for a {self.type_name}") for b in self.ports
                if "theta" not in bodies[b].dofs]

    def speed_constraint(self, bodies):
        return {self.body_a: 1.0, self.body_b: -1.0}

    def centre_offset(self, bodies):
        return np.zeros(2)  # the two bodies share an axis

    def damping_coefficient(self, layout: Layout) -> float:
        if self.damping is not None:
            return self.damping
        return torsional_damping(self.stiffness, self.damping_ratio, layout.bodies[self.body_a].inertia,
                                 layout.bodies[self.body_b].inertia)

    def matrices(self, layout: Layout):
        B = np.zeros((1, layout.n))
        B[0, layout.dof(self.body_a, "theta")] = 1.0
        B[0, layout.dof(self.body_b, "theta")] = -1.0
        return B, np.array([[self.stiffness]]), np.array([[self.damping_coefficient(layout)]])
