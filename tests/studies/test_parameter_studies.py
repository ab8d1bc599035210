"""Parameter studies: the closed-form family against its members, the other routes, the folds.

Truth: the closed-form bifurcation family equals bifurcation_diagram of every member
(bit for bit); the harmonic-balance and Nyquist routes are independent routes through
the math; a refined fold is a maximum of the closed form evaluated directly around it.
"""

import dataclasses
import json
import math

import numpy as np
import pytest

from dfhunt.studies import REPORT_STUDIES, parameter_study, report_study
from dfhunt.studies import law_brand_profile
from dfhunt.wheelset import (
    bifurcation_diagram,
    bifurcation_family,
    critical_speed_curve,
    flange_contact,
    get_preset,
    get_profile,
    highest_speed,
)

BASE = get_preset("garg-base")
CONICAL = get_profile("garg-conical-new")


def assert_same_diagram(a, b):
    from dfhunt.wheelset.creep import describe_creep

    for f in dataclasses.fields(a):
        x, y = getattr(a, f.name), getattr(b, f.name)
        if f.name == "creep":  # a creep model holds mu = nan for linear creep: compare descriptions
            assert describe_creep(x) == describe_creep(y)
        elif isinstance(x, np.ndarray):
            assert np.array_equal(x, y, equal_nan=x.dtype.kind == "f"), f.name
        elif isinstance(x, float) and math.isnan(x):
            assert math.isnan(y), f.name
        else:
            assert x == y, f.name


@pytest.mark.parametrize("variant", ["report", "sidf"])
def test_family_members_are_the_single_diagrams(variant):
    ks = np.array([2e3, 1e4, 5e4, 1e5])
    fam = bifurcation_diagram(BASE.sweep(k_y=ks), CONICAL, conicity_df=variant)
    for i, k in enumerate(ks):
        d = bifurcation_diagram(BASE.replace(k_y=k), CONICAL, conicity_df=variant)
        assert_same_diagram(fam.member(i), d)
        v, y, w, at = highest_speed(d)
        assert (fam.fold_speed[i], fam.fold_amplitude[i], fam.fold_frequency[i], fam.fold_at[i]) == (v, y, w, at)


def test_family_with_two_folds_per_member_is_the_single_diagrams():
    # Law & Brand cubic with the flange: a minimum fold (contact) and a maximum fold (loss)
    lb, prof, fl = get_preset("law-brand"), law_brand_profile(1.2672), (flange_contact(0.03, 2e5),)
    ks = np.array([5e3, 1e4, 2e4])
    fam = bifurcation_family(lb.sweep(k_y=ks), prof, conicity_df="sidf", lateral_blocks=fl)
    for i, k in enumerate(ks):
        d = bifurcation_diagram(lb.replace(k_y=k), prof, conicity_df="sidf", lateral_blocks=fl)
        assert [f.kind for f in d.folds] == ["minimum", "maximum"]
        assert_same_diagram(fam.member(i), d)
    assert list(fam.lowest_speed_at) == ["fold"] * 3


def test_refined_fold_is_a_maximum_of_the_closed_form():
    s = report_study("k_psi")
    for i, k in enumerate(s.values("k_psi")):
        y, v = s.fold_amplitude[i], s.fold_speed[i]
        around = critical_speed_curve(BASE.replace(k_psi=k), CONICAL, y + np.array([-1e-4, 1e-4])).V_cr
        assert np.all(around < v)
        # finer than the 2001-point grid's best row
        grid = critical_speed_curve(BASE.replace(k_psi=k), CONICAL, s.amplitude).V_cr
        assert v >= np.nanmax(grid)


def test_rows_and_outputs(tmp_path):
    s = parameter_study(BASE, CONICAL, {"k_psi": [5e4, 5e5]})
    rows = s.rows
    assert [r["values"] for r in rows] == [{"k_psi": 5e4}, {"k_psi": 5e5}]
    assert set(rows[0]) >= {"values", "hopf_speed", "fold_speed", "fold_amplitude", "lowest_speed"}
    d = json.loads(json.dumps(s.to_dict()))
    assert d["units"]["fold_speed"] == "ft/s" and d["units"]["k_psi"] == "lbf ft/rad"
    text = s.to_csv(tmp_path / "s.csv")
    assert text.startswith("# units: k_psi=lbf ft/rad") and len(text.splitlines()) == 4
    curves = s.curves_to_csv()
    assert len(curves.splitlines()) == 2 + 2 * s.amplitude.size
    with pytest.raises(FileExistsError):
        s.to_csv(tmp_path / "s.csv", overwrite=False)


def test_zipped_and_grid_studies():
    z = parameter_study(BASE, CONICAL, {"f_L": [1e5, 4e6], "f_T": [1e5, 4e6]})
    assert z.shape == (2,) and z.varied == ("f_L", "f_T")
    g = parameter_study(BASE, CONICAL, {"k_y": [2e3, 1e5], "k_psi": [5e4, 1e5, 5e5]}, grid=True)
    assert g.shape == (2, 3)
    one = bifurcation_diagram(BASE.replace(k_y=1e5, k_psi=5e5), CONICAL)
    assert g.lowest_speed[1, 2] == one.lowest_speed and g.hopf_speed[1, 2] == one.hopf_speed
    with pytest.raises(ValueError, match="equal lengths"):
        parameter_study(BASE, CONICAL, {"k_y": [2e3, 1e5], "k_psi": [5e4]})
    with pytest.raises(ValueError, match="nothing to vary"):
        parameter_study(BASE, CONICAL)
    with pytest.raises(ValueError, match="unknown method"):
        parameter_study(BASE, CONICAL, {"k_y": [2e3]}, method="eigen")


@pytest.mark.parametrize("method", ["harmonic-balance", "nyquist"])
def test_other_routes_sweep_and_agree(method):
    vary = {"k_psi": [5e4, 5e5]}
    cf = parameter_study(BASE, CONICAL, vary, conicity_df="sidf")
    other = parameter_study(BASE, CONICAL, vary, conicity_df="sidf", method=method)
    assert isinstance(other.diagrams, tuple) and len(other.diagrams) == 2
    for k in ("hopf_speed", "fold_speed", "lowest_speed"):
        np.testing.assert_allclose(getattr(other, k), getattr(cf, k), rtol=1e-9)
    assert list(other.fold_at) == list(cf.fold_at)


def test_report_studies_have_the_report_ranges():
    r = REPORT_STUDIES
    assert (min(r["k_y"].vary["k_y"]), max(r["k_y"].vary["k_y"])) == (2e3, 1e5) and r["k_y"].base == {"k_psi": 1e5}
    assert (min(r["k_psi"].vary["k_psi"]), max(r["k_psi"].vary["k_psi"])) == (5e4, 5e5)
    assert r["k_psi"].base == {"k_y": 5e4}
    assert r["creep"].vary["f_L"] == r["creep"].vary["f_T"]
    assert (min(r["creep"].vary["f_L"]), max(r["creep"].vary["f_L"])) == (1e5, 4e6)
    m, W = np.array(r["mass"].vary["m"]), np.array(r["mass"].vary["W"])
    np.testing.assert_allclose(W, 32.2 * m, rtol=1e-15)
    assert r["axle-load"].vary["W"][1] - r["axle-load"].vary["W"][0] == pytest.approx(20000.0)
    with pytest.raises(ValueError, match="available"):
        report_study("nope")


def test_track_stiffness_barely_matters():
    s = report_study("k_track")
    assert np.ptp(s.fold_speed) / s.fold_speed.mean() < 1e-5
