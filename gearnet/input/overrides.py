"""Overrides: `KEY=VALUE` pairs that change an assembly's YAML tree before it is built.

    --set loads.rotor_torque.wind.mean="9 m/s" --set loads.rotor_torque.wind.seed=3
    gearnet.load(path, overrides=["connectors.main_shaft.stiffness=2e8 N*m/rad"])
    gearnet.load(path, overrides={"stages.stage1.sun_mesh.damping_ratio": 0.08})

KEY is the dotted path of a key in the assembly file (`bodies.gear1.eccentricity`,
`stages.stage1.ring_support.stiffness.theta`); a list item is `.N` or `[N]`
(`stages.stage1.planet_angles.1`). VALUE is read as a YAML flow value, as if written in the file:
`3`, `9 m/s`, `on`, `[0, 120 deg, 240 deg]`, `{x: 1e8 N/m, y: 1e8 N/m}`. It is read as the file
reader reads a file (gearnet.input.yamlio: at most MAX_VALUES values once aliases are expanded, no
recursive alias, no duplicate key), and a YAML tag (`!!set`, `!!binary`, `!x`) is refused: a
drivetrain's values are numbers, text, lists and mappings.

An override does exactly what editing the file would: the value replaces the key's value in the
located tree (a mapping replaces a mapping whole), before library parts are merged and components
built, so every check of the file applies to it. It may give a key the file does not spell (a key
a library part provides, or an optional key of the component); the component's schema then says
whether the key exists. What an override cannot do is name a component the file does not have:
the top-level section and, under bodies, stages, connectors and loads, the component's name must
exist (a typo gets a "did you mean"). Each value is located where it was given: `--set KEY` on the
command line, or the file and line of the key (a sweep file), so that errors read like YAML ones:

    --set connectors.main_shaft.stifness: unknown key (did you mean 'stiffness'?)
"""
from __future__ import annotations

import re
from dataclasses import dataclass
from typing import Any

import yaml

from ..errors import SpecError
from .suggest import did_you_mean
from .yamlio import LocatedList, LocatedMap, explicit_tag, parse_yaml

NAMED_SECTIONS = ("bodies", "stages", "connectors", "loads")  # their second level names a component
CLI_ORIGIN = "--set"
MAX_LABEL = 120  # characters of a key as messages show it (a longer one is cut: one readable line)


@dataclass(frozen=True)
class Override:
    """One override: the dotted key, its value (plain Python, as YAML reads it) and where it was
    given: file and line (None on the command line) and the prefix errors show before the key
    (`--set `; `grid.` or `cases[2].` in a sweep file)."""

    key: str
    value: Any
    file: str | None = None
    line: int | None = None
    prefix: str = CLI_ORIGIN + " "

    @property
    def where(self) -> tuple:
        return self.file, self.line, _cut(self.prefix + self.key, MAX_LABEL)

    def label(self, parts) -> str:
        """How errors name the key `parts` (a head of this override's key; the whole key as written)."""
        whole = len(parts) == len(split_key(self.key))
        return _cut(self.prefix + (self.key if whole else ".".join(parts)), MAX_LABEL)

    def error(self, message, label=None) -> SpecError:
        return SpecError(message, self.file, self.line, label or self.where[2])


def parse_value(text: str):
    """A VALUE as YAML reads it in a flow context ('9 m/s' -> '9 m/s', '3' -> 3, '[1, 2]' -> [1, 2]),
    as plain Python; SpecError (unlocated) for a value the file reader would refuse, or a tag."""
    if not text.strip():
        return None
    try:
        tag = explicit_tag(text)
    except yaml.YAMLError:
        tag = None  # the reader below says what is wrong
    if tag is not None:
        raise SpecError(f"the YAML tag {tag[:40]!r} has no place in a value (write it as in the file: a number "
                        "with its unit, text, a list or a mapping)")
    return plain(parse_yaml(text, "<value>", what="value"))


def _cut(text: str, n: int = 60) -> str:
    return text if len(text) <= n else text[:n - 3] + "..."


def parse_override(text: str, origin: str = CLI_ORIGIN) -> Override:
    """`KEY=VALUE` (the first '=' splits) into an Override located at `<origin> KEY`."""
    key, sep, value = str(text).partition("=")
    key = key.strip()
    if not sep or not key:
        raise SpecError("expected KEY=VALUE (e.g. loads.rotor_torque.wind.seed=3)", key=f"{origin} {_cut(text)}")
    label = _cut(f"{origin} {key}", MAX_LABEL)
    try:
        parsed = parse_value(value)
    except SpecError as exc:
        raise SpecError(f"cannot read the value {_cut(value)!r} as YAML: {exc.message}", key=label) from None
    return Override(key, parsed, prefix=f"{origin} ")


def as_overrides(overrides, origin: str = CLI_ORIGIN) -> list:
    """Overrides from None, a list of `KEY=VALUE` strings or Overrides, or a {key: value} mapping
    (values as Python values: a string stays a string, '9 m/s' included)."""
    if not overrides:
        return []
    if isinstance(overrides, dict):
        return [Override(str(k), v, prefix=f"{origin} ") for k, v in overrides.items()]
    if isinstance(overrides, (str, Override)):
        overrides = [overrides]
    return [o if isinstance(o, Override) else parse_override(o, origin) for o in overrides]


def split_key(key: str) -> list:
    """'a.b[1].c' -> ['a', 'b', '1', 'c']."""
    return [p for p in re.sub(r"\[(\d+)\]", r".\1", key).split(".")]


def apply_overrides(doc: LocatedMap, overrides, errors: list, top_keys=()) -> LocatedMap:
    """A copy of `doc` with the overrides applied in order; each problem appended to `errors`
    (that override is then skipped). The maps and lists on an override's path are copied, so `doc`
    itself is never changed."""
    items = overrides.items() if isinstance(overrides, dict) else (
        [overrides] if isinstance(overrides, (str, Override)) else overrides or [])
    for item in items:
        try:
            (o,) = as_overrides(dict([item]) if isinstance(overrides, dict) else [item])
            doc = _apply(doc, o, tuple(top_keys))
        except SpecError as exc:
            errors.append(exc)
    return doc


def _apply(doc, o: Override, top_keys) -> LocatedMap:
    parts = split_key(o.key)
    if any(p == "" for p in parts):
        raise o.error("empty part in the key")
    root = _copy_map(doc)
    node = root
    for depth, part in enumerate(parts):
        last = depth == len(parts) - 1
        label = o.label(parts[:depth + 1])
        if isinstance(node, LocatedList):
            index = _index(node, part, o, label)
            if last:
                node[index] = _located(o.value, o, label)
                return root
            child = node[index]
            if not isinstance(child, (LocatedMap, LocatedList)):
                raise o.error(f"is {child!r}, not a mapping or a list: set {_join(parts[:depth + 1])} whole", label)
            node[index] = child = _copy(child)
            node = child
            continue
        key = _existing_key(node, part)
        if key is None:
            _check_new_key(node, part, depth, parts, top_keys, o, label)
            key = part
        if last:
            node._set(key, _located(o.value, o, label), o.where[:2] + (label,))
            return root
        child = node.get(key)
        if child is None and parts[depth + 1].lstrip("-").isdigit():
            raise o.error(f"no list {_join(parts[:depth + 1])} in the file: set the whole list "
                          f"({o.prefix}{_join(parts[:depth + 1])}='[...]')", label)
        if child is None:  # a mapping the file does not spell (a part's, or optional): made here
            child = LocatedMap(file=o.file, line=o.line, path=label)
        elif not isinstance(child, (LocatedMap, LocatedList)):
            raise o.error(f"is {child!r}, not a mapping: set {_join(parts[:depth + 1])} whole", label)
        else:
            child = _copy(child)
        if key not in node:
            where = o.where[:2] + (label,)
        elif isinstance(child, LocatedList):
            # A list keeps no location per item: its key takes the override's, so that a problem
            # the list's reader finds names the override.
            where = o.where
        else:
            where = node.where(key)
        node._set(key, child, where)
        node = child
    return root


def _check_new_key(node, part, depth, parts, top_keys, o, label):
    """A key the file does not have: allowed unless it names a top-level section or a component."""
    if depth == 0 and top_keys and part not in top_keys:
        raise o.error(f"unknown top-level key{did_you_mean(part, top_keys)}; expected one of "
                      f"{', '.join(sorted(top_keys))}", label)
    if depth == 1 and parts[0] in NAMED_SECTIONS:
        kind = parts[0][:-1] if parts[0] != "bodies" else "body"
        hint = did_you_mean(part, node)
        if not hint and parts[0] == "connectors" and "." in ".".join(parts[1:3]):
            hint = " (a planetary stage's meshes and bearings are set on the stage: stages.<stage>.sun_mesh, ...)"
        names = ", ".join(map(str, node)) or "none"
        raise o.error(f"no {kind} {_cut(part)!r} in the file{hint}; the {parts[0]} are {names}", label)


def _existing_key(node: LocatedMap, part: str):
    if part in node:
        return part
    for k in node:  # a YAML key read as a number or a boolean
        if not isinstance(k, str) and str(k) == part:
            return k
    return None


def _index(node: LocatedList, part, o, label) -> int:
    try:
        index = int(part)
    except ValueError:
        raise o.error(f"is a list: expected an item number 0..{len(node) - 1}, got {_cut(part)!r}", label) from None
    if not -len(node) <= index < len(node):
        raise o.error(f"no item {index}: the list has {len(node)} items (0..{len(node) - 1})", label)
    return index % len(node)


def _join(parts) -> str:
    return ".".join(parts)


def _located(value, o: Override, label):
    """The value as a located tree: every key and item where the override was given."""
    if isinstance(value, dict):
        result = LocatedMap(file=o.file, line=o.line, path=label)
        for k, v in value.items():
            child = _cut(f"{label}.{k}", MAX_LABEL)
            result._set(k, _located(v, o, child), (o.file, o.line, child))
        return result
    if isinstance(value, (list, tuple)):
        result = LocatedList(file=o.file, line=o.line, path=label)
        for i, v in enumerate(value):
            result._append(_located(v, o, _cut(f"{label}[{i}]", MAX_LABEL)), o.line)
        return result
    return value


def _copy(node):
    return _copy_map(node) if isinstance(node, LocatedMap) else _copy_list(node)


def _copy_map(m: LocatedMap) -> LocatedMap:
    out = LocatedMap(file=m.file, line=m.line, path=m.path)
    for k, v in m.items():
        out._set(k, v, m.where(k))
    return out


def _copy_list(lst: LocatedList) -> LocatedList:
    out = LocatedList(file=lst.file, line=lst.line, path=lst.path)
    for i, v in enumerate(lst):
        out._append(v, lst._written_line(i))
    return out


def plain(value):
    """A located tree as plain dicts and lists (for hashing and sending elsewhere)."""
    if isinstance(value, dict):
        return {k: plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [plain(v) for v in value]
    return value
