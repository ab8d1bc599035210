"""Backlash (play operator) against python-control's friction backlash."""

import control
import numpy as np
import pytest

from dfhunt.nonlinearities import backlash


@pytest.mark.parametrize("b", [0.2, 1.0, 3.0])
def test_against_python_control(b):
    pc = control.friction_backlash_nonlinearity(b)
    A = np.linspace(0.5 * b * 1.001, 20 * b, 30)
    N = backlash(b).describing_function(A)
    np.testing.assert_allclose(N, [pc.describing_function(a) for a in A], rtol=1e-13)
    np.testing.assert_allclose(backlash(b).describing_function(A, method="numeric"), N, rtol=1e-12)


def test_small_amplitude_output_never_moves():
    np.testing.assert_array_equal(backlash(1.0).describing_function([0.0, 0.2, 0.5]), 0.0)


def test_large_amplitude_tends_to_unity_with_lag():
    N = backlash(1.0).describing_function(1e4)
    assert abs(N - 1) < 1e-3 and N.imag < 0


def test_waveform_and_errors():
    pc = control.friction_backlash_nonlinearity(2.0)
    x = np.array([0.0, 1.0, 2.0, 1.0, 0.0, -1.0, -3.0, 0.0])
    np.testing.assert_array_equal(backlash(2.0)(x), [pc(v) for v in x])
    with pytest.raises(ValueError, match="width"):
        backlash(0.0)
