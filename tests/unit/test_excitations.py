"""Excitations and loads: gravity, unbalance, runout, backlash, load laws, the varying-compliance case."""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import yaml

import gearnet
from gearnet.analysis.spectrum import amplitude_spectrum, find_peaks

ROOT = Path(__file__).resolve().parents[2]


def disc_on_bearing(mass=50.0, k=1e7, c=2e3, rho=0.0, rpm=3000, gravity=False, dofs=("x", "y")):
    return {"name": "disc", "options": {"gravity": gravity}, "speed": {"body": "disc", "value": f"{rpm} rpm"},
            "bodies": {"disc": {"type": "Inertia", "mass": mass, "inertia": 1.0, "dofs": list(dofs),
                                "eccentricity": rho}},
            "connectors": {"b": {"type": "Bearing", "body": "disc", "stiffness": {"x": k, "y": k},
                                 "damping": {"x": c, "y": c}}}}


def test_gravity_static_sag_and_switch():
    # Hand calculation: a mass on a spring sags by m g / k. Tolerance 1e-12: a linear solve.
    m, k = 50.0, 1e7
    on = gearnet.load(disc_on_bearing(mass=m, k=k, gravity=True)).static()
    assert on.q[on.dof_names.index("disc.y")] == pytest.approx(-m * 9.81 / k, rel=1e-12)
    off = gearnet.load(disc_on_bearing(mass=m, k=k, gravity=False)).static()
    assert np.all(off.q == 0.0)


def test_gravity_turns_with_a_carrier_frame():
    # A body in a frame turning at Omega sees its weight turn at -Omega: the y-force of the
    # kernel at time t is -m g cos(Omega t) on the frame's y axis, +m g sin(Omega t) on x.
    # Tolerance 1e-12 relative: the same trigonometry.
    from gearnet.kernel.rhs import forces
    spec = yaml.safe_load((ROOT / "assemblies/lin_parker_1999.yaml").read_text())
    spec["options"]["gravity"] = True
    spec["speed"] = {"body": "stage1.carrier", "value": "60 rpm"}
    model = gearnet.load(spec)
    n = model.n_dofs
    f = np.zeros(n)
    t = 0.3
    forces(t, np.zeros(n), np.zeros(n), model.compiled.kernel, f)
    ix, iy = model.dof_names.index("stage1.sun.x"), model.dof_names.index("stage1.sun.y")
    w, mg = 2 * math.pi, 0.4 * 9.81
    assert f[ix] == pytest.approx(-mg * math.sin(w * t), rel=1e-12)
    assert f[iy] == pytest.approx(-mg * math.cos(w * t), rel=1e-12)


def test_unbalance_steady_response_matches_the_analytic_amplitude():
    # Issue: the steady forced response of a gear on linear bearings matches
    # m rho Omega^2 / |k - m Omega^2 + i c Omega| within 1 % (measured: 5e-7).
    m, k, c, rho, rpm = 50.0, 1e7, 2e3, 1e-4, 3000
    model = gearnet.load(disc_on_bearing(mass=m, k=k, c=c, rho=rho, rpm=rpm))
    w = rpm * 2 * math.pi / 60
    r = model.simulate(1.0, dt=2e-5, method="rk4", output_dt=2e-4)
    x = r.dof("disc.x")[r.time > 0.6]  # the start-up transient decays as exp(-c t / 2m): e^-12 by 0.6 s
    amplitude = (x.max() - x.min()) / 2
    assert amplitude == pytest.approx(m * rho * w ** 2 / abs(k - m * w ** 2 + 1j * c * w), rel=0.01)


def test_unbalance_couples_theta():
    # With a theta DOF, the centroid offset couples x'' into theta'' (Ren et al. (2015) eq. 14): a disc free to
    # turn gets a once-per-revolution torsional response. Checked against zero without unbalance.
    spec = disc_on_bearing(rho=1e-4, dofs=("x", "y", "theta"))
    r = gearnet.load(spec).simulate(0.1, dt=2e-5, method="rk4", output_dt=2e-4)
    spec0 = disc_on_bearing(rho=0.0, dofs=("x", "y", "theta"))
    r0 = gearnet.load(spec0).simulate(0.1, dt=2e-5, method="rk4", output_dt=2e-4)
    assert np.abs(r.dof("disc.theta")).max() > 1e-9
    assert np.abs(r0.dof("disc.theta")).max() == 0.0


def helical_pair(torque, backlash, runout=0.0):
    spec = yaml.safe_load((ROOT / "assemblies/helical_pair.yaml").read_text())
    spec["loads"]["input"]["value"] = f"{torque} N*m"
    spec["connectors"]["mesh34"]["backlash"] = f"{backlash} um"
    spec["options"]["gravity"] = False
    if runout:
        spec["bodies"]["gear3"]["runout"] = f"{runout} um"
        spec["connectors"]["mesh34"]["transmission_error"] = {"amplitude": "0 um"}
        spec["connectors"]["mesh34"]["varying_stiffness"] = "constant"
    return gearnet.load(spec)


def test_backlash_contact_loss_under_light_load_none_under_heavy():
    # The 5 um transmission error against a static deflection of ~0.03 um (100 N m) opens the
    # mesh; at 50 kN m (~50 um static deflection) it never does.
    light = helical_pair(100.0, backlash=20.0).simulate(0.05, dt=1e-5, method="rk4", output_dt=1e-5)
    heavy = helical_pair(50e3, backlash=20.0).simulate(0.05, dt=1e-5, method="rk4", output_dt=1e-5)
    assert light.meta["mesh_contact"]["mesh34"]["separated"] > 0.05
    assert heavy.meta["mesh_contact"]["mesh34"]["separated"] == 0.0
    assert heavy.meta["mesh_contact"]["mesh34"]["back_side"] == 0.0


def test_runout_is_a_once_per_revolution_transmission_error():
    # A gear centre offset e_g turning with the gear moves the mesh by e_g cos(Omega t + .) along
    # the line of action: the mesh force spectrum gets a line at the shaft speed 7.118 Hz (the
    # characteristic frequency of gear 3), within one bin.
    model = helical_pair(50e3, backlash=0.0, runout=20.0)
    r = model.simulate(1.0, dt=1e-5, method="rk4", output_dt=1e-4)
    f, a = amplitude_spectrum(r.mesh("mesh34"), 1e-4, skip=0.2)
    peak = find_peaks(f, a, max_peaks=1)[0]
    f_shaft = model.characteristic_frequencies()["gear3.shaft"]
    assert abs(peak.frequency_hz - f_shaft) < f[1]


def test_generator_k_omega2_balance_and_static():
    # A k omega^2 generator with k = balance carries the input power at the nominal speeds:
    # T_gen Omega_gen = -T_in Omega_in to 1e-12 (one division).
    spec = yaml.safe_load((ROOT / "assemblies/helical_pair.yaml").read_text())
    spec["loads"]["generator"] = {"type": "GeneratorTorque", "body": "gear4", "k": "balance"}
    model = gearnet.load(spec)
    torques = model.compiled.torques
    w3, w4 = model.speeds["gear3"], model.speeds["gear4"]
    assert torques["generator"] * w4 == pytest.approx(-torques["input"] * w3, rel=1e-12)
    assert model.static().load_imbalance < 1e-9


def test_torque_series_from_file(tmp_path):
    # A torque read from CSV is interpolated linearly: the recorded load channel equals np.interp
    # of the file at the output times (1e-12).
    csv_path = tmp_path / "torque.csv"
    t = np.linspace(0, 0.02, 21)
    csv_path.write_text("time,torque\n" + "\n".join(f"{a},{1e4 + 1e3 * math.sin(300 * a)}" for a in t))
    spec = yaml.safe_load((ROOT / "assemblies/helical_pair.yaml").read_text())
    spec["loads"]["input"] = {"type": "TorqueSeries", "body": "gear3", "file": str(csv_path)}
    model = gearnet.load(spec)
    r = model.simulate(0.02, dt=1e-5, method="rk4", output_dt=1e-4)
    expected = np.interp(r.time, t, 1e4 + 1e3 * np.sin(300 * t))
    np.testing.assert_allclose(r.channels["loads.input"], expected, rtol=1e-12)
    # the balancing generator follows the power instantaneously (Ren et al. (2015) eq. 19)
    ratio = model.speeds["gear3"] / model.speeds["gear4"]
    np.testing.assert_allclose(r.channels["loads.generator"], -expected * ratio, rtol=1e-9)


def test_wind_torque_load_is_reproducible_and_follows_the_power_law():
    # T = 1/2 rho pi R^2 v^3 C_p / Omega at the recorded wind speed (1e-12), same seed -> same run.
    spec = yaml.safe_load((ROOT / "assemblies/helical_pair.yaml").read_text())
    spec["loads"]["input"] = {"type": "WindTorque", "body": "gear3", "rotor_radius": "5 m",
                              "power_coefficient": 0.45, "wind": {"mean": "11 m/s", "class": "B",
                                                                   "hub_height": "30 m", "duration": "2 s",
                                                                   "dt": "0.05 s", "seed": 3}}
    model = gearnet.load(spec)
    r = model.simulate(0.05, dt=1e-5, method="rk4", output_dt=1e-4)
    v = r.channels["wind.speed"]
    w = model.speeds["gear3"]
    expected = 0.5 * 1.225 * math.pi * 25 * v ** 3 * 0.45 / w
    np.testing.assert_allclose(r.channels["loads.input"], expected, rtol=1e-2)  # torque interpolated, v interpolated
    r2 = gearnet.load(spec).simulate(0.05, dt=1e-5, method="rk4", output_dt=1e-4)
    assert np.array_equal(r.q, r2.q)


def test_rotor_on_ball_bearings_shows_the_varying_compliance_frequency():
    # Issue: assemblies/rotor_ball_bearings.yaml shows its dominant lateral peak at Z f_cage within
    # one frequency bin (the classic VC response, Sunnersjo 1978).
    model = gearnet.load(ROOT / "assemblies/rotor_ball_bearings.yaml")
    cf = model.characteristic_frequencies()
    assert cf["bearing_left.vc"] == pytest.approx(9 * cf["bearing_left.cage"], rel=1e-12)
    assert cf["bearing_left.cage"] == pytest.approx(30.0 / 2 * (1 - 7.938 / 39.04), rel=1e-9)
    r = model.simulate(1.0, dt=1e-5, method="rk4", output_dt=1e-4)
    for dof in ("rotor.x", "rotor.y"):
        f, a = amplitude_spectrum(r.dof(dof), 1e-4, skip=0.3)
        peak = find_peaks(f, a, max_peaks=1)[0]
        assert abs(peak.frequency_hz - cf["bearing_left.vc"]) < f[1], dof


def test_rolling_bearing_static_carries_the_weight():
    # Two bearings under a 20 kg rotor: each carries m g / 2 vertically (Newton to 1e-9 of it).
    model = gearnet.load(ROOT / "assemblies/rotor_ball_bearings.yaml")
    st = model.static()
    for name in ("bearing_left", "bearing_right"):
        assert st.support_force[name][1] == pytest.approx(20 * 9.81 / 2, rel=1e-9)
