"""Basic rating life (ISO 281): the load rating C (gearnet.physics.bearing_rating), the equivalent
load P = X Fr + Y Fa, and L10 of a load and speed history (gearnet.analysis.bearing_life).

Sources and tolerances:
- hand calculations (L10 = (C/P)^p, the revolution-weighted p-mean of two load levels, the ISO 281
  formulas written out in the test): 1e-12 relative, float rounding only;
- the ISO 281 rating of the 6205 (library/bearings.yaml geometry: Z = 9, D_w = 7.938 mm,
  D_pw = 39.04 mm) against its catalogue rating C = 14.0 kN (the standard rating of 62-series
  tables, the part's dynamic_load_rating): within 1 %, the catalogue prints three digits of the
  same ISO 281 rating and D_pw is Harris's nominal, not the maker's drawing. Against the SKF
  Explorer rating 14.8 kN: 4-7 % below it, since a maker's rating includes its own material and
  quality factor (SKF Explorer is rated above ISO 281's b_m);
- X, Y, e: ISO 281:2007 Table 3 values at their rows, exact;
- chunked == whole: 1e-12 relative (the same sums in another order);
- the planet bearing's speed: the planet relative to the carrier, |Omega_p - Omega_c| =
  (r_ring / r_planet) Omega_c with the ring held (Willis, base radii as the model's), 1e-9 relative.
"""
from __future__ import annotations

import math

import numpy as np
import pytest
import yaml
from conftest import ROOT, lin_parker_turning

import gearnet
from gearnet.analysis.bearing_life import BearingLifeSink, bearing_life, unrated_bearings
from gearnet.components.rolling_bearing import RollingBearing
from gearnet.output.model_info import ConnectorInfo, ModelInfo
from gearnet.output.results import Results
from gearnet.physics import bearing_rating as iso

ROTOR = ROOT / "assemblies" / "rotor_ball_bearings.yaml"
REL = 1e-12


def _part(name):
    parts = yaml.safe_load((ROOT / "library" / "bearings.yaml").read_text())["parts"]
    return {k: v for k, v in parts[name].items() if k != "type"}


@pytest.fixture(scope="module")
def rotor():
    """The rotor on two 6205s at 1800 rpm (catalogue C = 14.0 kN), and its ModelInfo."""
    model = gearnet.load(ROTOR)
    return model, ModelInfo.from_model(model)


def _results(model, info, time, forces, v=None):
    """Results of `model` with the given support forces {bearing: (n, 3)} and no displacements."""
    n = len(time)
    return Results(time=np.asarray(time, float), dof_names=list(model.dof_names), q=np.zeros((n, len(model.dof_names))),
                   v=v, support_force={k: np.asarray(f, float) for k, f in forces.items()},
                   support_dofs={k: ["x", "y", "z"] for k in forces}, info=info)


# --- the load rating C ---------------------------------------------------------------------------
def test_iso281_rating_of_the_6205_against_its_catalogue_rating():
    part = _part("deep_groove_6205")
    bearing = RollingBearing.build("b", {**part, "body": "rotor"})
    c_catalogue, source = bearing.load_rating()
    assert (c_catalogue, source) == (14.0e3, "catalogue")
    c_iso = iso.dynamic_load_rating("ball", 9, 7.938e-3, 39.04e-3)
    # by hand: f_c at D_w/D_pw = 0.20333 between Table 2's 59.9 (0.20) and 59.8 (0.21)
    fc = 59.9 + (7.938 / 39.04 - 0.20) / 0.01 * (59.8 - 59.9)
    assert c_iso == pytest.approx(1.3 * fc * 9 ** (2 / 3) * 7.938 ** 1.8, rel=REL)
    assert c_iso == pytest.approx(c_catalogue, rel=0.01)
    assert 0.93 < c_iso / 14.8e3 < 0.96  # SKF Explorer 6205: a maker's rating above ISO 281's
    no_c = RollingBearing.build("b", {**part, "body": "rotor", "dynamic_load_rating": None})
    assert no_c.load_rating() == (pytest.approx(c_iso, rel=REL), "ISO 281")


def test_iso281_roller_rating_by_hand():
    # the gearbox's planet bearing: Z = 18, D_we = 40 mm, L_we = 80 mm, D_pw = 260 mm, b_m = 1.1
    c = iso.dynamic_load_rating("roller", 18, 0.040, 0.260, roller_length=0.080)
    fc = 88.2 + (40 / 260 - 0.15) / 0.01 * (88.5 - 88.2)  # Table 4 between 0.15 and 0.16
    assert c == pytest.approx(1.1 * fc * 80 ** (7 / 9) * 18 ** 0.75 * 40 ** (29 / 27), rel=REL)


def test_iso281_ball_formula_is_continuous_at_25_4_mm():
    # 3.647 D_w^1.4 = D_w^1.8 at D_w = 25.4 mm (3.647 = 25.4^0.4 to four digits): 1e-4 relative
    below = iso.dynamic_load_rating("ball", 20, 25.4e-3 * (1 - 1e-9), 250e-3, math.radians(25), 2)
    above = iso.dynamic_load_rating("ball", 20, 25.4e-3 * (1 + 1e-9), 250e-3, math.radians(25), 2)
    assert above == pytest.approx(below, rel=1e-4)


def test_a_geometry_outside_the_fc_table_has_no_rating_and_says_why(rotor):
    b = RollingBearing.build("b", {"body": "g", "kind": "ball", "elements": 6, "element_diameter": "20 mm",
                                   "pitch_diameter": "40 mm"})
    rating = b.life_rating()
    assert rating["dynamic_load_rating"] is None and "outside the ISO 281 f_c table" in rating["rating_source"]
    info = ModelInfo(name="m", file="", connectors=(ConnectorInfo("b", "RollingBearing", ("g", "ground"), "bearings",
                                                                  "b", life_rating=rating),))
    assert "f_c table" in unrated_bearings(info)["b"]
    with pytest.raises(KeyError, match="f_c table"):
        BearingLifeSink(0.0, ["b"]).open(info, {})


# --- the equivalent load P -----------------------------------------------------------------------
def test_equivalent_load_factors_of_iso281_table3():
    pair = iso.load_factors("ball", math.radians(25), 2)  # double-row / paired, 25 deg: e = 0.68
    Fr = np.array([1000.0, 1000.0])
    Fa = np.array([600.0, 800.0])  # Fa/Fr 0.6 <= e, 0.8 > e
    assert iso.equivalent_load(Fr, Fa, pair) == pytest.approx([1000 + 0.92 * 600, 0.67 * 1000 + 1.41 * 800], rel=REL)
    single = iso.load_factors("ball", math.radians(40), 1)  # e = 1.14, X = 0.35, Y = 0.57
    assert iso.equivalent_load([1000.0, 1000.0], [1000.0, 2000.0], single) == pytest.approx(
        [1000.0, 0.35 * 1000 + 0.57 * 2000], rel=REL)
    groove = iso.load_factors("ball", 0.0, 1)
    # with C0r: Fa/C0r = 0.056 gives e = 0.26, Y = 1.71; without: the first row, e = 0.19, Y = 2.30
    assert iso.equivalent_load([1000.0], [560.0], groove, static_load_rating=1e4) == pytest.approx(
        [0.56 * 1000 + 1.71 * 560], rel=REL)
    assert iso.equivalent_load([1000.0, 1000.0], [150.0, 250.0], groove) == pytest.approx(
        [1000.0, 0.56 * 1000 + 2.30 * 250], rel=REL)
    roller = iso.load_factors("roller", 0.0, 1)
    assert iso.equivalent_load([1000.0], [300.0], roller) == pytest.approx([1000.0], rel=REL)  # P = Fr


# --- L10 of a history --------------------------------------------------------------------------
def test_constant_load_gives_c_over_p_to_the_p(rotor):
    model, info = rotor
    t = np.linspace(0.0, 1.0, 101)
    force = np.tile([3000.0, -4000.0, 0.0], (len(t), 1))  # Fr = 5000 N, Fa = 0: P = Fr
    life = bearing_life(_results(model, info, t, {"bearing_left": force, "bearing_right": force}))["bearing_left"]
    assert (life.dynamic_load_rating, life.rating_source, life.life_exponent) == (14.0e3, "catalogue", 3.0)
    assert life.equivalent_load == pytest.approx(5000.0, rel=REL)
    assert life.L10 == pytest.approx((14.0e3 / 5000.0) ** 3, rel=REL)
    assert life.mean_speed == pytest.approx(1800.0, rel=REL)
    assert life.revolutions == pytest.approx(1800.0 / 60.0 * 1.0, rel=REL)
    assert life.L10h == pytest.approx((14.0e3 / 5000.0) ** 3 * 1e6 / (60 * 1800.0), rel=REL)


def test_two_load_levels_give_the_revolution_weighted_p_mean(rotor):
    model, info = rotor
    # 1 s at 1800 rpm under P1 = 4 kN, then 1 s at 3600 rpm under P2 = 7 kN: the revolutions are
    # shared 1 : 2, so P_eq = (P1^3 / 3 + 2 P2^3 / 3)^(1/3), n_mean = 2700 rpm
    t = np.linspace(0.0, 2.0, 201)
    second = t > 1.0 + 1e-9  # each sample carries the step before it
    force = np.zeros((len(t), 3))
    force[:, 0] = np.where(second, 7000.0, 4000.0)
    v = np.zeros((len(t), len(model.dof_names)))
    v[:, model.dof_names.index("rotor.theta")] = np.where(second, 1800.0 * 2 * math.pi / 60, 0.0)
    life = bearing_life(_results(model, info, t, {"bearing_left": force, "bearing_right": force}, v=v),
                        bearings=["bearing_left"])["bearing_left"]
    p_eq = (4000.0 ** 3 / 3 + 2 * 7000.0 ** 3 / 3) ** (1 / 3)
    assert life.equivalent_load == pytest.approx(p_eq, rel=REL)
    assert life.mean_speed == pytest.approx(2700.0, rel=REL)
    assert life.L10 == pytest.approx((14.0e3 / p_eq) ** 3, rel=REL)
    assert life.L10h == pytest.approx((14.0e3 / p_eq) ** 3 * 1e6 / (60 * 2700.0), rel=REL)
    # the window: from t = 1 s on only the second level counts
    late = bearing_life(_results(model, info, t, {"bearing_left": force, "bearing_right": force}, v=v),
                        t_from=1.0)["bearing_left"]
    assert late.equivalent_load == pytest.approx(7000.0, rel=REL)
    assert late.duration == pytest.approx(1.0, rel=REL)


def test_chunked_equals_whole(rotor):
    model, info = rotor
    rng = np.random.default_rng(7)
    n = 997
    t = np.cumsum(rng.uniform(0.5e-3, 1.5e-3, n))
    forces = {b: rng.normal(0.0, 3000.0, (n, 3)) for b in ("bearing_left", "bearing_right")}
    v = np.zeros((n, len(model.dof_names)))
    v[:, model.dof_names.index("rotor.theta")] = rng.normal(0.0, 20.0, n)
    whole_results = _results(model, info, t, forces, v=v)
    whole = bearing_life(whole_results, t_from=t[100])
    sink = BearingLifeSink(t_from=t[100])
    sink.open(info, {})
    cuts = [0, 3, 50, 101, 102, 400, 401, 750, n]
    for a, b in zip(cuts[:-1], cuts[1:]):
        sink.write(whole_results.samples(a, b))
    chunked = sink.close("ok")
    for name, life in whole.items():
        for key, value in life.to_dict().items():
            other = chunked[name].to_dict()[key]
            assert other == (pytest.approx(value, rel=REL) if isinstance(value, float) else value), (name, key)


def test_planet_bearing_turns_relative_to_the_carrier():
    doc = lin_parker_turning(rpm=1000.0)
    stage = doc["stages"]["stage1"]
    stage["planet_bearing"] = {"type": "RollingBearing", "kind": "roller", "elements": 12,
                               "element_diameter": "8 mm", "pitch_diameter": "40 mm", "roller_length": "10 mm",
                               "dynamic_load_rating": "20 kN"}
    model = gearnet.load(doc)
    info = ModelInfo.from_model(model)
    t = np.linspace(0.0, 0.1, 11)
    names = [c.name for c in info.connectors if c.life_rating]
    assert names == [f"stage1.planet{k}_bearing" for k in (1, 2, 3)]
    forces = {name: np.tile([1000.0, 0.0, 0.0], (len(t), 1)) for name in names}
    lives = bearing_life(_results(model, info, t, forces))
    relative_rpm = 137.5 / 50.15 * 1000.0  # ring held: Omega_p - Omega_c = -(r_ring / r_planet) Omega_c
    for life in lives.values():
        assert life.mean_speed == pytest.approx(relative_rpm, rel=1e-9)
        assert life.L10h == pytest.approx((20.0 / 1.0) ** (10 / 3) * 1e6 / (60 * relative_rpm), rel=1e-9)
    absolute_rpm = abs(info.body("stage1.planet1").speed) * 60 / (2 * math.pi)
    assert abs(absolute_rpm - relative_rpm) > 900.0  # the absolute planet speed would be wrong


def test_model_info_carries_the_rating_and_reads_older_files(rotor):
    _, info = rotor
    rating = info.connector("bearing_left").life_rating
    assert rating["dynamic_load_rating"] == 14.0e3 and rating["static_load_rating"] == 7.85e3
    assert ModelInfo.from_dict(info.to_dict()) == info
    older = info.to_dict()
    for c in older["connectors"]:
        del c["life_rating"]
    assert ModelInfo.from_dict(older).connector("bearing_left").life_rating is None
