"""Time domain and exact orbits with creep saturation, against an independent integration.

The reference right-hand side is written here from the model text of the issue (docs/creep.md),
with the Shen-Hedrick-Elkins law typed in by hand and the profile through its public maps;
orbits found by dfhunt's shooting are re-integrated with it by scipy's solve_ivp, and their
Floquet multipliers recomputed from finite differences of that integration.  The amplitudes
printed in the issue (exact orbits measured independently) are checked to their 4 digits.
"""

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from dfhunt.wheelset import get_preset, get_profile, periodic_orbit, periodic_orbits, simulate
from dfhunt.wheelset.time_domain import WheelsetEquations

P = get_preset("garg-base").replace(k_track=math.inf)
PROF = get_profile("garg-conical-new")


def she_eps(u):
    return 1 - u / 3 + u * u / 27 if u < 3 else 1 / u


def reference_rhs(mu):
    """The model text: m y'' + 2 f_L xi_y eps + k_y y + F_g(y) = 0, C psi'' + (k_psi - K_a) psi
    + 2 f_T l xi_x eps = 0, xi_y = y'/V - psi, xi_x = l psi'/V + (Delta_r/2)/r0, N = W/2."""
    p = P

    def f(t, x, V):
        y, yd, psi, psid = x
        yy = np.array([y])
        c = float(PROF.conicity_map(yy)[0])
        fg = float(PROF.gravitational_force(yy, p.W, p.l)[0])
        ka = float(PROF.yaw_gravitational_stiffness(yy, p.W, p.l)[0])
        xi_y = yd / V - psi
        xi_x = p.l * psid / V + c / p.r0
        u = math.hypot(p.f_T * xi_x, p.f_L * xi_y) / (mu * p.W / 2)
        eps = she_eps(u) if math.isfinite(mu) else 1.0
        return [yd, -(2 * p.f_L * xi_y * eps + p.k_y * y + fg) / p.m,
                psid, -((p.k_psi - ka) * psi + 2 * p.f_T * p.l * xi_x * eps) / p.C]

    return f


@pytest.mark.parametrize("mu", [0.05, 0.3, 3.0, math.inf])
def test_equations_against_the_model_text(mu):
    eq = WheelsetEquations(P, PROF, (), f"she:{mu}")
    ref = reference_rhs(mu)
    rng = np.random.default_rng(5)
    for x in rng.normal(size=(6, 4)) * [0.08, 1.5, 0.01, 0.5]:
        np.testing.assert_allclose(eq.rhs(0.0, x, 150.0), ref(0.0, x, 150.0), rtol=1e-12, atol=1e-12)


@pytest.mark.parametrize("creep", ["she:0.3", "polach:0.15"])
def test_jacobian_and_speed_derivative_against_differences(creep):
    eq = WheelsetEquations(P, PROF, (), creep)
    x = np.array([0.09, 0.8, 0.004, -0.3])
    h = 1e-7
    fd = np.array([(eq.rhs(0, x + h * e, 150.0) - eq.rhs(0, x - h * e, 150.0)) / (2 * h) for e in np.eye(4)]).T
    np.testing.assert_allclose(eq.jacobian(0, x, 150.0), fd, rtol=1e-6, atol=1e-6)
    dv = (eq.rhs(0, x, 150.0 + 1e-4) - eq.rhs(0, x, 150.0 - 1e-4)) / 2e-4
    np.testing.assert_allclose(eq.speed_derivative(0, x, 150.0), dv, rtol=1e-6, atol=1e-9)


def test_linear_law_and_infinite_friction_keep_todays_equations():
    x = np.array([0.1, 0.5, 0.002, 0.3])
    base = WheelsetEquations(P, PROF)
    for c in ("linear", ("she", math.inf)):
        eq = WheelsetEquations(P, PROF, (), c)
        assert np.array_equal(eq.rhs(0, x, 150.0), base.rhs(0, x, 150.0))
        assert np.array_equal(eq.jacobian(0, x, 150.0), base.jacobian(0, x, 150.0))


def test_simulation_with_saturation_matches_the_independent_integration_and_records_it():
    x0 = [0.05, 0.0, 0.0, 0.0]
    s = simulate(P, PROF, 150.0, dict(zip(("y", "y_dot", "psi", "psi_dot"), x0)), 1.5, creep="she:0.3")
    ref = solve_ivp(reference_rhs(0.3), (0, 1.5), x0, args=(150.0,), method="DOP853", rtol=1e-11,
                    atol=1e-13, dense_output=True)
    np.testing.assert_allclose(s.y, ref.sol(s.t)[0], atol=1e-8)
    assert s.to_dict()["creep"]["law"] == "she" and s.to_dict()["creep"]["mu"] == 0.3


def _monodromy_by_differences(f, x0, T, V, h=1e-6):
    cols = []
    for e in np.eye(4):
        step = h * max(1.0, abs(x0 @ e))
        end = [solve_ivp(f, (0, T), x0 + sgn * step * e, args=(V,), method="DOP853", rtol=1e-12,
                         atol=1e-14).y[:, -1] for sgn in (1, -1)]
        cols.append((end[0] - end[1]) / (2 * step))
    return np.array(cols).T


@pytest.mark.slow
def test_exact_orbit_at_mu_half_against_the_independent_integration_and_the_issue():
    orb = periodic_orbit(P, PROF, 150.0, creep="she:0.5", guess=(0.1353, 24.0))
    f = reference_rhs(0.5)
    sol = solve_ivp(f, (0, orb.period), orb.initial_state, args=(150.0,), method="DOP853", rtol=1e-12,
                    atol=1e-14)
    assert np.max(np.abs(sol.y[:, -1] - orb.initial_state) / [0.1, 2.0, 0.02, 0.5]) < 1e-8
    M = _monodromy_by_differences(f, orb.initial_state, orb.period, 150.0)
    mods = np.sort(np.abs(np.linalg.eigvals(M)))[::-1]
    assert mods[0] == pytest.approx(orb.max_nontrivial_modulus, rel=1e-4)
    assert not orb.stable
    assert round(orb.amplitude, 4) == 0.1353                     # the issue's exact orbit
    assert orb.summary()["creep"] == {"law": "she", "mu": 0.5, "mu_defaulted": False, "parameters": {},
                                      "note": "creep law she, mu = 0.5"}


@pytest.mark.slow
def test_unstable_cycle_moves_out_and_softens_as_friction_drops():
    # the issue: 0.1228 ft (linear creep), 0.1233 ft at mu = 3, 0.1353 ft at mu = 0.5, and the
    # largest Floquet multiplier falls to about 2.6 by mu = 0.48
    got = {}
    for c in ("linear", "she:3", "she:0.48"):
        r = periodic_orbits(P, PROF, 150.0, creep=c, conicity_df="sidf")
        got[c] = r.orbits[0]
    assert round(got["linear"].amplitude, 4) == 0.1228
    assert round(got["she:3"].amplitude, 4) == 0.1233
    assert got["linear"].max_nontrivial_modulus > 7.0
    assert got["she:0.48"].max_nontrivial_modulus == pytest.approx(2.6, abs=0.1)
