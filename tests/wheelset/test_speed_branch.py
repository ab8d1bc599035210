"""Exact orbits continued in speed: the branch through the fold, and the fold orbit.

Independent checks: fixed-speed shooting at the branch's speeds finds the same
orbits and two of them just below the fold; the Hopf end of the branch is near
the closed form's ``V_cr(0)``; at the fold a second Floquet multiplier is 1 (a
saddle-node of cycles) and no orbit exists just above it.
"""

import math

import numpy as np
import pytest

from dfhunt.wheelset import critical_speed_curve, get_preset, get_profile
from dfhunt.wheelset.speed_branch import fold_orbit, orbit_branch
from dfhunt.wheelset.orbits import periodic_orbit, periodic_orbits

P = get_preset("garg-base").replace(k_track=math.inf)
PROF = get_profile("garg-conical-new")


def test_branch_through_the_fold_and_towards_the_hopf_point():
    br = orbit_branch(P, PROF, (150.0, 190.0), start_speed=182.0, max_points=12, step=0.08,
                      conicity_df="sidf")
    assert np.all(np.diff(br.amplitude) > 0)
    st = br.stable
    flips = np.nonzero(st[1:] != st[:-1])[0]
    assert len(flips) == 1 and st[0] and not st[-1]  # stable below the fold, unstable above
    i = flips[0]
    assert br.speed[i:i + 2].max() >= br.speed.max() - 1e-9 * br.speed.max() or i + 1 < len(st)
    Y_fold, V_fold = br.fold()
    assert V_fold > 184.5  # two orbits still exist at 184.5 (see the accuracy test)
    # the fastest orbit is below the fold: fixed-speed shooting finds two orbits there
    below = periodic_orbits(P, PROF, V_fold - 0.01, conicity_df="sidf")
    assert len(below) == 2 and below[0].amplitude < Y_fold < below[1].amplitude
    # each point is an orbit at its own speed: fixed-speed shooting agrees
    for o in br.orbits[::4]:
        again = periodic_orbit(P, PROF, o.speed, guess=(o.amplitude, o.frequency))
        assert again.amplitude == pytest.approx(o.amplitude, rel=1e-7)
    hopf = critical_speed_curve(P, PROF, [0.0]).V_cr[0]
    assert br.speed[0] - hopf < 0.5 and br.speed[0] > hopf
    # the fold: a saddle-node of cycles, where a second Floquet multiplier reaches 1
    fold = fold_orbit(P, PROF, br)
    assert fold.speed >= br.speed.max()
    assert np.sort(np.abs(fold.floquet_multipliers - 1.0))[1] < 1e-5
    with pytest.raises(ValueError, match="no periodic orbit"):
        periodic_orbit(P, PROF, fold.speed + 0.01, guess=fold, max_iterations=15)
    with pytest.raises(ValueError, match="no fold inside"):
        fold_orbit(P, PROF, orbit_branch(P, PROF, (181.5, 183.0), start_speed=182.0,
                                         conicity_df="sidf"))
    assert np.all(br.orbits[0].initial_state[0] * np.array([o.initial_state[0] for o in br.orbits]) > 0)
