"""Shooting returns the minimal period: a guess at 1/k of the frequency never yields a k-fold orbit.

Expected values are exact or independent of the code under test: the Hopf
normal form r' = r (mu - r^2), theta' = omega has the period 2 pi / omega and
the non-trivial multiplier exp(-2 mu T); the van der Pol oscillator with
mu = 1 has the period 6.663286859323130 (the classical value, e.g. Grimshaw,
*Nonlinear Ordinary Differential Equations*, and every numerical table of it)
and, by Liouville's formula, the non-trivial multiplier
det M = exp(integral of div f = mu (1 - x^2) over one period); a k-fold
traversal has the monodromy M_min^k, so its multipliers are the k-th powers
(checked against :func:`monodromy_matrix` integrated over k T).
"""

import math

import numpy as np
import pytest

from dfhunt.engine.periodic import (
    MinimalPeriodError,
    PeriodicOrbit,
    continue_periodic_orbits,
    monodromy_matrix,
    reduce_to_minimal_period,
    shoot_periodic_orbit,
    shoot_with_free_parameter,
    traversal_count,
)
from dfhunt.engine.periodic.flow import make_jacobian
from dfhunt.engine.periodic.phase import make_phase
from dfhunt.engine.periodic.shooting import orbit_from

#: The period of the van der Pol limit cycle for mu = 1 (classical value, 16 digits).
VDP_PERIOD_MU1 = 6.663286859323130


def hopf(t, x, mu, w):
    r2 = x[0] ** 2 + x[1] ** 2
    return np.array([(mu - r2) * x[0] - w * x[1], w * x[0] + (mu - r2) * x[1]])


def van_der_pol(t, x, mu=1.0):
    return np.array([x[1], mu * (1.0 - x[0] ** 2) * x[1] - x[0]])


def _orbit_with_period(fun, x0, T, args=()):
    """A converged-looking PeriodicOrbit through x0 with the period T (no Newton iteration)."""
    jacf = make_jacobian(fun, None)
    x0 = np.asarray(x0, dtype=float)
    return orbit_from(fun, jacf, x0, T, args, rtol=1e-11, atol=1e-13, method="DOP853",
                      parameter=None, converged=True, reason="", iterations=0, residual=0.0,
                      phase=make_phase("extremum", fun, jacf, 0, x0, args))


@pytest.mark.parametrize("k", [2, 3, 5])
@pytest.mark.parametrize("phase", ["extremum", "hyperplane"])
def test_hopf_started_at_k_periods_returns_the_minimal_orbit(k, phase):
    mu, w = 0.25, 2.0
    T = 2 * math.pi / w
    orb = shoot_periodic_orbit(hopf, [0.55, 0.02], k * T * 1.01, args=(mu, w),
                               phase_condition=phase)
    assert orb.converged
    assert orb.period == pytest.approx(T, rel=1e-10)
    assert orb.period_reduced_from == pytest.approx(k * T, rel=1e-9)
    assert orb.reduced_traversals == k
    assert orb.max_abs(0) == pytest.approx(0.5, rel=1e-9)
    # the multipliers are those of one traversal (exact formula), not their k-th powers
    assert abs(orb.floquet_multipliers[1] - math.exp(-2 * mu * T)) < 1e-8
    assert orb.trivial_multiplier_error < 1e-8
    assert orb.to_dict(trajectory=False)["period_reduced_from"] == pytest.approx(k * T, rel=1e-9)


def test_an_orbit_shot_at_its_own_period_is_not_reduced():
    orb = shoot_periodic_orbit(hopf, [0.55, 0.02], 3.0, args=(0.25, 2.0))
    assert orb.period == pytest.approx(math.pi, rel=1e-10)
    assert orb.period_reduced_from is None and orb.reduced_traversals == 1
    assert traversal_count(orb) == 1
    d = orb.to_dict(trajectory=False)
    assert d["period_reduced_from"] is None and "period_reduced_from" in d["units"]


def test_van_der_pol_started_at_twice_its_period():
    orb = shoot_periodic_orbit(van_der_pol, [2.0, 0.0], 2 * 6.7)
    assert orb.converged and orb.reduced_traversals == 2
    assert orb.period == pytest.approx(VDP_PERIOD_MU1, rel=1e-9)
    assert orb.period_reduced_from == pytest.approx(2 * VDP_PERIOD_MU1, rel=1e-9)
    # Liouville: det M = exp(integral of mu (1 - x^2) dt); the trivial multiplier is 1, so the
    # other one is det M.  Trapezoidal rule on the periodic samples (spectrally accurate).
    div = 1.0 - orb.states[0, :-1] ** 2
    mu_liouville = math.exp(div.mean() * orb.period)
    assert abs(orb.floquet_multipliers[1] - mu_liouville) < 1e-7 * mu_liouville
    # |mu_minimal|^2 is the multiplier of the double traversal, from the variational
    # equations integrated over 2 T by monodromy_matrix (an independent integration)
    _, M2 = monodromy_matrix(van_der_pol, orb.initial_state, 2 * orb.period)
    mu2 = np.sort(np.abs(np.linalg.eigvals(M2)))
    assert mu2[0] == pytest.approx(abs(orb.floquet_multipliers[1]) ** 2, rel=1e-6)
    assert mu2[1] == pytest.approx(1.0, abs=1e-7)


def test_traversal_count_is_the_largest_k_returning():
    # a 6-fold traversal returns at T/2, T/3 and T/6: the count is 6, not 2 or 3
    T = math.pi
    x0 = [0.5, 0.0]
    for k in (1, 2, 4, 6, 7):
        assert traversal_count(_orbit_with_period(hopf, x0, k * T, (0.25, 2.0))) == k
    # a period that is not a multiple (1.5 T) returns at no T/k
    assert traversal_count(_orbit_with_period(hopf, x0, 1.5 * T, (0.25, 2.0))) == 1


def test_reduction_that_cannot_be_confirmed_is_refused_with_the_reason():
    twice = _orbit_with_period(hopf, [0.5, 0.0], 2 * math.pi, (0.25, 2.0))

    def failing(x, T):
        raise ValueError("the trajectory could not be integrated")

    with pytest.raises(MinimalPeriodError, match=r"traversed 2 times.*could not be integrated.*"
                                                 r"2 times the frequency"):
        reduce_to_minimal_period(twice, failing)

    def elsewhere(x, T):  # converges, but to an orbit through another state
        return shoot_periodic_orbit(hopf, [0.3, 0.0], T, args=(0.09, 2.0))

    with pytest.raises(MinimalPeriodError, match="converged to another orbit"):
        reduce_to_minimal_period(twice, elsewhere)
    assert isinstance(MinimalPeriodError("x"), ValueError)


def test_free_parameter_shooting_from_a_double_orbit_returns_the_minimal_one():
    twice = _orbit_with_period(hopf, [0.5, 0.0], 2 * math.pi, (0.25, 2.0))
    # x0[0] = 0.8 fixes mu = 0.64 (exact); the period stays pi
    o = shoot_with_free_parameter(lambda t, x, mu: hopf(t, x, mu, 2.0), twice, 0.25,
                                  [1.0, 0.0, 0.0, 0.0], 0.8)
    assert o.converged and o.parameter == pytest.approx(0.64, rel=1e-9)
    assert o.period == pytest.approx(math.pi, rel=1e-10) and o.reduced_traversals == 2
    assert abs(o.floquet_multipliers[1] - math.exp(-2 * 0.64 * math.pi)) < 1e-7


@pytest.mark.parametrize("method", ["natural", "pseudo-arclength"])
def test_continuation_from_a_double_orbit_follows_the_minimal_family(method):
    twice = _orbit_with_period(hopf, [0.5, 0.0], 2 * math.pi, (0.25, 2.0))
    assert isinstance(twice, PeriodicOrbit) and traversal_count(twice) == 2
    b = continue_periodic_orbits(lambda t, x, mu: hopf(t, x, mu, 2.0), twice, 0.25,
                                 stop_parameter=0.5, step=0.1, method=method)
    assert b.stop_reason == "reached the end of the parameter range"
    assert np.allclose(b.periods, math.pi, rtol=1e-9)
    assert b.orbits[0].period_reduced_from == pytest.approx(2 * math.pi, rel=1e-9)
    for o in b.orbits:
        assert traversal_count(o) == 1
        assert o.max_abs(0) == pytest.approx(math.sqrt(o.parameter), rel=1e-8)
