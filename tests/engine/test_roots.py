"""Vectorized root finding against exact roots.

Expected values are closed forms: the zeros of cos (odd multiples of pi/2), of a cubic
with known roots, square roots of a complex number, and the Jacobian determinant
``|f'(z)|^2`` of a holomorphic map (negative for its complex conjugate).
"""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from dfhunt.engine.roots import (
    BRACKET_XTOL_REL,
    bracketed_roots,
    newton2,
    sign_change_brackets,
)


def test_sign_change_brackets_of_cos_and_of_exact_zeros():
    x = np.linspace(0.0, 10.0, 101)
    idx = sign_change_brackets(x, np.cos(x), np.ones(x.size, bool))
    roots = (2 * np.arange(3) + 1) * np.pi / 2  # pi/2, 3pi/2, 5pi/2 < 10
    assert idx.tolist() == [int(np.floor(r / 0.1)) for r in roots]
    # a sample exactly on a root counts once, as the left end of its cell
    f = np.array([1.0, 0.0, -1.0, 0.0, 0.0, 2.0])
    assert sign_change_brackets(np.arange(6.0), f, np.ones(6, bool)).tolist() == [1, 4]
    # invalid samples break brackets
    valid = np.ones(x.size, bool)
    valid[idx[0] + 1] = False
    assert sign_change_brackets(x, np.cos(x), valid).tolist() == idx[1:].tolist()
    with pytest.raises(ValueError, match="same shape"):
        sign_change_brackets(x, np.cos(x)[:-1], valid[:-1])


def test_bracketed_roots_of_a_cubic_all_at_once():
    r_exact = np.array([-2.5, 0.3, 4.0])

    def f(x):
        return (x - r_exact[0]) * (x - r_exact[1]) * (x - r_exact[2])

    lo = np.array([-3.0, 0.0, 3.0])
    hi = np.array([-1.0, 1.0, 5.0])
    r = bracketed_roots(f, lo, hi, f(lo), f(hi))
    assert np.all(np.abs(r - r_exact) <= 4 * BRACKET_XTOL_REL * np.abs(r_exact))


def test_bracketed_roots_with_a_root_on_a_bracket_end_and_a_loose_tolerance():
    # cos has its zero exactly at the end of no bracket here; x**3 - 8 has the root 2 = hi
    def f(x):
        return x**3 - 8.0

    r = bracketed_roots(f, [0.0], [2.0], [-8.0], [0.0])
    assert r[0] == pytest.approx(2.0, rel=1e-15)
    loose = bracketed_roots(np.cos, [1.0], [2.0], [math.cos(1.0)], [math.cos(2.0)], xtol_rel=1e-4)
    assert abs(loose[0] - math.pi / 2) < 2e-4 * math.pi / 2


@settings(max_examples=30, deadline=None)
@given(st.lists(st.floats(0.05, 50.0), min_size=1, max_size=20))
def test_bracketed_roots_square_roots(values):
    c = np.array(values)
    lo = np.zeros_like(c)
    hi = np.maximum(c, 1.0)
    r = bracketed_roots(lambda x: x * x - c, lo, hi, -c, hi * hi - c)
    assert np.allclose(r, np.sqrt(c), rtol=1e-14, atol=0)


def test_newton2_complex_square_roots_and_the_jacobian_determinant():
    c = np.array([3 + 4j, -7 + 24j, 1 + 0.5j])
    z_exact = np.sqrt(c)  # principal roots, all with Re > 0 and Im > 0 here
    z0 = z_exact * (1 + 0.05 * np.array([1, -1, 1]))
    x, y, det = newton2(lambda x, y: (x + 1j * y) ** 2 - c, z0.real, z0.imag)
    assert np.allclose(x + 1j * y, z_exact, rtol=1e-14, atol=0)
    # holomorphic: U_x V_y - U_y V_x = |f'(z)|^2 = |2 z|^2
    assert np.allclose(det, np.abs(2 * z_exact) ** 2, rtol=1e-8)
    # the complex conjugate map reverses the orientation: the determinant changes sign
    x2, y2, det2 = newton2(lambda x, y: np.conj((x + 1j * y) ** 2 - c), z0.real, z0.imag)
    assert np.allclose(x2 + 1j * y2, z_exact, rtol=1e-14, atol=0)
    assert np.allclose(det2, -np.abs(2 * z_exact) ** 2, rtol=1e-8)


def test_newton2_keeps_the_shape_and_stops_early():
    calls = []

    def fun(x, y):
        calls.append(1)
        return (x - 2.0) + 1j * (y - 3.0)  # linear: one step up to the rounding of the FD Jacobian

    x, y, _ = newton2(fun, np.full((2, 3), 1.0), np.full((2, 3), 1.0))
    assert x.shape == (2, 3) and np.all(x == 2.0) and np.all(y == 3.0)
    # five evaluations per iteration: the step, a polish of the FD rounding, the check
    assert len(calls) <= 3 * 5
