"""The component graph: bodies as nodes, each connector as a small node on its edge.

    graph    GraphNodes + GraphEdges (static)

GraphEdges carry no labels in Rerun 0.41, hence the connector nodes, labelled "<name> (<type>)".
Positions from a Kamada-Kawai layout (deterministic), y-down.
"""
from __future__ import annotations

import networkx as nx
import rerun as rr

from .style import KIND_COLORS, PALETTE

GRAPH_SCALE = 450.0


def log_graph(rec, info):
    ids, labels, colors, radii = [], [], [], []
    for name, kind in info.graph_nodes:
        ids.append(name)
        labels.append(name)
        colors.append(KIND_COLORS.get(kind, PALETTE[0]))
        radii.append(12.0)
    edges = []
    for a, b, key, kind in info.graph_edges:
        cid = f"connector:{key}"
        ids.append(cid)
        labels.append(f"{key} ({kind})")
        colors.append(KIND_COLORS.get(kind, PALETTE[7]))
        radii.append(5.0)
        edges += [(a, cid), (cid, b)]
    h = nx.Graph()
    h.add_nodes_from(ids)
    h.add_edges_from(edges)
    try:
        layout = nx.kamada_kawai_layout(h, scale=GRAPH_SCALE)
    except Exception:  # pragma: no cover - no scipy, or a degenerate graph
        layout = nx.circular_layout(h, scale=GRAPH_SCALE)
    positions = [(1.8 * float(layout[i][0]), -float(layout[i][1])) for i in ids]  # wide views
    rec.log("graph", rr.GraphNodes(ids, labels=labels, colors=colors, radii=radii, show_labels=True,
                                   positions=positions),
            rr.GraphEdges(edges, graph_type="undirected"), static=True)
