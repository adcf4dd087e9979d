"""The recording's layout (blueprint): tabs Overview, Time series, Meshes & bearings, Spectra,
Orbits, from the sections the other parts logged."""
from __future__ import annotations

import rerun.blueprint as rrb

from .style import TIMELINE, entity


def key_channels(channels, most=3):
    """The channels for the overview: wind first, then loads, else the first ones."""
    rank = sorted(range(len(channels)), key=lambda i: (
        0 if channels[i][1].startswith("wind.") else 1 if channels[i][1].startswith("loads.") else 2, i))
    return [channels[i] for i in rank[:most]]


def _overview(s):
    sch = s["schematic"]
    schematic_view = rrb.Spatial2DView(origin=sch["origin"], name=sch["name"], visual_bounds=sch["bounds"])
    side = [rrb.GraphView(origin="graph", name="Component graph (connectors as small nodes)")]
    if s["meshes"]:
        side.append(rrb.TimeSeriesView(origin="meshes/force", name="Mesh forces [kN]"))
    if "shafts" in s["supports"]:
        side.append(rrb.TimeSeriesView(origin="supports/shafts", name="Shaft torques [kN m]"))
    bottom = [rrb.TextDocumentView(origin="info", name="Run")]
    key = key_channels(s["channels"])
    if key:
        bottom.append(rrb.Vertical(*[rrb.TimeSeriesView(origin=e, name=f"{name} [SI]") for e, name in key]))
    side.append(rrb.Horizontal(*bottom))
    return rrb.Horizontal(schematic_view, rrb.Vertical(*side, row_shares=[3, 2, 2, 3][:len(side)]),
                          column_shares=[3, 2], name="Overview")


def _time_series(s):
    tabs = [rrb.Grid(*[rrb.TimeSeriesView(origin=e, name=f"{body} DOFs") for e, body in items], name=group)
            for group, items in s["dofs"].items()]
    if s["channels"]:
        tabs.append(rrb.Grid(*[rrb.TimeSeriesView(origin=e, name=name) for e, name in s["channels"]],
                             name="channels"))
    return rrb.Tabs(*tabs, name="Time series")


def _meshes_and_bearings(s):
    views = []
    for group in s["meshes"]:
        views.append(rrb.TimeSeriesView(origin=entity("meshes", "force", group), name=f"{group} mesh forces [kN]"))
        if s["mesh_dte"]:
            views.append(rrb.TimeSeriesView(origin=entity("meshes", "dte", group), name=f"{group} DTE [um]"))
    for group in s["supports"]:
        unit = "torques [kN m]" if group == "shafts" else "forces [kN]"
        views.append(rrb.TimeSeriesView(origin=entity("supports", group), name=f"{group} support {unit}"))
    return rrb.Grid(*views, name="Meshes & bearings") if views else None


def _spectra(s):
    tabs = []
    for name, charts, docs in s["spectra"]:
        bars = [rrb.BarChartView(origin=e, name=title) for e, title in charts]
        texts = [rrb.TextDocumentView(origin=e, name=title) for e, title in docs]
        if bars:
            tabs.append(rrb.Horizontal(rrb.Vertical(*bars), rrb.Vertical(*texts), column_shares=[3, 2], name=name))
        else:
            tabs.append(rrb.Vertical(*texts, name=name))
    return rrb.Tabs(*tabs, name="Spectra") if tabs else None


def blueprint(s) -> rrb.Blueprint:
    """s: the sections {dofs, meshes, mesh_dte, supports, channels, spectra, orbits, schematic}."""
    tabs = [_overview(s), _time_series(s)]
    for tab in (_meshes_and_bearings(s), _spectra(s)):
        if tab is not None:
            tabs.append(tab)
    if s["orbits"]:
        tabs.append(rrb.Grid(*[rrb.Spatial2DView(origin=o, name=n, visual_bounds=b) for o, n, b in s["orbits"]],
                             name="Orbits"))
    return rrb.Blueprint(rrb.Tabs(*tabs, active_tab=0), rrb.BlueprintPanel(state="collapsed"),
                         rrb.SelectionPanel(state="collapsed"), rrb.TimePanel(state="collapsed", timeline=TIMELINE))
