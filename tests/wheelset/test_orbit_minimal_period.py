"""The wheelset's exact orbits have their minimal period, whatever the frequency of the guess.

The cases a new user reported: a guess at half (or a third of) the hunting
frequency used to return the orbit traversed twice (three times), with the
frequency divided and the multipliers raised to the k-th power.  The expected
values are independent of the reduction: the same orbit shot from a guess at
the right frequency, and the multipliers of the k-fold traversal integrated
afresh over k periods by :func:`dfhunt.engine.periodic.monodromy_matrix` (the
identity ``|mu_min|^k = |mu_k-fold|``).
"""

import numpy as np
import pytest

import dfhunt
from dfhunt.engine.periodic import monodromy_matrix
from dfhunt.wheelset import get_preset, get_profile
from dfhunt.wheelset.flange import flange_contact
from dfhunt.studies import law_brand_profile
from dfhunt.wheelset.time_domain import WheelsetEquations


def _k_fold_multiplier(orbit, k):
    """Largest non-trivial multiplier modulus of the orbit traversed k times (fresh integration)."""
    p, blocks = orbit.params, orbit.lateral_blocks
    eq = WheelsetEquations(p, orbit.profile, blocks)
    _, M = monodromy_matrix(eq.rhs, orbit.initial_state, k * orbit.period, args=(orbit.speed,),
                            jac=eq.jacobian)
    mu = np.linalg.eigvals(M)
    mu = np.delete(mu, np.argmin(np.abs(mu - 1.0)))
    return float(np.max(np.abs(mu)))


def _same_orbit(reduced, reference, k):
    assert reduced.frequency == pytest.approx(reference.frequency, rel=1e-8)
    assert reduced.amplitude == pytest.approx(reference.amplitude, rel=1e-8)
    assert reduced.max_nontrivial_modulus == pytest.approx(reference.max_nontrivial_modulus, rel=1e-6)
    assert reduced.stable == reference.stable
    assert reduced.orbit.reduced_traversals == k
    assert reduced.orbit.period_reduced_from == pytest.approx(k * reference.period, rel=1e-8)
    assert reference.orbit.period_reduced_from is None
    # |mu_min|^k equals the k-fold traversal's multiplier, integrated over k periods
    assert reduced.max_nontrivial_modulus ** k == pytest.approx(_k_fold_multiplier(reduced, k),
                                                                rel=1e-6)


@pytest.mark.slow
def test_garg_base_guess_at_half_the_frequency():
    p, prof = get_preset("garg-base"), get_profile("garg-conical-new")
    half = dfhunt.periodic_orbit(p, prof, 183.0, guess=(0.05, 10.6))
    right = dfhunt.periodic_orbit(p, prof, 183.0, guess=(0.05, 21.1))
    _same_orbit(half, right, 2)
    # the numbers of the report: 21.149 rad/s and |mu| = 0.9378 (0.9378^2 = 0.8794 was returned)
    assert half.frequency == pytest.approx(21.149, abs=5e-4)
    assert half.max_nontrivial_modulus == pytest.approx(0.9378, abs=5e-5)


@pytest.mark.slow
@pytest.mark.parametrize("bad_guess,good,k", [
    ((0.22, 18.0), 1, 2),     # next to the unstable flange cycle, half its frequency
    ((0.05, 11.1), 0, 2),     # the stable flange-contact cycle at half its frequency
])
def test_law_brand_flange_guesses_at_a_fraction_of_the_frequency(bad_guess, good, k,
                                                                 law_brand_flange_orbits_200):
    p = get_preset("law-brand")
    prof = law_brand_profile(2.5344)
    fl = (flange_contact(0.03, 2e5, params=p),)
    bad = dfhunt.periodic_orbit(p, prof, 200.0, guess=bad_guess, lateral_blocks=fl)
    # the reference: the same orbit shot from a guess at the right frequency (the SIDF cycle;
    # 0.2173 ft at 35.44 rad/s unstable, 0.0456 ft at 22.19 rad/s stable), at the same default
    # tolerances, computed once for the session (tests/conftest.py)
    good = law_brand_flange_orbits_200[1][good]
    _same_orbit(bad, good, k)
    if good.frequency > 30:  # the unstable cycle: the reported 35.44 rad/s, not 17.72
        assert bad.frequency == pytest.approx(35.44, abs=5e-3) and not bad.stable
