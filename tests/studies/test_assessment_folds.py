"""The assessment on a contact table says whether each fold / lowest speed it reports is a fold
the table resolves: the report polynomial tabulated keeps its exact fold 184.094 ft/s as
resolved; a table with a contact jump at the grid's scale has its grid fold flagged; a table
assessed without finer tables says it is unchecked and how to check; no table, no flag."""

import json

import numpy as np
import pytest

from dfhunt.geometry.tabulated import TabulatedProfile
from dfhunt.studies.assessment import FOLDS_UNCHECKED, UNRESOLVED_MARK, assess
from dfhunt.wheelset.parameters import get_preset
from dfhunt.wheelset.profile import get_profile

AMPLITUDES = np.linspace(0, 0.185, 186)


def _table(fn, step, slope=None, half=0.19):
    y = np.round(np.arange(-half, half + step / 2, step), 12)
    angles = (slope(y), slope(-y)) if slope is not None else (None, None)
    return TabulatedProfile(y, fn(y), *angles, length_unit="ft", name=f"table {step:g}")


def test_the_polynomial_table_keeps_its_exact_fold_as_resolved():
    pp, p = get_profile("garg-conical-new"), get_preset("garg-base")
    base, *finer = (_table(pp.delta_r, s, pp.dg) for s in (0.002, 0.001, 0.0005))
    a = assess(p, base, amplitudes=AMPLITUDES, finer_profiles=finer)
    r = a.describing_function["report"]
    # the polynomial's own fold (docs: 184.094 ft/s, report DF), resolved by the table
    assert r["fold_at"] == "fold" and r["fold_speed"] == pytest.approx(184.094, abs=1e-3)
    assert r["fold_speed_resolved"] is True and r["fold_resolution"]["fold_speed"].startswith("resolved")
    assert r["lowest_speed_at"] == "validity limit" and r["lowest_speed_resolved"] is None
    assert a.fold_check.startswith("checked") and UNRESOLVED_MARK not in a.summary().split("assumes:")[0]
    assert json.loads(json.dumps(a.to_dict()))["fold_check"] == a.fold_check


def test_a_grid_fold_is_flagged_in_the_rows_the_summary_and_the_json():
    h, lam, yj, J = 0.004, 0.05, 0.006, 0.004

    def dr(y):
        return 2 * lam * y + J * np.sign(y) * (np.abs(y) > yj)

    p = get_preset("garg-base")
    base, *finer = (_table(dr, s) for s in (h, h / 2, h / 4))
    a = assess(p, base, amplitudes=AMPLITUDES, finer_profiles=finer)
    rows = a.describing_function
    # the maximum next to the Hopf point, 1.5 grid steps out, is the table's grid
    for r in rows.values():
        assert r["fold_at"] == "fold" and r["fold_amplitude"] <= 3 * h
        assert r["fold_speed_resolved"] is False
        assert r["fold_resolution"]["fold_speed"].startswith("not resolved")
    text = a.summary()
    line = next(s for s in text.splitlines() if s.startswith("fold speed ["))
    assert line.count(UNRESOLVED_MARK) == len(rows)
    for v, r in rows.items():  # never the number without its flag
        assert f"{r['fold_speed']:.3f}{UNRESOLVED_MARK}" in line
        assert f"{v} DF fold speed {r['fold_speed']:.2f} ft/s: not resolved" in text
    data = json.loads(json.dumps(a.to_dict()))
    assert all(data["describing_function"][v]["fold_speed_resolved"] is False for v in rows)


def test_an_unchecked_table_says_so_and_no_table_has_no_flag():
    pp, p = get_profile("garg-conical-new"), get_preset("garg-base")
    a = assess(p, _table(pp.delta_r, 0.002, pp.dg), amplitudes=AMPLITUDES)
    assert a.fold_check == FOLDS_UNCHECKED
    assert "folds: not checked against finer tables" in a.summary()
    assert "dfhunt bifurcation --profile wheel=" in " ".join(a.summary().split())
    assert all(r["fold_speed_resolved"] is None for r in a.describing_function.values())
    b = assess(p, pp)
    assert b.fold_check == "" and "fold_check" not in b.to_dict()
    assert "fold_speed_resolved" not in b.describing_function["report"]
    with pytest.raises(ValueError, match="finer_profiles"):
        assess(p, pp, finer_profiles=[pp])
