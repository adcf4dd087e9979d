"""Conversion of numbers with units ("12 mm", "17 rpm") to SI floats, via pint (a table of the
common plain units first, `_FAST`, so that most files need no pint registry)."""

from __future__ import annotations

import math
import numbers
import re

QUANTITIES: dict[str, str] = {
    "length": "m",
    "angle": "rad",
    "angular_velocity": "rad/s",
    "frequency": "Hz",
    "time": "s",
    "mass": "kg",
    "inertia": "kg*m^2",
    "stiffness": "N/m",
    "torsional_stiffness": "N*m/rad",
    "damping": "N*s/m",
    "torsional_damping": "N*m*s/rad",
    "force": "N",
    "torque": "N*m",
    "density": "kg/m^3",
    "pressure": "Pa",
    "speed": "m/s",
    "power": "W",
    "acceleration": "m/s^2",
    "mesh_stiffness_per_width": "N/m^2",
    "dimensionless": "",
    "ratio": "",
}

# Units named in error messages, to say what would have been accepted.
_EXAMPLES = {
    "angle": "rad, deg",
    "angular_velocity": "rpm, rad/s",
    "frequency": "Hz, 1/s",
    "inertia": "kg*m^2",
    "torsional_stiffness": "N*m/rad, N*m/deg",
    "torsional_damping": "N*m*s/rad",
    "mesh_stiffness_per_width": "N/(mm*um)",
    "dimensionless": "a plain number or %",
    "ratio": "a plain number or %",
}

# Torsional values are often written per radian implicitly ("N*m").
_IMPLICIT_PER_RADIAN = {"torsional_stiffness", "torsional_damping"}

_NUMBER = r"[+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?"
_NUMBER_RE = re.compile(rf"\s*({_NUMBER})\s*")
_QUANTITY_RE = re.compile(rf"\s*({_NUMBER})\s*(.*?)\s*")
_VECTOR_RE = re.compile(r"\s*\[(.*)\]\s*(.*?)\s*")

_registry = None

# (unit as written, quantity) -> its factor to the SI unit of the quantity, for the plain "<number>
# <unit>" forms the bundled assemblies and library parts write (and a few more prefixes of the same
# units): converted without pint, whose registry takes about a second to build (issue 18). Each
# factor is the float pint multiplies by (tests/unit/test_units_fast.py compares both paths bit
# for bit); any other unit, and any expression, goes to pint.
_FAST = {
    **{(u, "length"): f for u, f in (("m", 1.0), ("mm", 1e-3), ("um", 1e-6))},
    **{(u, "time"): f for u, f in (("s", 1.0), ("ms", 1e-3))},
    **{(u, "mass"): f for u, f in (("kg", 1.0), ("t", 1e3))},
    **{(u, "angle"): f for u, f in (("rad", 1.0), ("deg", math.pi / 180))},
    **{(u, "angular_velocity"): f for u, f in (("rad/s", 1.0), ("rpm", 2 * math.pi / 60))},
    ("Hz", "frequency"): 1.0,
    **{(u, "force"): f for u, f in (("N", 1.0), ("kN", 1e3))},
    **{(u, "torque"): f for u, f in (("N*m", 1.0), ("kN*m", 1e3))},
    **{(u, "power"): f for u, f in (("W", 1.0), ("kW", 1e3), ("MW", 1e6))},
    **{(u, "pressure"): f for u, f in (("Pa", 1.0), ("MPa", 1e6), ("GPa", 1e9))},
    ("m/s", "speed"): 1.0,
    ("kg/m^3", "density"): 1.0,
    ("kg*m^2", "inertia"): 1.0,
    ("N/m", "stiffness"): 1.0,
    ("N*s/m", "damping"): 1.0,
    ("N*m/rad", "torsional_stiffness"): 1.0,
    ("N*m*s/rad", "torsional_damping"): 1.0,
    ("%", "dimensionless"): 0.01,
}

MAX_EXPRESSION = 200  # characters of a value with units
MAX_EXPONENT = 100  # |n| of a power in a unit expression
_EXPONENT_RE = re.compile(rf"\s*(?:\(\s*({_NUMBER})(?:\s*/\s*({_NUMBER}))?\s*\)|({_NUMBER}))")
_POWER_OP_RE = re.compile(r"\*\*|\^")
_STRAY_RE = re.compile(r"[^\w\s.+\-*/^()%°]")  # pint would read "1,2 mm" as 12 mm
_INTEGER_RE = re.compile(r"(?<![\w.])(\d+)(?![\w.])")
SHOWN = 60  # characters of a value quoted in a message


def shown(value, limit=SHOWN) -> str:
    """A value as quoted in a message, cut to `limit` characters (an alias bomb's expanded list
    or a pasted table never floods the terminal, and is never written out whole)."""
    text = value if isinstance(value, str) else _brief(value, limit)
    return text if len(text) <= limit else text[:limit - 3] + "..."


def _brief(value, limit, depth=0) -> str:
    """repr of a value, but of at most 6 items of each list or mapping (nested ones too)."""
    if depth > 3:
        return "..."
    if isinstance(value, dict):
        items = [f"{_brief(k, limit, depth + 1)}: {_brief(v, limit, depth + 1)}" for k, v in list(value.items())[:6]]
        return "{" + ", ".join(items + (["..."] if len(value) > 6 else [])) + "}"
    if isinstance(value, (list, tuple)):
        items = [_brief(v, limit, depth + 1) for v in value[:6]]
        return "[" + ", ".join(items + (["..."] if len(value) > 6 else [])) + "]"
    return repr(value)[:limit] if not isinstance(value, str) else repr(value[:limit])


class UnitError(ValueError):
    """A value whose unit is missing, unknown or of the wrong kind."""


def _ureg():
    """The shared registry, in which radian is a base dimension [angle].

    Stock pint makes radian dimensionless, so 1 Hz would convert to 1 rad/s
    and "5 mm/m" would pass as an angle. The registry is therefore built from
    an edited copy of pint's own definitions file.
    """
    global _registry
    if _registry is None:
        import importlib.resources

        import pint

        files = importlib.resources.files("pint")
        text = (files / "default_en.txt").read_text(encoding="utf-8")
        constants = (files / "constants_en.txt").read_text(encoding="utf-8")
        edits = {
            "\nradian = [] = rad\n": "\nradian = [angle] = rad\n",
            # load_definitions() cannot follow @import for in-memory text
            "\n@import constants_en.txt\n": "\n" + constants + "\n",
        }
        for old, new in edits.items():
            if text.count(old) != 1:
                raise RuntimeError(f"unexpected pint definitions file: no {old.strip()!r}")
            text = text.replace(old, new)
        registry = pint.UnitRegistry(None)
        registry.load_definitions(text.splitlines())
        registry.define("@alias turn = rev")
        _registry = registry
    return _registry


def _check_quantity(quantity):
    if quantity not in QUANTITIES:
        raise ValueError(f"unknown quantity {quantity!r}")


def _kind(dimensionality):
    """Quantity name with this dimensionality, else the dimensionality itself."""
    ureg = _ureg()
    if not dimensionality:
        return "is dimensionless"
    for name, unit in QUANTITIES.items():
        if ureg.get_dimensionality(unit) == dimensionality:
            return f"is {'an' if name[0] in 'aeiou' else 'a'} {name}"
    return f"has dimension {dimensionality}"


def _expected(quantity):
    return f"expected {quantity} ({_EXAMPLES.get(quantity, QUANTITIES[quantity])})"


def to_si(value, quantity) -> float:
    """Convert a number or a "<number> <unit>" string to a float in the SI unit of `quantity`.

    Bare numbers, and strings holding only a number, are taken as already SI.
    """
    _check_quantity(quantity)
    if isinstance(value, bool) or not isinstance(value, (numbers.Real, str)):
        raise UnitError(f"'{shown(value)}' is not a number with a unit")
    if isinstance(value, str) and not _NUMBER_RE.fullmatch(value):
        return _convert(value, quantity)
    try:
        result = float(value)
    except OverflowError:
        result = math.inf
    if not math.isfinite(result):
        raise UnitError(f"'{shown(value)}' is not a finite number")
    return result


def _check_expression(text):
    """Refuse what pint would take long over before it sees it: long texts, powers of powers and
    large or computed exponents (pint evaluates integer powers exactly: 9**9**9 never returns)."""
    if len(text) > MAX_EXPRESSION:
        raise UnitError(f"'{shown(text)}' is too long for a value with units (over {MAX_EXPRESSION} characters)")
    stray = _STRAY_RE.search(text)
    if stray:
        raise UnitError(f"'{shown(text)}': {stray.group(0)!r} has no place in a number with units")
    for op in _POWER_OP_RE.finditer(text):
        m = _EXPONENT_RE.match(text, op.end())
        if m is None:
            raise UnitError(f"'{shown(text)}': an exponent must be a plain number, e.g. (38.7 mm)**2")
        num, den, bare = m.groups()
        try:
            exponent = float(num) / float(den) if den else float(num if num is not None else bare)
        except ZeroDivisionError:
            exponent = math.inf
        if not abs(exponent) <= MAX_EXPONENT:
            raise UnitError(f"'{shown(text)}': the exponent {shown(m.group(0).strip(), 20)} is out of range "
                            f"(at most {MAX_EXPONENT} in size)")
        rest = text[m.end():].lstrip()
        if rest.startswith(("**", "^")):
            raise UnitError(f"'{shown(text)}': a power of a power is not supported")


def _convert(text, quantity):
    _check_expression(text)
    try:
        return _convert_checked(text, quantity)
    except UnitError:
        raise
    except Exception:  # overflow, a complex or array magnitude, a unit pint cannot convert
        raise UnitError(f"'{shown(text)}' is not a valid number with a unit") from None


def _convert_checked(text, quantity):
    match = _QUANTITY_RE.fullmatch(text)
    factor = _FAST.get((match.group(2), quantity)) if match else None
    if factor is not None:
        return _finite(float(match.group(1)) * factor, text)
    return _with_pint(text, quantity)


def _with_pint(text, quantity):
    match = _QUANTITY_RE.fullmatch(text)
    ureg = _ureg()
    if match and match.group(2):
        try:
            q = ureg.Quantity(float(match.group(1)), match.group(2))
        except Exception:  # pint raises many kinds for malformed unit expressions
            q = _expression(text, ureg)
    else:
        q = _expression(text, ureg)
    target = QUANTITIES[quantity]
    if target == "":
        # q.unitless would also let "5 mm/m" through
        if q.units in (ureg.dimensionless, ureg.percent):
            return _finite(q.to("dimensionless").magnitude, text)
        raise UnitError(f"'{shown(text)}' has a unit, {_expected(quantity)}")
    if quantity in _IMPLICIT_PER_RADIAN and q.dimensionality == ureg.get_dimensionality(target + "*rad"):
        q = q / ureg.radian
    if q.dimensionality != ureg.get_dimensionality(target):
        raise UnitError(f"'{shown(text)}' {_kind(q.dimensionality)}, {_expected(quantity)}")
    return _finite(q.to(target).magnitude, text)


def _finite(magnitude, text) -> float:
    if isinstance(magnitude, complex) or not isinstance(magnitude, numbers.Real):
        raise UnitError(f"'{shown(text)}' is not a real number")
    try:
        result = float(magnitude)
    except OverflowError:
        result = math.inf
    if not math.isfinite(result):
        raise UnitError(f"'{shown(text)}' is not a finite number")
    return result


def _expression(text, ureg):
    """Arithmetic of quantities, e.g. "0.39 kg * (38.7 mm)**2", evaluated by pint's own parser
    with every integer made a float (so that no exact big-integer arithmetic can run long)."""
    if not any(ch.isdigit() for ch in text):
        raise UnitError(f"'{shown(text)}' is not a number with a unit")
    try:
        q = ureg.parse_expression(_INTEGER_RE.sub(r"\1.0", text))
    except Exception:  # pint raises many kinds for malformed expressions
        raise UnitError(f"'{shown(text)}' has an unknown unit or is not a valid expression") from None
    return q if isinstance(q, ureg.Quantity) else ureg.Quantity(_finite(q, text))


def convert_to(text: str, unit: str) -> float:
    """A string with units in `unit` (a pint unit expression), with to_si's checks; UnitError
    when it has another dimension."""
    _check_expression(text)
    try:
        ureg = _ureg()
        q = _expression(text, ureg)
        if q.dimensionality != ureg.get_dimensionality(unit):
            raise UnitError(f"'{shown(text)}' {_kind(q.dimensionality)}, expected {unit}")
        return _finite(q.to(unit).magnitude, text)
    except UnitError:
        raise
    except Exception:
        raise UnitError(f"'{shown(text)}' is not a valid number with a unit") from None


def to_si_vector(values, quantity) -> list[float]:
    """Convert each element of a list, or a "[0, 120, 240] deg" string, to SI floats."""
    _check_quantity(quantity)
    if isinstance(values, str):
        match = _VECTOR_RE.fullmatch(values)
        if not match:
            raise UnitError(f"'{shown(values)}' is not a list of numbers")
        inner, unit = match.groups()
        items = [item.strip() for item in inner.split(",")] if inner.strip() else []
        for item in items:
            if not _NUMBER_RE.fullmatch(item):
                raise UnitError(f"'{shown(values)}': '{shown(item, 20)}' is not a number")
        return [to_si(f"{item} {unit}" if unit else item, quantity) for item in items]
    if isinstance(values, (list, tuple)):
        result = []
        for i, item in enumerate(values):
            try:
                result.append(to_si(item, quantity))
            except UnitError as exc:
                raise UnitError(f"item {i}: {exc}") from None
        return result
    raise UnitError(f"'{shown(values)}' is not a list")


def format_si(value, quantity) -> str:
    """Short display of an SI value with its unit, e.g. "5e+08 N/m"."""
    _check_quantity(quantity)
    unit = QUANTITIES[quantity]
    return f"{value:g} {unit}" if unit else f"{value:g}"
