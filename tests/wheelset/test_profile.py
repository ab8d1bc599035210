"""Polynomial profiles: wheelset maps against the report's printed expressions (Section 2 and 4)."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from dfhunt.wheelset.profile import (
    GARG_CONICAL_NEW_COEFFICIENTS,
    PolynomialProfile,
    available_profiles,
    get_profile,
)

W, L = 32.2 * 90, 2.5


def report_F_g(a, y, W, l):
    """The report's Section 4 expression F_g = W/l {2(a1 + a2 l) y + 4(a3 + a4 l) y^3 + ...}."""
    a = list(a) + [0.0] * 24
    total = 0.0
    for k in range(1, 11):
        total = total + 2 * k * (a[2 * k - 1] + a[2 * k] * l) * y ** (2 * k - 1)
    return W / l * total


def virtual_work_F_g(profile, y, W, l, h=1e-6):
    """Section 2: F_g = W/(2l)(r1 - r2) + W/(2l)(r1' - r2') y + W/2 (r1' + r2'), derivatives by differences."""
    r1 = lambda v: profile.g(v)  # noqa: E731  (r0 and g(0) cancel in differences)
    r2 = lambda v: profile.g(-v)  # noqa: E731
    d1 = (r1(y + h) - r1(y - h)) / (2 * h)
    d2 = (r2(y + h) - r2(y - h)) / (2 * h)
    return W / (2 * l) * (r1(y) - r2(y)) + W / (2 * l) * (d1 - d2) * y + W / 2 * (d1 + d2)


coeff = st.floats(-5, 5, allow_nan=False)


@settings(max_examples=60, deadline=None)
@given(st.lists(coeff, min_size=2, max_size=9), st.floats(-0.3, 0.3))
def test_gravitational_force_matches_both_printed_forms(coeffs, y):
    p = PolynomialProfile(tuple(coeffs))
    ours = float(p.gravitational_force(y, W, L))
    assert ours == pytest.approx(report_F_g(coeffs, y, W, L), rel=1e-9, abs=1e-9)
    assert ours == pytest.approx(float(virtual_work_F_g(p, y, W, L)), rel=1e-5, abs=1e-5)


@settings(max_examples=60, deadline=None)
@given(st.lists(coeff, min_size=2, max_size=9), st.floats(-0.3, 0.3))
def test_delta_r_and_yaw_stiffness(coeffs, y):
    p = PolynomialProfile(tuple(coeffs))
    g = lambda v: sum(c * v**n for n, c in enumerate(coeffs))  # noqa: E731
    assert float(p.delta_r(y)) == pytest.approx(g(y) - g(-y), abs=1e-12)
    h = 1e-6
    dg = lambda v: (g(v + h) - g(v - h)) / (2 * h)  # noqa: E731
    # M_N = (W l/2)(r1' - r2') psi with r2' = -g'(-y)  (errata item 6)
    assert float(p.yaw_gravitational_stiffness(y, W, L)) == pytest.approx(
        W * L / 2 * (dg(y) + dg(-y)), rel=1e-6, abs=1e-4)


def test_cone():
    c = PolynomialProfile.cone(0.05)
    y = np.linspace(-0.2, 0.2, 7)
    np.testing.assert_allclose(c.delta_r(y), 0.1 * y, atol=1e-15)
    # cone: F_g = W/(2l)(2 a y) + W/(2l)(2a) y = 2 W a y / l ; K_a = W l a
    np.testing.assert_allclose(c.gravitational_force(y, W, L), 2 * W * 0.05 * y / L, atol=1e-12)
    np.testing.assert_allclose(c.yaw_gravitational_stiffness(y, W, L), W * L * 0.05)
    assert math.isinf(c.max_amplitude)


def test_garg_conical_new_errata_8_and_10():
    p = get_profile("garg-conical-new")
    assert p.degree == 18
    assert GARG_CONICAL_NEW_COEFFICIENTS[4] == 0.190724e02  # not the printed 0.198724D+02
    assert p.max_amplitude == 0.185
    # errata 10: g'(y) changes sign at y = 0.179 ft (the flange tip region)
    y = np.linspace(0.15, 0.185, 35001)
    s = np.sign(p.dg(y))
    crossing = y[np.nonzero(np.diff(s))[0]]
    assert crossing.size >= 1
    assert crossing[0] == pytest.approx(0.179, abs=5e-4)
    assert p.in_domain([0.185, 0.1851]).tolist() == [True, False]
    assert available_profiles() == ["garg-conical-new"]


def test_length_unit_conversion_is_physical():
    p = get_profile("garg-conical-new")
    q = p.to_length_unit("mm")
    y_ft = np.linspace(-0.18, 0.18, 11)
    np.testing.assert_allclose(q.delta_r(y_ft * 304.8), p.delta_r(y_ft) * 304.8, rtol=1e-9, atol=1e-9)
    assert q.max_amplitude == pytest.approx(0.185 * 304.8)


@pytest.mark.parametrize("kwargs, match", [
    (dict(coefficients=()), "at least"),
    (dict(coefficients=(0, float("nan"))), "coefficients"),
    (dict(coefficients=(0, 1), validity=(0.1, 0.2)), "lo < 0 < hi"),
    (dict(coefficients=(0, 1), length_unit="furlong"), "length_unit"),
])
def test_bad_profiles(kwargs, match):
    with pytest.raises(ValueError, match=match):
        PolynomialProfile(**kwargs)


def test_unknown_profile():
    with pytest.raises(ValueError, match="garg-conical-new"):
        get_profile("s1002")
