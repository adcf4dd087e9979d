"""Shaft torques in the direction of power flow (issue 15, gearnet/analysis/power_flow.py): a
shaft's or coupling's `.T` is the torque it transmits, positive when it carries power from the
input side to the output side, whichever order `between` names its bodies in and whichever way
the train turns; the static result, the run, the tables and the load durations see one sign."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import gearnet
from gearnet.analysis.fatigue import fatigue_of
from gearnet.output.channels import long_name
from gearnet.output.model_info import ModelInfo

ROOT = Path(__file__).resolve().parents[2]
REN = ROOT / "assemblies" / "ren2015_wind_turbine.yaml"
T = 500.0  # N m, driving a and braking b


def train(kind, order, rpm):
    """a driven by T along its rotation, b braked by T against it, one shaft between them."""
    return {"options": {"gravity": False},
            "bodies": {"a": {"type": "Inertia", "inertia": 2.0}, "b": {"type": "Inertia", "inertia": 3.0}},
            "connectors": {"s": {"type": kind, "between": list(order), "stiffness": "1e5 N*m/rad"}},
            "loads": {"drive": {"type": "Torque", "body": "a", "value": f"{T} N*m", "sense": "driving"},
                      "brake": {"type": "Torque", "body": "b", "value": f"{T} N*m", "sense": "braking"}},
            "speed": {"body": "a", "value": f"{rpm} rpm"}}


@pytest.mark.parametrize("kind", ["Shaft", "TorsionalCoupling"])
@pytest.mark.parametrize("order", [("a", "b"), ("b", "a")])
@pytest.mark.parametrize("rpm", [100, -100])
def test_the_transmitted_torque_is_positive_whatever_the_order_and_the_sense(kind, order, rpm):
    """Hand calculation: balanced loads, so the shaft carries T from a to b, exactly (1e-9:
    Newton's convergence). The raw torque on its first body is -T (a first) or +T (b first), and
    the sense of rotation flips the applied torques: the channel is +T in all eight cases, in the
    static result and through a run that starts there (its mean, 1e-6: the run stays at rest)."""
    model = gearnet.load(train(kind, order, rpm))
    static = model.static()
    assert static.support_force["s"][0] == pytest.approx(T, rel=1e-9)
    r = model.simulate(0.05, dt=1e-4, output_dt=1e-3, method="rk4")
    assert r.support_force["s"][:, 0].mean() == pytest.approx(T, rel=1e-6)
    power = r.support_force["s"][:, 0] * abs(model.speeds["a"])  # transmitted a -> b, the input side first
    assert power.mean() > 0


def test_bundled_gearbox_shafts_read_positive_and_so_do_their_load_durations():
    """Issue 15: every torque of the recording was negative and the load-duration histograms sat
    on negative torque. A short run of the bundled gearbox: each shaft's `.T` has a positive mean
    (the rotor's 1.1 MN m down to the generator's 11 kN m), the same in the table (to_pandas) as
    in the results, and every load-duration bin with time in it lies on positive torque."""
    model = gearnet.load(REN)
    r = model.simulate(0.05, output_dt=1e-4, method="dopri5")
    shafts = model.compiled.transmitting
    assert set(shafts) == {"main_shaft", "sun_shaft", "intermediate_shaft", "generator_shaft"}
    table = r.to_pandas()
    for name in shafts:
        torque = r.support_force[name][:, 0]
        assert torque.mean() > 0, name
        assert np.array_equal(table[f"{name}.T"].to_numpy(), torque)
    assert r.support_force["main_shaft"][:, 0].mean() == pytest.approx(1.1e6, rel=0.1)
    assert r.support_force["generator_shaft"][:, 0].mean() == pytest.approx(1.1e4, rel=0.1)
    result = fatigue_of(r, t_from=0.0, channels=["*.T"])
    assert sorted(result.channels) == sorted(f"{s}.T" for s in shafts)
    for name, channel in result.channels.items():
        ld = channel.load_duration
        occupied = np.asarray(ld.time) > 0
        assert occupied.any() and np.all(np.asarray(ld.edges[:-1])[occupied] > 0), name


def test_the_channel_says_its_sign():
    model = gearnet.load(REN)
    info = ModelInfo.from_model(model)
    by_name = {c.name: c for c in model.output_layout(info).channels}
    text = long_name(by_name["main_shaft.T"], info)
    assert "positive in the direction of power flow" in text, text
    assert "positive along +theta" in long_name(by_name["loads.rotor_torque"], info)
