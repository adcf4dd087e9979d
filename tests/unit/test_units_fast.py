"""The plain "<number> <unit>" forms of gearnet.input.units._FAST convert without pint to the
same float as pint's registry (bit for bit, no tolerance), and they cover every plain unit the
bundled assemblies and their library parts write, so that loading them builds no registry
(start-up, issue 18; tests/unit/test_startup.py checks the modules)."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from gearnet.assembly.parse import load_spec
from gearnet.input import units
from gearnet.input.units import UnitError, to_si, to_si_vector

ROOT = Path(__file__).resolve().parents[2]
ASSEMBLIES = sorted((ROOT / "assemblies").glob("*.yaml"))

# magnitudes as files write them, and the edges: zero, signs, tiny, huge, overflowing to inf
_RANDOM = np.random.default_rng(18)
VALUES = (["0", "-0", "1", "17", "12.5", "-3.25", "2.1e11", "1e-300", "1.7976931348623157e308", "1e400", ".5",
           "+7"] + [repr(float(v)) for v in 10.0 ** _RANDOM.uniform(-12, 12, 40) * _RANDOM.choice([-1, 1], 40)])


def _outcome(convert, text, quantity):
    try:
        return convert(text, quantity)
    except UnitError as exc:
        return f"UnitError: {exc}"


@pytest.mark.parametrize("unit, quantity", sorted(units._FAST))
def test_each_fast_unit_converts_as_pint_does(unit, quantity):
    for value in VALUES:
        for text in (f"{value} {unit}", f"  {value}{unit} "):
            fast = _outcome(to_si, text, quantity)
            pint = _outcome(units._with_pint, text, quantity)
            assert fast == pint and type(fast) is type(pint), (text, fast, pint)
            assert isinstance(fast, str) or np.float64(fast).tobytes() == np.float64(pint).tobytes()


def test_the_fast_path_builds_no_registry(monkeypatch):
    monkeypatch.setattr(units, "_registry", None)
    monkeypatch.setattr(units, "_ureg", lambda: pytest.fail("the pint registry was built"))
    assert to_si("17 rpm", "angular_velocity") == 17 * units._FAST[("rpm", "angular_velocity")]
    assert to_si_vector("[0, 120, 240] deg", "angle") == pytest.approx([0.0, 2.0943951023931953, 4.1887902047863905])


def test_a_unit_of_the_wrong_kind_still_gets_pints_message():
    with pytest.raises(UnitError, match="is a length, expected angle"):
        to_si("12 mm", "angle")
    with pytest.raises(UnitError, match="not a finite number"):
        to_si("1e400 mm", "length")


@pytest.mark.parametrize("path", ASSEMBLIES, ids=[p.stem for p in ASSEMBLIES])
def test_every_plain_unit_of_the_bundled_assemblies_is_fast(path, monkeypatch):
    """A plain "<number> <unit>" that reached pint would build the registry; arithmetic
    ("kg * (38.7 mm)**2") is pint's to evaluate."""
    slow = []
    with_pint = units._with_pint

    def spy(text, quantity):
        match = units._QUANTITY_RE.fullmatch(text)
        if match and match.group(2) and not any(c.isdigit() for c in match.group(2)):
            slow.append((match.group(2), quantity))
        return with_pint(text, quantity)

    monkeypatch.setattr(units, "_with_pint", spy)
    errors: list = []
    load_spec(path, errors=errors)
    assert errors == []
    assert sorted(set(slow)) == []
