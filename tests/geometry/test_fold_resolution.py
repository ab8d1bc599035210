"""Which folds a tabulated profile resolves: the criterion on fold chains with known behaviour,
and on tables of a smooth profile (every fold resolved) and of a profile with a contact jump
one grid step from the centre (the grid-scale folds flagged)."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from dfhunt.geometry.fold_resolution import (
    CONTRACTION,
    GRID_STEPS,
    MOVE_STEPS,
    classify_folds,
    table_grid_step,
)
from dfhunt.geometry.tabulated import TabulatedProfile
from dfhunt.wheelset.bifurcation import bifurcation_diagram
from dfhunt.wheelset.fold_check import check_fold_resolution
from dfhunt.wheelset.parameters import get_preset
from dfhunt.wheelset.profile import get_profile

H = (0.1, 0.05, 0.025)


def _one(chain, hopf=200.0):
    return classify_folds([[c] for c in chain], H, hopf_speed=hopf, length_unit="mm",
                          speed_unit="ft/s")[0]


def test_first_order_convergence_far_from_the_centre_is_resolved():
    # moves halve at each halving of the step: first-order convergence
    ok, why = _one([(5.0, 100.0, "maximum"), (5.02, 101.0, "maximum"), (5.03, 101.5, "maximum")])
    assert ok and why.startswith("resolved")


def test_a_fold_that_vanishes_is_not_resolved():
    levels = [[(5.0, 100.0, "maximum")], [(5.0, 100.0, "maximum")], [(5.0, 100.0, "minimum")]]
    ok, why = classify_folds(levels, H)[0]
    assert not ok and "no maximum on the table 4x finer" in why


def test_a_fold_following_the_grid_near_the_centre_is_not_resolved():
    # amplitude one grid step on every table: it converges onto the Hopf point, not to a fold
    ok, why = _one([(0.1, 141.69, "maximum"), (0.05, 141.97, "maximum"), (0.025, 142.04, "maximum")],
                   hopf=141.686)
    assert not ok and "within 3 grid steps of the centre and moves" in why


def test_the_same_chain_far_from_the_centre_is_judged_by_convergence():
    ok, _ = _one([(5.1, 141.69, "maximum"), (5.05, 141.97, "maximum"), (5.025, 142.04, "maximum")],
                 hopf=100.0)
    assert ok


def test_moves_that_do_not_shrink_are_not_resolved():
    ok, why = _one([(5.105, 100.49, "maximum"), (5.106, 101.54, "maximum"), (5.108, 102.39, "maximum")])
    assert not ok and "does not converge" in why


def test_a_fold_standing_out_less_than_it_moves_is_not_resolved():
    base = [(4.958, 113.4383, "maximum"), (5.0, 113.4352, "minimum")]
    fine = [(4.958, 113.447, "maximum"), (5.05, 113.43, "minimum")]
    finest = [(4.959, 113.449, "maximum"), (5.075, 113.42, "minimum")]
    flags = classify_folds([base, fine, finest], H, hopf_speed=141.7)
    assert [ok for ok, _ in flags] == [False, False]
    assert all("neighbouring fold" in why for _, why in flags)


@settings(max_examples=40, deadline=None)
@given(scale=st.sampled_from([1.0, 1 / 304.8, 1e-3, 25.4]),
       a=st.floats(0.5, 10), v=st.floats(20, 300), d1=st.floats(0, 1), r=st.floats(0, 1.5))
def test_flags_do_not_depend_on_the_length_unit(scale, a, v, d1, r):
    chain = [(a, v, "maximum"), (a + 0.1 * d1, v * (1 + 0.01 * d1), "maximum"),
             (a + 0.1 * d1 * (1 + r), v * (1 + 0.01 * d1 * (1 + r)), "maximum")]
    base = classify_folds([[c] for c in chain], H, hopf_speed=1e3)[0][0]
    scaled = [(x * scale, s, k) for x, s, k in chain]
    assert classify_folds([[c] for c in scaled], [h * scale for h in H], hopf_speed=1e3)[0][0] == base


def test_bad_input_is_refused_with_the_reason():
    with pytest.raises(ValueError, match="at least two finer"):
        classify_folds([[], []], (0.1, 0.05))
    with pytest.raises(ValueError, match="decreasing"):
        classify_folds([[], [], []], (0.1, 0.2, 0.05))
    with pytest.raises(TypeError, match="not a tabulated profile"):
        table_grid_step(get_profile("garg-conical-new"))


def test_constants_are_the_documented_ones():
    assert (GRID_STEPS, MOVE_STEPS, CONTRACTION) == (3.0, 0.25, 0.6)


#: Amplitude grid of the table diagrams (ft): coarse, the folds are located by root finding.
AMPLITUDES = np.linspace(0, 0.185, 186)


def _table(fn, step, slope=None, half=0.19):
    y = np.round(np.arange(-half, half + step / 2, step), 12)
    angles = (slope(y), slope(-y)) if slope is not None else (None, None)
    return TabulatedProfile(y, fn(y), *angles, length_unit="ft", name=f"table {step:g}")


def test_a_smooth_profile_keeps_its_fold_and_loses_the_grid_one():
    # the report's polynomial as knife-edge contact tables: the exact fold (184.094 ft/s, report
    # DF, from the polynomial itself) is resolved; the table adds a minimum at Y = one grid step
    # next to the Hopf point, which follows the grid and is flagged
    pp, p = get_profile("garg-conical-new"), get_preset("garg-base")
    base, *finer = (_table(pp.delta_r, s, pp.dg) for s in (0.002, 0.001, 0.0005))
    d = check_fold_resolution(bifurcation_diagram(p, base, conicity_df="report",
                                                  amplitudes=AMPLITUDES), finer)
    exact = bifurcation_diagram(p, pp, conicity_df="report").folds
    resolved = [f for f in d.folds if f.resolved]
    assert len(exact) == len(resolved) == 1
    assert resolved[0].speed == pytest.approx(exact[0].speed, rel=1e-5)
    grid = [f for f in d.folds if not f.resolved]
    assert grid and all(f.amplitude <= GRID_STEPS * 0.002 and f.resolution.startswith("not resolved")
                        for f in grid)


def test_a_contact_jump_at_the_grid_scale_gives_unresolved_folds():
    # a cone with a jump of Delta_r 1.5 grid steps from the centre (a two-point contact):
    # the table's folds next to the Hopf point are at the grid's scale and flagged
    h, lam, yj, J = 0.004, 0.05, 0.006, 0.004

    def dr(y):
        return 2 * lam * y + J * np.sign(y) * (np.abs(y) > yj)

    p = get_preset("garg-base")
    tables = [_table(dr, s) for s in (h, h / 2, h / 4)]
    d = check_fold_resolution(bifurcation_diagram(p, tables[0], conicity_df="sidf",
                                                  amplitudes=AMPLITUDES), tables[1:])
    near = [f for f in d.folds if f.amplitude <= GRID_STEPS * h]
    assert near and all(f.resolved is False for f in near)
    assert all(f.resolution for f in d.folds)
