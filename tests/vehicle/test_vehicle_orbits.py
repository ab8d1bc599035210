"""The nonlinear equations, time domain and exact orbits of a vehicle, against independent routes.

* the one-wheelset vehicle's equations are the wheelset's (``WheelsetEquations``), and so are its
  orbits (``periodic_orbit``: amplitude, period, Floquet multipliers);
* the Jacobian of the equations at the centre is the quasi-linear state matrix assembled by
  ``Vehicle.state_matrix`` (two independent assemblies of the same terms), and anywhere it is
  the central difference of the right-hand side (linear and saturated creep);
* a bogie whose frame is held still is two wheelsets with their primary suspension to ground:
  each moves on the single wheelset's orbit;
* the branch from the Hopf point of the one-wheelset vehicle has the wheelset's exact fold
  (docs/ground_truth.md: 185.1429 ft/s at Y = 0.0710 ft, from ``fold_orbit``, where two Floquet
  multipliers are 1).
"""

import math

import numpy as np
import pytest

from dfhunt.wheelset.flange import flange_contact
from dfhunt.vehicle import (Body, VehicleEquations, cooperrider_bogie, get_vehicle, rigid_track_vehicle,
                            vehicle_exact_speeds, vehicle_orbit_branch, vehicle_periodic_orbit,
                            vehicle_simulate, wheelset_vehicle)
from dfhunt.wheelset import (PolynomialProfile, WheelsetParameters, get_preset, get_profile,
                             hunting_limit_cycles, periodic_orbit)
from dfhunt.wheelset.time_domain import WheelsetEquations
from dfhunt.units import SI

BOGIE_PROFILE = PolynomialProfile((0.0, 0.1, 0.0, 2000.0), (-0.012, 0.012), "m", "rising conicity")


def _garg():
    return get_preset("garg-base"), get_profile("garg-conical-new")


@pytest.mark.parametrize("creep", [None, "she:0.3"])
def test_one_wheelset_vehicle_has_the_wheelsets_equations(creep):
    p, prof = _garg()
    flange = flange_contact(0.03, 1e6)
    ws = WheelsetEquations(p, prof, (flange,), creep)
    veh = VehicleEquations(wheelset_vehicle(p), prof, (flange,), creep)
    rng = np.random.default_rng(3)
    for _ in range(5):
        x = rng.normal(size=4) * np.array([0.05, 0.5, 0.003, 0.05])
        np.testing.assert_allclose(veh.rhs(0, x, 150.0), ws.rhs(0, x, 150.0), rtol=1e-13, atol=1e-12)
        np.testing.assert_allclose(veh.jacobian(0, x, 150.0), ws.jacobian(0, x, 150.0), rtol=1e-12,
                                   atol=1e-9)
        np.testing.assert_allclose(veh.speed_derivative(0, x, 150.0), ws.speed_derivative(0, x, 150.0),
                                   rtol=1e-12, atol=1e-12)


@pytest.mark.parametrize("name", ["cooperrider-dytsi", "cooperrider-dytsi-roll-locked"])
def test_jacobian_at_the_centre_is_the_assembled_state_matrix(name):
    v = get_vehicle(name)
    eq = VehicleEquations(v, BOGIE_PROFILE)
    w = v.wheelsets[0]
    kg = float(BOGIE_PROFILE.gravitational_stiffness_df(0.0, w.load, w.l))
    ka = float(BOGIE_PROFILE.yaw_gravitational_stiffness_df(0.0, w.load, w.l))
    for V in (10.0, 57.7, 120.0):
        A = v.state_matrix(V, 0.1, kg, ka)
        J = eq.jacobian(0.0, np.zeros(v.order), V)
        np.testing.assert_allclose(J, A, rtol=1e-12, atol=1e-9 * np.abs(A).max())


@pytest.mark.parametrize("creep", [None, "she:0.3"])
def test_bogie_jacobian_is_the_central_difference_of_the_equations(creep):
    v = get_vehicle("cooperrider-dytsi")
    eq = VehicleEquations(v, BOGIE_PROFILE, (flange_contact(0.0091, 1.4656e7),), creep)
    rng = np.random.default_rng(7)
    scale = np.tile([0.005, 0.1], v.order // 2) * 0.5
    V = 50.0
    for _ in range(3):
        x = rng.normal(size=v.order) * scale
        J = eq.jacobian(0, x, V)
        fd = np.empty_like(J)
        for k in range(v.order):
            h = 1e-7 * scale[k]
            e = np.zeros(v.order)
            e[k] = h
            fd[:, k] = (eq.rhs(0, x + e, V) - eq.rhs(0, x - e, V)) / (2 * h)
        np.testing.assert_allclose(J, fd, rtol=1e-5, atol=1e-6 * np.abs(J).max())
        dV = 1e-6 * V
        fdV = (eq.rhs(0, x, V + dV) - eq.rhs(0, x, V - dV)) / (2 * dV)
        np.testing.assert_allclose(eq.speed_derivative(0, x, V), fdV, rtol=1e-5,
                                   atol=1e-7 * np.abs(fdV).max())


def test_one_wheelset_vehicle_has_the_wheelsets_orbit():
    p, prof = _garg()
    ref = periodic_orbit(p, prof, 150.0, conicity_df="sidf")
    o = vehicle_periodic_orbit(wheelset_vehicle(p), prof, 150.0, guess=0.12)
    assert o.amplitude == pytest.approx(ref.amplitude, rel=1e-8)
    assert o.period == pytest.approx(ref.period, rel=1e-8)
    assert o.stable == ref.stable is False
    assert o.max_multiplier == pytest.approx(np.max(np.abs(ref.floquet_multipliers[1:])), rel=1e-5)
    assert o.trivial_multiplier_error < 1e-7
    assert "y_1=0.1228" in repr(o) and "ft/s" in repr(o)


def _held_frame_bogie():
    """The Cooperrider bogie with its frame held (all three coordinates locked)."""
    v = cooperrider_bogie()
    held = Body("f", 2918.9, 6780.0, 6780.0, locked=("y", "psi", "phi"))
    return type(v)(v.name + "-held", (held,), v.wheelsets, v.elements, units=SI)


def test_bogie_with_frame_held_is_two_single_wheelsets():
    v = _held_frame_bogie()
    Ks, Cs = v.suspension
    assert v.coordinates == ("y_1", "psi_1", "y_2", "psi_2")
    # the wheelsets are uncoupled: each has its primary suspension to ground
    assert np.all(Ks[:2, 2:] == 0) and np.all(Cs == 0) and Ks[0, 1] == 0
    w = v.wheelsets[0]
    params = WheelsetParameters(m=w.mass, C=w.yaw_inertia, k_y=Ks[0, 0], k_psi=Ks[1, 1], f_L=w.f22,
                                f_T=w.f11, r0=w.r0, l=w.l, W=w.load, units=SI, name="primary")
    prof = BOGIE_PROFILE
    cycle = hunting_limit_cycles(params, prof, 100.0).cycles[0]
    ref = periodic_orbit(params, prof, 100.0, guess=cycle)
    x = np.concatenate([ref.initial_state, ref.initial_state])  # both wheelsets on the orbit
    from dfhunt.engine.periodic import shoot_periodic_orbit

    eq = VehicleEquations(v, prof)
    o = shoot_periodic_orbit(eq.rhs, x, ref.period, args=(100.0,), jac=eq.jacobian)
    assert o.converged
    np.testing.assert_allclose(o.initial_state, x, rtol=1e-7, atol=1e-10)
    assert o.period == pytest.approx(ref.period, rel=1e-9)


def test_one_wheelset_vehicle_branch_has_the_wheelsets_exact_fold():
    p, prof = _garg()
    e = vehicle_exact_speeds(wheelset_vehicle(p), prof, max_points=9)
    # docs/ground_truth.md: fold_orbit 185.1429 ft/s, Y = 0.0710 ft; supercritical Hopf point
    assert e.fold_at == "fold"
    assert e.fold_speed == pytest.approx(185.1429, abs=6e-5)
    assert e.fold_amplitude == pytest.approx(0.0710, abs=6e-5)
    assert e.hopf_kind == "supercritical"
    assert not e.complete and e.lowest_speed_at == "hopf"  # on the part followed


def test_simulation_of_the_one_wheelset_vehicle_is_the_wheelsets():
    from dfhunt.wheelset import simulate

    p, prof = _garg()
    ref = simulate(p, prof, 150.0, {"y": 0.02}, 1.0, samples=201)
    s = vehicle_simulate(wheelset_vehicle(p), prof, 150.0, {"y_1": 0.02}, 1.0, samples=201)
    np.testing.assert_allclose(s.states["y_1"], ref.y, rtol=1e-8, atol=1e-11)
    assert s.termination == ref.termination == "completed"
    out = vehicle_simulate(wheelset_vehicle(p), prof, 150.0, {"y_1": 0.16}, 5.0)
    assert out.termination == "left-profile"


def test_rigid_track_vehicle_sets_every_track_stiffness_infinite():
    p = get_preset("garg-base")
    v = wheelset_vehicle(p)
    assert math.isfinite(v.wheelsets[0].k_track)
    assert all(math.isinf(w.k_track) for w in rigid_track_vehicle(v).wheelsets)


def test_bad_input_is_refused_by_name():
    v = get_vehicle("cooperrider-dytsi")
    with pytest.raises(ValueError, match="one per wheelset"):
        VehicleEquations(v, [BOGIE_PROFILE] * 3)
    with pytest.raises(ValueError, match="to_length_unit"):
        VehicleEquations(v, get_profile("garg-conical-new"))
    with pytest.raises(ValueError, match="unknown key 'y_3'"):
        vehicle_simulate(v, BOGIE_PROFILE, 50.0, {"y_3": 0.001}, 1.0)
    with pytest.raises(ValueError, match="guess"):
        vehicle_periodic_orbit(v, BOGIE_PROFILE, 50.0, guess=-1.0)
