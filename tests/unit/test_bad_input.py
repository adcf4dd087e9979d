"""Bad input gets a clear, located error, never a crash, a hang or a memory blow-up (issue 8,
requirements 15-18): each listed case, through `gearnet info` in-process. Every line on stderr is
`file:line: key: message`, and the message says what is wrong and, where there is one, the limit."""
from __future__ import annotations

import re
import time
import warnings
from pathlib import Path

import pytest

from gearnet.cli import main

ROOT = Path(__file__).resolve().parents[2]
HELICAL = (ROOT / "assemblies" / "helical_pair.yaml").read_text()
LIN_PARKER = (ROOT / "assemblies" / "lin_parker_1999.yaml").read_text()
REN = (ROOT / "assemblies" / "ren2015_wind_turbine.yaml").read_text()
ROTOR = (ROOT / "assemblies" / "rotor_ball_bearings.yaml").read_text()
TWO_STAGE = (ROOT / "assemblies" / "two_stage_parallel.yaml").read_text()
LINE = re.compile(r"^[^:]+:\d+: (?:[^\s']|'[^']*')+: .+")  # file:line: key: message (a key with spaces quoted)
# s: a refusal that takes longer hangs. Each case takes ~0.1 s; the bound is 200 times that, so that
# a loaded machine never fails it (issue 15), and the imports are made before (warm_imports).
HANG = 20


@pytest.fixture(scope="module", autouse=True)
def warm_imports():
    """The first `info` of a process imports numpy, scipy, pint and the kernels: outside the timed cases."""
    assert main(["info", str(ROOT / "assemblies" / "helical_pair.yaml"), "--quiet"]) == 0


def edited(text, old, new):
    assert old in text, old
    return text.replace(old, new)


def info(capsys, tmp_path, text, name="model.yaml"):
    """(exit code, stderr lines) of `gearnet info` on the text; every line is located, no warning."""
    path = tmp_path / name
    path.write_text(text)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        code = main(["info", str(path)])
    err = capsys.readouterr().err
    lines = err.splitlines()
    assert not caught, [str(w.message) for w in caught]
    for line in lines:
        assert LINE.match(line) and line.startswith(str(path)), line
        assert len(line) < 600
    return code, lines


def one_error(capsys, tmp_path, text, key, *fragments):
    code, lines = info(capsys, tmp_path, text)
    assert code == 2, lines
    hits = [line for line in lines if f": {key}: " in line]
    assert hits, lines
    for fragment in fragments:
        assert any(fragment in line for line in hits), (fragment, hits)
    return lines


# --- 15: tracebacks -------------------------------------------------------------------------------

@pytest.mark.parametrize("text, key", [
    (edited(HELICAL, "between: [gear3, gear4]", "between: [gear3, ground]"), "connectors.mesh34.between"),
    (edited(TWO_STAGE, "between: [input, gear1]", "between: [ground, gear1]"), "connectors.input_shaft.between"),
    (edited(HELICAL, "body: gear4}", "body: ground}"), "connectors.bearing4.body"),
    (edited(ROTOR, "bearing_left:  {part: bearings.deep_groove_6205, body: rotor}",
            "bearing_left:  {part: bearings.deep_groove_6205, body: ground}"), "connectors.bearing_left.body"),
    (edited(HELICAL, "  gear4: {part: ren2015.gear4}", "  ground: {part: ren2015.gear4}"), "bodies.ground"),
], ids=["mesh", "shaft", "bearing", "rolling-bearing", "body-named-ground"])
def test_ground_where_a_body_is_needed(capsys, tmp_path, text, key):
    one_error(capsys, tmp_path, text, key, "'ground'")


def test_null_body_is_reported_where_written(capsys, tmp_path):
    lines = one_error(capsys, tmp_path, edited(HELICAL, "gear4: {part: ren2015.gear4}", "gear4:"), "bodies.gear4",
                      "an empty body")
    assert len(lines) == 1  # the connectors naming it add nothing


@pytest.mark.parametrize("value, fragment", [
    ("0.39 kg * (38.7 mm)**2000", "exponent 2000 is out of range"),
    ("9**9**9 kg*m^2", "a power of a power"),
    ("2**(9*9*9) kg*m^2", "an exponent must be a plain number"),
    ("(-1)**0.5 kg*m^2", "not a real number"),
    ('"1,2 kg*m^2"', "',' has no place"),
])
def test_unit_expressions_that_pint_would_choke_on(capsys, tmp_path, value, fragment):
    text = edited(LIN_PARKER, "inertia: 0.39 kg * (38.7 mm)**2", f"inertia: {value}")
    start = time.perf_counter()
    one_error(capsys, tmp_path, text, "stages.stage1.sun.inertia", fragment)
    assert time.perf_counter() - start < HANG


@pytest.mark.parametrize("nu, fragment", [(1, "not below the limit of 0.5"), (0.5, "not below the limit of 0.5"),
                                          (-1, "below the minimum of -1"), (-2, "below the minimum of -1")])
def test_poisson_ratio_in_its_physical_range(capsys, tmp_path, nu, fragment):
    text = edited(ROTOR, "bearing_left:  {part: bearings.deep_groove_6205, body: rotor}",
                  f"bearing_left:  {{part: bearings.deep_groove_6205, body: rotor, poisson_ratio: {nu}}}")
    one_error(capsys, tmp_path, text, "connectors.bearing_left.poisson_ratio", fragment)


@pytest.mark.parametrize("run, key, fragment", [
    ("{dt: 1e-300 s}", "run.dt", "below the minimum of 1e-09 s"),
    ("{t_end: 1e300 s}", "run.t_end", "out of range"),
    # one limit: run_settings.MAX_STEPS
    ("{t_end: 1e4 s, dt: 1e-9 s, method: rk4}", "run.dt", "over the limit of 1e+12"),
])
def test_run_settings_that_cannot_run(capsys, tmp_path, run, key, fragment):
    one_error(capsys, tmp_path, HELICAL + f"run: {run}\n", key, fragment)


@pytest.mark.parametrize("text, key, fragment", [
    ("run: {output_dt: 1e-4 s}\noutputs: {interval: 1 ms}\n", "outputs.interval", "given twice"),
    ("outputs: {channels: 3}\n", "outputs.channels", "list of channel name patterns"),
    ("outputs: {channels: ['*.forse']}\n", "outputs.channels", "no channel '*.forse'"),
    ("outputs: {channel: ['*']}\n", "outputs.channel", "did you mean 'channels'"),
])
def test_outputs_that_cannot_be_written(capsys, tmp_path, text, key, fragment):
    one_error(capsys, tmp_path, HELICAL + text, key, fragment)


def test_run_guards_before_any_work(lin_parker):
    for kwargs, fragment in ((dict(t_end=1.0, dt=1e-300, method="rk4"), "dt=: 1e-300 s is out of range"),
                             (dict(t_end=1e4, dt=1e-9, method="rk4"), "steps, over the limit"),
                             (dict(t_end=1e4, dt=1e-6, output_dt=1e-6, method="rk4"), "GB, over the limit"),
                             (dict(t_end=float("nan"), dt=1e-5, method="rk4"), "t_end=: nan s is out of range")):
        with pytest.raises(ValueError, match=fragment):
            lin_parker.simulate(**kwargs)


# --- 16: hangs and blow-ups ---------------------------------------------------------------------------

@pytest.mark.parametrize("mass, key, fragment", [
    ("5e-324 kg", "stages.stage1.sun.mass", "below the minimum of 1e-09 kg"),
    ("1e-300 kg", "stages.stage1.sun.mass", "below the minimum of 1e-09 kg"),
    ("1e40 kg", "stages.stage1.sun.mass", "at most 1e+07 kg"),
])
def test_masses_out_of_range_fail_fast(capsys, tmp_path, mass, key, fragment):
    start = time.perf_counter()
    one_error(capsys, tmp_path, edited(LIN_PARKER, "mass: 0.4 kg", f"mass: {mass}"), key, fragment)
    assert time.perf_counter() - start < HANG


def test_inertia_floor(capsys, tmp_path):
    text = edited(LIN_PARKER, "inertia: 0.39 kg * (38.7 mm)**2", "inertia: 1e-300 kg*m^2")
    one_error(capsys, tmp_path, text, "stages.stage1.sun.inertia", "below the minimum of 1e-12 kg*m^2")


def test_alias_bomb_is_refused_quickly_and_briefly(capsys, tmp_path):
    bomb = "l0: &l0 [lol, lol, lol, lol, lol, lol, lol, lol, lol]\n"
    bomb += "".join(f"l{i}: &l{i} [{', '.join([f'*l{i - 1}'] * 9)}]\n" for i in range(1, 10))
    start = time.perf_counter()
    code, lines = info(capsys, tmp_path, bomb + HELICAL.split("\n", 1)[1])
    assert time.perf_counter() - start < HANG
    assert code == 2 and len(lines) == 1 and "expands to more than 200000 values, the limit" in lines[0]


def test_long_values_are_cut_in_messages(capsys, tmp_path):
    text = edited(HELICAL, "value: 50 kN*m", "value: [" + ", ".join(["1"] * 5000) + "]")
    lines = one_error(capsys, tmp_path, text, "loads.input.value", "...")
    assert all(len(line) < 300 for line in lines)


def test_uneven_torque_series_is_bounded(capsys, tmp_path):
    (tmp_path / "jumpy.csv").write_text("time,torque\n0,1\n1e-6,2\n1000,3\n")
    text = edited(HELICAL, "input:     {type: Torque, body: gear3, value: 50 kN*m, sense: driving}",
                  "input:     {type: TorqueSeries, body: gear3, file: jumpy.csv}")
    start = time.perf_counter()
    one_error(capsys, tmp_path, text, "loads.input.file", "over the limit of 1e+07", "even time grid")
    assert time.perf_counter() - start < HANG


@pytest.mark.parametrize("wind, key, fragment", [
    ("duration: 1e6 s", "loads.rotor_torque.wind.duration", "over the limit of 2e+06 samples"),
    ("duration: 1e8 s", "loads.rotor_torque.wind.duration", "a time is at most 1e+07 s"),
    ("dt: 1e-4 s", "loads.rotor_torque.wind.dt", "below the minimum of 0.01 s"),
])
def test_wind_series_length_is_bounded(capsys, tmp_path, wind, key, fragment):
    text = edited(REN, "duration: 120 s, dt: 0.05 s", wind)
    one_error(capsys, tmp_path, text, key, fragment)


def test_device_and_huge_files_are_not_read(capsys, tmp_path):
    assert main(["info", "/dev/zero"]) == 2
    assert "not a regular file" in capsys.readouterr().err
    big = tmp_path / "big.yaml"
    big.write_text("# " + "x" * (11 * 1024 * 1024) + "\n")
    assert main(["info", str(big)]) == 2
    assert "over the limit of 10 MB" in capsys.readouterr().err
    assert main(["info", str(tmp_path)]) == 2


@pytest.mark.parametrize("text, key, fragment", [
    (edited(ROTOR, "bearing_left:  {part: bearings.deep_groove_6205, body: rotor}",
            "bearing_left:  {part: bearings.deep_groove_6205, body: rotor, elements: 10000000}"),
     "connectors.bearing_left.elements", "above the limit of 1000 rolling elements per row"),
    (edited(LIN_PARKER, "planets: 3", "planets: 1000"), "stages.stage1.planets", "above the limit of 64 planets"),
], ids=["elements", "planets"])
def test_impossible_sizes_name_the_key_and_the_limit(capsys, tmp_path, text, key, fragment):
    start = time.perf_counter()
    one_error(capsys, tmp_path, text, key, fragment)
    assert time.perf_counter() - start < HANG


# --- 17: wrong values accepted, messages that do not locate -------------------------------------------

@pytest.mark.parametrize("angles, fragment", [
    ('"[0, 0, 0] deg"', "planets 1 and 2 are both at 0 deg"),
    ('"[0, 360, 120] deg"', "planets 1 and 2 are both at 0 deg"),
    ("[0, 120, 400]", "outside -360..360 deg"),
])
def test_planet_angles_must_place_the_planets(capsys, tmp_path, angles, fragment):
    text = edited(LIN_PARKER, "planets: 3", f"planets: 3\n    planet_angles: {angles}")
    one_error(capsys, tmp_path, text, "stages.stage1.planet_angles", fragment)


@pytest.mark.parametrize("angles", ['"[0, 30, 240] deg"', "[0, 0.5, 1]"])
def test_overlapping_planets_of_a_lumped_stage_are_a_warning(capsys, tmp_path, angles):
    # Issue 15: Lin & Parker's stage has no teeth counts, a lumped model whose radii need not fit
    # (these cases were errors before); with teeth counts an overlap stays an error
    # (tests/literature/test_lin_parker_and_kinematics.py).
    text = edited(LIN_PARKER, "planets: 3", f"planets: 3\n    planet_angles: {angles}")
    code, lines = info(capsys, tmp_path, text)
    assert code == 0 and len(lines) == 1, lines
    assert ": stages.stage1.planet_angles: warning: planets 1 and 2 overlap" in lines[0]


def test_bearing_to_its_own_body(capsys, tmp_path):
    text = edited(HELICAL, "body: gear4}", "body: gear4, other: gear4}")
    one_error(capsys, tmp_path, text, "connectors.bearing4.other", "joins 'gear4' to itself")


@pytest.mark.parametrize("text, key", [
    (edited(HELICAL, "damping_ratio: 0.05 ", "flank: true, damping_ratio: 0.05 ").replace(
        "flank: true, damping_ratio: 0.05", "damping_ratio: 0.05\n    flank: true"), "connectors.mesh34.flank"),
    (edited(ROTOR, "body: rotor}\n  bearing_right", "body: rotor, load_constant: true}\n  bearing_right"),
     "connectors.bearing_left.load_constant"),
    (edited(ROTOR, "body: rotor}\n  bearing_right", "body: rotor, load_constant: .nan}\n  bearing_right"),
     "connectors.bearing_left.load_constant"),
    (edited(HELICAL, "value: 50 kN*m", "value: true"), "loads.input.value"),
    (edited(HELICAL, "427.1 rpm", "yes"), "speed.value"),
], ids=["flank", "load_constant", "load_constant-nan", "torque", "speed"])
def test_booleans_and_nan_are_no_numbers(capsys, tmp_path, text, key):
    one_error(capsys, tmp_path, text, key)


def test_an_assembly_needs_bodies(capsys, tmp_path):
    one_error(capsys, tmp_path, "name: empty\n", "bodies", "needs bodies")
    one_error(capsys, tmp_path, "name: empty\nbodies: {}\n", "bodies", "needs bodies")


def test_base_radius_beside_teeth_and_module(capsys, tmp_path):
    text = edited(HELICAL, "gear3: {part: ren2015.gear3}", "gear3: {part: ren2015.gear3, base_radius: 0.3}")
    one_error(capsys, tmp_path, text, "bodies.gear3.base_radius", "does not match teeth and module", "not both")


@pytest.mark.parametrize("override, key, fragment", [
    ("eccentricity: 1e300 m", "bodies.gear3.eccentricity", "out of range"),
    ("eccentricity: 0.5 m", "bodies.gear3.eccentricity", "above the limit of 0.1 m"),
    ("mass: 1e40 kg", "bodies.gear3.mass", "at most 1e+07 kg"),
    ("runout: 1 m", "bodies.gear3.runout", "above the limit of 0.01 m"),
    ("eccentricity_phase: 1000 deg", "bodies.gear3.eccentricity_phase", "outside -360..360 deg"),
    ("face_width: 20 m", "bodies.gear3.face_width", "above the limit of 10 m"),
    ("teeth: 100000", "bodies.gear3.teeth", "above the limit of 10000 teeth"),
])
def test_upper_bounds_of_body_values(capsys, tmp_path, override, key, fragment):
    text = edited(HELICAL, "gear3: {part: ren2015.gear3}", f"gear3: {{part: ren2015.gear3, {override}}}")
    one_error(capsys, tmp_path, text, key, fragment)


@pytest.mark.parametrize("old, new, key, fragment", [
    ("amplitude: 5 um", "amplitude: 1e40 m", "connectors.mesh34.transmission_error.amplitude", "out of range"),
    ("amplitude: 5 um", "amplitude: 2 mm", "connectors.mesh34.transmission_error.amplitude", "above the limit"),
    ("center_line_angle: 0 deg", "center_line_angle: 400 deg", "connectors.mesh34.center_line_angle",
     "outside -360..360 deg"),
    ("damping_ratio: 0.05 ", "damping_ratio: 1e300 ", "connectors.mesh34.damping_ratio", "out of range"),
    ("427.1 rpm", "1e300 rpm", "speed.value", "at most 100000 rad/s"),
])
def test_upper_bounds_of_connector_values(capsys, tmp_path, old, new, key, fragment):
    one_error(capsys, tmp_path, edited(HELICAL, old, new), key, fragment)


def test_gear_without_teeth_whose_mass_is_derived_names_the_body(capsys, tmp_path):
    text = edited(HELICAL, "gear3: {part: ren2015.gear3}",
                  "gear3: {type: Gear, pressure_angle: 20 deg, face_width: 0.1, helix_angle: 15 deg, hand: right}")
    one_error(capsys, tmp_path, text, "bodies.gear3", "give teeth (with module) or base_radius")


def test_bore_larger_than_the_gear_names_the_key(capsys, tmp_path):
    text = edited(HELICAL, "gear4: {part: ren2015.gear4}", "gear4: {part: ren2015.gear4, bore_diameter: 1 m}")
    one_error(capsys, tmp_path, text, "bodies.gear4.bore_diameter", "smaller than the pitch diameter")


def test_divergence_names_the_dof_that_ran_away_most():
    import numpy as np

    from gearnet.kernel.rk4 import _check
    limit = np.array([1.0, 1.0, 1e4, np.inf, np.inf, np.inf])
    assert _check(np.array([0.5, 0.1, 10.0, 1e9, 0, 0]), limit) == -1
    assert _check(np.array([2.0, 30.0, 10.0, 0, 0, 0]), limit) == 1  # not the first over its limit
    assert _check(np.array([2.0, 1.0, 5e5, 0, 0, 0]), limit) == 2  # 50 times its limit beats 2 times
    assert _check(np.array([2.0, 1.0, np.nan, 0, 0, 0]), limit) == 2  # not finite: the worst of all


# --- 18: every error of a file in one pass ---------------------------------------------------------------

def test_stage_reports_every_sub_spec_error(capsys, tmp_path):
    text = edited(LIN_PARKER, "sun_mesh:  {stiffness: 5e8 N/m", "sun_mesh:  {stiffness: 5e8 mm")
    text = edited(text, "ring_mesh: {stiffness: 5e8 N/m", "ring_mesh: {stiffness: 5e8 kg")
    text = edited(text, "carrier: {mass: 5.43 kg", "carrier: {mass: 5.43 m")
    code, lines = info(capsys, tmp_path, text)
    assert code == 2
    for key in ("sun_mesh.stiffness", "ring_mesh.stiffness", "carrier.mass"):
        assert any(f"stages.stage1.{key}: " in line for line in lines), (key, lines)


def test_misspelt_stage_key_hides_nothing_and_suggests_the_closest(capsys, tmp_path):
    text = edited(LIN_PARKER, "planet_bearing:", "planet_bearingz:")
    text = edited(text, "sun_mesh:  {stiffness: 5e8 N/m", "sun_mesh:  {stiffness: 5e8 mm")
    code, lines = info(capsys, tmp_path, text)
    assert code == 2
    assert any("planet_bearingz: unknown key (did you mean 'planet_bearing'?)" in line for line in lines), lines
    assert any("sun_mesh.stiffness: '5e8 mm' is a length" in line for line in lines), lines


def test_did_you_mean_for_types_and_top_level_keys(capsys, tmp_path):
    text = edited(HELICAL, "type: Mesh", "type: Mesj").replace("connectors:", "conectors:")
    code, lines = info(capsys, tmp_path, text)
    assert any("conectors: unknown top-level key (did you mean 'connectors'?)" in line for line in lines), lines
