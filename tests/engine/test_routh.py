"""The Routh-Hurwitz test of any order and the characteristic polynomial from determinants,
against roots chosen by hand (numpy.poly of known roots) and the eigenvalues of the state matrix."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from dfhunt.engine.routh import (characteristic_polynomial, routh_crossing_frequency,
                                 routh_first_column, routh_margin)


def test_routh_column_of_a_cubic_by_hand():
    # s^3 + 2 s^2 + 3 s + 4: rows 1, 2, (2*3 - 1*4)/2 = 1, 4
    assert routh_first_column([1.0, 2.0, 3.0, 4.0]).tolist() == [1.0, 2.0, 1.0, 4.0]
    # s^3 + s^2 + s + 2: (1*1 - 1*2)/1 = -1: two roots in the right half plane
    col = routh_first_column([1.0, 1.0, 1.0, 2.0])
    assert col.tolist() == [1.0, 1.0, -1.0, 2.0]
    assert routh_margin([1.0, 1.0, 1.0, 2.0]) < 0


def _roots(draw_re, draw_im):
    pairs = [complex(r, i) for r, i in zip(draw_re, draw_im)]
    return np.array(pairs + [z.conjugate() for z in pairs])


@settings(max_examples=60, deadline=None)
@given(st.lists(st.floats(0.05, 20.0), min_size=1, max_size=6),
       st.lists(st.floats(0.1, 30.0), min_size=6, max_size=6),
       st.lists(st.booleans(), min_size=6, max_size=6),
       st.floats(0.05, 10.0), st.booleans())
def test_margin_sign_is_stability(re, im, unstable, real_root, real_unstable):
    """margin > 0 exactly when every root of a polynomial built from its roots has Re < 0."""
    signs = [1.0 if u else -1.0 for u in unstable[: len(re)]]
    roots = _roots([s * r for s, r in zip(signs, re)], im[: len(re)])
    roots = np.append(roots, real_root if real_unstable else -real_root)
    coeffs = np.poly(roots).real
    stable = bool(np.all(roots.real < 0))
    assert (routh_margin(coeffs) > 0) == stable


def test_crossing_frequency_of_a_pair_on_the_axis():
    # (s^2 + 9)(s + 1)(s + 2)(s + 5): the s^1 row vanishes, omega = 3
    coeffs = np.poly([3j, -3j, -1.0, -2.0, -5.0]).real
    col = routh_first_column(coeffs)
    assert abs(col[-2]) <= 1e-9 * np.max(np.abs(col[:-2]))
    assert routh_crossing_frequency(coeffs) == pytest.approx(3.0, rel=1e-12)


def test_vectorized_over_a_batch():
    a = np.array([[1.0, 6.0, 11.0, 6.0], [1.0, 1.0, 1.0, 2.0]])
    assert routh_first_column(a).shape == (2, 4)
    assert (routh_margin(a) > 0).tolist() == [True, False]


@settings(max_examples=30, deadline=None)
@given(st.integers(1, 5), st.integers(0, 10_000))
def test_characteristic_polynomial_against_eigenvalues(n, seed):
    """det(M s^2 + C s + K)/det(M) against numpy.poly of the state matrix's eigenvalues."""
    rng = np.random.default_rng(seed)
    m = rng.uniform(0.5, 5.0, n)
    C = rng.normal(size=(n, n)) + 3 * np.eye(n)
    K = rng.normal(size=(n, n)) * 10 + 30 * np.eye(n)
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-K / m[:, None], -C / m[:, None]]])
    ref = np.poly(np.linalg.eigvals(A)).real
    got = characteristic_polynomial(m, C, K)
    scale = np.abs(ref) + 1e-12 * np.max(np.abs(ref))
    assert np.max(np.abs(got - ref) / scale) < 1e-9


def test_characteristic_polynomial_with_roots_over_many_decades():
    """Roots from 1e-2 to 1e5 (a vehicle at low speed): every coefficient to 1e-10 relative."""
    roots = np.array([-1e-2, -0.3, -2.0, -40.0, -900.0, -1e5])
    # a diagonal second-order system with those roots in pairs: s^2 + (a + b) s + a b
    a, b = roots[0::2], roots[1::2]
    m = np.ones(3)
    got = characteristic_polynomial(m, np.diag(-(a + b)), np.diag(a * b))
    ref = np.poly(roots)
    assert np.max(np.abs(got - ref) / np.abs(ref)) < 1e-10
