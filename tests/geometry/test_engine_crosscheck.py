"""Two quadratures of the tabulated describing functions, and the harmonic conicity, cross-checked.

The default ('exact') is the closed form of the interpolated maps (tests/geometry/
test_piecewise_df.py checks it against the 'engine' quadrature, which declares every table
node a breakpoint and integrates each piece to rounding); the 'midpoint' rule is an
independent route (uniform nodes, no breakpoints).  The harmonic conicity's bias search is checked against the
engine's dual-input describing function.
"""

import dataclasses

import numpy as np
import pytest

from dfhunt.engine.describing import cycle_mean, describing_function, dual_input_describing_function
from dfhunt.geometry import DeltaRTable, equivalent_conicity
from dfhunt.geometry.contact import contact_geometry
from dfhunt.geometry.builtin import get_profile_data


@pytest.fixture(scope="module")
def s1002():
    g = contact_geometry(get_profile_data("s1002"), get_profile_data("uic60"),
                         np.round(np.arange(-100, 101) * 0.1, 10))
    return g.to_profile()


def test_tabulated_dfs_engine_and_midpoint_agree(s1002):
    p = dataclasses.replace(s1002, quadrature="midpoint")
    assert s1002.quadrature == "exact"
    Y = np.array([0.5, 1.0, 2.5, 4.0, 5.5, 7.0, 9.5])
    nodes = np.unique(np.abs(p.y_grid))
    half = lambda x: 0.5 * np.interp(x, p.y_grid, p.delta_r_grid)  # noqa: E731
    N = describing_function(half, Y, breakpoints=nodes).real
    np.testing.assert_allclose(s1002.conicity_df(Y, "sidf"), N, rtol=1e-12)
    np.testing.assert_allclose(p.conicity_df(Y, "report"), s1002.conicity_df(Y, "report"), rtol=5e-4)
    np.testing.assert_allclose(p.conicity_df(Y, "sidf"), N, rtol=2e-4)
    W, l = 1.0e5, 750.0
    Kg = describing_function(lambda x: p.gravitational_force(x, W, l), Y, breakpoints=nodes).real
    np.testing.assert_allclose(p.gravitational_stiffness_df(Y, W, l), Kg, rtol=2e-3,
                               atol=2e-4 * np.abs(Kg).max())
    Ka = cycle_mean(lambda x: p.yaw_gravitational_stiffness(x, W, l), Y, breakpoints=nodes)
    np.testing.assert_allclose(p.yaw_gravitational_stiffness_df(Y, W, l), Ka, rtol=2e-3)


def test_harmonic_conicity_with_bias_matches_dual_input_df():
    # an asymmetric pair (right wheel 0.3 mm larger, a progressive tread): Delta_r(0) = 0.3 mm
    y = np.linspace(-8, 8, 161)
    dr = 0.3 + 0.2 * y + 0.004 * y**3 + 0.05 * np.abs(y)
    t = DeltaRTable(y, dr)
    A = np.array([1.0, 3.0, 5.0])
    r = equivalent_conicity(t, A, "harmonic")
    assert r.valid.all() and np.all(r.bias < 0)
    # at the bias found, the cycle mean of Delta_r vanishes and N_A is the engine's dual-input gain
    half = lambda x: 0.5 * np.interp(x, y, dr)  # noqa: E731
    NA, NB = dual_input_describing_function(half, A, r.bias, breakpoints=y)
    np.testing.assert_allclose(r.conicity, NA.real, rtol=2e-5)
    np.testing.assert_allclose(NB * r.bias, 0.0, atol=2e-5)
