"""Nominal centres of every body in the inertial x-y plane (for schematics and plots).

Gears of a fixed-axis mesh sit a centre distance apart along the mesh's centre line; bodies
joined by a shaft share an axis; the members of a planetary stage sit about the stage centre,
planets on the carrier radius. Bodies reached by none of these sit at the origin.
"""
from __future__ import annotations

import math

import networkx as nx
import numpy as np

from ..components.mesh import Mesh
from ..components.support import Shaft
from .layout import GROUND


def body_positions(spec) -> dict:
    """{body: (x, y)} in metres at t = 0."""
    g = nx.Graph()
    g.add_nodes_from(spec.bodies)
    offsets = {}
    for con in spec.connectors.values():
        a, b = con.ports
        if isinstance(con, Mesh) and con.carrier is None:
            gi, gj = spec.bodies[a], spec.bodies[b]
            dist = gj.pitch_radius - gi.pitch_radius if gj.internal else gi.pitch_radius + gj.pitch_radius
            e = np.array([math.cos(con.center_line_angle), math.sin(con.center_line_angle)])
            # internal: the line runs from the ring to the planet
            vec = -dist * e if gj.internal else dist * e
        elif b != GROUND and spec.bodies[a].stage is not None and spec.bodies[a].stage == spec.bodies[b].stage:
            vec = np.subtract(spec.bodies[b].position, spec.bodies[a].position)
        elif isinstance(con, Shaft):
            vec = np.zeros(2)
        else:
            continue
        g.add_edge(a, b)
        offsets[(a, b)] = vec
        offsets[(b, a)] = -vec
    pos = {}
    for comp in nx.connected_components(g):
        root = next(n for n in spec.bodies if n in comp)
        pos[root] = np.zeros(2)
        for a, b in nx.bfs_edges(g, root):
            pos[b] = pos[a] + offsets[(a, b)]
    return {n: tuple(float(c) for c in pos.get(n, (0.0, 0.0))) for n in spec.bodies}
