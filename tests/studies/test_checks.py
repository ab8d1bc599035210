"""Cross-checks before printing: ``assess`` and ``parameter_study`` refuse what the linear routes contradict.

Truth: the Hopf speed of garg-base on garg-conical-new is recomputed here from the raw
parameters by the Routh-Hurwitz formula of the quartic (``V^2 = c d f / (d^2 + c^2 a0 - c d e)``,
written out below, not the library's) with ``K_g(0)`` from a finite difference of the profile's
gravitational force — an independent route to the report's 181.124 ft/s.  The refusals use
parameters the linear routes are known to disagree on (``f_T = 1e-15``: eigenvalues 0.28 ft/s,
Routh-Hurwitz none, closed form 147 ft/s), and a Hopf speed shifted on purpose.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from dfhunt.studies import assess, parameter_study
from dfhunt.studies import assessment as assessment_module
from dfhunt.studies import parameter_studies as study_module
from dfhunt.studies.checks import HOPF_LINEAR_RTOL, hopf_check, linear_routes_check
from dfhunt.wheelset import PolynomialProfile, get_preset, get_profile, linear_stability
from dfhunt.wheelset.linear import LINEAR_ROUTES_RTOL, linear_cross_check


@pytest.fixture(scope="module")
def base():
    return get_preset("garg-base")


@pytest.fixture(scope="module")
def wheel():
    return get_profile("garg-conical-new")


def hurwitz_speed(p, profile):
    """The Hopf speed by the Routh-Hurwitz formula, from the raw parameters (module docstring)."""
    h = 1e-6
    kg = (profile.gravitational_force(h, p.W, p.l) - profile.gravitational_force(-h, p.W, p.l)) / (2 * h)
    if math.isfinite(p.k_track):
        kg = kg * p.k_track / (kg + p.k_track)  # in series with the track
    ka = float(profile.yaw_gravitational_stiffness(0.0, p.W, p.l))
    alpha = (profile.delta_r(h) - profile.delta_r(-h)) / (2 * h) / 2  # Delta_r'(0)/2
    cL, cT = 2 * p.f_L / p.m, 2 * p.f_T * p.l**2 / p.C
    ky, kp = p.k_y + kg, p.k_psi - ka
    c, f = cL + cT, cL * cT
    d = cL * kp / p.C + cT * ky / p.m
    e = kp / p.C + ky / p.m
    a0 = ky * kp / (p.m * p.C) + 4 * p.f_T * p.f_L * p.l * alpha / (p.r0 * p.m * p.C)
    return math.sqrt(c * d * f / (d * d + c * c * a0 - c * d * e))


# -- the good cases are unchanged, and say they were checked -------------------------------

def test_assess_garg_base_keeps_the_report_numbers_and_records_its_checks(base, wheel):
    a = assess(base, wheel)
    assert round(a.hopf_speed, 3) == 181.124
    assert a.hopf_speed == pytest.approx(hurwitz_speed(base, wheel), rel=1e-7)
    assert [round(a.describing_function[v]["fold_speed"], 3) for v in ("report", "sidf")] == [184.094, 185.144]
    c = a.to_dict()["checks"]
    assert c["linear_routes"]["routes"] == ["eigenvalues", "routh-hurwitz", "closed-form"]
    assert c["linear_routes"]["relative_spread"] < 1e-12 and c["linear_routes"]["rtol"] == LINEAR_ROUTES_RTOL
    assert c["linear_routes"]["critical_speed"] == pytest.approx(hurwitz_speed(base, wheel), rel=1e-7)
    assert c["hopf_against_linear"]["relative_difference"] < 1e-12
    assert c["hopf_against_linear"]["rtol"] == HOPF_LINEAR_RTOL


def test_assess_real_geometry_agrees_far_inside_the_tolerance(base):
    from dfhunt.geometry import get_profile
    from dfhunt.geometry import ContactSetup
    from dfhunt.studies import params_for_contact

    p = params_for_contact(base, ContactSetup())
    a = assess(p, get_profile("wheel=s1002,rail=uic60"))
    c = a.checks
    assert c["linear_routes"]["relative_spread"] < 1e-12
    assert c["hopf_against_linear"]["relative_difference"] < 1e-12
    lin = linear_stability(p, profile=a.profile, method="routh-hurwitz").critical_speed
    assert a.hopf_speed == pytest.approx(lin, rel=1e-12)


def test_profile_without_kinematic_oscillation_is_not_refused(base):
    # Delta_r'(0) = 0: no linear critical speed (no Hopf point) and no route to cross-check
    a = assess(base, PolynomialProfile((0.0, 0.0, 0.0, 5.0), (-0.1, 0.1)))
    assert math.isnan(a.hopf_speed) and a.hopf_kind == "none"
    assert "centred conicity 0 <= 0" in a.checks["linear_routes"]["skipped"]
    assert a.checks["hopf_against_linear"]["with_hopf_point"] == 0


def test_study_keeps_its_numbers_and_records_checks(base, wheel):
    s = parameter_study(base, wheel, {"k_psi": [5e4, 5e5]})
    assert [round(v, 2) for v in s.fold_speed.tolist()] == [173.84, 270.64]
    for i, k_psi in enumerate((5e4, 5e5)):
        assert s.hopf_speed[i] == pytest.approx(hurwitz_speed(base.replace(k_psi=k_psi), wheel), rel=1e-7)
    c = s.to_dict()["checks"]
    assert c["hopf_against_linear"]["members"] == 2 and c["hopf_against_linear"]["relative_difference"] < 1e-12
    assert c["linear_routes"]["relative_spread"] < 1e-12


# -- the linear routes on a family with profile= (sweep and grid): the loop's numbers -------------

@pytest.mark.parametrize("family", [
    lambda p: p.sweep(W=[2500.0, 2898.0, 3500.0], l=[2.4, 2.5, 2.6]),
    lambda p: p.grid(m=[60.0, 90.0], k_track=[1e5, math.inf], W=[2500.0, 3500.0]),
])
def test_family_cross_check_is_the_loop_over_members(base, wheel, family):
    fam = family(base)
    results, spread = linear_cross_check(fam, profile=wheel)
    assert spread < 1e-12
    for m, r in results.items():
        assert np.shape(r.critical_speed) == fam.shape
        for idx, member in fam.members():
            single = linear_stability(member, profile=wheel, method=m).critical_speed
            assert r.critical_speed[idx] == pytest.approx(single, rel=1e-12)
            if m == "routh-hurwitz":
                assert single == pytest.approx(hurwitz_speed(member, wheel), rel=1e-7)
    assert isinstance(results["eigenvalues"].to_dict()["model_description"], str)


# -- refusals ------------------------------------------------------------------------------

def test_assess_refuses_parameters_the_routes_disagree_on(base, wheel):
    with pytest.raises(ValueError, match="linear-stability routes disagree") as e:
        assess(base.replace(f_T=1e-15), wheel)
    assert all(m in str(e.value) for m in ("eigenvalues", "routh-hurwitz", "closed-form"))


@pytest.mark.parametrize("method", ["closed-form", "harmonic-balance"])
def test_study_refuses_naming_the_member(base, wheel, method):
    with pytest.raises(ValueError, match=r"disagree for 1 of 2 members \(f_T = 1e-15: eigenvalues") as e:
        parameter_study(base, wheel, {"f_T": [1e-15, 4e5]}, method=method)
    assert "drop those values from the family" in str(e.value)


def test_study_names_at_most_three_members(base, wheel):
    values = [1e-15, 4e5, 1e-14, 1e-13, 1e-12]
    with pytest.raises(ValueError, match="for 4 of 5 members") as e:
        parameter_study(base, wheel, {"f_T": values})
    msg = str(e.value)
    assert msg.count("f_T = ") == 3 and "and 1 more" in msg and "f_T = 400000" not in msg


def test_grid_refusal_names_both_values(base, wheel):
    with pytest.raises(ValueError, match="for 2 of 4 members") as e:
        parameter_study(base, wheel, {"f_T": [1e-15, 4e5], "k_y": [1e3, 5e4]}, grid=True)
    assert "k_y = 1000, f_T = 1e-15" in str(e.value) and "k_y = 50000, f_T = 1e-15" in str(e.value)


def _shifted(real, factor):
    def check(params, profile=None, lateral_blocks=()):  # a HuntingModel alone, or params, profile
        out = real(params, profile, lateral_blocks)
        return dict(out, critical_speed=np.asarray(out["critical_speed"]) * factor)
    return check


def test_assess_refuses_a_hopf_speed_the_linear_speed_contradicts(base, wheel, monkeypatch):
    # a route that drifted by 1e-5 (ten times the tolerance): the diagram no longer agrees
    monkeypatch.setattr(assessment_module, "linear_routes_check", _shifted(linear_routes_check, 1 + 1e-5))
    with pytest.raises(ValueError, match=r"Hopf speed of the diagram disagrees .*diagram V\(0\) 181.124 ft/s"):
        assess(base, wheel)
    monkeypatch.setattr(assessment_module, "linear_routes_check", _shifted(linear_routes_check, 1 + 1e-7))
    assert round(assess(base, wheel).hopf_speed, 3) == 181.124  # within the tolerance


def test_study_refuses_hopf_speeds_the_linear_speeds_contradict(base, wheel, monkeypatch):
    monkeypatch.setattr(study_module, "linear_routes_check", _shifted(linear_routes_check, 1 - 1e-4))
    with pytest.raises(ValueError, match=r"for 2 of 2 members \(k_psi = 50000: diagram V\(0\)"):
        parameter_study(base, wheel, {"k_psi": [5e4, 5e5]})


def test_hopf_check_needs_both_or_neither(base):
    lin = {"critical_speed": 150.0, "relative_spread": 0.0}
    assert hopf_check(lin, 150.0 * (1 + 1e-9), base)["hopf_against_linear"]["relative_difference"] < 2e-9
    with pytest.raises(ValueError, match="diagram V\\(0\\) none, eigenvalues 150 ft/s"):
        hopf_check(lin, math.nan, base)
    with pytest.raises(ValueError, match="diagram V\\(0\\) 150 ft/s, eigenvalues none"):
        hopf_check({"critical_speed": math.inf}, 150.0, base)
    assert hopf_check({"critical_speed": math.inf}, math.nan, base)["hopf_against_linear"]["with_hopf_point"] == 0


# -- scales: a family is checked member by member, with the single set's limits -------------------

@pytest.mark.parametrize("values", [[1.0, 1e200], [1e200, 2.5], [2.5, 1e-40]])
def test_family_scales_are_the_members_scales(base, values):
    with pytest.raises(ValueError) as single:
        base.replace(l=next(v for v in values if v in (1e200, 1e-40)))
    with pytest.raises(ValueError) as fam:
        base.sweep(l=values)
    bad = next(v for v in values if v in (1e200, 1e-40))
    assert str(fam.value).startswith(f"`l` = {bad:g} ft (in the family's worst member, l = {bad:g}; 1 of 2")
    # the same quantity, value and working range as the single set's refusal
    assert str(single.value).split(" is too ")[1] == str(fam.value).split(" is too ")[1]


def test_grid_member_out_of_scale_on_one_axis_is_refused_naming_it(base):
    # l on one axis, k_y on the other: f_T l^2/C involves l only (it raised a numpy broadcast error)
    with pytest.raises(ValueError) as e:
        base.grid(l=[1e200, 2.5], k_y=[1e3, 2e3, 3e3])
    assert str(e.value).startswith("`l` = 1e+200 ft (in the family's worst member, l = 1e+200; 3 of 6 members")
    assert "l must lie in [3.00e-17, 3.00e+13] ft" in str(e.value)  # sqrt(1e-30 C/f_T), sqrt(1e30 C/f_T)
