"""Linear stability: three independent routes, the report's numbers and errata items 1-3."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from scipy.optimize import brentq

from dfhunt.wheelset.closed_form import critical_speed_curve
from dfhunt.wheelset.linear import LINEAR_METHODS, LINEAR_MODELS, linear_stability
from dfhunt.wheelset.parameters import WheelsetParameters, get_preset
from dfhunt.wheelset.plant import Wheelset
from dfhunt.wheelset.profile import PolynomialProfile, get_profile


def test_base_case_errata_3():
    r = linear_stability(get_preset("garg-base"), 0.05)
    # 184.160 is the Section 3 cone without gravitational stiffness; the text's "184.26" is the
    # cone with its own K_g, K_a (test_text_184_26_is_the_cone_with_its_gravitational_stiffness)
    assert round(r.critical_speed, 3) == 184.160
    assert round(r.oscillation_frequency, 3) == 21.146
    assert round(r.kinematic_frequency, 3) == 21.265
    assert r.units["critical_speed"] == "ft/s"
    assert r.model == "section-3-cone" and r.lateral_stiffness == 0.0 and r.yaw_stiffness == 0.0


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


def _hurwitz_boundary_by_hand(p, alpha, kg, ka):
    """V where H3 = a3 a2 a1 - a1^2 - a3^2 a0 of the printed Section 3 polynomial vanishes,
    with k_y -> k_y + K_g and k_psi -> k_psi - K_a (root found numerically, not by the formula)."""
    q = p.replace(k_y=p.k_y + kg, k_psi=p.k_psi - ka)

    def H3(V):
        _, a3, a2, a1, a0 = printed_characteristic_polynomial(q, V, alpha)
        return a3 * a2 * a1 - a1**2 - a3**2 * a0

    V = brentq(H3, 50.0, 500.0, xtol=1e-12)
    _, a3, _, a1, _ = printed_characteristic_polynomial(q, V, alpha)
    return V, math.sqrt(a1 / a3)


def test_text_184_26_is_the_cone_with_its_gravitational_stiffness():
    p = get_preset("garg-base")
    alpha = 0.05
    kg_cone = 2 * p.W * alpha / p.l                  # 115.92 lbf/ft: F_g = (2 W alpha / l) y
    kg = kg_cone * 1e6 / (kg_cone + 1e6)             # in series with the 1e6 lbf/ft track
    ka = p.W * p.l * alpha                           # 362.25 lbf ft/rad
    assert kg_cone == pytest.approx(115.92, abs=1e-9) and ka == pytest.approx(362.25, abs=1e-9)
    V_hand, w_hand = _hurwitz_boundary_by_hand(p, alpha, kg, ka)
    assert round(V_hand, 2) == 184.26                # the report's text value, to its digits
    beta = math.sqrt(p.r0 * p.l / alpha)
    for m in LINEAR_METHODS:
        r = linear_stability(p, profile=PolynomialProfile.cone(0.05), method=m)
        assert r.model == "profile-linearised" and r.profile == "cone:0.05"
        assert r.critical_speed == pytest.approx(V_hand, rel=1e-10)
        assert r.oscillation_frequency == pytest.approx(w_hand, rel=1e-10)
        assert r.kinematic_frequency == pytest.approx(V_hand / beta, rel=1e-10)
        assert r.lateral_stiffness == pytest.approx(kg, rel=1e-12)
        assert r.yaw_stiffness == pytest.approx(ka, rel=1e-12)
    assert round(r.critical_speed, 3) == 184.258 and round(r.kinematic_frequency, 3) == 21.276
    # the Section 3 model is the other number, 184.160, for the same cone
    assert _hurwitz_boundary_by_hand(p, alpha, 0.0, 0.0)[0] == pytest.approx(
        linear_stability(p, 0.05).critical_speed, rel=1e-10)


def test_law_brand_both_linear_models():
    p = get_preset("law-brand")                       # rigid track
    sec3 = linear_stability(p, 0.05)
    prof = linear_stability(p, profile=PolynomialProfile.cone(0.05))
    V3, _ = _hurwitz_boundary_by_hand(p, 0.05, 0.0, 0.0)
    Vp, _ = _hurwitz_boundary_by_hand(p, 0.05, 2 * p.W * 0.05 / p.l, p.W * p.l * 0.05)
    assert sec3.critical_speed == pytest.approx(V3, rel=1e-10) and round(V3, 3) == 126.425
    assert prof.critical_speed == pytest.approx(Vp, rel=1e-10) and round(Vp, 2) == 126.56
    # `curve` on cone:0.05 (the closed-form scheme) is flat at the profile-linearised value
    c = critical_speed_curve(p, PolynomialProfile.cone(0.05), [0.01, 0.1])
    np.testing.assert_allclose(c.V_cr, prof.critical_speed, rtol=1e-10)


def test_profile_linearisation_of_the_new_conical_wheel_is_the_hopf_speed():
    # at Y1 -> 0 the V_cr(Y1) scheme starts at the Hopf speed 181.124 ft/s (README, bifurcation);
    # the eigenvalue route on the linearised profile finds the same boundary
    p, prof = get_preset("garg-base"), get_profile("garg-conical-new")
    r = linear_stability(p, profile=prof)
    a1 = prof.coefficients[1]
    assert r.conicity == pytest.approx(a1, rel=1e-14)   # Delta_r'(0)/2 = a1
    c = critical_speed_curve(p, prof, [0.0])
    assert r.critical_speed == pytest.approx(float(c.V_cr[0]), rel=1e-10)
    assert round(r.critical_speed, 3) == 181.124


def test_model_is_named_in_every_result():
    p = get_preset("garg-base")
    for r in (linear_stability(p, 0.05), linear_stability(p, 0.05, lateral_stiffness=100.0),
              linear_stability(p, profile=PolynomialProfile.cone(0.05))):
        d = r.to_dict()
        assert d["model"] in LINEAR_MODELS and d["model"] == r.model
        assert d["model_description"] == r.model_description and r.model_description
    assert linear_stability(p, 0.05, lateral_stiffness=100.0).model == "quasi-linear"
    assert "no gravitational stiffness" in linear_stability(p, 0.05).model_description
    # the profile's own K_g = 2 W alpha / l = 115.92 (the README's), and the series value (issue 23)
    assert "K_g = 115.92 lbf/ft (the profile's; 115.907 lbf/ft in series with k_track" in \
        linear_stability(p, profile=PolynomialProfile.cone(0.05)).model_description


def test_stable_at_is_the_sign_of_the_spectral_abscissa():
    p = get_preset("garg-base")
    r = linear_stability(p, profile=PolynomialProfile.cone(0.05))
    V = np.array([100.0, 184.0, 184.5, 250.0])
    kg, ka = r.lateral_stiffness, r.yaw_stiffness
    ev = np.linalg.eigvals(Wheelset(p).state_matrix(V, 0.05, kg, ka))
    np.testing.assert_array_equal(r.stable_at(V), np.max(ev.real, axis=-1) < 0)


def test_profile_errors():
    p = get_preset("garg-base")
    cone = PolynomialProfile.cone(0.05)
    with pytest.raises(ValueError, match="not both"):
        linear_stability(p, 0.05, profile=cone)
    with pytest.raises(ValueError, match="is needed"):
        linear_stability(p)
    with pytest.raises(ValueError, match="come from the profile"):
        linear_stability(p, profile=cone, lateral_stiffness=3.0)
    with pytest.raises(ValueError, match="length unit"):
        linear_stability(p, profile=cone.to_length_unit("m"))
    with pytest.raises(ValueError, match="centred conicity"):
        linear_stability(p, profile=PolynomialProfile((0.0, 0.0, 0.1)))
