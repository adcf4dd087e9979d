"""The sweep file (SWEEP.yaml): a base assembly, overrides for every case, a grid and/or a list of
cases, run settings, outputs and the analysed window. Read into a SweepSpec, every problem located
(file, line, key) and reported at once, as for an assembly::

    name: ren2015_seeds                        # default: the file's stem
    base: ../assemblies/ren2015_wind_turbine.yaml   # relative to this file, or a bundled assembly name
    set:                                       # overrides for every case (KEY: VALUE as with --set)
      loads.rotor_torque.wind.duration: 600 s
    grid:                                      # the cartesian product of these values (last key fastest)
      loads.rotor_torque.wind.mean: [8 m/s, 10 m/s, 12 m/s]
      loads.rotor_torque.wind.seed: [1, 2, 3, 4, 5, 6]
      # or files: {glob: openfast/*.outb} (relative to this file), a case per file in name order
    cases:                                     # and/or a list: each a mapping of overrides, with an
      - label: cut-out wind                    # optional label, run, outputs and analysis of its own
        loads.rotor_torque.wind.mean: 25 m/s
        run: {dt: 5e-6 s}
    run: {t_end: 600 s, dt: 1e-5 s, output_dt: 1e-3 s, method: rk4}
    outputs: {store: false, channels: ["*.theta", "mesh*.force", "wind.speed"]}
    analysis: {skip: 60 s, woehler_exponents: [3, 10]}   # the start-up left out; the DELs' S-N slopes
    batch: 8                                   # cases integrated together, at most (rk4; 1: each alone)

The cases are the grid's points followed by the listed ones. Later overrides win: `set`, then the
grid point, then the case's own keys. A case's run settings are its `run:`, else the sweep's `run:`,
else the assembly's own `run:` section (after the case's overrides), else gearnet's defaults.
"""
from __future__ import annotations

import itertools
import os
from dataclasses import dataclass, field
from pathlib import Path

from ..assembly.bundled import bundled_assemblies, resolve_assembly
from ..assembly.parse import RUN_PARAMS
from ..errors import SpecError, SpecErrors
from ..input.overrides import Override, plain
from ..input.params import Param, nonnegative, read_params
from ..input.suggest import did_you_mean
from ..input.units import shown
from ..input.yamlio import TOP as TOP_OF_FILE
from ..input.yamlio import LocatedList, LocatedMap, load_yaml, parse_yaml, read_input_file
from ..run_settings import METHODS

TOP = ("name", "description", "base", "set", "grid", "cases", "run", "outputs", "analysis", "batch")
RUN = {  # the ranges of an assembly's run section (gearnet.assembly.parse.RUN_PARAMS)
    "t_end": Param("time", None, check=RUN_PARAMS["t_end"].check),
    "dt": Param("time", None, check=RUN_PARAMS["dt"].check, doc="rk4 step"),
    "output_dt": Param("time", None, check=RUN_PARAMS["output_dt"].check, doc="sample interval of the results"),
    "method": Param(kind="choice", default=None, choices=tuple(METHODS)),
    "rtol": Param("dimensionless", None, check=RUN_PARAMS["rtol"].check,
                  doc="relative tolerance of an error-controlled method"),
    "atol": Param("length", None, check=RUN_PARAMS["atol"].check,
                  doc="absolute tolerance of an error-controlled method, m and rad"),
}
OUTPUTS = {
    "store": Param(kind="bool", default=None,
                   doc="write each case's channels (outputs.channels) to its own .zarr store"),
    "channels": Param(kind="any", default=None,
                      doc="name patterns of the channels in the table (fnmatch, in order; a leading ! leaves out)"),
}
ANALYSIS = {"skip": Param("time", None, check=nonnegative,
                          doc="start-up time left out of the statistics (at most 90 % of the run)"),
            "woehler_exponents": Param(kind="list", default=None,
                                       doc="S-N slopes m of the damage-equivalent loads (default 3, 5, 8, 10)")}
CASE_RESERVED = ("label", "run", "outputs", "analysis")  # the other keys of a case are overrides
MAX_GLOB_FILES = 10_000  # files of one {glob: PATTERN} axis of the grid


@dataclass
class CaseSpec:
    """One case as the sweep file gives it, before the assembly is read."""

    index: int
    label: str
    overrides: list  # Override, in the order they apply: set, grid point, the case's own
    values: dict  # {key: value} of the keys that vary (the grid's and the listed cases'), as written
    run: dict = field(default_factory=dict)  # the sweep's run settings updated by the case's (SI; None: not given)
    outputs: dict = field(default_factory=dict)
    analysis: dict = field(default_factory=dict)
    where: tuple = (None, None, None)  # (file, line, key) of the case in the sweep file


@dataclass
class SweepSpec:
    name: str
    file: str
    description: str
    base: str  # the assembly file
    base_text: str
    cases: list  # CaseSpec
    varied: list  # the keys that vary, in the order they first appear
    batch: int | None = None  # cases integrated together, at most (gearnet.sweep.batch; None: the default)


def load_sweep(path) -> SweepSpec:
    """Read and check a sweep file (SpecErrors with every problem)."""
    file = str(path)
    doc = load_yaml(file)
    errors: list = []
    if not isinstance(doc, LocatedMap):
        raise SpecErrors([SpecError("expected a mapping at the top of the sweep file", file, 1, TOP_OF_FILE)])
    for key in doc:
        if key not in TOP:
            errors.append(doc.error(key, f"unknown key{did_you_mean(key, TOP)}; a sweep has {', '.join(TOP)}"))
    base, base_text = _base(doc, file, errors)
    run = read_params(_map(doc, "run", errors), RUN, errors)
    outputs = read_params(_map(doc, "outputs", errors), OUTPUTS, errors)
    _check_channels(doc.get("outputs"), errors)
    analysis = read_params(_map(doc, "analysis", errors), ANALYSIS, errors)
    common = [Override(str(k), plain(v), file, m.key_line(k), "set.") for m in [_map(doc, "set", errors)]
              for k, v in m.items()]
    points = _grid(_map(doc, "grid", errors), errors, Path(base).parent if base else None)
    listed = _cases(doc, errors)
    batch = _batch(doc, errors)
    if errors:
        raise SpecErrors(errors)
    varied = list(dict.fromkeys([o.key for o in (points[0] if points else [])] +
                                [o.key for c in listed for o in c["overrides"]]))
    cases = []
    grid_where = doc.where("grid") if "grid" in doc else doc.where("cases")
    for point in points:
        cases.append(CaseSpec(len(cases), _label(point), common + point, {o.key: o.value for o in point},
                              dict(run), dict(outputs), dict(analysis), grid_where))
    for c in listed:
        own = c["overrides"]
        cases.append(CaseSpec(len(cases), c["label"] or _label(own), common + own, {o.key: o.value for o in own},
                              _update(run, c["run"]), _update(outputs, c["outputs"]), _update(analysis, c["analysis"]),
                              c["where"]))
    if not cases:
        cases.append(CaseSpec(0, "base", common, {}, dict(run), dict(outputs), dict(analysis), doc.where("base")))
    name = doc.get("name", Path(file).stem)
    return SweepSpec(name=str(name), file=file, description=str(doc.get("description", "") or ""), base=base,
                     base_text=base_text, cases=cases, varied=varied, batch=batch)


def _batch(doc, errors) -> int | None:
    """The sweep file's `batch:` (cases integrated together, at most): a whole number, at least 1."""
    value = doc.get("batch")
    if value is None:
        return None
    if isinstance(value, bool) or not isinstance(value, int) or value < 1:
        errors.append(doc.error("batch", f"expected a whole number of cases, at least 1 (1: every case alone), "
                                         f"got {shown(str(value), 60)!r}"))
        return None
    return value


def _base(doc, file, errors):
    """(the base assembly's path, its text): relative to the sweep file, else a bundled assembly."""
    base = doc.get("base")
    if not isinstance(base, str) or not base:
        errors.append(doc.error("base", "give the base assembly: a path relative to this file or a bundled "
                                        "assembly's name") if "base" in doc else
                      SpecError("missing key (the assembly the cases change)", file, doc.line or 1, "base"))
        return "", ""
    candidate = Path(file).parent / base
    path = candidate if candidate.is_file() else Path(resolve_assembly(base))
    if not path.is_file():
        hint = did_you_mean(Path(base).stem, bundled_assemblies())
        errors.append(doc.error("base", f"file not found: {base} (relative to {Path(file).parent or '.'}; "
                                        f"or a bundled assembly{hint})"))
        return "", ""
    if path.suffix.lower() not in (".yaml", ".yml"):
        errors.append(doc.error("base", f"{shown(base, 240)!r} is not an assembly file (.yaml)"))
        return "", ""
    try:
        text = read_input_file(path, what="assembly file").decode("utf-8")
        assembly = parse_yaml(text, str(path))
    except SpecError as exc:  # located in the base file
        errors.append(exc)
        return "", ""
    except UnicodeDecodeError:
        errors.append(doc.error("base", f"{shown(base, 240)!r} is not UTF-8 text"))
        return "", ""
    if not isinstance(assembly, LocatedMap):  # never a bundled assembly's name: the base is a file's content
        errors.append(doc.error("base", f"{shown(base, 240)!r}: expected an assembly (a mapping of keys at the "
                                        f"top of the file)"))
        return "", ""
    return str(path), text


def _grid(grid: LocatedMap, errors, base_dir=None) -> list:
    """The grid's points: lists of Overrides, the last key varying fastest."""
    axes = []
    for key, values in grid.items():
        if isinstance(values, LocatedMap) and "glob" in values:
            axis = _glob_axis(grid, key, values, errors, base_dir)
            if axis:
                axes.append(axis)
            continue
        if not isinstance(values, LocatedList) or not values:
            errors.append(grid.error(key, "expected a non-empty list of values, e.g. [8 m/s, 10 m/s]"))
            continue
        axes.append([Override(str(key), plain(v), grid.file, values.item_line(i), "grid.")
                     for i, v in enumerate(values)])
    return [list(p) for p in itertools.product(*axes)] if axes else []


def _glob_axis(grid, key, values, errors, base_dir) -> list:
    """A grid axis of files: `{glob: PATTERN}` (relative to the sweep file), one value a file in
    name order, each written relative to the base assembly (as a `file:` key in it is read)."""
    pattern = values["glob"]
    if set(values) != {"glob"} or not isinstance(pattern, str) or not pattern.strip():
        errors.append(grid.error(key, "expected {glob: PATTERN}, e.g. {glob: openfast/*.outb}, or a list of values"))
        return []
    folder = Path(grid.file).parent if grid.file else Path(".")
    root, rest = (Path(Path(pattern).anchor), str(Path(pattern).relative_to(Path(pattern).anchor))) \
        if Path(pattern).is_absolute() else (folder, pattern)
    try:
        found = sorted(p for p in root.glob(rest) if p.is_file())
    except (ValueError, NotImplementedError, OSError) as exc:
        errors.append(values.error("glob", f"{shown(pattern, 240)!r} is not a file pattern ({exc})"))
        return []
    if not found:
        errors.append(values.error("glob", f"{shown(pattern, 240)!r} matches no file (relative to {folder})"))
        return []
    if len(found) > MAX_GLOB_FILES:
        errors.append(values.error("glob", f"{shown(pattern, 240)!r} matches {len(found)} files, over the limit "
                                           f"of {MAX_GLOB_FILES} cases of one axis"))
        return []
    line = values.key_line("glob")
    return [Override(str(key), os.path.relpath(p, base_dir) if base_dir else str(p), grid.file, line, "grid.")
            for p in found]


def _cases(doc, errors) -> list:
    raw = doc.get("cases")
    if raw is None:
        return []
    if not isinstance(raw, LocatedList):
        errors.append(doc.error("cases", "expected a list of cases, each a mapping of KEY: VALUE"))
        return []
    out = []
    for i, case in enumerate(raw):
        if not isinstance(case, LocatedMap):
            errors.append(raw.error(i, "expected a mapping of KEY: VALUE (and optional label, run, outputs)"))
            continue
        prefix = f"cases[{i}]."
        overrides = [Override(str(k), plain(v), case.file, case.key_line(k), prefix)
                     for k, v in case.items() if k not in CASE_RESERVED]
        label = case.get("label")
        if label is not None and not isinstance(label, (str, int, float)):
            errors.append(case.error("label", "expected a short text"))
        _check_channels(case.get("outputs"), errors)
        out.append({"overrides": overrides, "label": None if label is None else str(label),
                    "run": read_params(_map(case, "run", errors), RUN, errors),
                    "outputs": read_params(_map(case, "outputs", errors), OUTPUTS, errors),
                    "analysis": read_params(_map(case, "analysis", errors), ANALYSIS, errors),
                    "where": raw.where(i)})
    return out


def _check_channels(outputs, errors):
    if not isinstance(outputs, LocatedMap) or outputs.get("channels") is None:
        return
    pats = outputs["channels"]
    if not (isinstance(pats, list) and pats and all(isinstance(p, str) for p in pats)):
        errors.append(outputs.error("channels", "expected a list of name patterns, e.g. ['*.theta', 'wind.speed']"))


def _update(base: dict, own: dict) -> dict:
    return {**base, **{k: v for k, v in own.items() if v is not None}}


def _label(overrides) -> str:
    """'mean=8 m/s, seed=1': each varied key's last part and its value."""
    return ", ".join(f"{o.key.rsplit('.', 1)[-1]}={_text(o.value)}" for o in overrides) or "base"


def _text(value) -> str:
    if isinstance(value, str):
        return value
    import yaml
    return yaml.safe_dump(value, default_flow_style=True, width=1000).strip().removesuffix("\n...").strip()


def _map(doc, key, errors) -> LocatedMap:
    value = doc.get(key)
    if value is None:
        return LocatedMap(file=doc.file, line=doc.line, path=key if not doc.path else f"{doc.path}.{key}")
    if not isinstance(value, LocatedMap):
        errors.append(doc.error(key, "expected a mapping"))
        return LocatedMap(file=doc.file, line=doc.line, path=key)
    return value
