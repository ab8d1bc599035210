"""Regimes once the folds of a diagram on a contact table are checked: built from the resolved
folds only (an unresolved fold bounds no range), a range whose table regime changes at an
unresolved fold is 'unresolved', and the diagram says which folds were left out and why.

Expectations are independent of the table: the report polynomial itself (its exact regimes,
with the fold 184.094 ft/s), a table of a cone with a contact jump at the grid's scale (whose
grid folds must bound nothing), and the rule that marking every fold resolved changes nothing.
"""

import dataclasses

import numpy as np
import pytest

from dfhunt.geometry.tabulated import TabulatedProfile
from dfhunt.studies.formatting import diagram_text
from dfhunt.wheelset.bifurcation import bifurcation_diagram
from dfhunt.wheelset.fold_check import check_fold_resolution
from dfhunt.wheelset.parameters import get_preset
from dfhunt.wheelset.profile import get_profile
from dfhunt.wheelset.verdict import REGIMES, regime_ranges

AMPLITUDES = np.linspace(0, 0.185, 186)


def _table(fn, step, slope=None, half=0.19):
    y = np.round(np.arange(-half, half + step / 2, step), 12)
    angles = (slope(y), slope(-y)) if slope is not None else (None, None)
    return TabulatedProfile(y, fn(y), *angles, length_unit="ft", name=f"table {step:g}")


def _jump_tables(h=0.004, lam=0.05, yj=0.006, jump=0.004):
    """A cone with a jump of Delta_r 1.5 grid steps from the centre, on grids h, h/2, h/4."""
    def dr(y):
        return 2 * lam * y + jump * np.sign(y) * (np.abs(y) > yj)

    return [_table(dr, s) for s in (h, h / 2, h / 4)]


def _bounds(regimes):
    return [r["from"] for r in regimes[1:]]


def test_the_polynomial_table_keeps_the_polynomials_regimes():
    # the report polynomial tabulated: after the check its regimes are those of the polynomial
    # itself (same regimes in the same order; the hunting range 181.12 .. 184.094 ft/s)
    pp, p = get_profile("garg-conical-new"), get_preset("garg-base")
    base, *finer = (_table(pp.delta_r, s, pp.dg) for s in (0.002, 0.001, 0.0005))
    d = check_fold_resolution(bifurcation_diagram(p, base, conicity_df="report",
                                                  amplitudes=AMPLITUDES), finer)
    exact = bifurcation_diagram(p, pp, conicity_df="report", amplitudes=AMPLITUDES)
    assert [r["regime"] for r in d.regimes] == [r["regime"] for r in exact.regimes] == [
        "stable", "stable-bounded-basin", "hunting", "unstable"]
    hunting = next(r for r in d.regimes if r["regime"] == "hunting")
    assert hunting["from"] == pytest.approx(181.124, rel=1e-4)
    assert hunting["to"] == pytest.approx(184.094, rel=1e-5)
    # the table's validity-limit row differs from the polynomial's by the table's resolution
    assert _bounds(d.regimes) == pytest.approx(_bounds(exact.regimes), rel=2e-3)
    assert d.regimes_note.startswith("1 fold(s) not resolved") and "minimum 181.13" in d.regimes_note


def test_grid_folds_bound_no_range_and_a_changing_regime_is_unresolved():
    p = get_preset("garg-base")
    tables = _jump_tables()
    speeds = [50.0, 88.0, 184.3, 300.0]
    raw = bifurcation_diagram(p, tables[0], conicity_df="sidf", amplitudes=AMPLITUDES, speeds=speeds)
    d = check_fold_resolution(raw, tables[1:])
    left = d.unresolved_folds
    assert left and all(f.resolved is False for f in left)
    ends = {r["from"] for r in d.regimes} | {r["to"] for r in d.regimes}
    assert not any(np.isclose(f.speed, e, rtol=1e-9) for f in left for e in ends)
    # on the raw table the grid fold above the Hopf point bounds a hunting range
    assert any(r["regime"] == "hunting" for r in raw.regimes)
    assert not any(r["regime"] == "hunting" for r in d.regimes)
    odd = [r for r in d.regimes if r["regime"] == "unresolved"]
    assert odd and all(r["description"] == REGIMES["unresolved"] for r in odd)
    for r in odd:  # the table's regimes, kept as such, tile the range
        parts = r["on_table"]
        assert len({q["regime"] for q in parts}) > 1
        assert parts[0]["from"] == r["from"] and parts[-1]["to"] == r["to"]
    assert d.regimes_note.startswith(f"{len(left)} fold(s) not resolved")
    assert all(f.resolution in d.regimes_note for f in left)
    assert d.to_dict()["regimes_note"] == d.regimes_note
    # a tabulated speed inside an unresolved range is resolved when every finer table, on its
    # own, gives the same regime there; otherwise its verdict says so
    finer = [bifurcation_diagram(p, t, conicity_df="sidf", amplitudes=AMPLITUDES, speeds=speeds)
             for t in tables[1:]]
    for k, row in enumerate(d.speed_table):
        inside = any(r["from"] <= row["speed"] <= r["to"] for r in odd)
        same = all(f.speed_table[k]["regime"] == row["regime"] for f in finer)
        assert row.get("resolved") is (None if not inside else same)
        assert ("Not resolved by the contact table" in row["verdict"]) == (inside and not same)
    # 88 ft/s: below the table's lowest fold 90.55 ft/s (stable) but above the 2x table's
    # 85.56 ft/s (its resolution: the minimum moves 90.55 -> 85.56 -> 82.93 ft/s); 300 ft/s: unstable on all
    by_speed = {row["speed"]: row for row in d.speed_table}
    assert by_speed[88.0]["resolved"] is False and by_speed[300.0]["resolved"] is True
    text = diagram_text(d, p, "linear creep")
    assert "unresolved (centre" in text and "on the table:" in text


def test_marking_every_fold_resolved_or_unchecked_changes_nothing():
    # the regimes of a diagram with no unresolved fold are those of the unchecked diagram, so
    # every existing result stays what it was
    p = get_preset("garg-base")
    for v in ("sidf", "report"):
        d = bifurcation_diagram(p, _jump_tables()[0], conicity_df=v, amplitudes=AMPLITUDES)
        assert d.folds and d.regimes == regime_ranges(d)
        ok = dataclasses.replace(d, folds=tuple(dataclasses.replace(f, resolved=True) for f in d.folds))
        assert regime_ranges(ok) == d.regimes
        assert d.regimes_note == ok.regimes_note == ""
        assert "regimes_note" not in d.to_dict()


# -- the Hopf speed of a table (issue 23: it moved with the grid, unflagged) --------------------
def _smoothed_jump_tables(h, lam=0.05, jump=0.002, width=0.004, n=(1, 2, 4)):
    """Delta_r = 2 lam y + J tanh(y / w): a contact jump smoothed over w, on grids h/k. The table's
    secant slope at 0, 2 lam + J tanh(h/w)/h, tends to 2 lam + J/w like h^2: a Hopf speed that
    moves with the grid but converges."""
    return [_table(lambda y: 2 * lam * y + jump * np.tanh(y / width), h / k) for k in n]


def test_a_tables_hopf_speed_that_moves_with_the_grid_is_flagged_with_its_limit():
    p = get_preset("garg-base")
    base, *finer = _smoothed_jump_tables(0.001)  # h = w/4: the moves contract by 1/4
    d = bifurcation_diagram(p, base, amplitudes=AMPLITUDES)
    checked = check_fold_resolution(d, finer)
    assert checked.hopf_resolved is False and "moves with the table's grid" in checked.hopf_resolution
    # the limit h -> 0, independently: the same function on a grid 32x finer than the finest
    fine = _smoothed_jump_tables(0.001 / 128, n=(1,))[0]
    limit = bifurcation_diagram(p, fine, amplitudes=AMPLITUDES).hopf_speed
    assert abs(d.hopf_speed - limit) > 1e-3 * limit              # the base table is off ...
    assert checked.hopf_speed_refined == pytest.approx(limit, rel=2e-4)  # ... the extrapolation is not
    assert checked.to_dict()["hopf_resolved"] is False
    assert "not resolved by the contact table: it moves" in diagram_text(checked, p, "")


def test_a_smooth_tables_hopf_speed_is_resolved_and_unflagged():
    # the report polynomial tabulated: the secant slope at 0 is exact to O(h^2 a3), far below 1e-3
    prof = get_profile("garg-conical-new")
    tables = [_table(prof.delta_r, s, half=0.185) for s in (0.002, 0.001, 0.0005)]
    d = check_fold_resolution(bifurcation_diagram(get_preset("garg-base"), tables[0], amplitudes=AMPLITUDES),
                              tables[1:])
    assert d.hopf_resolved is True and d.hopf_resolution == ""
    assert "not resolved by the contact table: it" not in diagram_text(d, get_preset("garg-base"), "")


def test_a_jump_at_the_centre_gives_no_converging_hopf_speed():
    # Delta_r = 2 lam y + J sign(y): the secant slope 2 lam + J/h grows without bound as h -> 0
    p = get_preset("garg-base")
    tables = [_table(lambda y: 0.1 * y + 0.001 * np.sign(y), s) for s in (0.004, 0.002, 0.001)]
    d = check_fold_resolution(bifurcation_diagram(p, tables[0], amplitudes=AMPLITUDES), tables[1:])
    assert d.hopf_resolved is False and "does not converge" in d.hopf_resolution
    assert np.isnan(d.hopf_speed_refined)
