"""Defaults a gear engineer expects (issue 8, requirements 10-12): a planetary member gets an axial
DOF only where something couples it axially; a mesh without a stiffness law varies with its contact
ratio; an assembly-condition error names the fix."""
from __future__ import annotations

import numpy as np
import pytest
import yaml
from conftest import LIN_PARKER_YAML, ROOT, read_yaml

import gearnet
from gearnet.errors import SpecErrors


def lin_parker_default_dofs() -> dict:
    """Lin & Parker's spur stage on radial bearings, its DOFs from the default x, y, z, theta."""
    doc = read_yaml(LIN_PARKER_YAML)
    doc["options"].pop("dofs")
    return doc


def z_dofs(model):
    return [n for n in model.dof_names if n.endswith(".z")]


# --- 10: axial DOFs where something couples them ---------------------------------------------------

def test_spur_stage_on_radial_bearings_has_no_axial_dofs(lin_parker_modes):
    model = gearnet.load(lin_parker_default_dofs())
    assert z_dofs(model) == []
    f = model.modes().frequency_hz
    # the same 18 modes as the planar model: one rigid rotation, no axial modes near 0 Hz
    assert np.sum(f < 1.0) == 1
    np.testing.assert_allclose(np.sort(f), np.sort(lin_parker_modes.frequency_hz), rtol=1e-9, atol=1e-6)


def test_helical_stage_keeps_axial_dofs_where_the_meshes_push():
    doc = lin_parker_default_dofs()
    stage = doc["stages"]["stage1"]
    for member, hand in (("sun", "right"), ("planet", "left"), ("ring", "left")):
        stage[member].update(helix_angle="10 deg", hand=hand)
    model = gearnet.load(doc)
    z = z_dofs(model)
    assert "stage1.sun.z" in z and "stage1.ring.z" in z and "stage1.planet1.z" in z
    assert "stage1.carrier.z" not in z  # its planet bearings and support are radial


@pytest.mark.parametrize("edit, kept", [
    (lambda st: st["sun_support"]["stiffness"].update(z="1e8 N/m"), "stage1.sun.z"),
    (lambda st: st["planet_bearing"].update(damping={"z": "100 N*s/m"}), "stage1.carrier.z"),
    (lambda st: st["ring"].update(dofs=["x", "y", "z", "theta"]), "stage1.ring.z"),
], ids=["axial-support", "axial-planet-bearing-damping", "dofs-given"])
def test_axial_dof_kept_by_an_axial_bearing_or_given_dofs(edit, kept):
    doc = lin_parker_default_dofs()
    edit(doc["stages"]["stage1"])
    model = gearnet.load(doc)
    assert kept in z_dofs(model)
    assert "stage1.sun.z" not in z_dofs(model) or kept == "stage1.sun.z"


def test_three_stage_linear_keeps_its_axial_dofs():
    """Its stage sits on radial-axial supports: every member keeps z (42 DOF, as documented)."""
    model = gearnet.load(ROOT / "assemblies" / "three_stage_linear.yaml")
    assert model.n_dofs == 42 and "stage1.planet1.z" in model.dof_names


# --- 11: the stiffness of a mesh without a law varies ----------------------------------------------

def helical(varying=None) -> dict:
    doc = read_yaml(ROOT / "assemblies" / "helical_pair.yaml")
    mesh = doc["connectors"]["mesh34"]
    mesh.pop("varying_stiffness")
    if varying:
        mesh["varying_stiffness"] = varying
    return doc


def test_mesh_without_a_law_varies_with_its_contact_ratio():
    default = gearnet.load(helical())
    explicit = gearnet.load(helical("rectangular"))
    table = default.compiled.kernel.mesh_table
    assert table.std() > 0.1  # the mesh frequency is in the response
    np.testing.assert_array_equal(table, explicit.compiled.kernel.mesh_table)
    assert default.spec.connectors["mesh34"].varying == "rectangular"


def test_constant_stiffness_stays_possible():
    table = gearnet.load(helical("constant")).compiled.kernel.mesh_table
    np.testing.assert_array_equal(table, np.ones_like(table))


def test_stage_meshes_without_a_law_vary_and_lin_parker_stays_constant(lin_parker):
    doc = read_yaml(ROOT / "tests" / "models" / "seed_kinematics.yaml")
    model = gearnet.load(doc)
    tables = model.compiled.kernel.mesh_table
    assert all(row.std() > 0.1 for row in tables)  # sun_mesh: {damping_ratio: ...} and the parallel meshes
    table = lin_parker.compiled.kernel.mesh_table  # no teeth counts: constant, as Lin & Parker's table is
    np.testing.assert_array_equal(table, np.ones_like(table))


def test_default_wave_outside_its_contact_ratio_says_what_to_write():
    doc = helical()
    for gear in ("gear3", "gear4"):
        doc["bodies"][gear] = {"type": "Gear", "teeth": 100, "module": "5 mm", "pressure_angle": "14.5 deg",
                               "face_width": "50 mm"}
    with pytest.raises(SpecErrors) as info:
        gearnet.load(doc)
    text = str(info.value)
    assert "connectors.mesh34: varying_stiffness: a rectangular wave needs a contact ratio in 1..2" in text
    assert "give varying_stiffness: constant or fourier" in text
    doc["connectors"]["mesh34"]["varying_stiffness"] = "constant"
    gearnet.load(doc)


# --- 12: the assembly condition names the fix -----------------------------------------------------------

def ren(planets=3, angles=None) -> dict:
    doc = read_yaml(ROOT / "assemblies" / "ren2015_wind_turbine.yaml")
    stage = doc["stages"]["stage1"]
    stage["planets"] = planets
    if angles is not None:
        stage["planet_angles"] = angles
    return doc


@pytest.mark.parametrize("planets, angles, key, suggestion", [
    (4, None, "stages.stage1.planets", 'planet_angles: "[0, 91.2, 180, 268.8] deg"'),
    (3, "[0, 119, 240] deg", "stages.stage1.planet_angles", 'planet_angles: "[0, 120, 240] deg"'),
])
def test_assembly_condition_names_planet_angles_and_the_counts(planets, angles, key, suggestion):
    with pytest.raises(SpecErrors) as info:
        gearnet.load(ren(planets, angles))
    (err,) = info.value.errors
    assert err.key == key
    assert "z_sun + z_ring = 150" in err.message
    assert "with these teeth 1, 2, 3 planets assemble equally spaced" in err.message  # 5, 6, ... overlap
    assert suggestion in err.message
    fixed = yaml.safe_load(suggestion.replace("planet_angles: ", "x: "))["x"]
    gearnet.load(ren(planets, fixed))  # the suggested angles assemble


def test_too_many_planets_to_fit_say_how_many_fit():
    with pytest.raises(SpecErrors, match=r"overlap: .* \(at most 4 such planets fit, equally spaced\)"):
        gearnet.load(ren(6))  # 150 / 6 teeth assemble, but 6 planets of 600 mm do not fit on 450 mm
