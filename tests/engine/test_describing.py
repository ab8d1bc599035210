"""The numeric describing-function engine against exact formulas and independent quadrature.

Expected values come from formulas written out here (Gelb & Vander Velde's
saturation / relay functions, binomial factors of odd powers, elementary
integrals) or from scipy.integrate.quad on the defining integral — never from
the engine itself.
"""

import math

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st
from scipy.integrate import quad

from dfhunt.engine.block import Block, FunctionBlock
from dfhunt.engine.describing import (
    BlockEvaluationError,
    cycle_mean,
    describing_function,
    dual_input_describing_function,
    resolve_map,
)


def sat_exact(A, d=1.0):
    """Unit-slope saturation at input d: (2/pi)(asin r + r sqrt(1-r^2)), r = min(d/A, 1)."""
    A = np.asarray(A, dtype=float)
    r = np.minimum(d / A, 1.0)
    return 2 / np.pi * (np.arcsin(r) + r * np.sqrt(1 - r * r))


def quad_df(f, A):
    """(4/(pi A)) int_0^{pi/2} f_odd(A sin t) sin t dt by adaptive quadrature (independent route)."""
    g = lambda t: 0.5 * (f(A * np.sin(t)) - f(-A * np.sin(t))) * np.sin(t)
    val, _ = quad(g, 0, np.pi / 2, epsabs=1e-15, epsrel=1e-13, limit=500)
    return 4 / (np.pi * A) * val


# -- plain callables -----------------------------------------------------------------
def test_clip_over_thousand_amplitudes_meets_issue_accuracy():
    A = np.logspace(-1, 2, 1000)
    N = describing_function(lambda x: np.clip(x, -1, 1), A)
    assert N.shape == A.shape and N.dtype == complex
    err = np.max(np.abs(N - sat_exact(A)))
    assert err <= 1e-6          # the issue's requirement
    assert err <= 1e-13         # what kink location actually delivers


@pytest.mark.parametrize("kink", [0.7371, 1.0, 3.3, 57.0])
def test_kink_anywhere_is_located(kink):
    A = np.logspace(-1, 2, 300)
    N = describing_function(lambda x: np.clip(x, -kink, kink), A)
    assert np.max(np.abs(N - sat_exact(A, kink))) <= 1e-13


@pytest.mark.parametrize("d", [0.37, 0.45, 5.0])
def test_map_vanishing_beside_its_kink_dead_zone(d):
    """A dead zone is self-similar at its kink (zero on one side); it must still resolve."""
    A = np.logspace(-1, 2, 300)
    N = describing_function(lambda x: x - np.clip(x, -d, d), A)
    np.testing.assert_allclose(N.real, 1 - sat_exact(A, d), rtol=0, atol=1e-14)
    f = lambda y: np.sign(y) * (0.2 * np.maximum(np.abs(y) - d, 0) + np.maximum(np.abs(y) - d, 0) ** 3)
    r = resolve_map(f, 0.0, 4 * d)
    assert r.edges.size <= 6 and r.certified


def test_declared_breakpoints_give_the_same_answer():
    A = np.logspace(-1, 2, 200)
    f = lambda x: np.clip(x, -1, 1)
    N1 = describing_function(f, A, breakpoints=[1.0])
    assert np.max(np.abs(N1 - sat_exact(A))) <= 1e-14


def test_jump_map_relay_with_dead_zone():
    d, b = 0.3, 2.0
    f = lambda x: b * np.sign(x) * (np.abs(x) > d)
    A = np.linspace(0.05, 5, 101)
    exact = np.where(A > d, 4 * b / (np.pi * A) * np.sqrt(np.maximum(1 - (d / A) ** 2, 0)), 0.0)
    N = describing_function(f, A)
    assert np.max(np.abs(N - exact)) <= 1e-10  # jump collapsed to a breakpoint at ~1e-13 of the range


@pytest.mark.parametrize("n", [1, 3, 5, 7, 9])
def test_odd_powers_have_binomial_factors(n):
    A = np.array([0.3, 1.0, 2.5])
    factor = 2 * math.comb(n + 1, (n + 1) // 2) / 2 ** (n + 1)   # 1, 3/4, 5/8, 35/64, 63/128
    N = describing_function(lambda x: x**n, A)
    np.testing.assert_allclose(N.real, factor * A ** (n - 1), rtol=1e-13)


def test_even_part_has_no_first_harmonic():
    A = np.array([0.5, 1.0, 4.0])
    N = describing_function(lambda x: x + 3 * x**2 + np.abs(x), A)
    np.testing.assert_allclose(N, 1.0, rtol=0, atol=1e-14)


@pytest.mark.parametrize("f", [np.tanh, np.arctan, lambda x: x / (1 + x * x), np.sinh])
def test_smooth_multiscale_maps_against_quad(f):
    A = np.array([0.1, 1.0, 7.0, 30.0]) if f is not np.sinh else np.array([0.1, 1.0, 5.0])
    N = describing_function(f, A)
    ref = np.array([quad_df(f, a) for a in A])
    np.testing.assert_allclose(N.real, ref, rtol=1e-11, atol=1e-14)


def test_any_shape_in_same_shape_out():
    A = np.linspace(0.1, 3, 24).reshape(2, 3, 4)
    N = describing_function(np.tanh, A)
    assert N.shape == (2, 3, 4)
    assert describing_function(np.tanh, 2.0).shape == ()
    np.testing.assert_allclose(N.ravel(), describing_function(np.tanh, A.ravel()), rtol=0, atol=0)


def test_zero_amplitude_is_the_slope_at_origin():
    N = describing_function(lambda x: 3 * np.tanh(x), [0.0, 1e-8])
    np.testing.assert_allclose(N.real, 3.0, rtol=1e-12)


def test_value_at_one_amplitude_does_not_depend_on_the_others():
    f = lambda x: np.clip(x, -1, 1)
    alone = describing_function(f, [2.0])
    mixed = describing_function(f, [0.2, 2.0, 80.0])
    assert abs(alone[0] - mixed[1]) <= 1e-15


@pytest.mark.parametrize("bad", [-0.1, np.nan, np.inf, [1.0, -1.0]])
def test_bad_amplitudes_raise(bad):
    with pytest.raises(ValueError, match="amplitude"):
        describing_function(np.tanh, bad)


@pytest.mark.filterwarnings("ignore::RuntimeWarning")
def test_non_finite_output_names_the_block_and_amplitude():
    with pytest.raises(BlockEvaluationError, match=r"'logmap'.*x = -1\.0.*amplitude A = 1\.5"):
        describing_function(lambda x: np.log1p(x), [0.5, 1.5, 2.0], name="logmap")


def test_odd_part_of_an_even_map_is_rounding_noise_and_resolves(recwarn):
    x, y = [-1.0, 0.0, 1.0], [0.0, 3.0, 0.0]
    N = describing_function(lambda v: np.interp(v, x, y), [0.3, 1.0])
    assert np.max(np.abs(N)) < 1e-14
    assert not [w for w in recwarn if issubclass(w.category, RuntimeWarning)]


def test_scalar_only_callable_is_reported():
    with pytest.raises(ValueError, match="vectorized"):
        describing_function(lambda x: float(np.sum(x)), [1.0])


def test_unknown_keyword_raises():
    with pytest.raises(TypeError, match="tolerance"):
        describing_function(np.tanh, 1.0, tolerance=1e-3)


def test_unknown_method_raises():
    with pytest.raises(ValueError, match="method"):
        describing_function(np.tanh, 1.0, method="fast")


# -- properties (hypothesis) ------------------------------------------------------------
@settings(max_examples=40, deadline=None)
@given(k=st.floats(0.1, 10), a=st.floats(0.05, 20), d=st.floats(0.05, 5))
def test_scaling_of_the_input(k, a, d):
    """N_{f(k x)}(A) = k N_f(k A) / ... : for f(x) = clip(kx, -d, d), N(A) = k sat(A, d/k)."""
    N = describing_function(lambda x: np.clip(k * x, -d, d), a)
    assert abs(complex(N) - k * sat_exact(a, d / k)) <= 1e-12 * k


@settings(max_examples=30, deadline=None)
@given(c1=st.floats(-5, 5), c2=st.floats(-5, 5), a=st.floats(0.05, 10))
def test_linearity_in_the_map(c1, c2, a):
    f = lambda x: np.clip(x, -1, 1)
    g = lambda x: x**3
    N = describing_function(lambda x: c1 * f(x) + c2 * g(x), a)
    expected = c1 * sat_exact(a) + c2 * 0.75 * a * a
    assert abs(complex(N) - expected) <= 1e-12 * (1 + abs(c1) + abs(c2) * a * a)


# -- resolution of the map --------------------------------------------------------------
def test_resolve_map_finds_the_kinks():
    f = lambda x: np.abs(x - 0.4) + np.abs(x - 2.9)
    r = resolve_map(f, 0.0, 5.0)
    # kinks are pinned to KINK_WIDTH (1e-8) of their position, enough for rounding-level DFs
    assert np.min(np.abs(r.singular - 0.4)) < 1e-8 * 0.4
    assert np.min(np.abs(r.singular - 2.9)) < 1e-8 * 2.9
    assert r.certified
    A = np.array([0.5, 3.0, 5.0])
    ref = [quad_df(f, a) for a in A]
    np.testing.assert_allclose(describing_function(f, A).real, ref, rtol=1e-13)


def test_noisy_high_degree_polynomial_resolves_without_warning(recwarn):
    from dfhunt.wheelset import get_profile

    p = get_profile("garg-conical-new")
    r = resolve_map(p.conicity_map, 0.0, p.max_amplitude)
    assert r.certified
    assert not [w for w in recwarn if issubclass(w.category, RuntimeWarning)]


# -- cycle mean --------------------------------------------------------------------------
def test_cycle_mean_against_even_power_means():
    A = np.array([0.0, 0.5, 2.0])
    np.testing.assert_allclose(cycle_mean(lambda x: x**4, A), 3 / 8 * A**4, rtol=1e-13, atol=0)
    g = lambda x: np.minimum(np.abs(x), 1.0)                # kinked even map
    a = 3.0
    t0 = np.arcsin(1 / a)
    pts = [t0, np.pi - t0, np.pi + t0, 2 * np.pi - t0]
    ref = quad(lambda t: g(a * np.sin(t)), 0, 2 * np.pi, points=pts, epsabs=1e-15, limit=200)[0] / (2 * np.pi)
    assert abs(cycle_mean(g, a) - ref) <= 1e-12


# -- dual-input describing function ------------------------------------------------------
def test_dual_input_cubic_exact():
    A = np.array([0.5, 1.0, 2.0])
    B = np.array([-0.7, 0.0, 0.4])
    NA, NB = dual_input_describing_function(lambda x: x**3, A, B)
    np.testing.assert_allclose(NA.real, 0.75 * A**2 + 3 * B**2, rtol=1e-13)
    np.testing.assert_allclose(NB, B**2 + 1.5 * A**2, rtol=1e-8)   # B = 0: Richardson limit
    assert np.all(NA.imag == 0)


def test_dual_input_saturation_against_quad():
    f = lambda x: np.clip(x, -1, 1)
    A = np.array([0.5, 1.3, 3.0, 3.0])
    B = np.array([0.2, -0.4, 0.9, 2.5])
    NA, NB = dual_input_describing_function(f, A, B)
    for a, b, na, nb in zip(A, B, NA, NB):
        pts = [t for t in (np.arcsin(np.clip((s - b) / a, -1, 1)) for s in (-1, 1))]
        ia = quad(lambda t: f(b + a * np.sin(t)) * np.sin(t), -np.pi / 2, np.pi / 2, points=pts,
                  epsabs=1e-15, limit=200)[0]
        ib = quad(lambda t: f(b + a * np.sin(t)), -np.pi / 2, np.pi / 2, points=pts, epsabs=1e-15,
                  limit=200)[0]
        assert abs(na.real - 2 / (np.pi * a) * ia) <= 1e-12
        assert abs(nb - ib / (np.pi * b)) <= 1e-12


def test_dual_input_zero_bias_limit_is_fraction_of_time_unsaturated():
    """d<y>/dB at B = 0 for the unit saturation: mean of f'(A sin t) = (2/pi) asin(1/A)."""
    A = np.array([1.5, 2.0, 10.0])
    _, NB = dual_input_describing_function(lambda x: np.clip(x, -1, 1), A, 0.0)
    np.testing.assert_allclose(NB, 2 / np.pi * np.arcsin(1 / A), rtol=1e-9)


def test_dual_input_zero_bias_matches_the_sidf():
    A = np.logspace(-1, 1, 30)
    NA, _ = dual_input_describing_function(lambda x: np.clip(x, -1, 1), A, 0.0)
    np.testing.assert_allclose(NA.real, sat_exact(A), atol=1e-13)


def test_dual_input_refuses_bad_input():
    with pytest.raises(ValueError, match="amplitude"):
        dual_input_describing_function(np.tanh, 0.0, 1.0)
    with pytest.raises(ValueError, match="bias"):
        dual_input_describing_function(np.tanh, 1.0, np.nan)
    dom = FunctionBlock(np.sqrt, name="root", domain=(0.0, 4.0))
    with pytest.raises(ValueError, match="'root'"):
        dual_input_describing_function(dom, 1.0, 3.5)
    from dfhunt.nonlinearities import backlash

    with pytest.raises(ValueError, match="static"):
        dual_input_describing_function(backlash(1.0), 1.0, 0.5)


def test_dual_input_asymmetric_domain_ok():
    dom = FunctionBlock(np.sqrt, name="root", domain=(0.0, 4.0))
    NA, NB = dual_input_describing_function(dom, 1.0, 2.0)
    ia = quad(lambda t: np.sqrt(2 + np.sin(t)) * np.sin(t), 0, 2 * np.pi)[0]
    ib = quad(lambda t: np.sqrt(2 + np.sin(t)), 0, 2 * np.pi)[0]
    assert abs(NA.real - ia / np.pi) <= 1e-13
    assert abs(NB - ib / (4 * np.pi)) <= 1e-13
