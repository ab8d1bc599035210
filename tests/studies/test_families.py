"""Parameter families: array fields, the closed form and linear stability of a whole family.

Truth: every number of a family equals (bit for bit) the single computation of its
member (``params.replace(...)``), and the closed form of a cone equals the Routh-Hurwitz
boundary of the report's printed characteristic polynomial, written out here.
"""

import dataclasses
import math

import numpy as np
import pytest

from dfhunt.wheelset import PolynomialProfile, critical_speed_curve, get_preset, get_profile
from dfhunt.wheelset import flange_contact
from dfhunt.wheelset.linear import LINEAR_METHODS, hurwitz_stable, linear_stability, spectral_abscissa
from dfhunt.wheelset.parameters import WheelsetParameters

BASE = get_preset("garg-base")
CONICAL = get_profile("garg-conical-new")
Y = np.linspace(0.0, 0.185, 60)
FIELDS = ("m", "C", "k_y", "k_psi", "f_L", "f_T", "r0", "l", "W", "k_track")


def random_values(n, seed=7):
    rng = np.random.default_rng(seed)
    v = dict(m=rng.uniform(45, 180, n), C=rng.uniform(200, 500, n), k_y=rng.uniform(2e3, 1e5, n),
             k_psi=rng.uniform(5e4, 5e5, n), f_L=rng.uniform(1e5, 4e6, n), f_T=rng.uniform(1e5, 4e6, n),
             r0=rng.uniform(1.3, 1.7, n), l=rng.uniform(2.3, 2.7, n), W=rng.uniform(1.5e3, 2.3e4, n),
             k_track=rng.uniform(1e5, 1e7, n))
    v["k_track"][-1] = math.inf
    return v


def same_array(a, b):
    a, b = np.asarray(a), np.asarray(b)
    return a.shape == b.shape and (np.array_equal(a, b, equal_nan=True) if a.dtype.kind == "f"
                                   else np.array_equal(a, b))


# -- the parameter family ------------------------------------------------------------------
def test_sweep_members_equal_replace():
    fam = BASE.sweep(k_psi=[5e4, 1e5, 5e5], k_y=[2e3, 5e4, 1e5])
    assert fam.shape == (3,) and fam.size == 3 and fam.varied == ("k_y", "k_psi")
    for i, (ky, kp) in enumerate([(2e3, 5e4), (5e4, 1e5), (1e5, 5e5)]):
        m = fam[i]
        assert m == BASE.replace(k_y=ky, k_psi=kp) and hash(m) == hash(BASE.replace(k_y=ky, k_psi=kp))
        assert not m.is_family and isinstance(m.k_y, float)
    assert [idx for idx, _ in fam.members()] == [(0,), (1,), (2,)]


def test_grid_is_the_product():
    fam = BASE.grid(k_y=[2e3, 1e4, 1e5], k_psi=[5e4, 5e5])
    assert fam.shape == (3, 2)
    assert fam[(2, 1)] == BASE.replace(k_y=1e5, k_psi=5e5)
    assert fam[5] == fam[(2, 1)]  # flat C-order index
    assert fam.take([0, 5]).k_y.tolist() == [2e3, 1e5]
    assert fam.to_dict()["shape"] == [3, 2]


def test_family_arrays_are_validated_and_read_only():
    with pytest.raises(ValueError, match="`k_y`.*-1"):
        BASE.replace(k_y=[1e4, -1.0])
    with pytest.raises(ValueError, match="`m`"):
        BASE.replace(m=[90.0, math.inf])
    assert BASE.replace(k_track=[1e6, math.inf]).to_dict()["k_track"] == [1e6, "inf"]
    with pytest.raises(ValueError, match="broadcast"):
        BASE.replace(k_y=[1.0, 2.0], k_psi=[1.0, 2.0, 3.0])
    with pytest.raises(ValueError, match="equal lengths"):
        BASE.sweep(k_y=[1.0, 2.0], k_psi=[1.0, 2.0, 3.0])
    with pytest.raises(ValueError, match="unknown"):
        BASE.sweep(mass=[1.0])
    with pytest.raises(ValueError, match="already varies"):
        BASE.sweep(k_y=[1.0, 2.0]).sweep(k_psi=[1.0, 2.0])
    fam = BASE.sweep(k_y=[1e4, 2e4])
    with pytest.raises(ValueError):
        fam.k_y[0] = 5.0


def test_units_of_a_family():
    fam = BASE.sweep(k_y=[1e4, 2e4]).to_si()
    assert fam.k_y == pytest.approx(np.array([1e4, 2e4]) * 4.4482216152605 / 0.3048, rel=1e-14)


# -- the closed form of a family equals the loop -----------------------------------------------
def test_curve_family_equals_loop_varying_k_psi():
    ks = np.geomspace(5e4, 5e5, 40)
    fam = critical_speed_curve(BASE.sweep(k_psi=ks), CONICAL, Y)
    assert fam.V_cr.shape == (40, Y.size)
    for i, k in enumerate(ks):
        one = critical_speed_curve(BASE.replace(k_psi=k), CONICAL, Y)
        for c in one._columns:
            assert same_array(getattr(fam, c)[i], getattr(one, c)), c


@pytest.mark.parametrize("variant", ["report", "sidf"])
def test_curve_family_equals_loop_varying_every_field(variant):
    vals = random_values(6)
    fam = critical_speed_curve(BASE.sweep(**vals), CONICAL, Y, conicity_df=variant)
    for i in range(6):
        one = critical_speed_curve(BASE.replace(**{k: float(v[i]) for k, v in vals.items()}), CONICAL,
                                   Y, conicity_df=variant)
        for c in one._columns:
            assert same_array(getattr(fam, c)[i], getattr(one, c)), c


def test_curve_grid_with_a_flange_equals_loop():
    blocks = (flange_contact(0.1, 2e5),)
    fam = critical_speed_curve(BASE.grid(m=[60.0, 120.0], W=[2e3, 2e4]), CONICAL, Y, lateral_blocks=blocks)
    assert fam.V_cr.shape == (2, 2, Y.size)
    for i, m in enumerate([60.0, 120.0]):
        for j, w in enumerate([2e3, 2e4]):
            one = critical_speed_curve(BASE.replace(m=m, W=w), CONICAL, Y, lateral_blocks=blocks)
            for c in ("V_cr", "K_g", "K_a", "K_f", "psi", "valid", "reason"):
                assert same_array(getattr(fam, c)[i, j], getattr(one, c)), c
    # one row per (member, amplitude), the varied values first
    cols = fam.columns()
    assert list(cols)[:2] == ["m", "W"] and cols["V_cr"].size == 4 * Y.size
    assert fam.member((1, 0)).peak == critical_speed_curve(BASE.replace(m=120.0, W=2e3), CONICAL, Y,
                                                           lateral_blocks=blocks).peak


def printed_boundary(p, alpha, kg, ka):
    """V_cr where H3 of Section 3's printed characteristic polynomial vanishes (independent)."""
    m, C, fL, fT, r0, l = p.m, p.C, p.f_L, p.f_T, p.r0, p.l
    ky, kp = p.k_y + kg, p.k_psi - ka
    # s^4 + (c/V) s^3 + (e + f/V^2) s^2 + (d/V) s + a0
    c = 2 * (fL / m + fT * l**2 / C)
    e = kp / C + ky / m
    f = 4 * fT * fL * l**2 / (m * C)
    d = 2 * (fL / m * kp / C + ky / m * fT * l**2 / C)
    a0 = ky / m * kp / C + 4 * fT * fL / (r0 * m * C) * l * alpha
    return np.sqrt(c * d * f / (d * d + c * c * a0 - c * d * e))


def test_family_on_a_cone_is_the_printed_routh_boundary():
    alpha = 0.05
    cone = PolynomialProfile.cone(alpha, max_amplitude=0.2)
    vals = random_values(8, seed=3)
    vals["k_track"] = np.full(8, math.inf)
    fam = BASE.sweep(**vals)
    c = critical_speed_curve(fam, cone, [0.0, 0.1])
    # a cone's gravitational stiffnesses: K_g = 2 W alpha / l, K_a = W l alpha (errata item 3)
    expected = printed_boundary(fam, alpha, 2 * fam.W * alpha / fam.l, fam.W * fam.l * alpha)
    np.testing.assert_allclose(c.V_cr, np.stack([expected, expected], -1), rtol=1e-12)


# -- linear stability of a family --------------------------------------------------------------
@pytest.mark.parametrize("method", list(LINEAR_METHODS))
def test_linear_family_equals_loop(method):
    vals = random_values(7, seed=11)
    fam = BASE.sweep(**vals)
    r = linear_stability(fam, 0.05, method=method, lateral_stiffness=120.0, yaw_stiffness=300.0)
    assert r.critical_speed.shape == (7,)
    for i in range(7):
        one = linear_stability(fam[i], 0.05, method=method, lateral_stiffness=120.0, yaw_stiffness=300.0)
        assert r.critical_speed[i] == one.critical_speed
        assert r.oscillation_frequency[i] == one.oscillation_frequency
        assert r.kinematic_frequency[i] == one.kinematic_frequency
    np.testing.assert_allclose(r.critical_speed, printed_boundary(fam, 0.05, 120.0, 300.0), rtol=1e-9)


def test_linear_conicity_array_and_grid_broadcast():
    alphas = np.array([0.02, 0.05, 0.1, 0.2])
    r = linear_stability(BASE, alphas)
    assert [r.critical_speed[i] == linear_stability(BASE, a).critical_speed for i, a in enumerate(alphas)] \
        == [True] * 4
    g = linear_stability(BASE.sweep(k_y=[2e3, 5e4, 1e5]), alphas[:, None], method="routh-hurwitz")
    assert g.critical_speed.shape == (4, 3)
    assert g.critical_speed[3, 2] == linear_stability(BASE.replace(k_y=1e5), 0.2,
                                                      method="routh-hurwitz").critical_speed
    with pytest.raises(ValueError, match="`conicity`"):
        linear_stability(BASE, [0.05, -0.01])


# -- the Hurwitz sign test gives the spectral abscissa's flags ---------------------------------------
@pytest.mark.parametrize("variant", ["report", "sidf"])
def test_hurwitz_flags_are_the_eigenvalue_flags_on_the_bracket_grid(variant):
    from dfhunt.wheelset import QuasiLinearWheelset, default_amplitude_grid
    from dfhunt.wheelset.speed_at_amplitude import SPEED_BRACKET_FACTORS

    prob = QuasiLinearWheelset(BASE, CONICAL, variant, ())
    Yg = default_amplitude_grid(CONICAL)[::10]
    alpha, kg, ka = prob.conicity(Yg), prob.lateral_stiffness(Yg), prob.yaw_stiffness(Yg)
    scale = np.sqrt(BASE.r0 * BASE.l / alpha) * math.sqrt(BASE.k_psi / BASE.C)
    V = scale[:, None] * SPEED_BRACKET_FACTORS[None, :]
    by_eigenvalues = spectral_abscissa(BASE, V, alpha[:, None], kg[:, None], ka[:, None]) < 0
    by_hurwitz = hurwitz_stable(BASE, V, alpha[:, None], kg[:, None], ka[:, None])
    assert np.array_equal(by_eigenvalues, by_hurwitz)
    assert by_hurwitz.any() and (~by_hurwitz).any()


def test_hurwitz_detects_a_divergence():
    # a negative lateral stiffness beyond k_y: a real eigenvalue crosses (a0 < 0), no oscillation
    V = np.array([50.0, 150.0])
    assert not hurwitz_stable(BASE, V, 0.05, -2 * BASE.k_y).any()
    assert (spectral_abscissa(BASE, V, 0.05, -2 * BASE.k_y) > 0).all()


def test_family_fields_follow_dataclass_fields():
    assert tuple(f.name for f in dataclasses.fields(WheelsetParameters))[:10] == FIELDS


def test_single_wheelset_analyses_refuse_a_family_clearly():
    from dfhunt.wheelset import bifurcation_diagram, hunting_limit_cycles, periodic_orbit

    fam = BASE.sweep(k_y=[1e4, 2e4])
    for call in (lambda: hunting_limit_cycles(fam, CONICAL, 150.0),
                 lambda: periodic_orbit(fam, CONICAL, 150.0)):
        with pytest.raises(ValueError, match="takes one wheelset.*family of 2 varying k_y"):
            call()
    with pytest.raises(ValueError, match="parameter family"):
        bifurcation_diagram(fam, CONICAL, method="nyquist")
    with pytest.raises(ValueError, match="speeds"):
        bifurcation_diagram(fam, CONICAL, speeds=[150.0])
