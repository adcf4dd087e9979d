"""The step check against the truth: on the bundled wind turbine gearbox, its estimate of the
error at a step is compared with the error measured against a fine step (2.5e-6 s), over the
check's own window and over 0.2 s, and its recommended step is verified to meet the target.

Measured (docs/performance.md, "The step check"): estimate 3.4 %, 0.11 %, 0.015 % at 5e-5, 2e-5, 1e-5 s;
true over 0.2 s 5.2 %, 0.12 %, 0.016 %."""
from __future__ import annotations

from pathlib import Path

import pytest

import gearnet
from gearnet.analysis.simulate import run_rk4
from gearnet.analysis.step_check import check_step, vibration_error, window_for

REN = Path(__file__).resolve().parents[2] / "assemblies" / "ren2015_wind_turbine.yaml"
FINE, SPAN, GRID = 2.5e-6, 0.2, 1e-4


@pytest.fixture(scope="module")
def ren():
    model = gearnet.load(REN)
    y0 = model.initial_state()
    _, fine, status = run_rk4(model.compiled, y0, SPAN, FINE, GRID)
    assert status == "ok"
    return model, y0, fine[:, :model.n_dofs]


def true_error(model, y0, fine, dt, span=SPAN):
    _, Y, status = run_rk4(model.compiled, y0, span, dt, GRID)
    assert status == "ok"
    k = len(Y)
    return vibration_error(Y[:, :model.n_dofs], fine[:k], model.dof_names)[0]


@pytest.mark.parametrize("dt", [5e-5, 2e-5, 1e-5])
def test_estimate_against_the_error_of_a_fine_step(ren, dt):
    model, y0, fine = ren
    window = window_for(model.compiled.meshes.freq)
    check = check_step(model.compiled, y0, dt, 1e-4, window)
    assert check.order_measured and 2.0 < check.order < 4.0  # not RK4's 4: the laws are not smooth
    over_window = true_error(model, y0, fine, dt, span=round(window / GRID) * GRID)
    over_span = true_error(model, y0, fine, dt)
    assert check.error == pytest.approx(over_window, rel=0.35)  # Richardson on the window itself
    assert over_span / 2 < check.error < 2 * over_span  # and within a factor 2 over 0.2 s


def test_recommended_step_meets_the_target(ren):
    model, y0, fine = ren
    check = check_step(model.compiled, y0, 5e-5, 5e-5, window_for(model.compiled.meshes.freq))
    assert not check.ok and check.error > 0.02
    assert check.recommended_dt == pytest.approx(2.5e-5)
    assert true_error(model, y0, fine, check.recommended_dt) < check.target
