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


# -- the eccentricity equation and its inversion (issue 22: Newton instead of 64 bisection steps) --

def _k(ratio):
    """The semi-axis ratio ``k = n / m`` of the public coefficients."""
    m, n, _ = hertz_coefficients(ratio)
    return np.asarray(n / m)


def _legendre_ratio(k):
    """The eccentricity equation's right-hand side by Legendre's K, E (the form before Carlson's)."""
    from scipy.special import ellipe, ellipkm1

    q = k * k
    K, E = ellipkm1(q), ellipe(1.0 - q)
    return q * (K - E) / (E - q * K)


def test_eccentricity_ratio_against_legendre_where_well_conditioned():
    # away from the circle (no cancellation in K - E) the two forms agree to rounding
    from dfhunt.contact_mechanics import eccentricity_ratio

    k = np.linspace(0.02, 0.9, 45)
    assert np.max(np.abs(eccentricity_ratio(k) / _legendre_ratio(k) - 1)) < 1e-13


def test_eccentricity_ratio_limits():
    from dfhunt.contact_mechanics import eccentricity_ratio

    # the slender limit k^2 (ln(4/k) - 1), relative error O(k^2 ln k); the form before gave NaN
    # below k ~ 1.5e-8 (1 - k^2 rounds to 1) and lost digits of k^2 well before
    k = np.array([1e-6, 1e-9, 1e-30, 1e-100])
    assert np.allclose(eccentricity_ratio(k) / (k * k * (np.log(4 / k) - 1)), 1, rtol=1e-10, atol=0)
    # near the circle, the series of K - E and E - k^2 K (m = 1 - k^2; truncated at relative
    # O(0.15 m^3) < 2e-16 here): k^2 (1/2 + 3m/16 + 15m^2/128) / (1/2 + m/16 + 3m^2/128)
    k = np.sqrt(1 - np.array([1e-12, 1e-9, 1e-7, 1e-5]))
    m = 1 - k * k
    series = (1 - m) * (0.5 + m * (3 / 16 + m * 15 / 128)) / (0.5 + m * (1 / 16 + m * 3 / 128))
    assert np.allclose(eccentricity_ratio(k), series, rtol=1e-15, atol=0)
    assert float(eccentricity_ratio(1.0)) == 1.0


RATIOS = np.concatenate([np.logspace(-190, -1, 96), np.linspace(0.1, 0.99, 60),
                         1 - np.logspace(-15, -2, 40)])


def test_axis_ratio_against_brentq():
    # an independent solver of the same equation, to its tightest tolerance
    from scipy.optimize import brentq

    from dfhunt.contact_mechanics import eccentricity_ratio

    def root(x):
        return math.exp(brentq(lambda s: math.log(float(eccentricity_ratio(math.exp(s)))) - math.log(x),
                               math.log(1e-100), 0.0, xtol=1e-15, rtol=8.9e-16))

    ref = np.array([root(x) for x in RATIOS])
    assert np.max(np.abs(_k(RATIOS) / ref - 1)) < 1e-12


def test_axis_ratio_equals_the_bisection_before():
    # the 64-step bisection on log k of Legendre's form (the code before issue 22's change), where
    # that form is good to 1e-14 (it carried up to 5e-12 of cancellation near the circle and of
    # lost k^2 digits for slender ellipses, which the new form does not)
    ratio = np.linspace(1e-3, 0.99, 80)
    lo, hi = np.full(ratio.shape, math.log(1e-12)), np.zeros(ratio.shape)
    for _ in range(64):
        mid = 0.5 * (lo + hi)
        below = _legendre_ratio(np.exp(mid)) < ratio
        lo, hi = np.where(below, mid, lo), np.where(below, hi, mid)
    assert np.max(np.abs(_k(ratio) / np.exp(0.5 * (lo + hi)) - 1)) < 1e-12


def test_axis_ratio_floor_and_one():
    k = _k(np.array([1.0, 1e-250]))
    assert k[0] == 1.0 and k[1] == pytest.approx(1e-100, rel=1e-12)


@settings(max_examples=30, deadline=None)
@given(st.lists(st.floats(1e-30, 1.0), min_size=2, max_size=6))
def test_axis_ratio_of_an_element_does_not_depend_on_the_others(ratios):
    together = _k(np.array(ratios))
    alone = np.array([float(_k(x)) for x in ratios])
    assert np.array_equal(together, alone)
