"""Dead zone: identity minus saturation, and the flange deadband spring built on it."""

import math

import numpy as np
import pytest
from scipy.integrate import quad

from dfhunt.nonlinearities import dead_zone, saturation


def test_dead_zone_is_identity_minus_saturation():
    A = np.logspace(-2, 2, 50)
    N = dead_zone(0.7, slope=2.0).describing_function(A)
    np.testing.assert_allclose(N, 2.0 * (1 - saturation(0.7).describing_function(A)), atol=1e-15)
    assert np.all(N[A <= 0.7] == 0)


def test_against_quad():
    f = lambda x: np.where(np.abs(x) > 0.7, x - 0.7 * np.sign(x), 0.0)
    for A in (1.0, 3.0):
        t0 = np.arcsin(0.7 / A)
        ref = 4 / (np.pi * A) * quad(lambda t: f(A * np.sin(t)) * np.sin(t), t0, np.pi / 2)[0]
        assert abs(complex(dead_zone(0.7).describing_function(A)) - ref) < 1e-14


def test_map_and_errors():
    dz = dead_zone(1.0, 3.0)
    np.testing.assert_allclose(dz(np.array([-2.0, -1.0, 0.5, 1.5])), [-3.0, 0.0, 0.0, 1.5])
    with pytest.raises(ValueError, match="half_width"):
        dead_zone(0.0)
    assert math.isclose(dz.slope_at_origin, 0.0)
