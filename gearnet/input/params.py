"""Parameter schemas: read a component's YAML mapping into SI values, collecting every error."""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Callable

from ..errors import SpecError
from .suggest import did_you_mean
from .units import UnitError, to_si

REQUIRED = object()
DOF_TYPES = ("x", "y", "z", "theta")


@dataclass(frozen=True)
class Param:
    """One key of a component: its quantity (units.QUANTITIES name) or kind, default and check."""

    quantity: str | None = None
    default: Any = REQUIRED
    kind: str = "float"  # float | int | str | bool | choice | dofs | per_dof | list | map
    choices: tuple = ()
    check: Callable[[Any], str | None] | None = None
    doc: str = ""


def described(text: str, **bounds):
    """Mark a check function with what it requires, for docs/components.md and the JSON Schema:
    `text` (e.g. "must be > 0") and JSON Schema bounds of a bare (SI) number (`minimum`,
    `exclusiveMinimum`, `maximum`). The check itself is unchanged; see describe_check."""
    def mark(check):
        check.text = text
        check.bounds = bounds
        return check
    return mark


@described("must be > 0", exclusiveMinimum=0)
def positive(x):
    return None if x > 0 else "must be positive"


@described("must be >= 0", minimum=0)
def nonnegative(x):
    return None if x >= 0 else "must not be negative"


def angle_between(lo_deg, hi_deg):
    @described(f"must be within {lo_deg}..{hi_deg} deg", minimum=math.radians(lo_deg), maximum=math.radians(hi_deg))
    def check(x):
        if not (math.radians(lo_deg) <= x <= math.radians(hi_deg)):
            hint = " (a bare number is radians: write e.g. '20 deg')" if abs(x) > math.pi else ""
            return f"{math.degrees(x):.4g} deg is outside {lo_deg}..{hi_deg} deg{hint}"
        return None
    return check


@described("must be an integer > 0", minimum=1)
def positive_int(x):
    return None if x > 0 else "must be a positive integer"


_PROBES = (0.0, -1.0, 1e12, 0.5, 3.0)


def describe_check(check) -> str:
    """What a Param's check requires, in words ("" for no check): the text of a `described` check;
    otherwise the message the check gives on probe values, when every failing probe gives the same
    one (a lambda's fixed "must exceed 0.5"); else a generic note."""
    if check is None:
        return ""
    text = getattr(check, "text", None)
    if text:
        return text
    messages = set()
    for value in _PROBES:
        try:
            msg = check(value)
        except Exception:  # a probe of the wrong type for this check: no information
            continue
        if msg:
            messages.add(str(msg))
    return messages.pop() if len(messages) == 1 else "checked when read"


def _convert_one(value, p: Param, where):
    file, line, key = where
    try:
        if p.kind in ("float",):
            return to_si(value, p.quantity or "dimensionless")
        if p.kind == "int":
            if isinstance(value, bool) or not isinstance(value, int):
                raise UnitError(f"{value!r} is not an integer")
            return int(value)
        if p.kind == "bool":
            if isinstance(value, bool):
                return value
            if isinstance(value, str) and value.lower() in ("on", "off", "yes", "no", "true", "false"):
                return value.lower() in ("on", "yes", "true")
            raise UnitError(f"{value!r} is not true/false")
        if p.kind == "str":
            if not isinstance(value, str):
                raise UnitError(f"{value!r} is not a string")
            return value
        if p.kind == "choice":
            if value not in p.choices:
                raise UnitError(f"{value!r} is not one of {', '.join(map(str, p.choices))}")
            return value
        if p.kind == "dofs":
            items = [value] if isinstance(value, str) else value
            if not isinstance(items, list) or not items:
                raise UnitError("expected a list of DOFs, e.g. [x, y, theta]")
            bad = [d for d in items if d not in DOF_TYPES]
            if bad:
                raise UnitError(f"unknown DOF {bad[0]!r}; DOFs are x, y, z, theta")
            if len(set(items)) != len(items):
                raise UnitError("a DOF is listed twice")
            return tuple(d for d in DOF_TYPES if d in items)
        if p.kind == "list":
            from .units import to_si_vector
            return [float(v) for v in to_si_vector(value, p.quantity or "dimensionless")]
        if p.kind in ("map", "any"):
            return value
    except UnitError as exc:
        raise SpecError(str(exc), file, line, key) from None
    raise AssertionError(f"unknown parameter kind {p.kind}")


def read_params(spec, schema: dict[str, Param], errors: list, ignore=()) -> dict:
    """SI values for every key of `schema` found in `spec` (a LocatedMap), defaults for the rest.

    Unknown keys, missing required keys and bad values are appended to `errors` as SpecError;
    the returned dict then lacks the bad keys.
    """
    out = {}
    for key in spec:
        if key in schema or key in ignore:
            continue
        hint = did_you_mean(key, schema)
        errors.append(spec.error(key, f"unknown key{hint}"))
    for key, p in schema.items():
        if key not in spec or spec[key] is None:
            if p.default is REQUIRED:
                errors.append(spec.error_here(f"missing key {key!r}"))
            else:
                out[key] = p.default
            continue
        where = spec.where(key)
        try:
            if p.kind == "per_dof":
                out[key] = read_per_dof(spec[key], p, spec, key)
            else:
                val = _convert_one(spec[key], p, where)
                if p.check is not None and val is not None:
                    msg = p.check(val)
                    if msg:
                        raise SpecError(msg, *where)
                out[key] = val
        except SpecError as exc:
            errors.append(exc)
    return out


def read_per_dof(value, p: Param, parent, key) -> dict:
    """A mapping {x: .., y: .., z: .., theta: ..}; `theta` takes the torsional quantity.

    A single number applies to x and y (the common isotropic radial case).
    """
    torsional = {"stiffness": "torsional_stiffness", "damping": "torsional_damping"}
    if not hasattr(value, "items"):
        v = _convert_one(value, Param(p.quantity), parent.where(key))
        _check_nonneg(v, parent.where(key))
        return {"x": v, "y": v}
    out = {}
    for dof, raw in value.items():
        where = value.where(dof)
        if dof not in DOF_TYPES:
            raise SpecError(f"unknown DOF {dof!r}; DOFs are x, y, z, theta", *where)
        q = torsional.get(p.quantity, p.quantity) if dof == "theta" else p.quantity
        v = _convert_one(raw, Param(q), where)
        _check_nonneg(v, where)
        out[dof] = v
    return out


def _check_nonneg(v, where):
    if v < 0:
        raise SpecError("must not be negative", *where)
