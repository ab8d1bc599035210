"""Damper with relief valve: a frequency-dependent block, checked against quadrature."""

import math

import numpy as np
import pytest
from scipy.integrate import quad

from dfhunt.nonlinearities import relief_damper


def test_against_quadrature_of_the_defining_integral():
    c, F = 3.0, 2.0
    blk = relief_damper(c, F)
    for A, w in [(0.1, 1.0), (1.0, 1.0), (2.0, 5.0)]:
        f = lambda t: np.clip(c * A * w * np.cos(t), -F, F)
        pts = [] if c * A * w <= F else [np.arccos(F / (c * A * w))]
        pts = pts + [np.pi - p for p in pts] + [np.pi + p for p in pts] + [2 * np.pi - p for p in pts]
        b1 = quad(lambda t: f(t) * np.sin(t), 0, 2 * np.pi, points=pts or None, limit=200)[0] / np.pi
        a1 = quad(lambda t: f(t) * np.cos(t), 0, 2 * np.pi, points=pts or None, limit=200)[0] / np.pi
        N = complex(blk.describing_function(A, omega=w))
        assert abs(N - (b1 + 1j * a1) / A) < 1e-12


def test_linear_damper_and_zero_amplitude():
    blk = relief_damper(4.0)
    w = np.array([0.5, 2.0])
    np.testing.assert_allclose(blk.describing_function([0.0, 3.0], omega=w), 4j * w, rtol=1e-15)
    assert blk.frequency_dependent and not blk.memory


def test_large_amplitude_tends_to_a_relay_in_the_rate():
    c, F, w = 1.0, 0.5, 2.0
    A = 1e4
    N = complex(relief_damper(c, F).describing_function(A, omega=w))
    assert math.isclose(N.imag, 4 * F / (math.pi * A), rel_tol=1e-6) and N.real == 0


def test_needs_omega_and_rate():
    blk = relief_damper(1.0, 1.0)
    with pytest.raises(ValueError, match="omega"):
        blk.describing_function(1.0)
    with pytest.raises(ValueError, match="xdot"):
        blk(np.array([0.1]))
    np.testing.assert_allclose(blk.response(np.zeros(3), np.array([-5.0, 0.5, 5.0])), [-1.0, 0.5, 1.0])
