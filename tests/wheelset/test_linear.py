"""Linear stability: three independent routes, the report's numbers and errata items 1-3."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from dfhunt.wheelset.linear import LINEAR_METHODS, linear_stability
from dfhunt.wheelset.parameters import WheelsetParameters, get_preset
from dfhunt.wheelset.plant import Wheelset


def test_base_case_errata_3():
    r = linear_stability(get_preset("garg-base"), 0.05)
    assert round(r.critical_speed, 3) == 184.160  # the text's 184.26 is a misprint
    assert round(r.oscillation_frequency, 3) == 21.146
    assert round(r.kinematic_frequency, 3) == 21.265
    assert r.units["critical_speed"] == "ft/s"


def printed_characteristic_polynomial(p, V, alpha):
    """Section 3's printed characteristic equation (independent of the state matrix)."""
    m, C, ky, kp, fL, fT, r0, l = p.m, p.C, p.k_y, p.k_psi, p.f_L, p.f_T, p.r0, p.l
    return np.array([
        1.0,
        2 * (fL / (m * V) + fT * l**2 / (V * C)),
        kp / C + ky / m + 4 * fT * fL * l**2 / (m * C * V**2),
        2 * (fL / (V * m) * kp / C + ky / m * fT * l**2 / (V * C)),
        ky / m * kp / C + 4 * fT * fL / (r0 * m * C) * l * alpha,
    ])


def test_errata_1_state_matrix():
    p = get_preset("garg-base")
    V, alpha = 150.0, 0.05
    A = Wheelset(p).state_matrix(V, alpha)
    assert A[1, 2] == pytest.approx(2 * p.f_L / p.m)  # not 2 f_L/(V m)
    assert A[3, 3] == pytest.approx(-2 * p.f_T * p.l**2 / (V * p.C))  # sign restored
    np.testing.assert_allclose(np.poly(A), printed_characteristic_polynomial(p, V, alpha), rtol=1e-10)
    # the misprinted matrix does not give the printed characteristic equation
    bad = A.copy()
    bad[1, 2] = 2 * p.f_L / (V * p.m)
    bad[3, 3] = -bad[3, 3]
    assert not np.allclose(np.poly(bad), printed_characteristic_polynomial(p, V, alpha), rtol=1e-3)


def test_errata_2_missing_square():
    p = get_preset("garg-base")
    alpha = 0.05
    beta = math.sqrt(p.r0 * p.l / alpha)
    wpsi2, wy2 = p.k_psi / p.C, p.k_y / p.m
    wT2, wL2 = 2 * p.f_T * p.l**2 / (p.C * beta), 2 * p.f_L / (p.m * beta)
    printed = (wpsi2 + wT2 / wL2 * wy2) / ((1 + math.sqrt(wT2 / wL2)) * (1 - (wpsi2 - wy2) / (wL2 + wpsi2)))
    # the printed (unsquared) formula
    X, S = wpsi2 + wT2 / wL2 * wy2, 1 + wT2 / wL2
    unsquared = X / (S * (1 - (wpsi2 - wy2) / (wL2 + wT2)))
    assert beta * math.sqrt(unsquared) == pytest.approx(174.16, abs=0.01)
    assert beta * math.sqrt(printed) != pytest.approx(184.16, abs=0.5)
    r = linear_stability(p, alpha, method="closed-form")
    assert r.critical_speed == pytest.approx(184.160, abs=5e-4)


def test_characteristic_coefficients_match_matrix():
    ws = Wheelset(get_preset("law-brand"))
    V = np.array([50.0, 120.0, 300.0])
    coeffs = np.stack(ws.characteristic_coefficients(V, 0.05, 1234.0, 567.0), axis=-1)
    A = ws.state_matrix(V, 0.05, 1234.0, 567.0)
    for i in range(3):
        np.testing.assert_allclose(np.poly(A[i])[1:], coeffs[i], rtol=1e-10)


positive = lambda lo, hi: st.floats(lo, hi, allow_nan=False, allow_infinity=False)  # noqa: E731


@settings(max_examples=60, deadline=None)
@given(m=positive(20, 300), C=positive(50, 2000), k_y=positive(1e3, 5e5), k_psi=positive(1e4, 1e6),
       f_L=positive(5e4, 5e6), f_T=positive(5e4, 5e6), r0=positive(1.0, 2.0), l=positive(2.0, 3.0),
       alpha=positive(0.01, 0.4), kg=positive(-500, 5e3), ka=positive(0, 3e3))
def test_three_routes_agree(m, C, k_y, k_psi, f_L, f_T, r0, l, alpha, kg, ka):
    p = WheelsetParameters(m=m, C=C, k_y=k_y, k_psi=k_psi, f_L=f_L, f_T=f_T, r0=r0, l=l, W=32.2 * m)
    if k_psi - ka <= 0 or k_y + kg <= 0:
        return
    res = {k: linear_stability(p, alpha, method=k, lateral_stiffness=kg, yaw_stiffness=ka)
           for k in LINEAR_METHODS}
    speeds = [r.critical_speed for r in res.values()]
    if all(math.isinf(v) for v in speeds):
        return
    assert all(math.isfinite(v) for v in speeds), res
    ref = res["eigenvalues"]
    for r in res.values():
        assert r.critical_speed == pytest.approx(ref.critical_speed, rel=1e-9)
        assert r.oscillation_frequency == pytest.approx(ref.oscillation_frequency, rel=1e-9)
    # and the eigenvalue route sits on the boundary: imaginary pair at V_cr
    ev = np.linalg.eigvals(Wheelset(p).state_matrix(ref.critical_speed, alpha, kg, ka))
    assert np.max(ev.real) == pytest.approx(0.0, abs=1e-7 * np.max(np.abs(ev)))


def test_stable_at_all_speeds():
    # no creep coupling limit: huge yaw stiffness and tiny conicity -> H3 never vanishes? build one
    p = get_preset("garg-base").replace(k_psi=1e9, k_y=1e9)
    r = linear_stability(p, 1e-6)
    for k in LINEAR_METHODS:
        rk = linear_stability(p, 1e-6, method=k)
        assert rk.stable_at_all_speeds == r.stable_at_all_speeds


def test_errors():
    p = get_preset("garg-base")
    with pytest.raises(ValueError, match="conicity"):
        linear_stability(p, -0.05)
    with pytest.raises(ValueError, match="available"):
        linear_stability(p, 0.05, method="nyquist")
    with pytest.raises(TypeError, match="unexpected"):
        linear_stability(p, 0.05, speed=3)
