"""DOF addressing and the placed bodies: what connectors need to lower themselves."""
from __future__ import annotations

from .input.params import DOF_TYPES
from .physics.frames import rot

GROUND = "ground"


class Layout:
    """Bodies placed in their frames, their nominal speeds, and the index of every named DOF.

    DOF names are `<body>.<dof>` (`stage1.planet2.theta`); the order is the bodies' order, then
    x, y, z, theta. The same names are the result columns and the recording's entity paths.
    """

    def __init__(self, bodies: dict, speeds: dict):
        self.bodies = bodies
        self.speeds = speeds
        self.dof_names = []
        self.index = {}
        for name, body in bodies.items():
            for d in DOF_TYPES:
                if d in body.dofs:
                    self.index[(name, d)] = len(self.dof_names)
                    self.dof_names.append(f"{name}.{d}")
        self.n = len(self.dof_names)

    def dof(self, body: str, d: str):
        """Index of a DOF, or None where the body lacks it (or is ground)."""
        return self.index.get((body, d))

    def single(self, body: str, d: str) -> dict:
        """The row {index: 1.0} of one DOF, or {} where the body lacks it (or is ground)."""
        i = self.dof(body, d)
        return {} if i is None else {i: 1.0}

    def speed(self, body: str) -> float:
        return 0.0 if body == GROUND else self.speeds.get(body, 0.0)

    def frame_speed(self, body: str) -> float:
        """Nominal angular speed of the frame that holds the body's translations."""
        if body == GROUND:
            return 0.0
        frame = self.bodies[body].frame
        return 0.0 if frame is None else self.speeds.get(frame, 0.0)

    def point_rows(self, body: str, offset) -> tuple[list, list]:
        """Rows (frame x and y components) of the displacement of the body's point at `offset`
        (from its centre, frame coordinates): u + theta z x offset, as {dof index: coefficient}."""
        rx, ry = {}, {}
        if body == GROUND:
            return rx, ry
        b = self.bodies[body]
        r = rot(b.axis_angle)
        ix, iy, it = self.dof(body, "x"), self.dof(body, "y"), self.dof(body, "theta")
        if ix is not None:
            rx[ix] = rx.get(ix, 0.0) + r[0, 0]
            ry[ix] = ry.get(ix, 0.0) + r[1, 0]
            rx[iy] = rx.get(iy, 0.0) + r[0, 1]
            ry[iy] = ry.get(iy, 0.0) + r[1, 1]
        if it is not None and (offset[0] or offset[1]):
            # z x offset = (-offset_y, offset_x)
            rx[it] = rx.get(it, 0.0) - offset[1]
            ry[it] = ry.get(it, 0.0) + offset[0]
        return rx, ry


def combine(*terms) -> dict:
    """sum of coefficient * row, rows as {index: coefficient}."""
    out = {}
    for coef, row in terms:
        for k, v in row.items():
            out[k] = out.get(k, 0.0) + coef * v
    return {k: v for k, v in out.items() if v != 0.0}
