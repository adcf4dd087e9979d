"""gearnet.analysis.step_check: the error measure, the observed order, the recommended step."""
from __future__ import annotations

import math

import numpy as np
import pytest

from gearnet.analysis import step_check as sc


def test_vibration_error_is_about_the_mean_relative_and_worst_over_dofs():
    t = np.linspace(0, 1, 2001)[:, None]
    ref = np.hstack([5 + np.sin(2 * np.pi * 10 * t), 0.01 * np.cos(2 * np.pi * 3 * t), 1e-12 * t])
    a = ref.copy()
    a[:, 0] += 3.0  # another mean: no error
    a[:, 1] *= 1.02  # 2 % of that DOF's vibration
    a[:, 2] *= 5  # below FLOOR x the largest translation: not judged
    err, j = sc.vibration_error(a, ref, ["b.x", "b.y", "c.x"])
    assert j == 1 and err == pytest.approx(0.02, rel=1e-9)


def test_rotations_and_translations_are_judged_apart():
    t = np.linspace(0, 1, 501)[:, None]
    ref = np.hstack([1e-3 * np.sin(7 * t), 1e-9 * np.sin(11 * t)])  # a large rotation, a small translation
    a = ref * np.array([1.0, 1.1])
    err, j = sc.vibration_error(a, ref, ["g.theta", "g.x"])
    assert j == 1 and err == pytest.approx(0.1, rel=1e-9)


def test_order_measured_or_cautious_fallback():
    assert sc._order(8e-3, 1e-3) == (pytest.approx(3.0), True)
    assert sc._order(1e-2, 1e-2 / 2 ** 2.6) == (pytest.approx(2.6), True)
    assert sc._order(1e-3, 2e-3) == (sc.ORDER_FALLBACK, False)  # the smaller step differs more: no order
    assert sc._order(1e-2, 1e-8) == (sc.ORDER_FALLBACK, False)  # beyond RK4's 4
    assert sc._order(0.0, 0.0) == (sc.ORDER_FALLBACK, False)


def test_recommended_step_is_the_largest_output_dt_over_k_meeting_the_target():
    # e(h) = 4 % (h / 5e-5)^3: 1 % at 5e-5 * 4^(-1/3) = 3.15e-5 -> output_dt / 2 = 2.5e-5
    h, e = sc.recommend(5e-5, 0.04, 3.0, 5e-5)
    assert h == pytest.approx(2.5e-5) and e == pytest.approx(0.04 / 8)
    h, e = sc.recommend(1e-5, 0.0001, 3.0, 5e-5)  # fine already: at most GROWTH x dt
    assert h == pytest.approx(5e-5 / 3) and h <= sc.GROWTH * 1e-5
    h, _ = sc.recommend(1e-4, 10.0, 2.0, 1e-3)
    assert 1e-3 / h == pytest.approx(round(1e-3 / h)) and 10.0 * (h / 1e-4) ** 2 <= 0.01


def test_window_and_cost():
    assert sc.window_for([697.5, 163.7]) == pytest.approx(10 / 697.5)
    assert sc.window_for([5000.0]) == sc.WINDOW_MIN
    assert sc.window_for([]) == sc.WINDOW_MIN
    assert sc.window_for([697.5], t_end=0.005) == 0.005
    assert sc.relative_cost(0.02, 1.4) == pytest.approx(0.1)


def test_summary_and_lines_of_a_failed_check():
    c = sc.StepCheck(dt=5e-5, output_dt=5e-5, window=0.0143, error=0.034, worst_dof="gear4.theta", order=3.37,
                     order_measured=True, recommended_dt=2.5e-5, recommended_error=0.0033,
                     differences=(0.0303, 0.0029), checked_dt=5e-5)
    assert not c.ok and c.k == 2
    assert c.summary() == ("estimated error 3.4 % at dt 5e-05 s (worst DOF gear4.theta; target 1 %); "
                           "use --dt 2.5e-05 s (output_dt / 2, estimated 0.33 %)")
    text = "\n".join(c.lines())
    assert "observed order:          3.37" in text and "NOT met" in text
    assert sc.percent(math.inf) == "inf %"
