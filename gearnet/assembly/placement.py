"""Nominal centres of every body in the inertial x-y plane (for schematics and plots).

A connector may fix where its two bodies sit relative to each other (`centre_offset`: gears of a
fixed-axis mesh a centre distance apart along the mesh's centre line, bodies joined by a shaft on
one axis); the members of a planetary stage sit about the stage centre, planets on the carrier
radius. Bodies reached by none of these sit at the origin.
"""
from __future__ import annotations

import networkx as nx
import numpy as np

from ..layout import GROUND


def body_positions(spec) -> dict:
    """{body: (x, y)} in metres at t = 0."""
    g = nx.Graph()
    g.add_nodes_from(spec.bodies)
    offsets = {}
    for con in spec.connectors.values():
        a, b = con.ports
        vec = None if GROUND in (a, b) else con.centre_offset(spec.bodies)
        if vec is None:
            if b == GROUND or spec.bodies[a].stage is None or spec.bodies[a].stage != spec.bodies[b].stage:
                continue
            vec = np.subtract(spec.bodies[b].position, spec.bodies[a].position)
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
