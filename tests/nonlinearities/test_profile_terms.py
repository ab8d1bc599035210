"""Wheelset profile terms as blocks: conicity (SIDF and the report's cycle mean), K_g*, K_a*.

Expected values: exact formulas for cones and cubic profiles written out here,
adaptive quadrature of the defining integrals, and a duck-typed profile that
knows nothing of dfhunt.
"""

import math

import numpy as np
import pytest
from scipy.integrate import quad

from dfhunt.nonlinearities.profile_terms import (
    conicity_block,
    gravitational_force_block,
    yaw_gravitational_stiffness_block,
)
from dfhunt.wheelset import PolynomialProfile, get_profile

A1, A3 = 0.05, 2.0
CUBIC = PolynomialProfile((0.0, A1, 0.0, A3), validity=(-0.15, 0.15), name="cubic")


def test_cubic_conicity_sidf_and_report_variants():
    Y = np.linspace(0.0, 0.15, 16)
    sidf = conicity_block(CUBIC, "sidf").describing_function(Y)
    report = conicity_block(CUBIC, "report").describing_function(Y)
    np.testing.assert_allclose(sidf.real, A1 + 0.75 * A3 * Y**2, rtol=1e-14)      # errata item 5
    np.testing.assert_allclose(report.real, A1 + 0.5 * A3 * Y**2, rtol=1e-14)
    assert conicity_block(CUBIC, "report").describing_function_kind == "cycle-mean"


def test_report_variant_is_not_the_first_harmonic_but_the_secant_mean():
    blk = conicity_block(CUBIC, "report")
    Y = 0.1
    first_harmonic = 4 / (np.pi * Y) * quad(lambda t: blk(Y * np.sin(t)) * np.sin(t), 0, np.pi / 2)[0]
    secant_mean = quad(lambda t: CUBIC.conicity_map(Y * np.sin(t)) / (Y * np.sin(t)), 0, np.pi / 2)[0] * 2 / np.pi
    N = complex(blk.describing_function(Y))
    assert abs(N - secant_mean) < 1e-15
    assert abs(N - first_harmonic) > 1e-3
    assert abs(complex(blk.describing_function(Y, method="numeric")) - secant_mean) < 1e-15


def test_garg_profile_domain_is_refused_beyond_the_flange_tip():
    p = get_profile("garg-conical-new")
    blk = conicity_block(p)
    assert blk.domain == (-0.185, 0.185)
    with pytest.raises(ValueError, match=r"0\.19.*validity domain.*conicity"):
        blk.describing_function([0.1, 0.19])
    assert blk.units == {"input": "ft", "output": "ft"}


def test_cone_gravitational_and_yaw_stiffness():
    """Cone g = a v: F_g = 2 W a y / l, so K_g* = 2 W a / l; K_a = W l a (errata items 4, 6, 7)."""
    a, Wt, l, kt = 0.05, 2898.0, 2.5, 1e6
    cone = PolynomialProfile.cone(a, max_amplitude=0.3)
    Y = np.linspace(0, 0.3, 7)
    Kg = 2 * Wt * a / l
    np.testing.assert_allclose(gravitational_force_block(cone, Wt, l).describing_function(Y), Kg, rtol=1e-14)
    series = gravitational_force_block(cone, Wt, l, k_track=kt)
    np.testing.assert_allclose(series.describing_function(Y), Kg * kt / (Kg + kt), rtol=1e-14)
    assert series.describing_function_kind == "first-harmonic-series"
    np.testing.assert_allclose(series(Y), Kg * Y, rtol=1e-14)    # the map itself is rigid-track F_g
    np.testing.assert_allclose(yaw_gravitational_stiffness_block(cone, Wt, l).describing_function(Y),
                               Wt * l * a, rtol=1e-14)


def test_cubic_yaw_stiffness_cycle_mean():
    Wt, l = 2898.0, 2.5
    blk = yaw_gravitational_stiffness_block(CUBIC, Wt, l)
    Y = np.array([0.0, 0.05, 0.15])
    # K_a(y) = W l (a1 + 3 a3 y^2); <sin^2> = 1/2
    np.testing.assert_allclose(blk.describing_function(Y).real, Wt * l * (A1 + 1.5 * A3 * Y**2), rtol=1e-14)


class SmoothFlangeProfile:
    """A duck-typed profile (no dfhunt import, no describing functions): g(v) = a v + c tanh-like flange."""

    name = "duck"
    length_unit = "m"
    max_amplitude = 0.01

    def g(self, v):
        return 0.02 * v + 1e-4 * np.log(np.cosh(v / 0.004))

    def dg(self, v):
        return 0.02 + 0.025 * np.tanh(v / 0.004)

    def conicity_map(self, y):
        return 0.5 * (self.g(y) - self.g(-y))

    def gravitational_force(self, y, W, l):
        dr = self.g(y) - self.g(-y)
        drs = self.dg(y) + self.dg(-y)
        return W / (2 * l) * (dr + y * drs) + 0.5 * W * (self.dg(y) - self.dg(-y))

    def yaw_gravitational_stiffness(self, y, W, l):
        return 0.5 * W * l * (self.dg(y) + self.dg(-y))


def test_duck_typed_profile_uses_the_numeric_engine():
    p = SmoothFlangeProfile()
    blk = conicity_block(p, conicity_df="sidf")
    assert not blk.has_closed_form
    for Y in (0.001, 0.005, 0.01):
        ref = 4 / (np.pi * Y) * quad(lambda t: p.conicity_map(Y * np.sin(t)) * np.sin(t), 0, np.pi / 2,
                                     epsabs=1e-16)[0]
        assert abs(complex(blk.describing_function(Y)) - ref) < 1e-13
    assert abs(blk.slope_at_origin - 0.02) < 1e-12
    W, l = 1e5, 0.75
    gb = gravitational_force_block(p, W, l, k_track=5e7)
    Y = 0.008
    kg = 4 / (np.pi * Y) * quad(lambda t: p.gravitational_force(Y * np.sin(t), W, l) * np.sin(t), 0, np.pi / 2)[0]
    assert math.isclose(complex(gb.describing_function(Y)).real, kg * 5e7 / (kg + 5e7), rel_tol=1e-12)
    yb = yaw_gravitational_stiffness_block(p, W, l)
    ka = quad(lambda t: p.yaw_gravitational_stiffness(Y * np.sin(t), W, l), 0, 2 * np.pi)[0] / (2 * np.pi)
    assert math.isclose(complex(yb.describing_function(Y)).real, ka, rel_tol=1e-12)
    with pytest.raises(ValueError, match="validity domain"):
        blk.describing_function(0.02)


def test_bad_arguments():
    with pytest.raises(ValueError, match="unknown conicity_df 'mean'; available: report, sidf"):
        conicity_block(CUBIC, "mean")
    with pytest.raises(TypeError, match="renamed `conicity_df=`"):
        conicity_block(CUBIC, variant="sidf")
    with pytest.raises(ValueError, match="profile"):
        conicity_block(object())
    with pytest.raises(ValueError, match="W"):
        gravitational_force_block(CUBIC, -1.0, 2.5)
