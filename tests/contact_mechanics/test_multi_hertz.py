"""The load shared by two contact points against independent numbers: one point when the gap exceeds
the approach, equal shares of identical points, the vertical balance, the approach equation from
Hertz's own approaches, and the inverse problem (loads made from a chosen rigid approach)."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from dfhunt.contact_mechanics import hertz_compliance, hertz_contact, share_normal_load

E, NU = 2.1e11, 0.28


def test_one_point_when_the_gap_exceeds_the_approach():
    c1, c2, P, g1 = 2e-7, 1e-7, 8e4, 0.02
    one = c1 * (P / math.cos(g1)) ** (2 / 3) / math.cos(g1)  # one point's vertical approach
    N1, N2, dz = share_normal_load(P, c1, c2, [one * 1.001, 1.0, np.nan], g1, 0.3)
    assert np.all(N2 == 0) and np.all(N1 == P / math.cos(g1))
    np.testing.assert_allclose(dz, one, rtol=1e-15)
    N1, N2, _ = share_normal_load(P, c1, c2, one * 0.999, g1, 0.3)  # just within reach: a little
    assert 0 < N2 < 1e-3 * P


@pytest.mark.parametrize("angle", [0.0, 0.05, 0.6])
def test_two_identical_points_share_equally(angle):
    N1, N2, _ = share_normal_load(1e5, 3e-7, 3e-7, 0.0, angle, angle)
    assert N1 == pytest.approx(1e5 / (2 * math.cos(angle)), rel=1e-14)
    assert N2 == pytest.approx(N1, rel=1e-14)


@settings(max_examples=60, deadline=None)
@given(dz=st.floats(1e-6, 1e-4), frac=st.floats(0.0, 0.99), c1=st.floats(1e-8, 1e-6),
       c2=st.floats(1e-8, 1e-6), a1=st.floats(-0.8, 0.8), a2=st.floats(-0.8, 0.8))
def test_inverse_problem(dz, frac, c1, c2, a1, a2):
    """Loads made from a chosen rigid approach dz and gap g = frac dz are recovered."""
    g = frac * dz
    N1 = (dz * math.cos(a1) / c1) ** 1.5
    N2 = ((dz - g) * math.cos(a2) / c2) ** 1.5
    P = N1 * math.cos(a1) + N2 * math.cos(a2)
    n1, n2, z = share_normal_load(P, c1, c2, g, a1, a2)
    assert float(z) == pytest.approx(dz, rel=1e-12)
    assert float(n1) == pytest.approx(N1, rel=1e-11)
    assert float(n2) == pytest.approx(N2, rel=1e-11, abs=1e-11 * P)


def test_approach_equation_and_balance_with_hertz_own_approaches():
    """Each patch's approach by Hertz's elliptic integrals (no compliance used) meets the rigid
    approach: delta1/cos(g1) - delta2/cos(g2) = gap; the vertical loads sum to P."""
    A1, B1, A2, B2 = 1.087, 0.41, 1.09, 2.6  # 1/m: a tread patch and a flange-root one
    a1, a2, P, gap = 0.0234, 0.0624, 8e4, 2e-5
    c1, c2 = hertz_compliance(A1, B1, E, NU), hertz_compliance(A2, B2, E, NU, 5e4)
    N1, N2, dz = share_normal_load(P, c1, c2, gap, a1, a2)
    assert N2 > 0
    d1 = float(hertz_contact(A1, B1, N1, E, NU).approach[0])
    d2 = float(hertz_contact(A2, B2, N2, E, NU).approach[0])
    assert d1 / math.cos(a1) - d2 / math.cos(a2) == pytest.approx(gap, rel=1e-10)
    assert d1 / math.cos(a1) == pytest.approx(float(np.ravel(dz)[0]), rel=1e-12)
    assert float(np.ravel(N1 * math.cos(a1) + N2 * math.cos(a2))[0]) == pytest.approx(P, rel=1e-14)


def test_compliance_is_hertz_law():
    """delta = c N^(2/3): the same c at any load (Hertz's approach grows as N^(2/3))."""
    c = [float(hertz_compliance(1.0, 3.0, E, NU, n)[0]) for n in (1.0, 1e3, 1e6)]
    np.testing.assert_allclose(c, c[0], rtol=1e-12)
    circle = 1 / (2 * 0.05)  # a circle, R = 0.05 m: delta = a^2/R, a^3 = 3 N R / (4 E*)
    e_star = E / (2 * (1 - NU**2))
    assert float(hertz_compliance(circle, circle, E, NU)[0]) == pytest.approx(
        (3 * 0.05 / (4 * e_star)) ** (2 / 3) / 0.05, rel=1e-12)


@pytest.mark.parametrize("args, msg", [
    ((0.0, 1e-7, 1e-7, 0.0), "vertical_load"), ((1e5, -1e-7, 1e-7, 0.0), "compliance1"),
    ((1e5, 1e-7, np.nan, 0.0), "compliance2"), ((1e5, 1e-7, 1e-7, -1e-6), "gap2")])
def test_bad_input(args, msg):
    with pytest.raises(ValueError, match=msg):
        share_normal_load(*args)
