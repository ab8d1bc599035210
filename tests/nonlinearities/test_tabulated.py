"""Tabulated (interpolated) block: exact DF of the interpolant, domain refused outside the table."""

import numpy as np
import pytest
from scipy.integrate import quad

from dfhunt.nonlinearities import saturation, tabulated


def test_tabulated_saturation_equals_saturation():
    t = tabulated([-5.0, -1.0, 1.0, 5.0], [-1.0, -1.0, 1.0, 1.0])
    A = np.linspace(0.0, 5.0, 51)
    np.testing.assert_allclose(t.describing_function(A), saturation(1.0).describing_function(A), atol=1e-15)


def test_irregular_table_against_quad():
    x = np.array([-2.0, -1.3, -0.1, 0.0, 0.35, 1.1, 2.0])
    y = np.array([-3.0, -1.0, -0.05, 0.0, 0.5, 0.7, 2.2])
    t = tabulated(x, y)
    for A in (0.05, 0.5, 1.2, 2.0):
        pts = sorted({np.arcsin(min(1, abs(k) / A)) for k in x})
        ref = quad(lambda s: np.interp(A * np.sin(s), x, y) * np.sin(s), 0, 2 * np.pi, limit=400,
                   points=pts + [np.pi + p for p in pts] + [np.pi - p for p in pts] + [2 * np.pi - p for p in pts],
                   epsabs=1e-15)[0] / (np.pi * A)
        assert abs(complex(t.describing_function(A)) - ref) < 1e-12


def test_odd_extension():
    t = tabulated([0.0, 1.0, 3.0], [0.0, 1.0, 1.0], odd=True)
    np.testing.assert_allclose(t(np.array([-2.0, -0.5, 0.5])), [-1.0, -0.5, 0.5])
    assert t.domain == (-3.0, 3.0)


def test_refuses_outside_the_table():
    t = tabulated([-1.0, 0.0, 2.0], [-1.0, 0.0, 3.0])
    with pytest.raises(ValueError, match=r"validity domain.*\[-1\.0, 2\.0\]"):
        t.describing_function(1.5)
    with pytest.raises(ValueError, match="outside the domain"):
        t(np.array([2.5]))
    with pytest.raises(ValueError, match="increasing"):
        tabulated([0.0, 0.0, 1.0], [0.0, 1.0, 2.0])
    with pytest.raises(ValueError, match="odd=True"):
        tabulated([0.5, 1.0], [0.0, 1.0], odd=True)
