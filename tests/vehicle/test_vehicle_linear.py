"""The vehicle's linear routes against independent numbers: the single wheelset's closed form
(report Section 3), a bogie whose frame is held still, the rigid bogie's kinematic mode
derived from its creep balance, and eigenvalues against Routh-Hurwitz."""

import dataclasses
import math

import numpy as np
import pytest

from dfhunt.units import SI
from dfhunt.vehicle import (Body, LateralSpring, Vehicle, WheelsetPart, YawSpring, get_vehicle,
                            vehicle_linear_cross_check, vehicle_linear_stability, wheelset_vehicle)
from dfhunt.wheelset import Wheelset, WheelsetParameters, get_preset, linear_stability

BOGIES = ("cooperrider-dytsi", "cooperrider-dytsi-roll-locked")


def test_one_wheelset_vehicle_is_the_wheelset():
    p = get_preset("garg-base")
    v = wheelset_vehicle(p)
    assert v.state_names == ("y_1", "y_1_dot", "psi_1", "psi_1_dot")
    V = np.array([50.0, 150.0, 300.0])
    A1 = v.state_matrix(V, 0.05, 1000.0, 500.0)
    A2 = Wheelset(p).state_matrix(V, 0.05, 1000.0, 500.0)
    np.testing.assert_allclose(A1, A2, rtol=1e-15, atol=0)
    closed = linear_stability(p, 0.05, method="closed-form").critical_speed
    for method in ("eigenvalues", "routh-hurwitz"):
        r = vehicle_linear_stability(v, 0.05, method=method)
        assert r.critical_speed == pytest.approx(closed, rel=1e-9)
        assert r.kind == "hopf" and r.units["critical_speed"] == "ft/s"


def _held(vehicle):
    frame = vehicle.bodies[0]
    return dataclasses.replace(vehicle, bodies=(dataclasses.replace(frame, locked=("y", "psi", "phi")),))


def _wheelset_alone(P):
    """Each wheelset of a held bogie: primary suspension to ground, k_y = 2 k1, k_psi = 2 k2 s1^2."""
    return WheelsetParameters(m=P["m_w"], C=P["I_wz"], k_y=2 * P["k1"], k_psi=2 * P["k2"] * P["s1"] ** 2,
                              f_L=P["f22"], f_T=P["f11"], r0=P["r0"], l=P["l"], W=P["W"], units=SI)


@pytest.mark.parametrize("conicities", [(0.1, 0.1), (0.1, 0.15), (0.3, 0.05)])
def test_held_frame_splits_into_two_wheelsets(conicities):
    """Frame held: the bogie's critical speed is the lower of its two wheelsets' closed forms."""
    bogie = get_vehicle("cooperrider-dytsi")
    ws = _wheelset_alone(bogie.parameters)
    expected = min(linear_stability(ws, a, method="closed-form").critical_speed for a in conicities)
    held = _held(bogie)
    assert held.coordinates == ("y_1", "psi_1", "y_2", "psi_2")
    assert vehicle_linear_stability(held, conicities).critical_speed == pytest.approx(expected, rel=1e-9)
    if conicities[0] != conicities[1]:  # distinct roots: Routh-Hurwitz is well conditioned
        r = vehicle_linear_stability(held, conicities, method="routh-hurwitz")
        assert r.critical_speed == pytest.approx(expected, rel=1e-9)


@pytest.mark.parametrize("name", BOGIES)
@pytest.mark.parametrize("conicity", [0.05, 0.1, 0.25])
def test_eigenvalues_agree_with_routh_hurwitz(name, conicity):
    res = vehicle_linear_cross_check(get_vehicle(name), conicity, rtol=1e-9)
    eig, rh = res["eigenvalues"], res["routh-hurwitz"]
    assert math.isfinite(eig.critical_speed) and eig.kind == "hopf"
    assert rh.oscillation_frequency == pytest.approx(eig.oscillation_frequency, rel=1e-8)


def _rigid(f11=None):
    bogie = get_vehicle("cooperrider-dytsi-roll-locked")
    changes = dict(k1=1e12, k2=1e12, k4=0.0, D2=0.0, k6=0.0, D6=0.0)
    if f11 is not None:
        changes.update(f11=f11, f22=f11)
    return bogie.replace(**changes)


def _kinematic_eigenvalue(vehicle, V, conicity, expected):
    ev = np.linalg.eigvals(vehicle.state_matrix(V, conicity))
    return ev[np.argmin(np.abs(ev - 1j * expected))]


@pytest.mark.parametrize("equal_creep", [False, True])
def test_rigid_bogie_has_the_kinematic_mode(equal_creep):
    """k1, k2 -> inf, no secondary suspension: at low speed the oscillation tends to the
    kinematic frequency of the creep balance (classic l^2 / (l^2 + u2^2) for f11 = f22)."""
    bogie = _rigid(2.0e7 if equal_creep else None)
    P, alpha = bogie.parameters, 0.1
    share = P["f11"] * P["l"] ** 2 / (P["f11"] * P["l"] ** 2 + P["f22"] * P["u2"] ** 2)
    if equal_creep:
        assert share == pytest.approx(P["l"] ** 2 / (P["l"] ** 2 + P["u2"] ** 2), rel=1e-15)
    errors = []
    for V in (2.0, 0.5):
        w_k = V * math.sqrt(alpha / (P["r0"] * P["l"]) * share)
        assert bogie.kinematic_frequency(V, alpha)["rigid_bogie"] == pytest.approx(w_k, rel=1e-14)
        lam = _kinematic_eigenvalue(bogie, V, alpha, w_k)
        errors.append(abs(lam.imag / w_k - 1))
        assert abs(lam.real) < 1e-3 * w_k
    assert errors[-1] < 1e-3 and errors[-1] <= errors[0]


def test_plant_closes_to_the_state_matrix():
    """delta_r_half_i = alpha y_i, F_g_i = K_g y_i, M_N_i = K_a psi_i on every wheelset."""
    bogie = get_vehicle("cooperrider-dytsi")
    G = bogie.plant(40.0)
    assert G.ninputs == 8 and G.noutputs == 7 and G.nstates == 14
    assert G.input_labels[:4] == ["delta_r_half_1", "F_g_1", "M_N_1", "F_flange_1"]
    alpha, kg, ka = 0.12, 3e5, 2e4
    Kfb = np.zeros((G.ninputs, G.noutputs))
    names = bogie.coordinates
    for w, name in enumerate(("1", "2")):
        Kfb[4 * w, names.index(f"y_{name}")] = alpha
        Kfb[4 * w + 1, names.index(f"y_{name}")] = kg
        Kfb[4 * w + 2, names.index(f"psi_{name}")] = ka
    Acl = G.A + G.B @ Kfb @ G.C
    np.testing.assert_allclose(Acl, bogie.state_matrix(40.0, alpha, kg, ka), rtol=1e-13, atol=1e-9)


def test_each_wheelset_its_own_gains():
    bogie = get_vehicle("cooperrider-dytsi")
    A = bogie.state_matrix(30.0, [0.1, 0.2])
    B = bogie.state_matrix(30.0, 0.1)
    i = 2 * bogie.coordinates.index("psi_2") + 1
    j = 2 * bogie.coordinates.index("y_2")
    assert A[i, j] == pytest.approx(2 * B[i, j], rel=1e-15)
    assert bogie.state_matrix([10.0, 20.0], np.array([[0.1], [0.2]])).shape == (2, 14, 14)
    with pytest.raises(ValueError, match="one per wheelset"):
        bogie.state_matrix(30.0, [0.1, 0.2, 0.3])


def test_frame_roll_matters_and_mode_shape_is_normalised():
    full = vehicle_linear_stability(get_vehicle("cooperrider-dytsi"), 0.1)
    locked = vehicle_linear_stability(get_vehicle("cooperrider-dytsi-roll-locked"), 0.1)
    assert full.critical_speed < locked.critical_speed
    assert full.mode_shape["y_1"] == 1.0 and "phi_f" in full.mode_shape
    assert "phi_f" not in locked.mode_shape
    d = full.to_dict()
    assert d["units"]["critical_speed"] == "m/s" and d["order"] == 14
    assert "cooperrider-dytsi" in repr(full) and "m/s" in repr(full)


def test_replace_rebuilds_from_parameters():
    bogie = get_vehicle("cooperrider-dytsi")
    stiff = bogie.replace(k1=2 * bogie.parameters["k1"])
    assert stiff.suspension[0][0, 0] > bogie.suspension[0][0, 0]
    with pytest.raises(ValueError, match="no parameter 'k9'"):
        bogie.replace(k9=1.0)


def test_bad_parts_are_refused():
    ws = WheelsetPart("1", 1000.0, 600.0, 2e7, 2e7, 0.45, 0.75, 1e5)
    with pytest.raises(ValueError, match="not in the vehicle"):
        Vehicle("v", (), (ws,), (LateralSpring("2", None, 1e6),))
    with pytest.raises(ValueError, match="used twice"):
        Vehicle("v", (Body("1", 1.0, 1.0, 1.0),), (ws,), ())
    with pytest.raises(ValueError, match="at least one WheelsetPart"):
        Vehicle("v", (), (), ())
    with pytest.raises(ValueError, match="two different parts"):
        YawSpring("1", "1", 1e6)
    with pytest.raises(ValueError, match="mass"):
        WheelsetPart("1", -1.0, 600.0, 2e7, 2e7, 0.45, 0.75, 1e5)
    v = Vehicle("v", (), (ws,), (LateralSpring("1", None, 1e6, count=1),))
    with pytest.raises(ValueError, match="conicity"):
        vehicle_linear_stability(v, -0.1)
    with pytest.raises(ValueError, match="closed form"):
        vehicle_linear_stability(v, 0.1, method="closed-form")
    with pytest.raises(ValueError, match=r"one per wheelset \(1\); got \[0.1, 0.2\]"):
        vehicle_linear_stability(v, [0.1, 0.2])


def test_profile_linearised_one_wheelset_vehicle_is_the_wheelsets():
    """--profile on the one-wheelset vehicle: the wheelset's own profile-linearised route."""
    from dfhunt.wheelset import PolynomialProfile

    p = get_preset("garg-base")
    cone = PolynomialProfile.cone(0.05)
    ref = linear_stability(p, profile=cone, method="closed-form")
    for method in ("eigenvalues", "routh-hurwitz"):
        r = vehicle_linear_stability(wheelset_vehicle(p), profile=cone, method=method)
        assert r.model == "profile-linearised"
        assert r.critical_speed == pytest.approx(ref.critical_speed, rel=1e-9)
        assert r.lateral_stiffness[0] == pytest.approx(ref.lateral_stiffness, rel=1e-14)


def test_profile_on_a_bogie_uses_each_wheelsets_load():
    """A cone's K_g = 2 W alpha / l and K_a = W l alpha (profile_linearisation's doctest), per wheelset."""
    from dfhunt.wheelset import PolynomialProfile

    bogie = get_vehicle("cooperrider-dytsi")
    P = bogie.parameters
    r = vehicle_linear_stability(bogie, profile=PolynomialProfile.cone(0.1, length_unit="m"))
    assert r.lateral_stiffness == pytest.approx((2 * P["W"] * 0.1 / P["l"],) * 2, rel=1e-12)
    assert r.yaw_stiffness == pytest.approx((P["W"] * P["l"] * 0.1,) * 2, rel=1e-12)
    with pytest.raises(ValueError, match="convert it"):
        vehicle_linear_stability(bogie, profile=PolynomialProfile.cone(0.1))


def test_messages_name_the_parameter_and_the_flat_profile():
    from dfhunt.wheelset import PolynomialProfile

    bogie = get_vehicle("cooperrider-dytsi")
    with pytest.raises(ValueError, match=r"`m_w` must be finite and > 0 \(kg\)"):
        bogie.replace(m_w=-1.0)
    hollow = PolynomialProfile((0.0, -0.02), length_unit="m")
    with pytest.raises(ValueError, match="centred conicity -0.02 <= 0 on wheelset 1"):
        vehicle_linear_stability(bogie, profile=hollow)
    text = repr(bogie)
    assert len(text.splitlines()) <= 3 and "14 states" in text and "x = +1.074 m" in text
