"""The wind turbine's operating curve (docs/model.md section 14): its regions, the pitch's high-pass,
its input (speed and generator law from the curve, errors located) and the constant-power law in
the kernel, each against a hand calculation."""
from __future__ import annotations

import copy
import math
from pathlib import Path

import numpy as np
import pytest
import yaml

import gearnet
from gearnet.errors import SpecErrors
from gearnet.physics.operating_curve import CurveError, OperatingCurve, high_pass

ROOT = Path(__file__).resolve().parents[2]
RPM = math.pi / 30


def curve(**changes):
    """The bundled turbine's curve (assemblies/ren2015_wind_turbine_operating.yaml)."""
    values = dict(cut_in=3.5, cut_out=25.0, rated_power=2e6, rated_rotor_speed=17 * RPM, min_rotor_speed=9 * RPM,
                  optimal_tsr=7.5, cp_max=0.47, rotor_radius=40.0)
    return OperatingCurve(**{**values, **changes})


# --- regions ------------------------------------------------------------------------------------

def test_rated_wind_gives_rated_power():
    # 1/2 rho pi R^2 cp V_rated^3 = P_rated: a cube root and its cube, 1e-12 relative.
    c = curve()
    assert 0.5 * 1.225 * math.pi * 40 ** 2 * 0.47 * c.rated_wind ** 3 == pytest.approx(2e6, rel=1e-12)
    assert c.rated_wind == pytest.approx(11.1392, abs=1e-4)  # hand: (2e6 / 3079.5)^(1/3)


def test_region_2_tracks_the_optimal_tip_speed_ratio():
    # 6 m/s: Omega = 7.5 * 6 / 40 = 1.125 rad/s, within [9, 17] rpm; T = P / Omega (1e-12).
    op = curve().operating_point(6.0)
    assert op.rotor_speed == pytest.approx(1.125, rel=1e-12)
    assert op.torque == pytest.approx(0.5 * 1.225 * math.pi * 1600 * 0.47 * 216 / 1.125, rel=1e-12)
    assert op.region == "below_rated"


def test_speed_clipped_to_min_and_rated():
    c = curve()
    assert c.operating_point(3.5).rotor_speed == 9 * RPM  # tsr V / R = 0.656 rad/s < 9 rpm
    assert c.operating_point(10.5).rotor_speed == 17 * RPM  # region 2.5: 1.97 rad/s clipped
    assert c.operating_point(18.0).rotor_speed == 17 * RPM


def test_rated_power_held_above_rated():
    # Region 3: P = T Omega = P_rated within 1e-9 relative at every wind up to cut-out.
    c = curve()
    for v in np.linspace(c.rated_wind, 25.0, 41):
        op = c.operating_point(float(v))
        assert op.torque * op.rotor_speed == pytest.approx(2e6, rel=1e-9)
        assert op.power == 2e6
    # 24 m/s: rated torque, not (24 / 11.14)^3 = 10 times it as at fixed speed and constant C_p
    assert c.operating_point(24.0).torque == pytest.approx(2e6 / (17 * RPM), rel=1e-12)


@pytest.mark.parametrize("boundary", ["min", "rated_speed", "rated_wind"])
def test_speed_and_torque_continuous_at_region_boundaries(boundary):
    # Either side of a boundary (1e-9 m/s apart) speed and torque differ by at most 1e-7 relative
    # (their slopes times 1e-9 m/s, a few 1e-9 relative).
    c = curve()
    v = {"min": c.min_rotor_speed * 40 / 7.5, "rated_speed": c.rated_rotor_speed * 40 / 7.5,
         "rated_wind": c.rated_wind}[boundary]
    lo, hi = c.operating_point(v - 1e-9), c.operating_point(v + 1e-9)
    assert hi.rotor_speed == pytest.approx(lo.rotor_speed, rel=1e-7)
    assert hi.torque == pytest.approx(lo.torque, rel=1e-7)


def test_k_omega2_equals_aerodynamic_torque_at_optimal_tsr():
    # k = 1/2 rho pi R^5 cp / tsr^3: k Omega^2 = T_aero at Omega = tsr V / R (region 2), 1e-12;
    # the generator's gain through the operating point is this k there.
    c = curve()
    assert c.optimal_gain == pytest.approx(0.5 * 1.225 * math.pi * 40 ** 5 * 0.47 / 7.5 ** 3, rel=1e-12)
    for v in (5.5, 7.0, 9.0):
        op = c.operating_point(v)
        assert c.optimal_gain * op.rotor_speed ** 2 == pytest.approx(op.torque, rel=1e-12)
        assert c.generator_gain(v) == pytest.approx(c.optimal_gain, rel=1e-12)
        assert c.generator_torque(op.rotor_speed, v) == pytest.approx(op.torque, rel=1e-12)
    # above rated: constant power P / Omega at any speed
    assert c.generator_torque(1.9, 18.0) == pytest.approx(2e6 / 1.9, rel=1e-15)


def test_torque_sensitivity_is_three_torques_per_wind():
    # dT/dV = 3 T / V at fixed Omega and C_p at its optimum (dC_p/dlambda = 0); a central
    # difference of 1/2 rho pi R^2 cp V^3 / Omega at 6 m/s agrees to 1e-6 relative.
    c = curve()
    op = c.operating_point(6.0)
    def f(v):
        return 0.5 * 1.225 * math.pi * 1600 * 0.47 * v ** 3 / op.rotor_speed
    assert op.torque_per_wind == pytest.approx((f(6.001) - f(5.999)) / 0.002, rel=1e-6)
    np.testing.assert_allclose(c.wind_torque([5.0, 6.0, 7.0], 6.0),
                               op.torque + op.torque_per_wind * np.array([-1, 0, 1]), rtol=1e-15)


def test_parked_outside_cut_in_cut_out():
    c = curve()
    c.operating_point(3.5)
    c.operating_point(25.0)  # the ends are inclusive
    for v in (3.49, 25.01):
        with pytest.raises(ValueError, match="parked"):
            c.operating_point(v)


def test_inconsistent_curves_refused():
    with pytest.raises(CurveError, match="min_rotor_speed"):
        curve(min_rotor_speed=20 * RPM)
    with pytest.raises(CurveError, match="rated wind"):  # 2 MW reached only at 11.1 m/s > cut_out
        curve(cut_out=10.0)
    with pytest.raises(CurveError, match="Betz"):
        curve(cp_max=0.6)


# --- the pitch's first-order response ------------------------------------------------------------

def test_high_pass_step_response_has_the_time_constant():
    # A unit step at sample 10 decays as exp(-(t - t_10) / tau): exact at the samples (1e-12).
    dt, tau = 0.05, 1.7
    x = np.zeros(200)
    x[10:] = 1.0
    y = high_pass(x, dt, tau)
    assert np.all(y[:10] == 0.0)
    n = np.arange(190)
    np.testing.assert_allclose(y[10:], np.exp(-n * dt / tau), rtol=1e-12)
    # after one tau 1/e of the step is left: slow wind changes are regulated away
    assert y[10 + 34] == pytest.approx(math.exp(-1.0), rel=1e-12)


def test_high_pass_passes_fast_and_removes_slow_changes():
    # Sinusoids: gain omega tau / sqrt(1 + (omega tau)^2) once settled (amplitude fitted over whole
    # periods): 0.5 Hz passes (0.983), 0.005 Hz is cut to 0.053. Tolerance 2 %: the filter is exact
    # for steps at the samples, not for a sinusoid sampled 40 times a period (+1.4 % at 0.5 Hz).
    dt, tau = 0.05, 1.7
    t = np.arange(0, 3000, dt)
    for f in (0.5, 0.005):
        y = high_pass(np.sin(2 * np.pi * f * t), dt, tau)
        w = 2 * np.pi * f * tau
        late = t >= 1000
        s, c = np.sin(2 * np.pi * f * t[late]), np.cos(2 * np.pi * f * t[late])
        amplitude = math.hypot(2 * np.mean(y[late] * s), 2 * np.mean(y[late] * c))
        assert amplitude == pytest.approx(w / math.hypot(1, w), rel=2e-2)


# --- input, lowering, kernel ---------------------------------------------------------------------

def operating_doc():
    return yaml.safe_load((ROOT / "assemblies/ren2015_wind_turbine_operating.yaml").read_text())


def small_turbine(mean="6 m/s", generator="operating_curve"):
    """A two-inertia turbine (rotor, generator on one shaft, ratio 1): the curve's speeds and laws
    with no gearbox to reflect them."""
    doc = operating_doc()
    rotor = copy.deepcopy(doc["loads"]["rotor_torque"])
    rotor["wind"].update(mean=mean, duration="4 s")
    return {"name": "two_inertia", "options": {"gravity": False},
            "speed": {"body": "rotor", "value": "operating_curve"},
            "bodies": {"rotor": {"type": "Inertia", "inertia": "3.5e6 kg*m^2"},
                       "generator": {"type": "Inertia", "inertia": "7.3e5 kg*m^2"}},
            "connectors": {"shaft": {"type": "Shaft", "between": ["rotor", "generator"], "stiffness": "1.5e8 N*m/rad",
                                     "damping_ratio": 0.02}},
            "loads": {"rotor_torque": {**rotor, "body": "rotor"},
                      "generator_torque": {"type": "Torque", "body": "generator", "value": generator}},
            "run": {"t_end": "1 s", "method": "rk4", "dt": "1e-3 s"}}


@pytest.mark.parametrize("mean, rpm", [(6.0, 7.5 * 6 / 40 / RPM), (11.0, 17.0), (18.0, 17.0)])
def test_input_speed_follows_the_curve(mean, rpm):
    model = gearnet.load(small_turbine(f"{mean} m/s"))
    assert model.speeds["rotor"] == pytest.approx(rpm * RPM, rel=1e-12)
    op = curve().operating_point(mean)
    assert model.compiled.torques["rotor_torque"] == pytest.approx(op.torque, rel=1e-12)
    assert model.compiled.torques["generator_torque"] == pytest.approx(-op.torque, rel=1e-12)


def test_generator_laws_lowered_by_region():
    # Below rated -k w|w|, k = T / Omega^2 (the optimal gain in region 2). Above, the generator's
    # constant power on its filtered speed is the constant -P / Omega; the rotor (pitch) holds
    # +2 MW as P / w.
    below = gearnet.load(small_turbine("6 m/s")).compiled.kernel
    assert below.sp_k.tolist() == pytest.approx([curve().optimal_gain], rel=1e-12)
    assert below.pw_p.size == 0
    model = gearnet.load(small_turbine("18 m/s"))
    above = model.compiled.kernel
    assert above.sp_k.size == 0
    assert above.pw_p.tolist() == pytest.approx([2e6], rel=1e-12)
    assert above.pw_dof.tolist() == [model.compiled.dof_names.index("rotor.theta")]
    np.testing.assert_allclose(above.pw_w, 17 * RPM, rtol=1e-12)
    ig = model.compiled.dof_names.index("generator.theta")
    assert above.f_const[ig] == pytest.approx(-2e6 / (17 * RPM), rel=1e-12)


def test_constant_power_force_in_the_kernel_against_hand_values():
    # f = P / (Omega + theta') on the law's DOF: P = 2e6 W, Omega = 1.780236 rad/s, theta' = 0.01
    # rad/s on the rotor gives 2e6 / 1.790236 = 1.117171e6 N m (1e-12; one division), plus the
    # shaft's damping force; the generator carries its constant -2e6 / Omega and the shaft's.
    from gearnet.kernel.rhs import forces
    model = gearnet.load(small_turbine("18 m/s"))
    d = model.compiled.kernel._replace(ts_dof=np.zeros(0, dtype=np.int64))  # the series off: the laws alone
    names = model.compiled.dof_names
    ir, ig = names.index("rotor.theta"), names.index("generator.theta")
    q, v = np.zeros(len(names)), np.zeros(len(names))
    v[ir] = 0.01
    f = np.zeros(len(names))
    forces(0.0, q, v, d, f)
    omega = 17 * RPM
    C = model.compiled.C
    assert 2e6 / (omega + 0.01) == pytest.approx(1.117171e6, rel=1e-6)
    assert f[ir] == pytest.approx(2e6 / (omega + 0.01) - C[ir, ir] * 0.01, rel=1e-12)
    assert f[ig] == pytest.approx(-2e6 / omega - C[ig, ir] * 0.01, rel=1e-12)


def test_load_channels_reproduce_the_laws():
    # The recorded torques are the kernel's laws at the recorded speeds (1e-12): k w|w| on the
    # generator below rated, -P / Omega above; P / w plus the pitched fluctuation on the rotor above.
    for mean in ("6 m/s", "18 m/s"):
        model = gearnet.load(small_turbine(mean))
        r = model.simulate(0.5, dt=1e-3, method="rk4", output_dt=1e-2)
        assert r.status == "ok"
        w = model.speeds["generator"] + r.v[:, r.dof_names.index("generator.theta")]
        k = model.compiled.kernel
        expected = -2e6 / model.speeds["generator"] if mean == "18 m/s" else -k.sp_k[0] * w * np.abs(w)
        np.testing.assert_allclose(r.channels["loads.generator_torque"], expected, rtol=1e-12)
    # above rated the rotor's torque is 2 MW / w_rotor + the high-passed fluctuation (zero at t = 0)
    wr = model.speeds["rotor"] + r.v[:, r.dof_names.index("rotor.theta")]
    assert r.channels["loads.rotor_torque"][0] == pytest.approx(2e6 / wr[0], rel=1e-12)


def test_mean_wind_outside_the_curve_is_an_input_error():
    doc = small_turbine("2 m/s")
    with pytest.raises(SpecErrors) as exc:
        gearnet.load(doc)
    text = str(exc.value)
    assert "loads.rotor_torque.wind.mean" in text and "parked" in text and len(text.splitlines()) == 1


def test_curve_errors_are_located():
    doc = small_turbine()
    doc["loads"]["rotor_torque"]["operating_curve"]["min_rotor_speed"] = "20 rpm"
    with pytest.raises(SpecErrors, match=r"operating_curve\.min_rotor_speed: must not exceed rated_rotor_speed"):
        gearnet.load(doc)
    doc = small_turbine()
    doc["loads"]["rotor_torque"]["operating_curve"]["cut_of"] = "25 m/s"
    with pytest.raises(SpecErrors, match=r"cut_of: unknown key \(did you mean 'cut_out'\?\)"):
        gearnet.load(doc)


def test_speed_given_apart_from_the_curve_is_refused():
    doc = small_turbine("6 m/s")
    doc["speed"]["value"] = "17 rpm"
    with pytest.raises(SpecErrors, match="value: operating_curve"):
        gearnet.load(doc)


def test_operating_curve_generator_needs_a_curve():
    doc = small_turbine()
    del doc["loads"]["rotor_torque"]["operating_curve"]
    doc["speed"]["value"] = "17 rpm"
    with pytest.raises(SpecErrors, match="'operating_curve' needs exactly one WindTorque"):
        gearnet.load(doc)


def test_override_of_the_mean_wind_moves_the_operating_point():
    # --set loads.rotor_torque.wind.mean gives the case its own rotor speed and torques.
    model = gearnet.load(ROOT / "assemblies/ren2015_wind_turbine_operating.yaml",
                         overrides=["loads.rotor_torque.wind.mean=6 m/s"])
    op = curve().operating_point(6.0)
    assert model.speeds["hub"] == pytest.approx(op.rotor_speed, rel=1e-12)
    assert model.compiled.torques["rotor_torque"] == pytest.approx(op.torque, rel=1e-12)
    ratio = model.speeds["generator"] / model.speeds["hub"]
    assert model.compiled.torques["generator_torque"] == pytest.approx(-op.torque / ratio, rel=1e-12)


def test_bundled_operating_sweep_runs_each_case_at_its_operating_point():
    # sweeps/ren2015_operating_smoke.yaml: each case's model (as a sweep worker builds it) turns at
    # the curve's rotor speed and carries its mean rotor torque, the generator balancing its power
    # (1e-12 relative: the same formulas, one kinematic solve).
    from gearnet.sweep.case import resolve_cases
    from gearnet.sweep.spec import load_sweep
    from gearnet.sweep.task import load_case_model
    sweep = load_sweep(ROOT / "sweeps/ren2015_operating_smoke.yaml")
    cases = resolve_cases(sweep)
    assert [c.values["loads.rotor_torque.wind.mean"] for c in cases] == ["4 m/s", "8 m/s", "12 m/s", "20 m/s"]
    c = curve()
    for case, mean in zip(cases, (4.0, 8.0, 12.0, 20.0)):
        model = load_case_model(case.payload(sweep, None))
        op = c.operating_point(mean)
        assert model.speeds["hub"] == pytest.approx(op.rotor_speed, rel=1e-12)
        torques = model.compiled.torques
        assert torques["rotor_torque"] == pytest.approx(op.torque, rel=1e-12)
        assert torques["generator_torque"] * model.speeds["generator"] == pytest.approx(-op.power, rel=1e-12)
