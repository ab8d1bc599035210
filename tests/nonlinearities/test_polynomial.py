"""Polynomial block: exact odd-power factors, even powers give nothing."""

import math
from fractions import Fraction

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st
from scipy.integrate import quad

from dfhunt.nonlinearities import odd_power_factor, polynomial


def test_factors_are_the_textbook_values():
    # Gelb & Vander Velde: x^3 -> 3/4 A^2, x^5 -> 5/8 A^4, x^7 -> 35/64 A^6, x^9 -> 63/128 A^8
    assert [odd_power_factor(n) for n in (1, 3, 5, 7, 9)] == [
        Fraction(1), Fraction(3, 4), Fraction(5, 8), Fraction(35, 64), Fraction(63, 128)]
    assert odd_power_factor(4) == 0


@pytest.mark.parametrize("n", [3, 11, 19])
def test_factor_equals_the_defining_integral(n):
    ref = 4 / np.pi * quad(lambda t: np.sin(t) ** (n + 1), 0, np.pi / 2, epsabs=1e-16)[0]
    assert abs(float(odd_power_factor(n)) - ref) < 1e-14


@settings(max_examples=30, deadline=None)
@given(coeffs=st.lists(st.floats(-3, 3), min_size=1, max_size=10), A=st.floats(0.01, 2.0))
def test_closed_form_equals_numeric(coeffs, A):
    blk = polynomial(coeffs)
    Nc = complex(blk.describing_function(A))
    Nn = complex(blk.describing_function(A, method="numeric"))
    scale = sum(abs(c) * A ** max(n - 1, 0) for n, c in enumerate(coeffs)) + 1e-300
    assert abs(Nc - Nn) <= 1e-12 * scale


def test_even_and_constant_terms_vanish():
    N = polynomial([5.0, 0.0, 3.0, 0.0, -1.0]).describing_function([0.3, 2.0])
    np.testing.assert_array_equal(N, 0.0)


def test_errors():
    with pytest.raises(ValueError, match="coefficients"):
        polynomial([])
    with pytest.raises(ValueError, match=r"coefficients\[1\]"):
        polynomial([0.0, math.nan])
