"""Hertz's ellipse against independent numbers: the circle's closed form, the published m, n
coefficients, symmetry, scaling laws, and flagged concave gaps."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from dfhunt.contact_mechanics import hertz_coefficients, hertz_contact

E, NU = 2.1e11, 0.28
E_STAR = E / (2 * (1 - NU**2))  # two steel bodies: 1/E* = 2 (1 - nu^2) / E


def test_circle_closed_form():
    # ball of relative radius R on a plane: a^3 = 3 N R / (4 E*), p0 = 3 N / (2 pi a^2), delta = a^2 / R
    R, N = 0.46, 80e3
    h = hertz_contact(1 / (2 * R), 1 / (2 * R), N, E, NU)
    a = (3 * N * R / (4 * E_STAR)) ** (1 / 3)
    assert h.a[0] == pytest.approx(a, rel=1e-12) and h.b[0] == pytest.approx(a, rel=1e-12)
    assert h.p0[0] == pytest.approx(3 * N / (2 * math.pi * a * a), rel=1e-12)
    assert h.approach[0] == pytest.approx(a * a / R, rel=1e-12)


# Timoshenko & Goodier, Theory of Elasticity (1970), Section 140 (from Whittemore & Petrenko,
# 1921): theta (deg), m, n, with cos(theta) = (B - A) / (A + B).  Those hand-computed tables carry
# errors of a few units in the third decimal (D. H. Cooper, J. Appl. Mech. 36, 1969, lists the
# errors of the older tables): the 70 deg entry is printed 1.284, 0.802 (here 1.2851, 0.7999),
# hence the tolerance of 2.5e-3; the others agree to 6e-4.
PUBLISHED_MN = [(30, 2.731, 0.493), (40, 2.136, 0.567), (50, 1.754, 0.641), (60, 1.486, 0.717),
                (70, 1.284, 0.802), (80, 1.128, 0.893), (90, 1.0, 1.0)]


@pytest.mark.parametrize("theta, m, n", PUBLISHED_MN)
def test_published_m_n(theta, m, n):
    c = math.cos(math.radians(theta))
    mm, nn, _ = hertz_coefficients((1 - c) / (1 + c))
    assert float(mm) == pytest.approx(m, abs=2.5e-3)
    assert float(nn) == pytest.approx(n, abs=2.5e-3)


def test_m_n_are_the_semi_axes():
    # a_major = m (3 N / (4 E* (A + B)))^(1/3): the coefficients and the full solution agree
    A, B, N = 0.3, 1.7, 5e4
    h = hertz_contact(A, B, N, E, NU)
    m, n, r = hertz_coefficients(A / B)
    X = (3 * N / (4 * E_STAR * (A + B))) ** (1 / 3)
    assert h.a[0] == pytest.approx(float(m) * X, rel=1e-10)  # major along the smaller curvature
    assert h.b[0] == pytest.approx(float(n) * X, rel=1e-10)
    assert h.approach[0] == pytest.approx(float(r) * X * X * (A + B), rel=1e-10)


@settings(max_examples=40, deadline=None)
@given(st.floats(0.01, 100.0), st.floats(0.01, 100.0), st.floats(1.0, 1e6))
def test_symmetry_and_scaling(A, B, N):
    h = hertz_contact([A, B, A], [B, A, B], [N, N, 8 * N], E, NU)
    # swapping the curvatures swaps the semi-axes
    assert h.a[0] == pytest.approx(h.b[1], rel=1e-9) and h.b[0] == pytest.approx(h.a[1], rel=1e-9)
    # a, b ~ N^(1/3), approach ~ N^(2/3), p0 ~ N^(1/3): eight times the load
    assert h.a[2] == pytest.approx(2 * h.a[0], rel=1e-12)
    assert h.b[2] == pytest.approx(2 * h.b[0], rel=1e-12)
    assert h.approach[2] == pytest.approx(4 * h.approach[0], rel=1e-12)
    assert h.p0[2] == pytest.approx(2 * h.p0[0], rel=1e-12)
    # the mean pressure is two thirds of the maximum: N = (2/3) p0 pi a b
    assert N == pytest.approx(2 / 3 * h.p0[0] * math.pi * h.a[0] * h.b[0], rel=1e-12)


def test_curvature_scaling():
    # doubling both curvatures: a, b ~ (A + B)^(-1/3)
    h = hertz_contact([0.5, 1.0], [2.0, 4.0], 1e4, E, NU)
    assert h.a[0] / h.a[1] == pytest.approx(2 ** (1 / 3), rel=1e-12)


def test_slender_limit_line_contact():
    # A -> 0: the ellipse tends to Hertz's line contact of width 2 b, b^2 = 4 (N / 2a) R / (pi E*),
    # R = 1/(2B), loosely (the log-slow approach): check the eccentricity equation at k -> 0
    h = hertz_contact(1e-9, 1.0, 1e3, E, NU)
    assert h.valid[0] and h.a[0] / h.b[0] > 1e3


def test_concave_flagged_never_a_number():
    h = hertz_contact([1.0, 1.0, -1.0], [1.0, -0.5, 1.0], 1e3)
    assert h.valid.tolist() == [True, False, False]
    assert np.isnan(h.a[1:]).all() and np.isnan(h.p0[1:]).all()
    assert "lateral direction" in h.reason[1] and "conformal" in h.reason[1]
    assert "rolling direction" in h.reason[2]


@pytest.mark.parametrize("kw, msg", [
    ({"normal_load": 0.0}, "normal_load"), ({"normal_load": -1.0}, "normal_load"),
    ({"youngs_modulus": 210.0}, "GPa"), ({"youngs_modulus": -1.0}, "youngs_modulus"),
    ({"poisson": 0.6}, "poisson"), ({"poisson": -0.1}, "poisson"),
])
def test_bad_input(kw, msg):
    args = {"A": 1.0, "B": 1.0, "normal_load": 1e3, **kw}
    with pytest.raises(ValueError, match=msg):
        hertz_contact(**args)


@pytest.mark.parametrize("eps", [1e-14, 1e-10, 1e-6, 1e-4])
def test_near_circle_first_order(eps):
    # A = (1 - eps) B: by hand, m = e^2 ~ 4 eps / 3, k ~ 1 - 2 eps / 3, c ~ 1 + eps / 6, so the
    # semi-axes move by a/a0 - 1 ~ eps / 2 (along the smaller curvature) and b/a0 - 1 ~ -eps / 6
    h = hertz_contact([1.0 - eps, 1.0], [1.0, 1.0], 1e4, E, NU)
    a0 = h.a[1]
    assert h.a[0] / a0 - 1 == pytest.approx(eps / 2, rel=1e-3)
    assert h.b[0] / a0 - 1 == pytest.approx(-eps / 6, rel=1e-3)
