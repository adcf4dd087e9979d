"""YAML -> component objects: bodies, connectors and loads, with library parts and stage blocks.

Every problem is collected and raised together as SpecErrors, each naming file, line and key.
"""
from __future__ import annotations

import os
from dataclasses import dataclass, field
from pathlib import Path

from ..components import registry
from ..components.gear_profile import warn_shift_limits
from ..components.lubrication import read_lubrication
from ..errors import SpecError, SpecErrors
from ..input.assumed import assumed_entries
from ..input.overrides import apply_overrides
from ..input.params import Param, nonnegative, quantity, read_params, within
from ..input.suggest import did_you_mean
from ..input.units import UnitError, shown
from ..input.yamlio import TOP, LocatedList, LocatedMap, deep_merge, load_yaml, located_from_python
from ..layout import GROUND
from ..run_settings import DEFAULT_METHOD, DEFAULT_RTOL, METHODS, RANGES, resolve_run_settings
from .beams import check_stations_used, expand_beams, failed_beam
from .bundled import LIBRARY_DIR, resolve_assembly
from .planetary import drop_free_axial, expand_planetary, warn_free_tilt
from .run_length import file_speed, file_t_end

TOP_KEYS = {"name", "description", "library", "options", "speed", "bodies", "stages", "connectors", "loads", "run",
            "outputs", "reference", "lubrication"}
RUN_PARAMS = {  # defaults, ranges and the methods: gearnet.run_settings, which resolves them
    "t_end": Param("time", None, check=within(0, RANGES["t_end"][1], "s", lo_open=True), doc="end time (default 1 s)"),
    "dt": Param("time", None, check=within(*RANGES["dt"]), doc="rk4 step (default 1e-5 s; rk4 only)"),
    "output_dt": Param("time", None, check=within(*RANGES["output_dt"]), doc="output interval (default 1e-4 s)"),
    "spectrum_skip": Param("time", None, check=nonnegative, doc="start-up time left out of spectra"),
    "method": Param(kind="choice", default=None, choices=tuple(METHODS),
                    doc=f"integrator (default: {DEFAULT_METHOD}; dt is rk4's, rtol and atol the others')"),
    "rtol": Param("dimensionless", None, check=within(*RANGES["rtol"][:2]),
                  doc=f"relative tolerance of an error-controlled method (default {DEFAULT_RTOL:g}; scipy's 1e-8)"),
    "atol": Param("length", None, check=within(*RANGES["atol"]),
                  doc="absolute tolerance on displacements (m) and rotations (rad) of an error-controlled method; "
                      "velocities: times 2 pi f_max of the meshes (default rtol * 1e-5)"),
}
OUTPUT_PARAMS = {
    "channels": Param(kind="patterns", default=None,
                      doc="channel name patterns, in order, '!' takes out (default: all; runs over 60 s: all but "
                          "the velocities)"),
    "interval": Param("time", None, check=within(1e-9, 100, "s"),
                      doc="sample interval of the outputs (the same setting as run.output_dt)"),
    "precision": Param(kind="choice", default="float64", choices=("float64", "float32"),
                       doc="of the samples a .zarr store holds: float32 halves its size (about 7 digits); "
                           "the time stays float64"),
}
OPTION_PARAMS = {
    "gravity": Param(kind="bool", default=True),
    "dofs": Param(kind="dofs", default=("x", "y", "z", "theta")),
    "gravity_acceleration": Param("acceleration", 9.81, check=within(0, 1000, "m/s^2")),
}
SPEED_PARAMS = {"body": Param(kind="str"),
                "value": Param(kind="any", doc="angular velocity (rpm, rad/s), or operating_curve: the rotor speed "
                                               "of the body's WindTorque operating curve at its mean wind, or "
                                               "openfast: the mean rotor speed of the body's OpenFASTLoads file")}


@dataclass
class Spec:
    """The drivetrain as authored: component objects, before placement and lowering."""

    name: str
    file: str
    bodies: dict = field(default_factory=dict)  # name -> Body
    connectors: dict = field(default_factory=dict)  # name -> Connector
    loads: dict = field(default_factory=dict)  # name -> Load
    stages: dict = field(default_factory=dict)  # name -> StageInfo
    beams: dict = field(default_factory=dict)  # name -> BeamShaft (expanded into its nodes and elements)
    input_speed: tuple | None = None  # (body, rad/s)
    gravity: float = 9.81  # 0 when off
    where: dict = field(default_factory=dict)  # component name -> LocatedMap it came from
    name_where: dict = field(default_factory=dict)  # component name -> (file, line, key) of the name itself
    failed: set = field(default_factory=set)  # names written but not built (their errors are reported)
    failed_ports: set = field(default_factory=set)  # bodies named by connectors that were not built
    description: str = ""
    run: dict = field(default_factory=dict)  # the run section as given (t_end, dt, output_dt, method, ...), SI
    run_where: dict = field(default_factory=dict)  # run key -> (file, line, key) where it is written
    outputs: dict = field(default_factory=dict)  # channels (patterns or None), where (file, line, key of channels)
    reference: dict = field(default_factory=dict)  # published values to compare with (see gearnet.report)
    lubrication: object = None  # gearnet.components.lubrication.Lubrication of `lubrication:`; None: the default
    warnings: list = field(default_factory=list)  # SpecWarnings: accepted, but shown by the command line
    assumed: list = field(default_factory=list)  # gearnet.input.assumed.Assumption: `assumed:` keys, code defaults


class Library:
    """Reusable parts: `library/<file>.yaml` holds `parts: {name: spec}`, referenced as `<file>.<name>`."""

    def __init__(self, dirs):
        self.parts = {}
        for d in dirs:
            for path in sorted(Path(d).glob("*.yaml")):
                doc = load_yaml(str(path))
                parts = doc.get("parts") if isinstance(doc, LocatedMap) else None
                if not isinstance(parts, LocatedMap):
                    raise SpecError("a library file needs a 'parts' mapping", str(path), 1, "parts")
                for name, spec in parts.items():
                    self.parts[f"{path.stem}.{name}"] = spec

    def resolve(self, spec, errors, _through=()):
        """The spec with its `part` expanded (overrides applied), or None if the part is unknown."""
        if not isinstance(spec, LocatedMap) or "part" not in spec:
            return spec
        ref = spec["part"]
        if not isinstance(ref, str) or ref not in self.parts:
            hint = did_you_mean(ref, self.parts) if isinstance(ref, str) else ""
            errors.append(spec.error("part", f"unknown part {shown(ref)!r}{hint}" if isinstance(ref, str) else
                                     f"{shown(ref)} is not a part name (<file>.<name>)"))
            return None
        if ref in _through:
            errors.append(spec.error("part", f"part {shown(ref)!r} refers to itself (through {' -> '.join(_through)})"))
            return None
        part = self.parts[ref]
        if not isinstance(part, LocatedMap):
            errors.append(spec.error("part", f"part {shown(ref)!r} is not a mapping"))
            return None
        base = self.resolve(part, errors, (*_through, ref))
        if base is None:
            return None
        merged = deep_merge(base, spec)
        merged.pop("part", None)
        return merged


def load_spec(source, file: str | None = None, errors: list | None = None, overrides=None) -> Spec:
    """Parse a drivetrain from a YAML path or a Python dict into component objects.

    `overrides` (`KEY=VALUE` strings, a {key: value} mapping or gearnet.input.overrides.Override
    objects) change the YAML tree first, as editing the file would.

    With `errors` given, problems are appended to it and the spec of what did parse is returned
    (so that graph validation can report its own problems too); otherwise they are raised.
    """
    collect = errors is not None
    if isinstance(source, (str, os.PathLike)):
        file = resolve_assembly(source)
        doc = load_yaml(file)
    else:
        file = file or "<dict>"
        doc = located_from_python(source, file)
    if not isinstance(doc, LocatedMap):
        raise SpecErrors([SpecError("expected a mapping at the top of the file", file,
                                    getattr(doc, "line", 1) or 1, TOP)])
    errors = errors if collect else []
    if overrides:
        doc = apply_overrides(doc, overrides, errors, TOP_KEYS)
    for key in doc:
        if key not in TOP_KEYS:
            hint = did_you_mean(key, TOP_KEYS)
            errors.append(doc.error(key, f"unknown top-level key{hint}; expected one of {', '.join(sorted(TOP_KEYS))}"))
    library = Library([LIBRARY_DIR] + _library_dirs(doc, file, errors))
    opts = read_params(_map(doc, "options", errors), OPTION_PARAMS, errors)
    spec = Spec(name=str(doc.get("name", Path(file).stem)), file=file, description=str(doc.get("description", "")),
                gravity=opts.get("gravity_acceleration", 9.81) if opts.get("gravity", True) else 0.0)
    default_dofs = opts.get("dofs", ("x", "y", "z", "theta"))

    def add(kind, table, name, obj, where, name_at):
        """name_at: (file, line, key) where the name is written."""
        if name == GROUND:
            errors.append(SpecError(f"{GROUND!r} is the fixed frame, not a name for a {kind}", *name_at))
            spec.failed.add(name)
            return
        if name in spec.bodies or name in spec.connectors or name in spec.loads:
            first = spec.name_where.get(name)
            also = f" (already {first[2]}, line {first[1]})" if first and first[1] is not None else ""
            errors.append(SpecError(f"duplicate name {shown(name)!r}{also}", *name_at))
            return
        if obj is None:
            spec.failed.add(name)
            return
        table[name] = obj
        spec.where[name] = where
        spec.name_where[name] = name_at
        spec.assumed.extend(assumed_entries(name, where))

    bodies = _map(doc, "bodies", errors)
    for name, raw in _named(bodies, errors):
        body_spec = library.resolve(raw, errors) if isinstance(raw, LocatedMap) else None
        if not isinstance(raw, LocatedMap):
            errors.append(bodies.error(name, "expected a mapping" if raw is not None else
                                       "an empty body: expected a mapping {type: ..., ...} or {part: ...}"))
            spec.failed.add(name)
            continue
        if body_spec is None:
            spec.failed.add(name)
            continue
        cls = _registered("body", body_spec, "part", errors)
        if cls is None:
            spec.failed.add(name)
            continue
        add("body", spec.bodies, name, cls.from_spec(name, body_spec, errors, default_dofs=default_dofs), body_spec,
            bodies.where(name))

    stages = _map(doc, "stages", errors)
    for stage_name, raw in _named(stages, errors):
        if not isinstance(raw, LocatedMap):
            errors.append(stages.error(stage_name, "expected a mapping"))
            continue
        if raw.get("type", "Planetary") != "Planetary":
            errors.append(raw.error("type", "unknown stage type; only Planetary"))
            continue
        made = expand_planetary(stage_name, raw, library, errors, default_dofs, spec.warnings)
        if made is None:
            spec.failed.update(f"{stage_name}.{m}" for m in ("sun", "ring", "carrier"))
            spec.failed.update(f"{stage_name}.planet{k + 1}" for k in range(64))
            continue
        info, new_bodies, new_connectors = made
        spec.stages[stage_name] = info
        spec.assumed.extend(assumed_entries(stage_name, raw))
        taken = {n for n in new_bodies if n in spec.bodies or n in spec.connectors or n in spec.loads}
        for name, (obj, where) in new_bodies.items():
            add("body", spec.bodies, name, obj, where, stages.where(stage_name))
        for name, (obj, where) in new_connectors.items():
            if taken & set(obj.ports):  # its member's name is reported taken: its checks would be of the other
                spec.failed.add(name)
                spec.failed_ports.update(obj.ports)
                continue
            add("connector", spec.connectors, name, obj, where, stages.where(stage_name))

    connectors = _map(doc, "connectors", errors)
    for name, raw in _named(connectors, errors):
        con_spec = library.resolve(raw, errors) if isinstance(raw, LocatedMap) else None
        if con_spec is None:
            if not isinstance(raw, LocatedMap):
                errors.append(connectors.error(name, "expected a mapping" if raw is not None else
                                               "an empty connector: expected a mapping {type: ..., ...}"))
            else:
                spec.failed_ports.update(raw[k] for k in ("body", "other") if isinstance(raw.get(k), str))
                pair = raw.get("between")
                spec.failed_ports.update(p for p in (pair if isinstance(pair, list) else []) if isinstance(p, str))
            spec.failed.add(name)
            continue
        cls = _registered("connector", con_spec, "between", errors)
        con = None if cls is None else cls.from_spec(name, con_spec, errors)
        if con is None:
            pair = con_spec.get("between")
            spec.failed_ports.update(p for p in (pair if isinstance(pair, list) else []) if isinstance(p, str))
            spec.failed_ports.update(con_spec[k] for k in ("body", "other") if isinstance(con_spec.get(k), str))
            failed_beam(spec, name, con_spec)
        add("connector", spec.connectors, name, con, con_spec, connectors.where(name))

    expand_beams(spec, errors)
    drop_free_axial(spec)
    warn_free_tilt(spec)
    warn_shift_limits(spec)

    loads = _map(doc, "loads", errors)
    for name, raw in _named(loads, errors):
        if not isinstance(raw, LocatedMap):
            errors.append(loads.error(name, "expected a mapping"))
            continue
        cls = _registered("load", raw, "body", errors)
        add("load", spec.loads, name, None if cls is None else cls.from_spec(name, raw, errors), raw, loads.where(name))
    check_stations_used(spec, errors)

    if "speed" in doc:
        sp = read_params(_map(doc, "speed", errors), SPEED_PARAMS, errors)
        if "body" in sp and "value" in sp:
            value = _input_speed(spec, doc["speed"], sp["body"], sp["value"], errors, doc.get("loads"))
            if value is not None:
                spec.input_speed = (sp["body"], value)
                spec.where["<speed>"] = doc["speed"]
    written = any(isinstance(doc.get(k), dict) and doc[k] for k in ("bodies", "stages"))
    if not bodies and not stages and not spec.beams and not written:
        where = doc.where("bodies") if "bodies" in doc else (file, 1, "bodies")
        errors.append(SpecError("an assembly needs bodies (or a planetary stage, or a beam shaft): there are none",
                                *where))
    run_map = _map(doc, "run", errors)
    n_errors = len(errors)
    spec.run = read_params(run_map, RUN_PARAMS, errors)  # every key; None: not given (the resolver's default)
    spec.run_where = {k: run_map.where(k) for k in run_map if k in RUN_PARAMS}
    from_file = file_t_end(spec) if spec.run.get("t_end") is None else None
    if from_file is not None:  # a run as long as its loads' file (gearnet.assembly.run_length)
        spec.run["t_end"], spec.run_where["t_end"] = from_file
    _read_outputs(spec, _map(doc, "outputs", errors), run_map, errors)
    if len(errors) == n_errors:  # the section's settings together (dt with the method, the step count)
        try:
            resolve_run_settings(spec.run, file_where=spec.run_where)
        except SpecError as exc:
            errors.append(exc)
    spec.reference = _plain(_map(doc, "reference", errors))
    spec.lubrication = read_lubrication(doc.get("lubrication"), errors, doc)
    if errors and not collect:
        raise SpecErrors(errors)
    return spec


def _input_speed(spec, where, body, raw, errors, doc_loads):
    """The input speed in rad/s: a value with its unit, or `operating_curve`, the rotor speed of the
    operating curve of the WindTorque on `body` at its mean wind; None on an error (in errors)."""
    if raw == "openfast":
        return file_speed(spec, where, body, errors, doc_loads)
    if raw != "operating_curve":
        try:
            return quantity(raw, "angular_velocity")
        except (UnitError, ValueError, TypeError) as exc:
            detail = str(exc) if isinstance(exc, UnitError) else f"{shown(raw)} is not a number with a unit"
            errors.append(where.error("value", detail))
            return None
    curved = [ld for ld in spec.loads.values() if getattr(ld, "curve", None) is not None and ld.body == body]
    if len(curved) != 1:
        loads_failed = any(name in spec.failed for name in (doc_loads or {}))
        if not loads_failed:  # else the load's own error says why
            errors.append(where.error("value", f"'operating_curve' needs one WindTorque with an operating_curve on "
                                               f"body {body!r}; there are {len(curved)}"))
        return None
    return curved[0].operating_point().rotor_speed


def _named(section, errors):
    """(name, value) of a section's entries whose names are text (a YAML 1: or null: is refused)."""
    for name, raw in section.items():
        if isinstance(name, str) and name:
            yield name, raw
        else:
            errors.append(section.error(name, f"{shown(name)!r} is not a name: names are text"))


def _read_outputs(spec, outputs, run_map, errors):
    """The `outputs` section: channel patterns (checked against the model's channels once it is
    built, gearnet.model) and the sample interval, which is run.output_dt by another name."""
    values = read_params(outputs, OUTPUT_PARAMS, errors)
    spec.outputs = {"channels": values.get("channels"), "precision": values.get("precision") or "float64",
                    "where": outputs.where("channels") if "channels" in outputs else None}
    if values.get("interval") is not None:
        if "output_dt" in run_map:
            errors.append(outputs.error("interval", "the sample interval is given twice: here and as run.output_dt"))
        spec.run["output_dt"] = values["interval"]
        spec.run_where["output_dt"] = outputs.where("interval")


def _plain(obj):
    """A located YAML tree as plain dicts and lists (for pass-through sections)."""
    if isinstance(obj, dict):
        return {k: _plain(v) for k, v in obj.items()}
    if isinstance(obj, list):
        return [_plain(v) for v in obj]
    return obj


def _registered(role, spec, fallback_key, errors):
    """The registered class named by the mapping's `type`, or None (the problem in errors)."""
    types = registry(role)
    type_name = spec.get("type")
    if not isinstance(type_name, str) or type_name not in types:
        hint = did_you_mean(type_name, types) if isinstance(type_name, str) else ""
        named = f" {shown(type_name)!r}" if "type" in spec else ": no type given"
        errors.append(spec.error("type" if "type" in spec else fallback_key,
                                 f"unknown {role} type{named}{hint}; one of {', '.join(types)}"))
        return None
    return types[type_name]


def _map(doc, key, errors) -> LocatedMap:
    value = doc.get(key)
    if value is None:
        return LocatedMap(file=doc.file, line=doc.line, path=key)
    if not isinstance(value, LocatedMap):
        errors.append(doc.error(key, "expected a mapping"))
        return LocatedMap(file=doc.file, line=doc.line, path=key)
    return value


def _library_dirs(doc, file, errors) -> list:
    """The folders of `library:` (a name or a list of names, beside the assembly file); one that
    is not a folder is an error located at its key or item."""
    given = doc.get("library")
    if given is None:
        return []
    items = given if isinstance(given, list) else [given]
    dirs = []
    for i, name in enumerate(items):
        where = given.where(i) if isinstance(given, LocatedList) else doc.where("library")
        if not isinstance(name, str) or not name.strip():
            errors.append(SpecError(f"{shown(name)!r} is not a folder name: library is a folder beside the "
                                    "assembly, or a list of them", *where))
            continue
        path = Path(file).parent / name
        if not path.is_dir():
            what = "is not a folder" if path.exists() else "does not exist"
            errors.append(SpecError(f"the library folder {name!r} {what} (looked for {path})", *where))
            continue
        dirs.append(path)
    return dirs
