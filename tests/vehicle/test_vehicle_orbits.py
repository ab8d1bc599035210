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


# -- the fast route of the exact orbits: fused variational equations, kinks locked on their piece --
def _blocks_each():
    """Different blocks on the two wheelsets: the flange on both, a linear spring on wheelset 2."""
    from dfhunt.nonlinearities import polynomial

    fl = flange_contact(0.0091, 1.4656e7)
    return ((fl,), (fl, polynomial((0.0, 2.0e5))))


@pytest.mark.parametrize("creep", [None, "she:0.3"])
@pytest.mark.parametrize("blocks", ["flange", "each"])
def test_fused_variational_equations_are_rhs_jacobian_and_speed_derivative(creep, blocks):
    v = rigid_track_vehicle(get_vehicle("cooperrider-dytsi"))
    lateral = (flange_contact(0.0091, 1.4656e7),) if blocks == "flange" else _blocks_each()
    eq = VehicleEquations(v, BOGIE_PROFILE, lateral, creep)
    n, V = v.order, 45.0
    rng = np.random.default_rng(11)
    for _ in range(4):  # inside and beyond the flange clearance
        x = rng.normal(size=n) * np.tile([0.008, 0.1], n // 2)
        Phi, s = rng.normal(size=(n, n)), rng.normal(size=n)
        J = eq.jacobian(0, x, V)
        want = np.concatenate([eq.rhs(0, x, V), (J @ Phi).ravel(), J @ s + eq.speed_derivative(0, x, V)])
        got = eq.variational(0, np.concatenate([x, Phi.ravel(), s]), V)
        np.testing.assert_allclose(got, want, rtol=1e-12, atol=1e-12 * np.abs(want).max())
        np.testing.assert_allclose(eq.variational(0, np.concatenate([x, Phi.ravel()]), V), want[:n + n * n],
                                   rtol=1e-12, atol=1e-12 * np.abs(want).max())


def test_a_locked_flange_is_the_tangent_of_its_piece():
    v = rigid_track_vehicle(get_vehicle("cooperrider-dytsi"))
    c, k = 0.0091, 1.4656e7
    eq = VehicleEquations(v, BOGIE_PROFILE, (flange_contact(c, k),))
    kinks = eq.switches
    iy = eq.lateral_state_indices()
    x = np.zeros(v.order)
    x[iy] = [0.0095, -0.0085]  # wheelset 1 in contact, wheelset 2 not
    np.testing.assert_allclose(kinks(x), x[iy] ** 2 - c ** 2)
    free = eq.variational(0, np.concatenate([x, np.eye(v.order).ravel()]), 40.0)
    kinks.lock([-1.0, 1.0])  # wheelset 1 held on the free piece, wheelset 2 on the contact piece
    held = eq.variational(0, np.concatenate([x, np.eye(v.order).ravel()]), 40.0)
    kinks.lock(None)
    m = eq.vehicle.mass_vector[iy // 2]
    # the flange force k (y - c) is removed on wheelset 1, the contact line k (y + c) added on 2
    np.testing.assert_allclose((held - free)[iy + 1], [k * (0.0095 - c) / m[0], -k * (-0.0085 + c) / m[1]],
                               rtol=1e-9)
    Jh = held[v.order:].reshape(v.order, v.order) - free[v.order:].reshape(v.order, v.order)
    np.testing.assert_allclose(Jh[iy + 1, iy], [k / m[0], -k / m[1]], rtol=1e-6)


def test_one_wheelset_vehicle_in_flange_contact_has_the_wheelsets_orbit():
    # the vehicle's route restarts on the flange's kinks; the wheelset's steps across them
    p, prof = _garg()
    fl = flange_contact(0.11, 1e5)
    ref = periodic_orbit(p, prof, 150.0, conicity_df="sidf", lateral_blocks=(fl,))
    assert ref.amplitude > 0.11  # in contact
    o = vehicle_periodic_orbit(wheelset_vehicle(p), prof, 150.0, guess=ref.amplitude, lateral_blocks=(fl,))
    assert o.amplitude == pytest.approx(ref.amplitude, rel=1e-9)
    assert o.period == pytest.approx(ref.period, rel=1e-9)
    assert o.max_multiplier == pytest.approx(np.max(np.abs(ref.floquet_multipliers[1:])), rel=1e-6)
    assert o.trivial_multiplier_error < 1e-8


def test_branch_hopf_point_linearises_every_wheelsets_own_blocks():
    # wheelset 2 carries a linear spring: its K_g grows by the spring's slope, wheelset 1's does not
    from dfhunt.vehicle import vehicle_linear_stability

    v = rigid_track_vehicle(get_vehicle("cooperrider-dytsi"))
    blocks = _blocks_each()
    w = v.wheelsets[0]
    kg = float(BOGIE_PROFILE.gravitational_stiffness_df(0.0, w.load, w.l))
    ka = float(BOGIE_PROFILE.yaw_gravitational_stiffness_df(0.0, w.load, w.l))
    gains = (0.1, np.array([kg, kg + 2.0e5]), ka)

    def growth(V):  # the spectral abscissa of the state matrix assembled with those gains
        return np.max(np.linalg.eigvals(v.state_matrix(V, *gains)).real)

    from scipy.optimize import brentq

    expected = brentq(growth, 20.0, 150.0, xtol=1e-12)
    e = vehicle_exact_speeds(v, BOGIE_PROFILE, lateral_blocks=blocks, max_points=3)
    assert e.hopf_speed == pytest.approx(expected, rel=1e-9)
    lead = vehicle_linear_stability(v, profile=BOGIE_PROFILE, lateral_blocks=blocks[0]).critical_speed
    assert abs(lead / expected - 1) > 1e-3  # the leading wheelset's blocks for both would differ
    first = e.branch.orbits[0]  # a small orbit (2 % of the validity) starts at the Hopf point
    assert first.speed == pytest.approx(expected, rel=2e-3)
    assert first.trivial_multiplier_error < 1e-8


def test_a_branch_back_at_the_equilibrium_ends_at_the_second_hopf_point():
    # the flanged bogie's exact branch returns to small orbits near 101 m/s (docs/vehicles.md), where
    # the centred bogie's critical mode restabilises: the eigenvalues' second crossing, found here
    # from the state matrix assembled with the profile's centred gains
    from scipy.optimize import brentq

    from dfhunt.vehicle._orbits import _return_hopf

    v = rigid_track_vehicle(get_vehicle("cooperrider-dytsi"))
    w = v.wheelsets[0]
    gains = (0.1, float(BOGIE_PROFILE.gravitational_stiffness_df(0.0, w.load, w.l)),
             float(BOGIE_PROFILE.yaw_gravitational_stiffness_df(0.0, w.load, w.l)))
    second = brentq(lambda V: np.max(np.linalg.eigvals(v.state_matrix(V, *gains)).real), 90.0, 110.0,
                    xtol=1e-12)
    eq = VehicleEquations(v, BOGIE_PROFILE, (flange_contact(0.0091, 1.4656e7),))
    assert _return_hopf(v, eq, 100.926) == pytest.approx(second, rel=1e-10)
    assert math.isnan(_return_hopf(v, eq, 80.0))  # no crossing within 5 %


def test_fused_variational_equations_of_a_protocol_only_profile(protocol_only):
    v = rigid_track_vehicle(get_vehicle("cooperrider-dytsi"))
    eq = VehicleEquations(v, [protocol_only(BOGIE_PROFILE, 'protocol'), BOGIE_PROFILE], (flange_contact(0.0091, 1.4656e7),))
    assert len(eq._fast["groups"]) == 2  # the two wheelsets' maps evaluated apart
    n, V = v.order, 45.0
    x = np.random.default_rng(5).normal(size=n) * np.tile([0.008, 0.1], n // 2)
    Phi = np.random.default_rng(6).normal(size=(n, n))
    J = eq.jacobian(0, x, V)
    want = np.concatenate([eq.rhs(0, x, V), (J @ Phi).ravel()])
    got = eq.variational(0, np.concatenate([x, Phi.ravel()]), V)
    np.testing.assert_allclose(got, want, rtol=1e-12, atol=1e-12 * np.abs(want).max())


def test_only_blocks_with_one_symmetric_kink_and_an_analytic_slope_are_locked():
    """The kink lock evaluates a block beyond its breakpoint by the tangent of the locked piece;
    that is exact only with an analytic slope (differences straddle the kink: a tabulated dead
    zone locked inside read 24.46 instead of 48.92 m/s^2 in review) and one kink per side."""
    from dfhunt.engine.block import FunctionBlock
    from dfhunt.vehicle._equations import _single_symmetric_kink

    assert _single_symmetric_kink(flange_contact(0.0091, 1.4656e7)) == 0.0091
    clip = FunctionBlock(lambda x: np.clip(x, -1, 1), name="sat", breakpoints=[1.0])
    assert _single_symmetric_kink(clip) is None                       # slope by differences

    class _Sloped(FunctionBlock):
        def derivative(self, x):
            return np.where(np.abs(x) < 1.0, 1.0, 0.0)

    assert _single_symmetric_kink(_Sloped(lambda x: np.clip(x, -1, 1), name="s", breakpoints=[1.0])) == 1.0
    assert _single_symmetric_kink(_Sloped(lambda x: x, name="b", breakpoints=[0.5, 1.0])) is None  # two
    assert _single_symmetric_kink(_Sloped(lambda x: x, name="c", breakpoints=[0.0, 1.0])) == 1.0
