import math
import subprocess
import sys
from pathlib import Path

import pytest

from gearnet.input.units import QUANTITIES, UnitError, format_si, to_si, to_si_vector


@pytest.mark.parametrize("value, quantity, expected", [
    ("17 rpm", "angular_velocity", 17 * 2 * math.pi / 60),
    ("17 rpm", "angular_velocity", 1.780236),
    ("2 rad/s", "angular_velocity", 2.0),
    ("180 deg/s", "angular_velocity", math.pi),
    ("1 rev/s", "angular_velocity", 2 * math.pi),
    ("22.5 deg", "angle", 0.392699),
    ("1 rev", "angle", 2 * math.pi),
    ("60 arcmin", "angle", math.pi / 180),
    ("0.5 rad", "angle", 0.5),
    ("12 mm", "length", 0.012),
    ("12mm", "length", 0.012),
    ("3 um", "length", 3e-6),
    ("14 N/(mm*um)", "mesh_stiffness_per_width", 1.4e10),
    ("1 N*m/deg", "torsional_stiffness", 57.29578),
    ("1 N*m/deg", "torsional_stiffness", 180 / math.pi),
    ("3 N*m/rad", "torsional_stiffness", 3.0),
    ("3 N*m", "torsional_stiffness", 3.0),
    ("2 N*m*s/rad", "torsional_damping", 2.0),
    ("1 N*m*s/deg", "torsional_damping", 180 / math.pi),
    ("5e8 N/m", "stiffness", 5e8),
    ("2 N/um", "stiffness", 2e6),
    ("1.2e5 kg*m^2", "inertia", 1.2e5),
    ("3 kg*mm^2", "inertia", 3e-6),
    ("2 N*s/mm", "damping", 2000.0),
    ("2 kHz", "frequency", 2000.0),
    ("50 Hz", "frequency", 50.0),
    ("50 1/s", "frequency", 50.0),
    ("2 ms", "time", 0.002),
    ("3 g", "mass", 0.003),
    ("2 kN", "force", 2000.0),
    ("4 N*mm", "torque", 0.004),
    ("7.85 g/cm^3", "density", 7850.0),
    ("210 GPa", "pressure", 2.1e11),
    ("36 km/h", "speed", 10.0),
    ("2 kW", "power", 2000.0),
    ("9.81 m/s^2", "acceleration", 9.81),
    ("50 %", "dimensionless", 0.5),
    ("50 %", "ratio", 0.5),
])
def test_conversion_factors(value, quantity, expected):
    assert to_si(value, quantity) == pytest.approx(expected, rel=1e-6)


@pytest.mark.parametrize("value, expected", [
    (5, 5.0), (2.5, 2.5), (-3, -3.0), ("5e8", 5e8), (" 0.25 ", 0.25), ("-1.5E-3", -1.5e-3),
])
@pytest.mark.parametrize("quantity", ["length", "angle", "angular_velocity", "frequency",
                                      "torsional_stiffness", "dimensionless"])
def test_bare_numbers_are_si(value, expected, quantity):
    result = to_si(value, quantity)
    assert result == expected and type(result) is float


@pytest.mark.parametrize("value, quantity, fragment", [
    ("5 mm", "angle", "'5 mm' is a length, expected angle (rad, deg)"),
    ("3 s", "angle", "is a time"),
    ("5 mm/m", "angle", "is dimensionless"),
    ("5 %", "angle", "expected angle"),
    ("1 Hz", "angular_velocity", "rpm, rad/s"),
    ("10 1/s", "angular_velocity", "rpm, rad/s"),
    ("60 rpm", "frequency", "is an angular_velocity, expected frequency"),
    ("1 rad/s", "frequency", "expected frequency"),
    ("5 mm", "dimensionless", "has a unit"),
    ("5 mm/m", "dimensionless", "has a unit"),
    ("2 rad", "ratio", "has a unit"),
    ("5 N", "torsional_stiffness", "is a force"),
    ("5 N*m/rad", "torque", "is a torsional_stiffness"),
    ("5 N/mm", "mesh_stiffness_per_width", "is a stiffness"),
    ("5 kg", "length", "is a mass, expected length (m)"),
    ("5 kg/s^3", "length", "has dimension"),
])
def test_wrong_dimension_rejected(value, quantity, fragment):
    with pytest.raises(UnitError) as info:
        to_si(value, quantity)
    assert fragment in str(info.value)
    assert "\n" not in str(info.value)


@pytest.mark.parametrize("value, fragment", [
    ("abc", "'abc' is not a number with a unit"),
    ("mm", "is not a number with a unit"),
    ("", "is not a number with a unit"),
    ("5 furlongz", "unknown unit"),
    ("5 (m", "unknown unit"),
    (True, "not a number"),
    (False, "not a number"),
    (None, "not a number"),
    ([5], "not a number"),
    (float("nan"), "not a finite number"),
    ("1e400", "not a finite number"),
])
def test_malformed_rejected(value, fragment):
    with pytest.raises(UnitError) as info:
        to_si(value, "length")
    assert fragment in str(info.value)


def test_unit_error_is_value_error():
    assert issubclass(UnitError, ValueError)


def test_unknown_quantity_is_a_programming_error():
    with pytest.raises(ValueError) as info:
        to_si(1, "lenght")
    assert not isinstance(info.value, UnitError)


def test_quantities_table():
    assert QUANTITIES["mesh_stiffness_per_width"] == "N/m^2"
    assert QUANTITIES["dimensionless"] == QUANTITIES["ratio"] == ""
    for quantity in QUANTITIES:
        assert to_si(2, quantity) == 2.0


def test_si_units_round_trip():
    for quantity, unit in QUANTITIES.items():
        if unit:
            assert to_si(f"2 {unit}", quantity) == pytest.approx(2.0)


def test_vector_from_list():
    assert to_si_vector([0, "120 deg", 1.5], "angle") == pytest.approx([0, 2 * math.pi / 3, 1.5])
    assert to_si_vector((1, 2), "length") == [1.0, 2.0]
    assert to_si_vector([], "length") == []


def test_vector_from_string_with_one_unit():
    assert to_si_vector("[0, 120, 240] deg", "angle") == pytest.approx(
        [0, 2 * math.pi / 3, 4 * math.pi / 3])
    assert to_si_vector("[1, 2.5]", "length") == [1.0, 2.5]
    assert to_si_vector("[] mm", "length") == []


@pytest.mark.parametrize("values, fragment", [
    (["1 mm"], "item 0: '1 mm' is a length"),
    ([1, "x"], "item 1: 'x' is not a number"),
    ("[1, x] deg", "'x' is not a number"),
    ("[1 mm, 2] deg", "'1 mm' is not a number"),
    ("[1, 2 deg", "not a list"),
    ("[1, 2] mm", "is a length"),
    (5, "not a list"),
])
def test_vector_errors(values, fragment):
    with pytest.raises(UnitError) as info:
        to_si_vector(values, "angle")
    assert fragment in str(info.value)


def test_format_si():
    assert format_si(5e8, "stiffness") == "5e+08 N/m"
    assert format_si(0.012, "length") == "0.012 m"
    assert format_si(0.5, "ratio") == "0.5"


def test_import_does_not_load_pint():
    code = "import sys, gearnet.input.units; assert 'pint' not in sys.modules"
    subprocess.run([sys.executable, "-c", code], check=True, cwd=Path(__file__).parents[2])
