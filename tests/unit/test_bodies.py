"""Bodies and connectors on their own: parameters, derived values, validation, one law each."""
from __future__ import annotations

import math

import numpy as np
import pytest

import gearnet
from gearnet.errors import SpecErrors

STEEL = 7850.0


def one_gear(**over):
    gear = {"type": "Gear", "teeth": 40, "module": "5 mm", "pressure_angle": "20 deg", "face_width": "50 mm",
            "dofs": ["theta"]}
    gear.update(over)
    return gear


def pair(g1=None, g2=None, mesh=None, speed="1000 rpm"):
    mesh = {"type": "Mesh", "between": ["g1", "g2"], **(mesh or {})}
    return {"name": "pair", "options": {"gravity": False}, "speed": {"body": "g1", "value": speed},
            "bodies": {"g1": g1 or one_gear(), "g2": g2 or one_gear(teeth=20)}, "connectors": {"m": mesh}}


def test_gear_mass_and_inertia_from_the_blank():
    # Hand calculation: disc of the pitch radius r = z m / 2 = 100 mm, b = 50 mm, steel:
    # m = rho pi r^2 b = 123.30 kg, J = m r^2 / 2 = 0.61650 kg m^2. Tolerance 1e-12: the same formula.
    g = gearnet.load(pair()).spec.bodies["g1"]
    m = STEEL * math.pi * 0.1 ** 2 * 0.05
    assert g.mass == pytest.approx(m, rel=1e-12)
    assert g.inertia == pytest.approx(m * 0.1 ** 2 / 2, rel=1e-12)
    # with a bore of 40 mm: annulus, J = m (R^2 + r^2) / 2
    g = gearnet.load(pair(g1=one_gear(bore_diameter="40 mm"))).spec.bodies["g1"]
    m = STEEL * math.pi * (0.1 ** 2 - 0.02 ** 2) * 0.05
    assert g.mass == pytest.approx(m, rel=1e-12)
    assert g.inertia == pytest.approx(m * (0.1 ** 2 + 0.02 ** 2) / 2, rel=1e-12)


def test_helical_gear_geometry():
    # Hand calculation (ISO 21771): z = 25, m_n = 6.5 mm, alpha_n = 20 deg, beta = 15 deg:
    # alpha_t = atan(tan 20 / cos 15) = 20.6469 deg; r = z m_n / (2 cos beta) = 84.1180 mm;
    # r_b = r cos alpha_t = 78.7093 mm; tan beta_b = tan beta cos alpha_t. Tolerance 1e-9: closed forms.
    g = gearnet.load(pair(g1=one_gear(teeth=25, module="6.5 mm", helix_angle="15 deg", hand="left"),
                          g2=one_gear(teeth=98, module="6.5 mm", helix_angle="15 deg", hand="right"))).spec.bodies["g1"]
    at = math.atan(math.tan(math.radians(20)) / math.cos(math.radians(15)))
    assert math.degrees(g.transverse_pressure_angle) == pytest.approx(20.6469, abs=1e-4)
    assert g.pitch_radius == pytest.approx(25 * 6.5e-3 / (2 * math.cos(math.radians(15))), rel=1e-12)
    assert g.base_radius == pytest.approx(g.pitch_radius * math.cos(at), rel=1e-12)
    assert math.tan(g.base_helix_angle) == pytest.approx(math.tan(math.radians(15)) * math.cos(at), rel=1e-12)
    assert g.hand_sign == -1


@pytest.mark.parametrize("over, key, words", [
    ({"pressure_angle": 20}, "pressure_angle", "a bare number is radians"),
    ({"helix_angle": "15 deg"}, "hand", "needs hand"),
    ({"face_width": None, "mass": None}, "bodies.g1", "face_width"),
    ({"mass": "5 mm"}, "mass", "is a length"),
    ({"teeth": 0}, "teeth", "positive integer"),
])
def test_gear_parameters_are_validated(over, key, words):
    gear = one_gear()
    gear.update(over)
    gear = {k: v for k, v in gear.items() if v is not None}
    with pytest.raises(SpecErrors) as exc:
        gearnet.load(pair(g1=gear))
    assert any(key in str(e) and words in str(e) for e in exc.value.errors), str(exc.value)


def test_ring_carrier_and_inertia_bodies():
    # A ring's blank is the annulus from its pitch radius to the outer diameter; a carrier's a disc
    # of its diameter and width; an Inertia is torsion-only by default. Tolerance 1e-12.
    doc = {"name": "star", "options": {"gravity": False, "dofs": ["x", "y", "theta"]},
           "speed": {"body": "stage1.sun", "value": "100 rpm"},
           "stages": {"stage1": {
               "planets": 3,
               "sun": {"teeth": 27, "module": "12 mm", "pressure_angle": "22.5 deg", "face_width": "100 mm"},
               "ring": {"teeth": 123, "module": "12 mm", "pressure_angle": "22.5 deg", "face_width": "100 mm",
                        "outer_diameter": "1700 mm"},
               "planet": {"teeth": 48, "module": "12 mm", "pressure_angle": "22.5 deg", "face_width": "100 mm"},
               "carrier": {"diameter": "1 m", "width": "200 mm"},
               "sun_mesh": {}, "ring_mesh": {},
               "planet_bearing": {"stiffness": {"x": 1e9, "y": 1e9}},
               "carrier_support": {"stiffness": {"x": 1e9, "y": 1e9, "theta": 1e9}},
               "ring_support": {"stiffness": {"x": 1e9, "y": 1e9}}}},
           "bodies": {"motor": {"type": "Inertia", "inertia": "2 kg*m^2"}},
           "connectors": {"s": {"type": "Shaft", "between": ["motor", "stage1.sun"], "stiffness": 1e6}}}
    model = gearnet.load(doc)
    b = model.spec.bodies
    r = 123 * 0.012 / 2
    m_ring = STEEL * math.pi * (0.85 ** 2 - r ** 2) * 0.1
    assert b["stage1.ring"].mass == pytest.approx(m_ring, rel=1e-12)
    m_c = STEEL * math.pi * 0.5 ** 2 * 0.2
    assert b["stage1.carrier"].mass == pytest.approx(m_c, rel=1e-12)
    assert b["stage1.carrier"].inertia == pytest.approx(m_c * 0.25 / 2, rel=1e-12)
    assert b["motor"].dofs == ("theta",)
    # a star stage (carrier held): planets turn at -z_s/z_p of the sun, the ring at -z_s/z_r
    w = model.speeds
    assert w["stage1.carrier"] == 0.0
    assert w["stage1.planet1"] == pytest.approx(-w["stage1.sun"] * 27 / 48, rel=1e-12)
    assert w["stage1.ring"] == pytest.approx(-w["stage1.sun"] * 27 / 123, rel=1e-12)
    # planet centres on the operating centre distance r_s + r_p, equally spaced
    p2 = b["stage1.planet2"].position
    assert math.hypot(*p2) == pytest.approx((27 + 48) * 0.012 / 2, rel=1e-12)
    assert math.degrees(math.atan2(p2[1], p2[0])) == pytest.approx(120.0, abs=1e-9)


def test_iso_mesh_stiffness_and_damping_ratio():
    # k = c' (0.75 eps_alpha + 0.25) b (ISO 6336-1, docs/model.md), c = 2 zeta sqrt(k m_e),
    # m_e = 1 / (r_b1^2 / J1 + r_b2^2 / J2). Tolerance 1e-12: the same closed forms.
    from gearnet.physics import gear_geometry as geo
    model = gearnet.load(pair(mesh={"damping_ratio": 0.07}))
    mesh, b = model.spec.connectors["m"], model.spec.bodies
    eps = geo.transverse_contact_ratio(40, 20, 0.005, math.radians(20), 0.0)
    k = 1.4e10 * (0.75 * eps + 0.25) * 0.05
    assert model.compiled.meshes.k_mean[0] == pytest.approx(k, rel=1e-12)
    me = 1 / (b["g1"].base_radius ** 2 / b["g1"].inertia + b["g2"].base_radius ** 2 / b["g2"].inertia)
    assert model.compiled.meshes.c[0] == pytest.approx(2 * 0.07 * math.sqrt(k * me), rel=1e-12)
    assert mesh.mesh_frequency(model.layout) == pytest.approx(40 * 1000 / 60, rel=1e-12)


def test_rectangular_stiffness_wave_in_the_kernel():
    # The kernel's k(t) over one mesh cycle: mean k_mean (1e-9, the table is normalised), double to
    # single contact 2 (edges smoothed over 2 % of the cycle), double contact for eps - 1 of the cycle.
    from gearnet.kernel.mesh import mesh_channels
    model = gearnet.load(pair(mesh={"varying_stiffness": "rectangular", "damping": 0}))
    d, n = model.compiled.kernel, model.n_dofs
    f_m = model.compiled.meshes.freq[0]
    q = np.zeros(n)
    q[0] = 1e-6 / model.compiled.meshes.W[0, 0]  # delta = 1 um
    times = np.arange(4000) / (4000 * f_m)
    k = []
    force, dte = np.zeros(1), np.zeros(1)
    for t in times:
        mesh_channels(t, q, np.zeros(n), d, force, dte)
        k.append(force[0] / 1e-6)
    k = np.array(k)
    assert k.mean() == pytest.approx(d.mesh_k[0], rel=1e-3)
    assert k.max() / k.min() == pytest.approx(2.0, rel=1e-9)
    eps = model.spec.connectors["m"].contact_ratio(model.layout)
    assert np.mean(k > 1.5 * k.min()) == pytest.approx(eps - 1, abs=0.01)


def test_planet_phasing_applied_automatically():
    # Parker & Lin (2004), docs/model.md section 2: relative to planet 1, the sun mesh of planet n lags
    # frac(z_s psi_n / 2 pi) cycles and the ring mesh frac(-z_r psi_n / 2 pi) (ring fixed, carrier
    # input: the sun turns forwards, the ring backwards relative to the carrier). 4 planets,
    # z_s = 26, z_r = 70: lags 0, 0.5, 0, 0.5 (sun) and 0, 0.5, 0, 0.5 (ring). Exact.
    doc = {"name": "phasing", "options": {"gravity": False, "dofs": ["theta"]},
           "speed": {"body": "stage1.carrier", "value": "100 rpm"},
           "stages": {"stage1": {
               "planets": 4,
               "sun": {"teeth": 26, "module": "3 mm", "pressure_angle": "20 deg", "mass": 1, "inertia": 0.01},
               "ring": {"teeth": 70, "module": "3 mm", "pressure_angle": "20 deg", "mass": 5, "inertia": 1},
               "planet": {"teeth": 22, "module": "3 mm", "pressure_angle": "20 deg", "mass": 1, "inertia": 0.01,
                          "dofs": ["x", "y", "theta"]},
               "carrier": {"mass": 5, "inertia": 0.5},
               "sun_mesh": {"stiffness": 1e8}, "ring_mesh": {"stiffness": 1e8},
               "planet_bearing": {"stiffness": {"x": 1e8, "y": 1e8}},
               "ring_support": {"stiffness": {"theta": 1e8}}}}}
    doc["stages"]["stage1"]["carrier"]["dofs"] = ["x", "y", "theta"]
    model = gearnet.load(doc)
    names = model.compiled.meshes.names
    phase = dict(zip(names, model.compiled.kernel.mesh_phase))
    for k, (sun, ring) in enumerate([(0, 0), (0.5, 0.5), (0, 0), (0.5, 0.5)]):
        assert phase[f"stage1.sun_planet{k + 1}"] == pytest.approx(sun, abs=1e-12)
        assert phase[f"stage1.ring_planet{k + 1}"] == pytest.approx(ring, abs=1e-12)


def test_linear_bearing_law_and_reaction():
    # A body-to-ground bearing: the static deflection under a force is F / k (gravity here);
    # a body-to-body bearing (planet to carrier): equal and opposite forces. Tolerance 1e-12.
    spec = {"name": "b", "options": {"gravity": True},
            "bodies": {"a": {"type": "Inertia", "mass": 10, "inertia": 1, "dofs": ["x", "y"]},
                       "b": {"type": "Inertia", "mass": 4, "inertia": 1, "dofs": ["x", "y"]}},
            "connectors": {"ka": {"type": "Bearing", "body": "a", "stiffness": {"x": 2e7, "y": 1e7}},
                           "kab": {"type": "Bearing", "body": "b", "other": "a", "stiffness": {"x": 5e6, "y": 5e6}}}}
    st = gearnet.load(spec).static()
    ya, yb = st.q[1], st.q[3]
    assert ya == pytest.approx(-14 * 9.81 / 1e7, rel=1e-12)
    assert yb - ya == pytest.approx(-4 * 9.81 / 5e6, rel=1e-12)
    assert st.support_force["kab"][1] == pytest.approx(4 * 9.81, rel=1e-12)  # holds b up
    assert st.support_force["ka"][1] == pytest.approx(14 * 9.81, rel=1e-12)
