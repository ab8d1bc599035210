"""The report's describing functions: exact factors against the printed ratios, and against quadrature.

Errata items 4 (K_g* uses first-harmonic factors), 5 (alpha_e* does not: cycle mean of the
secant conicity; the SIDF is a different object) and 6 (K_a* is a cycle mean).
"""

from fractions import Fraction

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from dfhunt.wheelset.profile import PolynomialProfile, get_profile
from dfhunt.wheelset.report_df import (
    conicity_factors,
    gravitational_stiffness_df,
    polynomial_conicity_df,
    series_stiffness,
    sidf_power_factor,
    sine_power_mean,
    yaw_gravitational_stiffness_df,
)

W, L = 32.2 * 90, 2.5
THETA = (np.arange(4096) + 0.5) * 2 * np.pi / 4096  # midpoint rule: spectral for smooth periodic maps


def first_harmonic(f, A):
    A = np.atleast_1d(A)[:, None]
    x = A * np.sin(THETA)
    return (2 * np.mean(f(x) * np.sin(THETA), axis=1)) / A[:, 0]


def cycle_mean(f, A):
    A = np.atleast_1d(A)[:, None]
    return np.mean(f(A * np.sin(THETA)), axis=1)


def test_Kg_factors_are_the_printed_ratios():
    # Section 4: K_g* factors of y^3, y^5, ..., y^17 as printed.
    printed = [Fraction(3, 4), Fraction(15, 24), Fraction(105, 192), Fraction(945, 1920),
               Fraction(10395, 23040), Fraction(135135, 322560), Fraction(2027025, 5160960),
               Fraction(34459425, 92897280)]
    ours = [sidf_power_factor(n) for n in range(3, 18, 2)]
    assert ours == printed
    assert float(sidf_power_factor(19)) == pytest.approx(6.5472907 / 18.579456, rel=1e-8)


def test_alpha_factors_are_the_printed_ratios():
    printed = [Fraction(1, 2), Fraction(3, 8), Fraction(15, 48), Fraction(105, 384),
               Fraction(945, 3840), Fraction(10395, 46080), Fraction(135135, 645120),
               Fraction(2027025, 10321920)]
    f = conicity_factors("report", 17)
    assert [f[n] for n in range(3, 18, 2)] == printed
    f21 = conicity_factors("report", 21)
    assert float(f21[19]) == pytest.approx(0.34459425 / 1.8579456, rel=1e-8)
    assert float(f21[21]) == pytest.approx(0.65472907 / 3.7158912, rel=1e-8)


def test_errata_5_the_two_conicity_variants_differ():
    # report factors 1/2, 3/8, 15/48 are means of sin^(n-1); SIDF factors 3/4, 5/8, 35/64.
    assert [str(f) for f in conicity_factors("sidf", 7)[3::2]] == ["3/4", "5/8", "35/64"]
    assert [str(sine_power_mean(j)) for j in (2, 4, 6)] == ["1/2", "3/8", "5/16"]
    p = PolynomialProfile((0.0, 0.05, 0.0, 2.0))
    Y = 0.1
    assert float(polynomial_conicity_df(p, Y, "report")) == pytest.approx(0.05 + 2.0 * Y**2 / 2)
    assert float(polynomial_conicity_df(p, Y, "sidf")) == pytest.approx(0.05 + 2.0 * 3 * Y**2 / 4)


coeff = st.floats(-50, 50, allow_nan=False)


@settings(max_examples=40, deadline=None)
@given(st.lists(coeff, min_size=2, max_size=12))
def test_variants_against_quadrature(coeffs):
    p = PolynomialProfile(tuple(coeffs))
    Y = np.array([0.01, 0.07, 0.15])
    # 'sidf' = first harmonic of Delta_r/2; 'report' = cycle mean of Delta_r/(2y)
    np.testing.assert_allclose(polynomial_conicity_df(p, Y, "sidf"), first_harmonic(p.conicity_map, Y),
                               rtol=1e-9, atol=1e-9)
    secant = lambda x: np.polynomial.polynomial.polyval(x, p.odd_coefficients[1:])  # Delta_r/(2y)  # noqa: E731
    np.testing.assert_allclose(polynomial_conicity_df(p, Y, "report"), cycle_mean(secant, Y), rtol=1e-9, atol=1e-9)
    # K_g* = first harmonic of F_g; K_a* = cycle mean of K_a(y)
    np.testing.assert_allclose(gravitational_stiffness_df(p, Y, W, L),
                               first_harmonic(lambda x: p.gravitational_force(x, W, L), Y),
                               rtol=1e-9, atol=1e-6)
    np.testing.assert_allclose(yaw_gravitational_stiffness_df(p, Y, W, L),
                               cycle_mean(lambda x: p.yaw_gravitational_stiffness(x, W, L), Y),
                               rtol=1e-9, atol=1e-6)


def test_vectorized_any_shape():
    p = get_profile("garg-conical-new")
    Y = np.linspace(0.0, 0.18, 12).reshape(3, 4)
    for f in (lambda y: polynomial_conicity_df(p, y), lambda y: gravitational_stiffness_df(p, y, W, L),
              lambda y: yaw_gravitational_stiffness_df(p, y, W, L)):
        out = f(Y)
        assert out.shape == (3, 4)
        np.testing.assert_allclose(out.ravel(), [float(f(v)) for v in Y.ravel()], rtol=1e-14)


def test_small_amplitude_limits():
    p = get_profile("garg-conical-new")
    a = p.coefficients
    assert float(polynomial_conicity_df(p, 0.0)) == a[1]
    assert float(gravitational_stiffness_df(p, 0.0, W, L)) == pytest.approx(W / L * 2 * (a[1] + a[2] * L))
    assert float(yaw_gravitational_stiffness_df(p, 0.0, W, L)) == pytest.approx(W * L * a[1])


def test_series_stiffness_errata_7():
    # Appendix C: AGS = KGS*1E6/(KGS+1E6)
    assert float(series_stiffness(5000.0, 1e6)) == pytest.approx(5000.0 * 1e6 / (1e6 + 5000.0))
    assert float(series_stiffness(5000.0, float("inf"))) == 5000.0


@pytest.mark.parametrize("bad", [-0.01, float("nan"), float("inf")])
def test_bad_amplitudes(bad):
    with pytest.raises(ValueError, match="amplitude"):
        polynomial_conicity_df(get_profile("garg-conical-new"), [0.01, bad])


def test_unknown_variant():
    with pytest.raises(ValueError, match="report"):
        polynomial_conicity_df(get_profile("garg-conical-new"), 0.01, "kb")
