"""Shooting, monodromy, Floquet multipliers and continuation on systems with known orbits.

Expected values are exact formulas: the Hopf normal form r' = r (mu - r^2),
theta' = omega has the orbit r = sqrt(mu), period 2 pi/omega and non-trivial
multiplier exp(-2 mu T); the quintic normal form r' = r (mu + r^2 - r^4) has
orbits on mu = r^4 - r^2 with a fold at r^2 = 1/2 and multiplier
exp(T (2 r^2 - 4 r^4)); linear flows have monodromy expm(A T).
"""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.linalg import expm

from dfhunt.engine.periodic import (
    CONTINUATION_METHODS,
    continue_periodic_orbits,
    floquet_multipliers,
    monodromy_matrix,
    shoot_periodic_orbit,
    shoot_with_free_parameter,
)


def hopf(t, x, mu, w):
    r2 = x[0] ** 2 + x[1] ** 2
    return np.array([(mu - r2) * x[0] - w * x[1], w * x[0] + (mu - r2) * x[1]])


def hopf_jac(t, x, mu, w):
    r2 = x[0] ** 2 + x[1] ** 2
    return np.array([[mu - r2 - 2 * x[0] ** 2, -w - 2 * x[0] * x[1]],
                     [w - 2 * x[0] * x[1], mu - r2 - 2 * x[1] ** 2]])


def quintic(t, x, mu, w=1.5):
    r2 = x[0] ** 2 + x[1] ** 2
    g = mu + r2 - r2 * r2
    return np.array([g * x[0] - w * x[1], w * x[0] + g * x[1]])


@pytest.mark.parametrize("mu,w", [(0.25, 2.0), (1.0, 1.0), (0.04, 3.0)])
@pytest.mark.parametrize("analytic", [True, False])
@pytest.mark.parametrize("phase", ["extremum", "hyperplane"])
def test_hopf_normal_form_orbit_period_and_multipliers(mu, w, analytic, phase):
    r = math.sqrt(mu)
    orb = shoot_periodic_orbit(hopf, [1.1 * r, 0.05 * r], 2 * math.pi / w * 1.03, args=(mu, w),
                               jac=hopf_jac if analytic else None, phase_condition=phase)
    T = 2 * math.pi / w
    assert orb.converged
    assert orb.period == pytest.approx(T, rel=1e-10)
    assert orb.max_abs(0) == pytest.approx(r, rel=1e-9)
    assert np.allclose(np.hypot(*orb.states), r, rtol=1e-9)
    tol = 1e-9 if analytic else 1e-6
    assert orb.trivial_multiplier_error < tol
    assert abs(orb.floquet_multipliers[1] - math.exp(-2 * mu * T)) < tol
    assert orb.stable
    assert orb.floquet_exponents[1].real == pytest.approx(-2 * mu, rel=1e-5)
    if phase == "extremum":  # f_0(x0) = 0 puts t = 0 at an extremum of x_0
        assert abs(hopf(0, orb.initial_state, mu, w)[0]) < 1e-10


def test_hyperplane_phase_condition_converges_from_a_poor_guess():
    # 20 % off in radius, 5 % in period: the extremum condition (nonlinear off the orbit)
    # fails from here, the hyperplane through the guess does not
    for guess in ([1.2, 0.1], [1.3, 0.2], [0.8, 0.1], [1.1, 0.3]):
        orb = shoot_periodic_orbit(hopf, guess, 2 * math.pi * 1.05, args=(1.0, 1.0),
                                   phase_condition="hyperplane")
        assert orb.converged and orb.max_abs(0) == pytest.approx(1.0, rel=1e-9)
        assert orb.period == pytest.approx(2 * math.pi, rel=1e-10)
    with pytest.raises(ValueError, match="extremum, hyperplane"):
        shoot_periodic_orbit(hopf, [1.5, 0.3], 6.0, args=(1.0, 1.0), phase_condition="poincare")


def test_unstable_orbit_of_the_quintic_normal_form():
    mu = -0.16  # orbits at r^2 = 0.2 (unstable) and 0.8 (stable)
    for r2, stable in ((0.2, False), (0.8, True)):
        orb = shoot_periodic_orbit(quintic, [math.sqrt(r2) * 1.03, 0.0], 4.0, args=(mu,))
        T = 2 * math.pi / 1.5
        assert orb.max_abs(0) == pytest.approx(math.sqrt(r2), rel=1e-9)
        assert orb.period == pytest.approx(T, rel=1e-10)
        expected = math.exp(T * (2 * r2 - 4 * r2 * r2))
        assert abs(orb.floquet_multipliers[1] - expected) < 1e-6 * max(1.0, expected)
        assert orb.stable is stable


def test_decoupled_stable_direction_gives_its_multiplier():
    lam = 0.7

    def f(t, x):
        return np.concatenate([hopf(t, x[:2], 0.5, 2.0), [-lam * x[2]]])

    orb = shoot_periodic_orbit(f, [0.8, 0.0, 0.05], 3.0)
    T = math.pi
    mults = sorted(abs(m) for m in orb.nontrivial_multipliers)
    assert mults == pytest.approx(sorted([math.exp(-lam * T), math.exp(-1.0 * T)]), rel=1e-6)
    assert abs(orb.initial_state[2]) < 1e-10


def test_monodromy_of_a_linear_flow_is_the_matrix_exponential():
    A = np.array([[0.1, -2.0, 0.0], [2.0, -0.3, 0.5], [0.0, 0.4, -1.0]])
    xT, M = monodromy_matrix(lambda t, x: A @ x, [1.0, -0.5, 0.2], 1.7, jac=lambda t, x: A)
    E = expm(1.7 * A)
    assert np.allclose(M, E, rtol=1e-9, atol=1e-11)
    assert np.allclose(xT, E @ np.array([1.0, -0.5, 0.2]), rtol=1e-9, atol=1e-11)


@settings(max_examples=10, deadline=None)
@given(st.lists(st.floats(-1.0, 1.0), min_size=4, max_size=4), st.floats(0.1, 2.0))
def test_monodromy_matches_expm_for_random_2x2(entries, T):
    A = np.array(entries).reshape(2, 2)
    _, M = monodromy_matrix(lambda t, x: A @ x, [1.0, 0.0], T)  # finite-difference Jacobian
    assert np.allclose(M, expm(T * A), rtol=1e-6, atol=1e-7)


def test_floquet_multipliers_order_trivial_first():
    mu = floquet_multipliers(np.diag([0.3, -1.5, 0.999999, 0.9]))
    assert mu[0] == pytest.approx(0.999999)
    assert [abs(m) for m in mu[1:]] == pytest.approx([1.5, 0.9, 0.3])


def test_pseudo_arclength_passes_the_fold_of_the_quintic_normal_form():
    mu0 = -0.16
    orb = shoot_periodic_orbit(quintic, [math.sqrt(0.8), 0.0], 4.2, args=(mu0,))
    br = continue_periodic_orbits(quintic, orb, mu0, step=0.05, method="pseudo-arclength",
                                  direction=[-1.0, 0.0, 0.0, 0.0], max_points=60,
                                  stop=lambda o: "small" if o.max_abs(0) ** 2 < 0.15 else None)
    r2 = np.array([o.max_abs(0) ** 2 for o in br.orbits])
    mu = br.parameters
    assert np.allclose(mu, r2 ** 2 - r2, atol=1e-8)  # every point is on the exact branch
    assert r2.max() >= 0.8 - 1e-9 and r2.min() < 0.2  # went round the fold r^2 = 1/2
    assert mu.min() == pytest.approx(-0.25, abs=5e-3)
    for o, s in zip(br.orbits, r2):
        if abs(s - 0.5) > 0.02:
            assert o.stable is bool(s > 0.5)


def test_natural_continuation_follows_the_hopf_branch_and_stops_at_a_fold():
    orb = shoot_periodic_orbit(hopf, [0.5, 0.0], math.pi, args=(0.25, 2.0))
    br = continue_periodic_orbits(lambda t, x, mu: hopf(t, x, mu, 2.0), orb, 0.25,
                                  stop_parameter=1.0, step=0.1, method="natural")
    assert br.parameters[-1] == pytest.approx(1.0)
    assert [o.max_abs(0) for o in br.orbits] == pytest.approx(np.sqrt(br.parameters), rel=1e-9)
    orb = shoot_periodic_orbit(quintic, [math.sqrt(0.8), 0.0], 4.2, args=(-0.16,))
    br = continue_periodic_orbits(quintic, orb, -0.16, stop_parameter=-0.3, step=0.02,
                                  method="natural")
    assert br.parameters.min() > -0.25
    assert "min_step" in br.stop_reason


def test_errors_name_the_problem():
    with pytest.raises(TypeError, match="bogus"):
        shoot_periodic_orbit(hopf, [0.5, 0], 3.0, args=(0.25, 2.0), bogus=1)
    with pytest.raises(ValueError, match="phase_index"):
        shoot_periodic_orbit(hopf, [0.5, 0], 3.0, args=(0.25, 2.0), phase_index=5)
    with pytest.raises(ValueError, match="period"):
        shoot_periodic_orbit(hopf, [0.5, 0], -3.0, args=(0.25, 2.0))
    orb = shoot_periodic_orbit(hopf, [0.5, 0.0], math.pi, args=(0.25, 2.0))
    f = lambda t, x, mu: hopf(t, x, mu, 2.0)  # noqa: E731
    with pytest.raises(ValueError, match="natural, pseudo-arclength"):
        continue_periodic_orbits(f, orb, 0.25, method="shooting-star")
    with pytest.raises(ValueError, match="scales"):
        continue_periodic_orbits(f, orb, 0.25, scales=[1.0, 2.0])
    assert set(CONTINUATION_METHODS) == {"natural", "pseudo-arclength"}


def test_collapse_onto_the_equilibrium_is_reported():
    # below the Hopf point (mu < 0) there is no orbit: Newton must not claim one
    orb = shoot_periodic_orbit(hopf, [0.3, 0.0], math.pi, args=(-0.2, 2.0), max_iterations=15)
    assert not orb.converged and orb.reason
    assert not orb.stable


@pytest.mark.parametrize("r2", [0.36, 0.5, 0.7])
def test_free_parameter_shooting_fixes_the_amplitude_even_at_the_fold(r2):
    # quintic normal form: the orbit of radius r exists at mu = r^4 - r^2 (fold at r^2 = 1/2)
    orb = shoot_periodic_orbit(quintic, [math.sqrt(0.8), 0.0], 4.2, args=(-0.16,))
    got = shoot_with_free_parameter(quintic, orb, -0.16, [1.0, 0.0, 0.0, 0.0], math.sqrt(r2))
    assert got.converged
    assert got.parameter == pytest.approx(r2 * r2 - r2, abs=1e-10)
    assert got.max_abs(0) == pytest.approx(math.sqrt(r2), rel=1e-10)
    expected = math.exp(got.period * (2 * r2 - 4 * r2 * r2))  # = 1 at the fold
    assert abs(got.floquet_multipliers[1] - expected) < 1e-6
    with pytest.raises(ValueError, match="constraint"):
        shoot_with_free_parameter(quintic, orb, -0.16, [0.0, 0.0, 0.0, 0.0], 0.5)


def test_orbit_to_dict_is_json_safe_with_units_and_the_exact_orbit():
    import json

    mu, w = 0.25, 2.0
    orb = shoot_periodic_orbit(hopf, [0.6, 0.0], 3.0, args=(mu, w), jac=hopf_jac)
    d = json.loads(json.dumps(orb.to_dict()))
    T = 2 * math.pi / w
    assert d["period"] == pytest.approx(T, rel=1e-10)
    assert d["frequency"] == pytest.approx(w, rel=1e-10)
    assert d["parameter"] is None and d["converged"] is True and d["stable"] is True
    m1 = d["floquet_multipliers"][1]
    assert abs(complex(m1["real"], m1["imag"]) - math.exp(-2 * mu * T)) < 1e-9
    assert d["max_nontrivial_modulus"] == pytest.approx(math.exp(-2 * mu * T), rel=1e-8)
    states = np.array(d["states"])
    assert states.shape == (2, len(d["time"])) and d["time"][-1] == pytest.approx(T, rel=1e-10)
    assert np.allclose(np.hypot(*states), math.sqrt(mu), rtol=1e-9)   # the orbit r = sqrt(mu)
    assert np.allclose(np.array(d["monodromy"]), orb.monodromy)
    assert set(d["units"]) == set(d) - {"units"}
    assert "time" in d["units"]["period"] and d["units"]["frequency"] == "rad/time"
    compact = orb.to_dict(trajectory=False)
    assert "states" not in compact and "time" not in compact and "states" not in compact["units"]


def test_branch_to_dict_and_reprs_are_short_and_say_what_they_hold():
    import json

    orb = shoot_periodic_orbit(hopf, [0.5, 0.0], math.pi, args=(0.25, 2.0))
    br = continue_periodic_orbits(lambda t, x, mu: hopf(t, x, mu, 2.0), orb, 0.25,
                                  stop_parameter=1.0, step=0.1, method="natural")
    d = json.loads(json.dumps(br.to_dict()))
    assert d["method"] == "natural" and d["stop_reason"] == br.stop_reason
    assert d["parameters"][-1] == pytest.approx(1.0) and len(d["orbits"]) == len(br)
    assert d["periods"] == pytest.approx([math.pi] * len(br), rel=1e-10)   # 2 pi / omega on the branch
    radii = [math.hypot(*o["initial_state"]) for o in d["orbits"]]
    assert radii == pytest.approx(np.sqrt(d["parameters"]), rel=1e-9)      # r = sqrt(mu)
    assert "states" not in d["orbits"][0] and set(d["units"]) == {"parameters", "periods"}
    r = repr(orb)
    assert r.startswith("PeriodicOrbit(period=3.14159") and "stable" in r and len(r) < 120
    rb = repr(br)
    assert rb.startswith("OrbitBranch(method='natural'") and f"{len(br)} orbits" in rb
    assert "parameter 0.25 .. 1" in rb and len(rb) < 200


@pytest.mark.parametrize("method", ["natural", "pseudo-arclength"])
def test_both_methods_share_the_driver_bookkeeping(method):
    # one progress call per new orbit, max_points and stop honoured, the same way for both
    orb = shoot_periodic_orbit(hopf, [0.5, 0.0], math.pi, args=(0.25, 2.0))
    f = lambda t, x, mu: hopf(t, x, mu, 2.0)  # noqa: E731
    calls = []
    br = continue_periodic_orbits(f, orb, 0.25, step=0.05, method=method, max_points=6,
                                  progress=lambda k, o: calls.append((k, o.parameter)))
    assert br.stop_reason == "reached max_points=6" and len(br) == 6
    assert calls == [(k + 1, o.parameter) for k, o in enumerate(br.orbits) if k > 0]
    assert np.all(np.diff(br.parameters) > 0)           # towards increasing mu by default
    br = continue_periodic_orbits(f, orb, 0.25, step=0.05, method=method,
                                  stop=lambda o: "far enough" if o.parameter > 0.4 else None)
    assert br.stop_reason == "far enough" and br.parameters[-2] <= 0.4 < br.parameters[-1]


# -- economies: fused variational equations, kinks, contraction stop, tangent from the orbit ----
def _deadband_oscillator(d, k):
    """``x'' + x + k dz(x) = 0`` with the dead zone ``dz`` of half-width ``d``: conservative, so
    every amplitude is a periodic orbit, its period in closed form (below)."""
    def f(t, x):
        return np.array([x[1], -x[0] - k * (x[0] - np.clip(x[0], -d, d))])

    def jac(t, x):
        return np.array([[0.0, 1.0], [-1.0 - (k if abs(x[0]) > d else 0.0), 0.0]])

    return f, jac


def _deadband_period(d, k, v0):
    """Inside ``|x| < d``: ``x = v0 sin t`` to ``x = d``; outside: a rotation of frequency
    ``sqrt(1 + k)`` about ``x_c = k d / (1 + k)`` to the turning point; four such quarters."""
    t1 = math.asin(d / v0)
    v1 = v0 * math.cos(t1)
    w2, xc = math.sqrt(1.0 + k), k * d / (1.0 + k)
    phi = math.atan2((d - xc) * w2, v1)
    return 4.0 * (t1 + (math.pi / 2 - phi) / w2)


class _Kinks:
    """``x^2 - d^2``, and (with ``locking``) the dead zone locked on its piece: ``lock`` the protocol
    of :func:`dfhunt.engine.periodic.flow.integrate_switching`."""

    def __init__(self, d, k, locking):
        self.d, self.k, self.locking, self.side = d, k, locking, None

    def __call__(self, x):
        return np.array([x[0] ** 2 - self.d ** 2])

    def lock(self, side):
        self.side = None if side is None or not self.locking else float(side[0])

    def field(self, t, x):  # the dead zone on its locked piece (its tangent beyond the kink)
        outside = abs(x[0]) > self.d if self.side in (None, 0.0) else self.side > 0
        k = self.k if outside else 0.0
        return np.array([x[1], -x[0] - k * (x[0] - math.copysign(self.d, x[0]))])


@pytest.mark.parametrize("locking", [False, True])
def test_integration_restarted_on_the_kinks_returns_after_the_exact_period(locking):
    from dfhunt.engine.periodic.flow import integrate_switching

    d, k, v0 = 0.6, 3.0, 1.0
    T = _deadband_period(d, k, v0)
    kinks = _Kinks(d, k, locking)
    sol = integrate_switching(kinks.field, np.array([0.0, v0]), T, kinks, method="DOP853",
                              rtol=1e-10, atol=1e-12, dense=True, lock=kinks.lock)
    assert sol.status == 0 and len(sol.switch_times) == 4  # |x| = d four times a period
    np.testing.assert_allclose(sol.y[:, -1], [0.0, v0], atol=1e-9)
    # the kinks are where the exact solution crosses |x| = d: x = v0 sin t inside
    assert sol.switch_times[0] == pytest.approx(math.asin(d / v0), abs=1e-9)
    np.testing.assert_allclose(sol.sol(sol.switch_times[0] / 2)[0], v0 * math.sin(sol.switch_times[0] / 2),
                               atol=1e-9)
    assert kinks.side is None  # unlocked at the end


@pytest.mark.parametrize("locking", [False, True])
def test_monodromy_across_kinks_has_the_conservative_multipliers(locking):
    from dfhunt.engine.periodic.flow import integrate_variational, make_jacobian

    d, k, v0 = 0.6, 3.0, 1.0
    f, jac = _deadband_oscillator(d, k)
    kinks = _Kinks(d, k, locking)
    T = _deadband_period(d, k, v0)
    xT, M, _, sol = integrate_variational(kinks.field, make_jacobian(f, jac, switches=kinks),
                                          np.array([0.0, v0]), T, (), rtol=1e-10, atol=1e-12,
                                          method="DOP853")
    assert len(sol.switch_times) == 4
    np.testing.assert_allclose(xT, [0.0, v0], atol=1e-9)
    # area preserving (det M = 1) and a family of orbits through x0 (both multipliers 1)
    assert np.linalg.det(M) == pytest.approx(1.0, abs=1e-8)
    assert np.trace(M) == pytest.approx(2.0, abs=1e-7)
    # the flow along the orbit is its own direction: M f(x0) = f(x(T)) = f(x0)
    np.testing.assert_allclose(M @ f(0, np.array([0.0, v0])), f(0, xT), atol=1e-8)


def test_contraction_stop_gives_the_same_orbit_with_fewer_iterations():
    mu, w = 0.25, 2.0
    kw = dict(args=(mu, w), jac=hopf_jac)
    ref = shoot_periodic_orbit(hopf, [0.6, 0.02], 3.0, **kw)
    fast = shoot_periodic_orbit(hopf, [0.6, 0.02], 3.0, contraction_stop=True, **kw)
    assert fast.converged and fast.iterations < ref.iterations
    assert fast.max_abs(0) == pytest.approx(0.5, rel=1e-10)  # the exact orbit r = sqrt(mu)
    np.testing.assert_allclose(fast.initial_state, ref.initial_state, atol=1e-9)


def test_fused_variational_and_economies_follow_the_exact_quintic_branch():
    mu0 = -0.16

    def jac(t, x, mu, w=1.5):
        r2 = x[0] ** 2 + x[1] ** 2
        g, dg = mu + r2 - r2 * r2, 1.0 - 2.0 * r2
        return np.array([[g + 2 * x[0] ** 2 * dg, -w + 2 * x[0] * x[1] * dg],
                         [w + 2 * x[0] * x[1] * dg, g + 2 * x[1] ** 2 * dg]])

    def dmu(t, x, mu):
        return np.array([x[0], x[1]])

    calls = []

    def variational(t, z, mu):  # the engine's layout: x, Phi row by row, then s
        calls.append(z.size)
        x, J = z[:2], jac(t, z[:2], mu)
        out = np.concatenate([quintic(t, x, mu), (J @ z[2:6].reshape(2, 2)).ravel()])
        return np.concatenate([out, J @ z[6:] + dmu(t, x, mu)]) if z.size > 6 else out

    orb = shoot_periodic_orbit(quintic, [math.sqrt(0.8), 0.0], 4.2, args=(mu0,), jac=jac)
    kw = dict(step=0.05, direction=[-1.0, 0.0, 0.0, 0.0], max_points=60, jac=jac,
              parameter_derivative=dmu, stop=lambda o: "small" if o.max_abs(0) ** 2 < 0.15 else None)
    ref = continue_periodic_orbits(quintic, orb, mu0, **kw)
    fast = continue_periodic_orbits(quintic, orb, mu0, variational=variational, contraction_stop=True,
                                    tangent_from_orbit=True, **kw)
    assert calls and set(calls) <= {6, 8}  # every integration went through the fused call
    r2 = np.array([o.max_abs(0) ** 2 for o in fast.orbits])
    assert np.allclose(fast.parameters, r2 ** 2 - r2, atol=1e-8)  # on the exact branch
    assert r2.max() >= 0.8 - 1e-9 and r2.min() < 0.2
    # fewer Newton iterations let the step grow sooner: the same branch, sampled no more densely
    assert len(fast) <= len(ref) and fast.parameters.min() == pytest.approx(-0.25, abs=5e-3)
    for o in fast.orbits:
        assert o.trivial_multiplier_error < 1e-8
