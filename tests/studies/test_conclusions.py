"""The report's conclusions from its parameter studies (Section 6, Section 7), tested in numbers.

Expected statements are the report's printed words; the numbers come from the closed
form (report's conicity DF and the first-harmonic one) over the report's ranges and,
for one conclusion, from exact fold orbits.
"""

import numpy as np
import pytest

from dfhunt.studies import CONCLUSIONS, report_conclusions, report_study
from dfhunt.studies.conclusions import CASES, case_parameters
from dfhunt.wheelset import get_preset, get_profile

VARIANTS = ("report", "sidf")


@pytest.fixture(scope="module")
def table():
    return report_conclusions(variants=VARIANTS)


def test_every_conclusion_holds_with_both_describing_functions(table):
    assert [c.key for c in CONCLUSIONS] == ["k_y", "k_psi", "creep", "mass", "axle load"]
    assert table.pivot() == {c.key: {f"{v} DF": True for v in VARIANTS} for c in CONCLUSIONS}


def test_cases_are_the_report_values():
    fam = case_parameters()
    base = get_preset("garg-base")
    assert fam[list(CASES).index("base")] == base
    m45 = fam[list(CASES).index("m=45")]
    assert m45.m == 45.0 and m45.W == pytest.approx(32.2 * 45.0)


@pytest.mark.parametrize("variant", VARIANTS)
def test_k_y_ten_fold_more_than_doubles_the_peak_on_the_upper_decade_only(variant):
    s = report_study("k_y", conicity_df=variant)
    k, peak = s.values("k_y"), s.fold_speed
    assert np.all(np.diff(peak) > 0)  # "the critical speed was increased with an increase in k_y"
    P = dict(zip(k.tolist(), peak.tolist()))
    assert P[1e5] / P[1e4] > 2.0
    # the lower decade does not double: the statement holds for the range's upper decade
    assert P[2e4] / P[2e3] < 1.5


@pytest.mark.parametrize("variant", VARIANTS)
def test_k_psi_ten_fold_raises_the_peak_more_than_half(variant):
    s = report_study("k_psi", conicity_df=variant)
    assert np.all(np.diff(s.fold_speed) > 0)
    assert s.fold_speed[-1] / s.fold_speed[0] > 1.5


@pytest.mark.parametrize("variant", VARIANTS)
def test_lower_creep_raises_the_peak_slightly_and_only_at_small_values(variant):
    s = report_study("creep", conicity_df=variant)
    f, peak = s.values("f_L"), s.fold_speed
    assert np.all(np.diff(peak) < 0)  # a decrease in creep coefficient raises it
    P = dict(zip(f.tolist(), peak.tolist()))
    assert P[4e5] / P[4e6] - 1 < 0.01  # insignificant above 4e5 lbf
    assert P[1e5] / P[4e6] - 1 < 0.15  # slight in all
    assert P[1e5] / P[4e5] - 1 > 5 * (P[4e5] / P[4e6] - 1)  # mostly at small values


@pytest.mark.parametrize("variant", VARIANTS)
def test_lighter_wheelset_and_higher_axle_load_raise_the_peak(variant):
    s = report_study("mass", conicity_df=variant)
    assert np.all(np.diff(s.fold_speed) < 0)  # heavier is slower (W = 32.2 m)
    creep = report_study("creep", conicity_df=variant)
    # "this increase is considerably higher than obtained with a decrease in creep coefficient"
    assert s.fold_speed.max() - s.fold_speed.min() > 2 * (creep.fold_speed.max() - creep.fold_speed.min())
    w = report_study("axle-load", conicity_df=variant)
    assert w.fold_speed[1] > w.fold_speed[0]
    # Figure 6-1: the peak moves to a larger amplitude with the load
    assert w.fold_amplitude[1] > w.fold_amplitude[0]


@pytest.mark.slow
def test_k_psi_conclusion_survives_the_exact_equations():
    from dfhunt.studies import exact_fold

    base, prof = get_preset("garg-base"), get_profile("garg-conical-new")
    lo, hi = (exact_fold(base.replace(k_psi=k), prof).speed for k in (5e4, 5e5))
    assert hi / lo > 1.5
    # the first-harmonic describing function's peaks are within 0.1 % of the exact folds
    s = report_study("k_psi", conicity_df="sidf")
    np.testing.assert_allclose([s.fold_speed[0], s.fold_speed[-1]], [lo, hi], rtol=1e-3)
