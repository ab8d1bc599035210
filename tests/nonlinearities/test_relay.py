"""Relay with dead zone and hysteresis against python-control and first principles."""

import control
import numpy as np
import pytest

from dfhunt.nonlinearities import relay


@pytest.mark.parametrize("b,c", [(1.0, 0.5), (2.0, 0.1), (0.3, 1.0)])
def test_hysteresis_relay_against_python_control(b, c):
    pc = control.relay_hysteresis_nonlinearity(b, c)
    A = np.linspace(c * 1.001, 10 * c, 30)
    N = relay(b, hysteresis=c).describing_function(A)
    np.testing.assert_allclose(N, [pc.describing_function(a) for a in A], rtol=1e-13)
    Nn = relay(b, hysteresis=c).describing_function(A, method="numeric")
    np.testing.assert_allclose(Nn, N, rtol=1e-12)


def test_waveform_matches_python_control_state_machine():
    pc = control.relay_hysteresis_nonlinearity(1.0, 0.5)
    x = np.array([0.0, 0.3, 0.6, 0.2, -0.4, -0.6, -0.2, 0.4, 0.7])
    np.testing.assert_array_equal(relay(1.0, hysteresis=0.5)(x), [pc(v) for v in x])


def test_below_switching_the_relay_never_switches():
    r = relay(1.0, hysteresis=0.5, dead_zone=0.2)
    A = np.array([0.0, 0.3, 0.7])          # 0.7 = d + h exactly: x never exceeds it
    np.testing.assert_array_equal(r.describing_function(A), 0.0)
    np.testing.assert_array_equal(r.describing_function(A, method="numeric"), 0.0)


def test_ideal_relay_and_dead_zone_relay():
    A = np.array([0.5, 1.0, 3.0])
    np.testing.assert_allclose(relay(2.0).describing_function(A), 8 / (np.pi * A), rtol=1e-15)
    d = 0.4
    N = relay(2.0, dead_zone=d).describing_function(A)
    np.testing.assert_allclose(N, 8 / (np.pi * A) * np.sqrt(1 - (d / A) ** 2), rtol=1e-14)
    assert not relay(2.0, dead_zone=d).memory


def test_three_level_hysteresis_from_switching_angles():
    """Output +b on [theta_on, theta_off]: b1 = (2b/pi)(cos on - cos off), a1 = (2b/pi)(sin off - sin on)."""
    b, d, h, A = 1.5, 0.3, 0.1, 0.9
    on = np.arcsin((d + h) / A)
    off = np.pi - np.arcsin((d - h) / A)
    ref = (2 * b / np.pi) * ((np.cos(on) - np.cos(off)) + 1j * (np.sin(off) - np.sin(on))) / A
    r = relay(b, hysteresis=h, dead_zone=d)
    assert abs(complex(r.describing_function(A)) - ref) < 1e-15
    assert abs(complex(r.describing_function(A, method="numeric")) - ref) < 1e-13


def test_errors():
    with pytest.raises(ValueError, match="hysteresis"):
        relay(1.0, hysteresis=-0.1)
    with pytest.raises(ValueError, match="unbounded"):
        relay(1.0).describing_function(0.0)
