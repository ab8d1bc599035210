"""The vehicle's harmonic balance with saturated creep, and its branch through turning points in Y_1,
against independent numbers: the single wheelset's own saturated-creep balance (the engine's vector
harmonic balance, another code path), the linear-creep vehicle in the small-amplitude limit, the
quasi-linear eigenproblem at every row and the linear route's restabilisation speed."""

import numpy as np
import pytest

from dfhunt.nonlinearities import deadband_spring
from dfhunt.vehicle import VehicleHuntingModel, get_vehicle, vehicle_bifurcation_diagram, wheelset_vehicle
from dfhunt.wheelset import get_preset, get_profile
from dfhunt.wheelset.bifurcation import bifurcation_diagram
from dfhunt.wheelset.profile import PolynomialProfile

POLY = PolynomialProfile((0.0, 0.1, 0.0, 2000.0), (-0.012, 0.012), "m", "poly")
FLANGE = deadband_spring(0.0091, 1.4656e7, units={"input": "m", "output": "N"})


@pytest.mark.parametrize("creep", ["she:0.3", "polach:0.15"])
def test_one_wheelset_vehicle_gives_the_wheelset_saturated_balance(creep):
    """The one-wheelset vehicle with saturated creep is the wheelset's vector harmonic balance
    (:mod:`dfhunt.wheelset.creep._balance`, solved by the engine's homotopy and continuation, not by
    the vehicle's Newton).  Both solve the same equations to a relative residual ~1e-13 with the
    same quadrature of the creep law on the ellipse; measured 2e-14 (she) and 8e-14 (polach):
    1e-9 leaves the margin of the conditioning near folds.  Where the branch runs off to
    V -> inf (a balance end) the vehicle's continuation may stop one grid row earlier, and goes on
    in arclength where the wheelset's grid cannot."""
    p, prof = get_preset("garg-base"), get_profile("garg-conical-new")
    Y = np.linspace(0.0, prof.max_amplitude, 201)
    wd = bifurcation_diagram(p, prof, amplitudes=Y, creep=creep)
    vd = vehicle_bifurcation_diagram(wheelset_vehicle(p), prof, amplitudes=Y, creep=creep)
    assert wd.method == "harmonic-balance" and vd.model.creep.label == creep
    # the wheelset's rows are a prefix of the grid; the vehicle's are the same grid rows (then,
    # where the grid's continuation stops inside the validity, its arclength rows beyond)
    k = int(wd.valid.sum()) - 1
    assert np.all(wd.valid[:k + 1]) and np.all(vd.valid[:k]) and np.array_equal(vd.amplitude[:k], Y[:k])
    np.testing.assert_allclose(vd.speed[:k], wd.speed[:k], rtol=1e-9, atol=0)
    np.testing.assert_allclose(vd.frequency[:k], wd.frequency[:k], rtol=1e-9, atol=0)
    assert vd.hopf_kind == wd.hopf_kind
    assert vd.speeds.fold_at == wd.speeds.fold_at
    assert [f.kind for f in vd.folds] == [f.kind for f in wd.folds]
    for a, b in zip(vd.folds, wd.folds):
        assert a.speed == pytest.approx(b.speed, rel=1e-9)
        assert a.amplitude == pytest.approx(b.amplitude, rel=1e-6)  # a fold's amplitude is flat


@pytest.mark.parametrize("law, order", [("she", 1), ("polach", 2)])
def test_saturated_creep_tends_to_linear_creep_at_small_amplitude(law, order):
    """As Y_1 -> 0 the saturated bogie's V(Y_1) is the linear-creep bogie's (S'(0) = 1: the Hopf
    point does not move), and the difference vanishes at the order of the law's first nonlinear
    term: Shen-Hedrick-Elkins S(u) = u - u^2/3 + ... (order Y), Polach's odd law (order Y^2)."""
    bogie = get_vehicle("cooperrider-dytsi")
    Y = np.linspace(0.0, 1e-5, 11)
    lin = vehicle_bifurcation_diagram(bogie, POLY, amplitudes=Y)
    sat = vehicle_bifurcation_diagram(bogie, POLY, amplitudes=Y, creep=f"{law}:0.3")
    assert sat.hopf_speed == pytest.approx(lin.hopf_speed, rel=1e-12)
    rel = np.abs(sat.speed[1:] / lin.speed[1:] - 1.0)
    assert rel.max() < 1e-5
    c = rel / Y[1:] ** order  # the leading coefficient: constant to the next order's share
    np.testing.assert_allclose(c, c[-1], rtol=0.02)
    # a friction coefficient far above any creep force: linear creep on the whole branch
    big = vehicle_bifurcation_diagram(bogie, POLY, amplitudes=np.linspace(0.0, 0.012, 61),
                                      creep=f"{law}:1e6")
    ref = vehicle_bifurcation_diagram(bogie, POLY, amplitudes=np.linspace(0.0, 0.012, 61))
    np.testing.assert_allclose(big.speed, ref.speed, rtol=1e-8)


@pytest.fixture(scope="module")
def flanged():
    """The done-criterion case: the bogie on poly:0,0.1,0,2000 (12 mm) with the flange on both."""
    return vehicle_bifurcation_diagram(get_vehicle("cooperrider-dytsi"), POLY, lateral_blocks=(FLANGE,))


def test_branch_is_followed_through_its_turning_point_in_y1(flanged, rows_solve_the_eigenproblem):
    """Against the flange the leading wheelset's amplitude turns back (about 11.38 mm) while the
    speed keeps rising: the branch goes on past it and returns to zero amplitude; every row of
    it, before and after the turn, is a fixed point of the quasi-linear eigenproblem (an
    independent route: eigenvalues of A(V, Y) at each wheelset's own amplitude)."""
    d = flanged
    y = d.amplitude[d.valid]
    top = int(np.argmax(y))
    assert 0 < top < y.size - 1 and 0.0112 < y[top] < 0.0116
    assert y[-1] == 0.0 and np.all(np.diff(y[top:]) < 0)
    rows = np.flatnonzero(d.valid & (d.amplitude > 0))[::37]
    assert np.any(rows > np.flatnonzero(d.valid)[top])
    rows_solve_the_eigenproblem(d, rows)


def test_branch_end_is_the_restabilisation_of_the_linear_vehicle(flanged):
    """The branch returns to Y_1 = 0 where the critical mode of the profile-linearised bogie
    restabilises: the largest real part of its eigenvalues, bracketed in speed (eigenvalues only),
    changes sign back there.  That speed is the diagram's highest speed with a cycle ('hopf'); no
    'balance end' is reported, and the cycles rising to it are stable by the slope rule."""
    from scipy.optimize import brentq

    d = flanged
    m = VehicleHuntingModel(get_vehicle("cooperrider-dytsi"), POLY, (FLANGE,))

    def abscissa(V):
        return np.max(np.linalg.eigvals(m.state_matrix(V, 0.0)).real)

    assert abscissa(90.0) > 0 > abscissa(103.0)
    v_end = brentq(abscissa, 90.0, 103.0, xtol=1e-12)
    sp = d.speeds
    assert sp.fold_at == "hopf" and sp.fold_amplitude == 0.0
    assert sp.fold_speed == pytest.approx(v_end, rel=1e-9)
    assert np.isnan(sp.balance_end_speed)
    assert d.lowest_speed_at == "fold" and d.hopf_kind == "subcritical"
    # the slope rule along the branch: stable from the minimum fold on, up to the end
    after = d.valid & (np.arange(d.valid.size) > np.nanargmin(d.speed))
    assert after.sum() > 100 and np.all(d.stable[after][1:])
    cycles = d.cycles_at(80.0)
    assert len(cycles) >= 1 and all(0 < c["amplitude"] < 0.012 for c in cycles)


def test_folds_after_turning_points_are_extrema_of_the_speed():
    """With Polach creep the bogie's branch turns in Y_1 and has folds in speed on the arclength
    part; each refined fold (a root of dV/ds) is at least the speed of every row around it (a
    maximum) or at most (a minimum), and within the rows' spacing of them."""
    d = vehicle_bifurcation_diagram(get_vehicle("cooperrider-dytsi"), POLY, creep="polach:0.15")
    assert len(d.folds) >= 3 and any(f.kind == "maximum" for f in d.folds)
    V = d.speed[d.valid]
    for f in d.folds:
        near = np.argsort(np.abs(V - f.speed))[:3]
        if f.kind == "maximum":
            assert f.speed >= V[near].max() - 1e-9 * f.speed
        else:
            assert f.speed <= V[near].min() + 1e-9 * f.speed
        assert abs(f.speed - V[near[0]]) < 1e-3 * f.speed


def test_saturated_df_cycle_against_the_exact_orbit():
    """The saturated-creep bogie (she:0.3 on both wheelsets, no flange) at 50 m/s: the sidf
    describing-function cycle against the exact periodic orbit of the saturated nonlinear equations
    (VehicleEquations: each wheelset's creep forces saturated at its own creepages, shot with
    Floquet multipliers; no describing function).  The first-harmonic error on this unstable branch
    is the tolerance: within 1 % in Y_1 (measured -0.40 %) as for linear creep (notebook 10), the
    frequency within 0.2 % (measured 0.04 %), both unstable."""
    from dfhunt.vehicle import vehicle_periodic_orbit

    bogie = get_vehicle("cooperrider-dytsi")
    d = vehicle_bifurcation_diagram(bogie, POLY, creep="she:0.3", conicity_df="sidf",
                                    amplitudes=np.linspace(0.0, 0.012, 241))
    (cycle,) = d.cycles_at(50.0)
    orbit = vehicle_periodic_orbit(bogie, POLY, 50.0, guess=cycle["amplitude"], creep="she:0.3")
    assert cycle["amplitude"] == pytest.approx(orbit.amplitude, rel=0.01)
    assert cycle["frequency"] == pytest.approx(orbit.frequency, rel=0.002)
    assert cycle["stable"] is False and orbit.stable is False


def _growth_rate(model, V, Y1, w, ratio):
    """The perturbed balance at fixed speed by eigenvalues only: the growth rate ``Re lambda`` of the
    eigenvalue of A(V, Y) nearest ``j w``, the trailing wheelset's amplitude iterated to the fixed
    point ``Y_2 = Y_1 |v_y2 / v_y1|`` of its eigenvector."""
    st = model.vehicle.state_names
    i1, i2 = st.index("y_1"), st.index("y_2")
    for _ in range(300):
        ev, vec = np.linalg.eig(model.state_matrix(V, np.array([Y1, Y1 * ratio])))
        k = np.argmin(np.abs(ev - 1j * w))
        new = abs(vec[i2, k] / vec[i1, k])
        if abs(new - ratio) < 1e-14:
            break
        ratio = new
    return ev[k].real


def test_stability_does_not_change_at_the_turning_point(flanged):
    """Through the turning point in Y_1 the slope rule along the branch (dV/ds > 0) keeps the cycles
    stable while dV/dY_1 changes sign.  Checked against the growth rate itself on both sides of the
    turn: at a fixed speed a cycle is stable when a slightly larger amplitude decays, d sigma/dY_1
    < 0, with sigma the growth rate of the quasi-linear bogie's mode at each wheelset's own
    amplitude (eigenvalues and a fixed-point iteration: not the balance's Newton).  (Elsewhere the
    two first-harmonic criteria may differ -- between the flange clearance and the minimum fold the
    growth rate's slope says stable where the slope rule, and the exact orbits' Floquet
    multipliers of notebook 10, say unstable -- so only the turn is tested here.)"""
    d = flanged
    top = int(np.nanargmax(np.where(d.valid, d.amplitude, np.nan)))
    rows = [top - 12, top - 4, top + 2, top + 6]
    assert d.amplitude[top + 6] < d.amplitude[top + 2] < d.amplitude[top]   # after the turn Y_1 falls
    assert d.amplitude[top - 12] < d.amplitude[top - 4] < d.amplitude[top]  # before it Y_1 rises
    assert np.all(np.diff(d.speed[top - 12:top + 7]) > 0) and np.all(d.stable[rows])
    for k in rows:
        Y1, V, w = d.amplitude[k], d.speed[k], d.frequency[k]
        r = d.coordinate_amplitude("y_2")[k] / Y1
        assert abs(_growth_rate(d.model, V, Y1, w, r)) < 1e-9 * w  # the row is a cycle
        slope = _growth_rate(d.model, V, Y1 * 1.001, w, r) - _growth_rate(d.model, V, Y1 * 0.999, w, r)
        assert slope < 0, (k, Y1, V, slope)
