"""The exact piecewise-polynomial describing functions of tabulated profiles, three routes.

* the engine's breakpoint-exact quadrature of the same interpolated maps (``quadrature='engine'``);
* scipy's adaptive quadrature of the defining integrals, split at every knot (independent code);
* closed forms where the interpolant is a known function: a cone (every DF equals its
  conicity), a saturated rolling-radius difference (the textbook saturation SIDF).
"""

import dataclasses
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate import quad

from dfhunt.geometry.builtin import get_profile_data
from dfhunt.geometry.contact import contact_geometry
from dfhunt.geometry.tabulated import TabulatedProfile

W, L = 1.0e5, 750.0


@pytest.fixture(scope="module")
def s1002():
    g = contact_geometry(get_profile_data("s1002"), get_profile_data("uic60"),
                         np.round(np.arange(-120, 121) * 0.1, 10))
    return g.to_profile()


def _all_dfs(p, Y):
    return {"sidf": p.conicity_df(Y, "sidf"), "report": p.conicity_df(Y, "report"),
            "K_g": p.gravitational_stiffness_df(Y, W, L),
            "K_a": p.yaw_gravitational_stiffness_df(Y, W, L)}


@pytest.mark.parametrize("gravity", ["contact-angles", "delta-r-only"])
def test_exact_equals_the_engine_quadrature_on_a_real_pair(s1002, gravity):
    p = s1002 if gravity == "contact-angles" else dataclasses.replace(
        s1002, tan_delta_right=None, tan_delta_left=None, gravity=gravity)
    assert p.quadrature == "exact"
    Y = np.concatenate([[0.0, 1e-4, 0.05], np.linspace(0.1, p.max_amplitude, 37), [p.max_amplitude + 0.1]])
    exact = _all_dfs(p, Y)
    engine = _all_dfs(dataclasses.replace(p, quadrature="engine"), Y)
    for k in exact:
        e, n = exact[k], engine[k]
        assert np.isnan(e[-1]) and np.isnan(n[-1]), k          # beyond the table: NaN, both
        assert e[0] == n[0], k                                  # Y = 0: the same centred value
        np.testing.assert_allclose(e[:-1], n[:-1], rtol=1e-12, atol=1e-12 * np.abs(n[:-1]).max(),
                                   err_msg=k)


def _quad_first_harmonic(f, A, knots):
    pts = [math.asin(k / A) for k in knots if 0 < k < A]
    v, _ = quad(lambda t: (f(A * math.sin(t)) - f(-A * math.sin(t))) / 2 * math.sin(t), 0, math.pi / 2,
                points=pts or None, limit=400, epsabs=0, epsrel=1e-12)
    return 4 * v / (math.pi * A)


def _quad_cycle_mean(g, A, knots):
    pts = [math.asin(k / A) for k in knots if 0 < k < A]
    v, _ = quad(lambda t: (g(A * math.sin(t)) + g(-A * math.sin(t))) / 2, 0, math.pi / 2,
                points=pts or None, limit=400, epsabs=0, epsrel=1e-12)
    return 2 * v / math.pi


@settings(max_examples=15, deadline=None)
@given(seed=st.integers(0, 2**31 - 1), n=st.integers(4, 25), A_frac=st.floats(0.05, 1.0))
def test_property_exact_equals_adaptive_quadrature_of_random_tables(seed, n, A_frac):
    rng = np.random.default_rng(seed)
    y = np.sort(np.concatenate([[-5.0, 4.0], rng.uniform(-5, 4, n)]))
    y = np.unique(np.round(y, 6))
    if not (y[0] < 0 < y[-1]):
        return
    d = np.cumsum(rng.uniform(0.0, 0.5, y.size)) - 2.0
    tr, tl = rng.uniform(-0.5, 0.5, y.size), rng.uniform(-0.5, 0.5, y.size)
    p = TabulatedProfile(y, d, tr, tl, "mm")
    A = A_frac * p.max_amplitude
    knots = np.abs(y)
    got = _all_dfs(p, np.array([A]))
    ref = {
        "sidf": _quad_first_harmonic(lambda x: float(p.conicity_map(x)), A, knots),
        "report": _quad_cycle_mean(lambda x: float(p.conicity_map(x)) / x if x else 0.0, A, knots),
        "K_g": _quad_first_harmonic(lambda x: float(p.gravitational_force(x, W, L)), A, knots),
        "K_a": _quad_cycle_mean(lambda x: float(p.yaw_gravitational_stiffness(x, W, L)), A, knots),
    }
    for k, v in ref.items():
        assert float(got[k][0]) == pytest.approx(v, rel=1e-9, abs=1e-11 * (abs(v) + W / L)), k


@pytest.mark.parametrize("gravity", ["contact-angles", "delta-r-only"])
def test_cone_gives_its_conicity_exactly(gravity):
    alpha = 0.15
    y = np.linspace(-9, 9, 37)
    t = np.full(y.size, alpha)
    p = (TabulatedProfile(y, 2 * alpha * y, t, t) if gravity == "contact-angles"
         else TabulatedProfile(y, 2 * alpha * y))
    Y = np.array([0.1, 0.25, 1.0, 3.3, 9.0])
    got = _all_dfs(p, Y)
    np.testing.assert_allclose(got["sidf"], alpha, rtol=1e-14)
    np.testing.assert_allclose(got["report"], alpha, rtol=1e-14)
    np.testing.assert_allclose(got["K_g"], 2 * W * alpha / L, rtol=1e-14)   # F_g = 2 W alpha y / l
    np.testing.assert_allclose(got["K_a"], W * L * alpha, rtol=1e-14)       # K_a = (W l / 2) 2 alpha


def test_saturated_delta_r_gives_the_saturation_describing_function():
    # Delta_r/2 = clip(y, -a, a): the textbook N(A) = (2/pi)(asin(a/A) + (a/A) sqrt(1 - (a/A)^2))
    a = 2.0
    y = np.array([-8.0, -a, 0.0, a, 8.0])
    p = TabulatedProfile(y, 2 * np.clip(y, -a, a))
    Y = np.array([0.5, 2.0, 2.5, 4.0, 8.0])
    r = np.minimum(a / Y, 1.0)
    ref = (2 / np.pi) * (np.arcsin(r) + r * np.sqrt(1 - r**2))
    np.testing.assert_allclose(p.conicity_df(Y, "sidf"), ref, rtol=1e-14)
    # the report's cycle mean of clip(y)/y: 1 below a, else (2/pi)(asin r + r ln((1 + cos)/sin)) ...
    # by the substitution-free route: (2/pi) [asin r + r * artanh(sqrt(1 - r^2))] for A > a
    c = np.sqrt(1 - r**2)
    ref_report = np.where(Y <= a, 1.0, (2 / np.pi) * (np.arcsin(r) + r * np.arctanh(c)))
    np.testing.assert_allclose(p.conicity_df(Y, "report"), ref_report, rtol=1e-13)


def test_describing_functions_are_reused_for_the_same_amplitudes(s1002):
    p = dataclasses.replace(s1002)
    Y = np.linspace(0.0, p.max_amplitude, 101)
    a = p.conicity_df(Y, "sidf")
    basis = p.__dict__["_basis_cache"][1]
    p.gravitational_stiffness_df(Y, W, L)
    assert p.__dict__["_basis_cache"][1] is basis
    p.conicity_df(Y[:50], "sidf")          # other amplitudes: a new basis, the same numbers
    np.testing.assert_array_equal(p.conicity_df(Y, "sidf"), a)


def test_each_amplitude_its_own_number_whatever_it_is_evaluated_with(s1002):
    # the sums run over the knots in order and skip only exact zeros: an amplitude's number
    # must not depend on the batch (the fold refinement's groups rely on it), the block it
    # falls in (BLOCK amplitudes per block) or the order of the amplitudes
    rng = np.random.default_rng(5)
    Y = np.concatenate([rng.uniform(1e-4, s1002.max_amplitude, 300), [s1002.max_amplitude]])
    full = _all_dfs(dataclasses.replace(s1002), Y)
    perm = rng.permutation(Y.size)
    shuffled = _all_dfs(dataclasses.replace(s1002), Y[perm])
    for k in full:
        np.testing.assert_array_equal(shuffled[k], full[k][perm], err_msg=k)
    for i in (0, 7, 150, Y.size - 1):
        one = _all_dfs(dataclasses.replace(s1002), Y[i:i + 1])
        two = _all_dfs(dataclasses.replace(s1002), Y[[i, (i + 3) % Y.size]])
        for k in full:
            assert one[k][0] == full[k][i] == two[k][0], (k, i)
