"""Study and assessment rows where a saturated-creep balance ends inside the validity.

A branch that rises from the Hopf point to the balance end has stable cycles at every speed
between them (checked by the limit cycles at one speed, another route), so its highest speed
with a cycle is not the Hopf speed: the row says it is not determined.
"""

import math

import numpy as np
import pytest

from dfhunt.studies import assess, parameter_study
from dfhunt.studies.assessment import BALANCE_END_FOLD_MEANING, MEANINGS
from dfhunt.studies.parameter_studies import BALANCE_END_AT, diagram_row
from dfhunt.wheelset import (
    bifurcation_diagram,
    get_preset,
    get_profile,
    highest_speed,
    hunting_limit_cycles,
)

BASE = get_preset("garg-base")
CONICAL = get_profile("garg-conical-new")
GRID = np.linspace(0.0, 0.185, 75)


@pytest.fixture(scope="module")
def study():
    return parameter_study(BASE, CONICAL, {"k_psi": [5e4, 1e5]}, creep="she:0.3", amplitudes=GRID)


def test_a_branch_rising_to_the_balance_end_has_no_fold_speed(study):
    d = study.diagram(0)
    assert not [f for f in d.folds if f.kind == "maximum"]
    row = diagram_row(d)
    assert math.isnan(row["fold_speed"]) and math.isnan(row["fold_amplitude"])
    assert row["fold_at"] == BALANCE_END_AT == "balance end"
    assert "not determined" in row["balance_end_note"]
    assert study.fold_at[0] == "balance end" and math.isnan(study.fold_speed[0])
    # another route: a stable cycle exists well above the Hopf speed (170.938 ft/s), so the
    # Hopf speed is not the highest speed with a cycle
    v = 1.5 * d.hopf_speed
    assert v < d.balance_end["speed"]
    cycles = hunting_limit_cycles(BASE.replace(k_psi=5e4), CONICAL, v, creep="she:0.3", amplitudes=GRID)
    assert any(c.stable for c in cycles)
    # the member with a maximum keeps its fold, the maximum of the rows before the end
    d1 = study.diagram(1)
    peak = max(f.speed for f in d1.folds if f.kind == "maximum")
    assert study.fold_speed[1] == peak and study.fold_at[1] == "fold"
    before = d1.amplitude <= max(f.amplitude for f in d1.folds)
    assert np.nanmax(d1.speed[before]) <= peak * (1 + 1e-9)


def test_polach_wet_rail_members_have_no_fold_speed():
    s = parameter_study(BASE, CONICAL, {"k_psi": [5e4, 1e5]}, creep="polach:0.15", amplitudes=GRID)
    assert list(s.fold_at) == ["balance end", "balance end"]
    assert np.all(np.isnan(s.fold_speed))
    assert all("balance_end_note" in r for r in s.rows)


def test_study_csv_and_units_carry_the_balance_end(study):
    text = study.to_csv()
    units_line, header = text.splitlines()[:2]
    assert "balance_end_amplitude=ft" in units_line and "balance_end_speed=ft/s" in units_line
    assert header.split(",")[-2:] == ["balance_end_amplitude", "balance_end_speed"]
    cols = study.columns()
    for i in range(2):
        end = study.diagram(i).balance_end
        assert cols["balance_end_amplitude"][i] == end["amplitude"]
        assert cols["balance_end_speed"][i] == end["speed"]
    assert study.units["balance_end_amplitude"] == "ft"
    assert study.to_dict()["units"]["balance_end_speed"] == "ft/s"


def test_linear_study_is_unchanged():
    s = parameter_study(BASE, CONICAL, {"k_psi": [5e4, 5e5]})
    assert "balance_end_amplitude" not in s.columns() and "balance_end_speed" not in s.units
    for i in range(2):
        v, y, _, at = highest_speed(bifurcation_diagram(BASE.replace(k_psi=[5e4, 5e5][i]), CONICAL))
        assert s.fold_speed[i] == pytest.approx(v, rel=1e-12) and s.fold_at[i] == at


def test_assess_with_saturated_creep_says_what_the_balance_knows():
    a = assess(BASE, CONICAL, creep="she:0.3", conicity_df="sidf", amplitudes=GRID)
    assert a.balance_ends
    d = a.to_dict()
    assert d["meaning"]["fold_speed"] == BALANCE_END_FOLD_MEANING
    assert "every motion grows to the flange" not in d["meaning"]["fold_speed"]
    assert "every motion grows to the flange" not in a.summary()
    assert "balance ends" in a.summary()
    assert d["units"]["balance_end_amplitude"] == "ft" and d["units"]["balance_end_speed"] == "ft/s"
    lin = assess(BASE, CONICAL, conicity_df="sidf")
    assert lin.to_dict()["meaning"] == MEANINGS and "balance_end_speed" not in lin.units


def test_assess_with_flange_and_saturated_creep_has_no_hopf_fold():
    from dfhunt.wheelset.flange import flange_contact

    blocks = (flange_contact(0.03, 2e5, params=BASE),)
    a = assess(BASE, CONICAL, creep="she:0.3", conicity_df="sidf", lateral_blocks=blocks,
               amplitudes=GRID)
    r = a.describing_function["sidf"]
    assert r["fold_at"] == "balance end" and math.isnan(r["fold_speed"])
    assert "181.124" not in a.summary().split("fold speed [ft/s]")[1].splitlines()[0]

