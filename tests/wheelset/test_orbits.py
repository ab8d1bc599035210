"""Exact periodic orbits of the wheelset: independent checks.

* Liouville: the trace of the Jacobian is the constant ``-2 f_L/(V m) - 2 f_T l^2/(V C)``,
  so ``det M = exp(T trace)`` — a check of the whole monodromy matrix;
* the trivial multiplier is 1;
* an independent implicit integrator (Radau) started on the orbit returns to it;
* transients started inside / outside an unstable orbit go opposite ways;
* on a cone the monodromy at the linear critical speed has a double multiplier 1
  (a neutral family, no isolated orbit) and no orbit exists elsewhere;
* near the Hopf point the amplitude tends to 0 as ``V -> V_H`` (from linear_stability)
  like ``sqrt(V - V_H)`` and the frequency tends to the linear oscillation frequency.

The continuation in speed and the fold are tested in ``test_speed_branch.py``, the
describing-function accuracy table in ``test_df_accuracy.py``.
"""

import math

import numpy as np
import pytest

from dfhunt.engine.periodic import monodromy_matrix
from dfhunt.wheelset import (
    PolynomialProfile,
    Wheelset,
    critical_speed_curve,
    get_preset,
    get_profile,
    linear_stability,
)
from dfhunt.wheelset.hunting import hunting_limit_cycles
from dfhunt.wheelset.orbits import periodic_orbit, periodic_orbits
from dfhunt.wheelset.time_domain import WheelsetEquations, simulate

BASE = get_preset("garg-base")
P = BASE.replace(k_track=math.inf)
PROF = get_profile("garg-conical-new")


@pytest.fixture(scope="module")
def unstable150():
    return periodic_orbit(P, PROF, 150.0, conicity_df="sidf")


@pytest.fixture(scope="module")
def orbits183():
    return periodic_orbits(P, PROF, 183.5, conicity_df="both")


def liouville_det(params, V, T):
    trace = -2 * params.f_L / (V * params.m) - 2 * params.f_T * params.l**2 / (V * params.C)
    return math.exp(trace * T)


def test_monodromy_obeys_liouville_and_has_the_trivial_multiplier(unstable150, orbits183):
    for o in [unstable150, *orbits183]:
        det = np.prod(o.floquet_multipliers).real
        assert det == pytest.approx(liouville_det(P, o.speed, o.period), rel=1e-6)
        assert o.trivial_multiplier_error < 1e-8
        assert o.initial_state[1] == pytest.approx(0.0, abs=1e-12)  # phase condition y_dot(0) = 0


def test_two_orbits_at_183_5_one_stable_inside_one_unstable_outside(orbits183):
    assert len(orbits183) == 2
    small, large = orbits183.orbits
    assert small.stable and not large.stable
    assert small.amplitude < large.amplitude < PROF.max_amplitude


def test_an_independent_integrator_started_on_the_orbit_stays_on_it(unstable150):
    o = unstable150
    sim = simulate(P, PROF, o.speed, o.initial_state, o.period, method="Radau", rtol=1e-11,
                   atol=1e-13, t_eval=o.t)
    scale = np.abs(np.vstack([o.y, o.y_dot, o.psi, o.psi_dot])).max(axis=1)
    got = np.vstack([sim.y, sim.y_dot, sim.psi, sim.psi_dot])
    ref = np.vstack([o.y, o.y_dot, o.psi, o.psi_dot])
    assert np.all(np.abs(got - ref).max(axis=1) < 1e-7 * scale)
    assert np.abs(got[:, -1] - o.initial_state).max(axis=0) < 1e-7 * scale.max()
    assert np.max(np.abs(sim.y)) == pytest.approx(o.amplitude, rel=1e-6)


def test_transients_inside_and_outside_an_unstable_orbit_go_opposite_ways(unstable150):
    o = unstable150
    inside = simulate(P, PROF, o.speed, 0.97 * o.initial_state, 3.0)
    outside = simulate(P, PROF, o.speed, 1.03 * o.initial_state, 3.0)
    assert inside.amplitude_trend == "decaying" and inside.final_amplitude < 0.9 * o.amplitude
    assert outside.termination == "left-profile"


def test_amplitude_converged_to_1e8_when_tolerances_are_halved(orbits183):
    for o in orbits183:
        fine = periodic_orbit(P, PROF, o.speed, guess=o, rtol=o.orbit.rtol / 2, atol=o.orbit.atol / 2)
        assert fine.amplitude == pytest.approx(o.amplitude, rel=1e-8)
        assert fine.frequency == pytest.approx(o.frequency, rel=1e-9)


def test_cone_has_a_neutral_family_at_the_critical_speed_and_no_orbit_elsewhere():
    alpha = 0.05
    cone = PolynomialProfile.cone(alpha, max_amplitude=0.2)
    lin = linear_stability(P, alpha, lateral_stiffness=2 * P.W * alpha / P.l,
                           yaw_stiffness=P.W * P.l * alpha)
    eq = WheelsetEquations(P, cone)
    V, w = lin.critical_speed, lin.oscillation_frequency
    T = 2 * math.pi / w
    _, M = monodromy_matrix(eq.rhs, [0.01, 0, 0, 0], T, args=(V,), jac=eq.jacobian)
    mu = np.sort_complex(np.linalg.eigvals(M))
    lam = np.linalg.eigvals(Wheelset(P).state_matrix(V, alpha, 2 * P.W * alpha / P.l, P.W * P.l * alpha))
    fast = np.sort_complex(np.exp(lam[np.abs(lam.real) > 1.0] * T))
    assert np.sum(np.abs(mu - 1.0) < 1e-7) == 2  # the amplitude is free: not isolated
    assert np.allclose(np.sort_complex(mu[np.abs(mu - 1.0) > 1e-3]), fast, atol=1e-9)
    for speed in (0.97 * V, 1.03 * V):
        with pytest.raises(ValueError, match="no periodic orbit"):
            periodic_orbit(P, cone, speed, guess=(0.01, w), max_iterations=12)


def test_near_the_hopf_point_amplitude_and_frequency_tend_to_the_linear_values():
    a1, a3 = 0.05, -3.0  # weakly nonlinear: effective conicity falls with amplitude
    prof = PolynomialProfile((0.0, a1, 0.0, a3), (-0.05, 0.05), "ft", "weak")
    lin = linear_stability(P, a1, lateral_stiffness=2 * P.W * a1 / P.l, yaw_stiffness=P.W * P.l * a1)
    V_H, w_H = lin.critical_speed, lin.oscillation_frequency
    Ys = np.array([0.004, 0.008])
    speeds = critical_speed_curve(P, prof, Ys, conicity_df="sidf").V_cr
    orbs = [periodic_orbit(P, prof, V, conicity_df="sidf") for V in speeds]
    Y = np.array([o.amplitude for o in orbs])
    w = np.array([o.frequency for o in orbs])
    # V - V_H ~ c Y^2: the offsets scale with the squared amplitude ...
    ratio = (speeds[1] - V_H) / (speeds[0] - V_H)
    assert ratio == pytest.approx((Y[1] / Y[0]) ** 2, rel=0.02)
    # ... and extrapolating to Y = 0 recovers the linear Hopf speed and frequency
    V0 = (speeds[0] * Y[1] ** 2 - speeds[1] * Y[0] ** 2) / (Y[1] ** 2 - Y[0] ** 2)
    w0 = (w[0] * Y[1] ** 2 - w[1] * Y[0] ** 2) / (Y[1] ** 2 - Y[0] ** 2)
    assert abs(V0 - V_H) < 0.02 * abs(speeds[0] - V_H)
    assert abs(w0 - w_H) < 0.05 * abs(w[0] - w_H)  # the frequency offset is only ~1e-6 relative
    assert all(o.stable for o in orbs)  # a3 < 0: supercritical


def test_orbit_outputs_and_errors(unstable150, tmp_path):
    o = unstable150
    d = o.summary()
    assert d["floquet_multipliers"][0].keys() == {"real", "imag"}
    assert d["stable"] is False
    assert o.to_csv(tmp_path / "o.csv").startswith("# units: t=s")
    h = o.plot()
    import matplotlib.pyplot as plt

    plt.close(h.figure)
    with pytest.raises(ValueError, match="predicts 2 limit cycles"):
        periodic_orbit(P, PROF, 183.5)
    with pytest.raises(ValueError, match="predicts 0 limit cycles"):
        periodic_orbit(P, PROF, 190.0)
    with pytest.raises(ValueError, match="`guess` must be"):
        periodic_orbit(P, PROF, 150.0, guess="big")
    with pytest.raises(ValueError, match="conicity_df"):
        periodic_orbit(P, PROF, 150.0, conicity_df="kb")
    with pytest.raises(TypeError, match="bogus"):
        periodic_orbit(P, PROF, 150.0, bogus=1)
    assert periodic_orbit(BASE, PROF, 150.0, conicity_df="sidf").params.k_track == math.inf


def test_orbit_with_a_flange_deadband_spring():
    from dfhunt.nonlinearities import deadband_spring

    flange = deadband_spring(0.1, 2e5)  # clearance 0.1 ft, 2e5 lbf/ft
    (cycle,) = hunting_limit_cycles(P, PROF, 150.0, conicity_df="sidf", lateral_blocks=(flange,)).cycles
    # the kinks slow the step control down: looser tolerances keep the test fast
    o = periodic_orbit(P, PROF, 150.0, guess=cycle, lateral_blocks=(flange,), rtol=1e-9, atol=1e-11)
    assert o.amplitude > 0.1  # the orbit reaches the flange ...
    free = periodic_orbit(P, PROF, 150.0, guess=(0.1228, 22.18))
    assert o.amplitude > free.amplitude  # ... which pushes the unstable cycle outwards
    # a lateral force depending on y only leaves the Jacobian's trace, hence det M, unchanged
    det = np.prod(o.floquet_multipliers).real
    assert det == pytest.approx(liouville_det(P, o.speed, o.period), rel=1e-5)
    assert o.trivial_multiplier_error < 1e-6  # the kink costs accuracy


def test_the_orbit_does_not_depend_on_the_unit_system(unstable150):
    """The same physical wheelset in SI: amplitude scales by 0.3048, frequency and multipliers stay."""
    si = periodic_orbit(P.to_si(), PROF.to_length_unit("m"), 150.0 * 0.3048)
    assert si.amplitude == pytest.approx(unstable150.amplitude * 0.3048, rel=1e-10)
    assert si.frequency == pytest.approx(unstable150.frequency, rel=1e-10)
    assert np.allclose(np.abs(si.floquet_multipliers[:2]), np.abs(unstable150.floquet_multipliers[:2]),
                       rtol=1e-7)
    assert si.units["amplitude"] == "m"


def test_results_are_json_safe_and_plot(unstable150, orbits183):
    import json

    import matplotlib.pyplot as plt

    json.dumps(unstable150.to_dict(), allow_nan=False)
    json.dumps(orbits183.to_dict(), allow_nan=False)
    h = orbits183.plot()
    assert h.axes.shape == (1, 1) and len(h.lines[0, 0]) == 2  # one closed curve per orbit
    plt.close("all")


def test_a_guess_outside_an_unstable_cycle_is_moved_inwards(unstable150):
    (cycle,) = hunting_limit_cycles(P, PROF, 150.0, conicity_df="report").cycles
    assert cycle.amplitude > 1.1 * unstable150.amplitude  # 11 % outside: escapes within a period
    o = periodic_orbit(P, PROF, 150.0, guess=cycle)
    assert "moved inwards" in o.guess
    assert o.amplitude == pytest.approx(unstable150.amplitude, rel=1e-9)
