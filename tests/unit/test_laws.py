"""The dead-band law of backlash and free play (gearnet.kernel.laws) against its definition
(docs/model.md section 2): exact, the law is a few comparisons and one subtraction."""
import numpy as np
import pytest

from gearnet.kernel.laws import apart_fraction, dead_band, in_contact


@pytest.mark.parametrize("x, b, g, contact", [
    (3.0, 0.0, 3.0, 1.0), (-3.0, 0.0, -3.0, 1.0), (0.0, 0.0, 0.0, 1.0),
    (5.0, 2.0, 3.0, 1.0), (-5.0, 2.0, -3.0, 1.0),
    (1.0, 2.0, 0.0, 0.0), (-2.0, 2.0, 0.0, 0.0), (2.0, 2.0, 0.0, 0.0),
])
def test_dead_band_definition(x, b, g, contact):
    """g(x) = x - b (x > b), 0 (|x| <= b), x + b (x < -b); g = x without backlash."""
    assert dead_band(x, b) == g
    assert in_contact(x, b) == contact


def test_apart_fraction():
    x = np.array([-3.0, -1.0, 0.0, 0.5, 2.0, 1.0])
    assert apart_fraction(x, 1.0) == pytest.approx(4 / 6, abs=0)
    assert apart_fraction(x, 0.0) == 0.0
