"""Saturation block against python-control's analytic saturation and an explicit integral."""

import control
import numpy as np
import pytest
from scipy.integrate import quad

from dfhunt.nonlinearities import saturation, saturation_gain


def test_known_value():
    # A = 2 delta: (2/pi)(pi/6 + sqrt(3)/4)
    assert abs(saturation_gain(2.0, 1.0) - (2 / np.pi) * (np.pi / 6 + np.sqrt(3) / 4)) < 1e-15


@pytest.mark.filterwarnings("ignore:asymmetric saturation")
@pytest.mark.parametrize("ub,lb", [(1.0, -1.0), (2.0, -0.5), (0.3, -1.7)])
def test_against_python_control(ub, lb):
    pc = control.saturation_nonlinearity(ub, lb)
    A = np.linspace(max(ub, -lb) * 1.01, 10, 25)   # python-control's formula holds beyond both limits
    N = saturation(ub, lb).describing_function(A)
    ref = np.array([pc.describing_function(a) for a in A])
    np.testing.assert_allclose(N, ref, rtol=1e-13)
    x = np.linspace(-5, 5, 101)
    np.testing.assert_array_equal(saturation(ub, lb)(x), pc(x))


def test_slope_and_asymmetry_against_quad():
    blk = saturation(2.0, -0.5, slope=3.0)
    f = lambda x: np.clip(3.0 * x, -0.5, 2.0)
    for A in (0.1, 0.5, 1.0, 4.0):
        u = [np.arcsin(min(1, d / A)) for d in (0.5 / 3, 2 / 3)]
        pts = [p for v in u for p in (v, np.pi - v, np.pi + v, 2 * np.pi - v)]
        ref = quad(lambda t: f(A * np.sin(t)) * np.sin(t), 0, 2 * np.pi, limit=200, points=pts,
                   epsabs=1e-15)[0] / (np.pi * A)
        assert abs(complex(blk.describing_function(A)) - ref) < 1e-11
    assert blk.breakpoints.tolist() == [0.5 / 3, 2 / 3]


def test_bad_parameters():
    with pytest.raises(ValueError, match="upper"):
        saturation(-1.0)
    with pytest.raises(ValueError, match="lower"):
        saturation(1.0, 0.5)
    with pytest.raises(ValueError, match="slope"):
        saturation(1.0, slope=0.0)
    with pytest.raises(TypeError):
        saturation(1.0, uper=2.0)
