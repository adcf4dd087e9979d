"""What a run writes: the output channels, chosen by name patterns (the `outputs` section of an
assembly, `--channels` on the command line), cut from every chunk of a streamed run.

Patterns are fnmatch globs over the channel names of gearnet.output.channels (`*.force`, `stage1.*`,
`loads.*`), applied in order; a leading "!" takes the matches out again: `["*", "!*.velocity"]` is
everything but the velocities. A pattern that matches nothing is an error naming it.

Defaults: every channel for a run of up to LONG_RUN (60 s); a longer run leaves out the
velocities (LONG_RUN_CHANNELS), which double its output and which the loads, spectra and orbits
do not need. The assembly's `outputs.channels`, then the command line's `--channels`, override.

A chunk keeps the DOFs, meshes and connectors any of whose channels is selected, their other
channels NaN; the velocities are left out (Results.v None) when no velocity is selected, the mesh
arrays when no mesh channel is. The selected names go to the sinks in meta["channels"]: the
sinks that write channel by channel (.zarr, .csv, .parquet) write those alone.
"""
from __future__ import annotations

from dataclasses import replace

import numpy as np

from .channels import Layout
from .results import Results
from .sink import Sink

LONG_RUN = 60.0  # s: a run longer than this writes LONG_RUN_CHANNELS by default
LONG_RUN_CHANNELS = ("*", "!*.velocity")


def default_channels(t_end: float):
    """The output channel patterns of a run that names none (None: every channel)."""
    return list(LONG_RUN_CHANNELS) if t_end > LONG_RUN else None


def run_channels(asked, spec_outputs: dict, t_end: float):
    """The patterns a run writes: those asked for (the command line's), else the assembly's
    outputs.channels, else default_channels(t_end)."""
    if asked:
        return list(asked)
    if spec_outputs.get("channels"):
        return list(spec_outputs["channels"])
    return default_channels(t_end)


class OutputSelection:
    """Cut Results chunks to the channels of `names` (of `layout`), with a fixed plan of columns."""

    def __init__(self, layout: Layout, names):
        self.layout, self.names = layout, list(names)
        chosen = {layout.by_name[n] for n in self.names}
        fields = lambda f: {(c.key, c.column) for c in chosen if c.field == f}  # noqa: E731
        q, v = fields("q"), fields("v")
        self.dofs = [j for j, d in enumerate(layout.dof_names) if (d, j) in q or (d, j) in v]
        self.q_off = [i for i, j in enumerate(self.dofs) if (layout.dof_names[j], j) not in q]
        self.velocities = bool(v)
        self.v_off = [i for i, j in enumerate(self.dofs) if (layout.dof_names[j], j) not in v]
        force, dte = fields("mesh_force"), fields("mesh_dte")
        self.meshes = [j for j, m in enumerate(layout.mesh_names) if (m, j) in force or (m, j) in dte]
        self.force_off = [i for i, j in enumerate(self.meshes) if (layout.mesh_names[j], j) not in force]
        self.dte_off = [i for i, j in enumerate(self.meshes) if (layout.mesh_names[j], j) not in dte]
        support = fields("support_force")
        self.supports = {name: [j for j in range(len(dofs)) if (name, j) in support]
                         for name, dofs in layout.support_dofs.items()}
        self.supports = {k: cols for k, cols in self.supports.items() if cols}
        self.channels = [c.key for c in layout.channels if c.field == "channels" and c in chosen]

    def __call__(self, chunk: Results) -> Results:
        def cut(a, cols, off):
            out = np.asarray(a)[:, cols]
            if off:
                out[:, off] = np.nan
            return out
        has_mesh = chunk.mesh_force is not None and bool(self.meshes)
        return replace(
            chunk, dof_names=[chunk.dof_names[j] for j in self.dofs], q=cut(chunk.q, self.dofs, self.q_off),
            v=cut(chunk.v, self.dofs, self.v_off) if self.velocities else None,
            mesh_names=[chunk.mesh_names[j] for j in self.meshes] if has_mesh else [],
            mesh_force=cut(chunk.mesh_force, self.meshes, self.force_off) if has_mesh else None,
            mesh_dte=cut(chunk.mesh_dte, self.meshes, self.dte_off) if has_mesh else None,
            support_force={k: np.asarray(chunk.support_force[k])[:, cols] for k, cols in self.supports.items()},
            support_dofs={k: [chunk.support_dofs[k][j] for j in cols] for k, cols in self.supports.items()},
            channels={k: chunk.channels[k] for k in self.channels})


class SelectedSink(Sink):
    """A sink that receives the chunks cut to a selection, while the other sinks of the same run
    get every channel (a sweep case's store beside its statistics)."""

    def __init__(self, inner: Sink, selection: "OutputSelection | None"):
        self.inner, self.selection, self.path = inner, selection, inner.path

    def check(self, option=None) -> None:
        self.inner.check(option or self.option)

    def open(self, info, meta: dict) -> None:
        meta = dict(meta or {})
        if self.selection is not None:
            meta["channels"] = self.selection.names
        self.inner.open(info, meta)

    def write(self, chunk: Results) -> None:
        self.inner.write(chunk if self.selection is None else self.selection(chunk))

    def close(self, status: str):
        return self.inner.close(status)

    def abort(self) -> None:
        self.inner.abort()


def output_selection(layout: Layout, patterns) -> OutputSelection | None:
    """The selection of `patterns` over the channels of `layout` (None: everything, no cut);
    KeyError naming a pattern that matches nothing."""
    if patterns is None:
        return None
    names = [c.name for c in layout.select(patterns)]
    return None if names == layout.names else OutputSelection(layout, names)
