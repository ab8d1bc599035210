"""Creep saturation in the stability assessment, its exact speeds and the parameter studies.

Truth, each from another route than the one under test:

* mu -> infinity: ``she:1e9`` goes through the vector harmonic balance, linear creep through
  the report's closed form; their speeds must agree;
* the exact fold of the saturated model: :func:`dfhunt.studies.exact_fold` (shooting on the
  saturated equations, a saddle-node with a Floquet multiplier 1) and the value measured
  independently by ``benchmarks/bench_creep.py`` (orbit_branch + fold_orbit from 183 ft/s,
  187.885 ft/s at mu = 0.3, quoted in docs/creep.md); the describing-function fold (187.93)
  must lie within 0.1 % of it;
* the Hopf speed with saturation: the centred wheelset's linear stability on the profile
  linearised at y = 0 (eigenvalues, no describing function), since S'(0) = 1;
* a study's members: :func:`dfhunt.wheelset.bifurcation_diagram` of each member alone.
"""

import math

import numpy as np
import pytest

from dfhunt.studies import assess, exact_fold, parameter_study
from dfhunt.studies.parameter_studies import ROW_KEYS, diagram_row
from dfhunt.wheelset import bifurcation_diagram, get_preset, get_profile, linear_stability
from dfhunt.wheelset.creep import describe_creep
from dfhunt.wheelset.creep._balance import REFUSED_ROUTES

BASE = get_preset("garg-base")
RIGID = BASE.replace(k_track=math.inf)
CONICAL = get_profile("garg-conical-new")
#: A coarse grid (0.5 mm-ish steps in ft) keeps the harmonic balance to a few seconds per diagram.
AMPS = np.linspace(0.0, 0.185, 371)
#: The exact fold at mu = 0.3 (ft/s), measured by benchmarks/bench_creep.py (docs/creep.md).
EXACT_FOLD_MU_03 = 187.885


@pytest.fixture(scope="module")
def she03():
    return assess(BASE, CONICAL, creep="she:0.3", amplitudes=AMPS)


@pytest.fixture(scope="module")
def exact_fold_03():
    return exact_fold(RIGID, CONICAL, creep="she:0.3")


def test_linear_creep_is_todays_closed_form_bit_for_bit():
    today = assess(BASE, CONICAL)
    for spec in ("linear", ("she", math.inf)):
        a = assess(BASE, CONICAL, creep=spec)
        assert a.describing_function == today.describing_function
        assert a.summary() == today.summary()
        assert (a.hopf_speed, a.hopf_frequency) == (today.hopf_speed, today.hopf_frequency)
    assert today.to_dict()["creep"]["law"] == "linear"


def test_infinite_friction_limit_is_the_closed_form():
    linear = assess(BASE, CONICAL, amplitudes=AMPS)
    huge = assess(BASE, CONICAL, creep="she:1e9", amplitudes=AMPS)
    for v in ("report", "sidf"):
        a, b = huge.describing_function[v], linear.describing_function[v]
        for k in ("hopf_speed", "fold_speed", "fold_amplitude", "lowest_speed"):
            assert a[k] == pytest.approx(b[k], rel=1e-7), (v, k)
        assert (a["fold_at"], a["lowest_speed_at"]) == (b["fold_at"], b["lowest_speed_at"])
        assert "balance_end_amplitude" not in a
    assert huge.to_dict()["creep"]["mu"] == 1e9


def test_hopf_speed_does_not_move_with_saturation(she03):
    ref = linear_stability(BASE, profile=CONICAL)
    assert she03.hopf_speed == pytest.approx(ref.critical_speed, rel=1e-8)
    for r in she03.describing_function.values():
        assert r["hopf_speed"] == pytest.approx(ref.critical_speed, rel=1e-8)


def test_exact_fold_of_the_saturated_model(exact_fold_03):
    f = exact_fold_03
    assert f.speed == pytest.approx(EXACT_FOLD_MU_03, abs=2e-3)
    assert f.summary()["creep"]["law"] == "she" and f.summary()["creep"]["mu"] == 0.3
    # a saddle-node of cycles: one non-trivial Floquet multiplier is 1 there
    assert f.max_nontrivial_modulus == pytest.approx(1.0, abs=0.05)
    # the linear-creep fold is lower (185.14 by the SIDF): saturation does move the fold
    assert f.speed > 186.0


def test_assessed_fold_is_within_the_exact_fold(she03, exact_fold_03):
    s = she03.describing_function["sidf"]
    assert s["fold_at"] == "fold"
    assert s["fold_speed"] == pytest.approx(exact_fold_03.speed, rel=1e-3)
    assert s["fold_amplitude"] == pytest.approx(exact_fold_03.amplitude, rel=0.02)
    # the lowest speed with a cycle is the balance's minimum fold (docs/creep.md: 178.6 ft/s)
    assert s["lowest_speed_at"] == "fold" and 177.0 < s["lowest_speed"] < 180.0


def test_a_balance_that_ends_inside_the_validity_is_flagged_not_taken_as_the_fold(she03):
    d = she03.diagrams["sidf"]
    r = she03.describing_function["sidf"]
    ends = np.flatnonzero(d.valid)
    assert d.amplitude[ends[-1]] < CONICAL.max_amplitude            # the balance stops short
    assert r["balance_end_amplitude"] == d.amplitude[ends[-1]]
    assert r["balance_end_speed"] > 2 * r["fold_speed"]              # a steep climb, not a fold
    assert "its branch ends inside the validity" in she03.summary()


def test_the_assessment_records_the_creep_model(she03):
    d = she03.to_dict()
    assert d["creep"] == describe_creep("she:0.3")
    text = she03.summary()
    assert text.splitlines()[1].startswith("creep law she, mu = 0.3")
    assert any(a.startswith("creep law she, mu = 0.3") for a in she03.assumptions)
    assert set(ROW_KEYS) <= set(d["describing_function"]["sidf"])


def test_default_friction_coefficient_is_said():
    a = assess(BASE, CONICAL, creep="she", conicity_df="sidf", amplitudes=AMPS)
    assert a.to_dict()["creep"]["mu"] == 0.3 and a.to_dict()["creep"]["mu_defaulted"]
    assert "mu = 0.3 (default friction coefficient: none given)" in a.summary()


def test_study_members_are_the_single_diagrams_and_the_base_member_is_the_assessment(she03):
    s = parameter_study(BASE, CONICAL, {"k_psi": [1e5, 2e5]}, conicity_df="sidf", creep="she:0.3",
                        amplitudes=AMPS)
    assert s.method == "harmonic-balance" and s.creep.label == "she:0.3"
    for i, (_, p) in enumerate(BASE.sweep(k_psi=[1e5, 2e5]).members()):
        d = bifurcation_diagram(p, CONICAL, conicity_df="sidf", amplitudes=AMPS, creep="she:0.3")
        np.testing.assert_array_equal(s.speed[i], d.speed)
        row = diagram_row(d)
        for k in ROW_KEYS:
            assert getattr(s, k)[i] == row[k], k
    base = she03.describing_function["sidf"]
    assert s.fold_speed[0] == base["fold_speed"] and s.lowest_speed[0] == base["lowest_speed"]
    assert s.to_dict()["creep"] == describe_creep("she:0.3")


def test_study_progress_and_infinite_friction_limit():
    calls = []
    vary = {"k_y": [2e4, 5e4]}
    huge = parameter_study(BASE, CONICAL, vary, conicity_df="sidf", creep="she:1e9", amplitudes=AMPS,
                           progress=lambda done, total: calls.append((done, total)))
    assert calls == [(1, 2), (2, 2)]
    closed = parameter_study(BASE, CONICAL, vary, conicity_df="sidf", amplitudes=AMPS)
    assert closed.method == "closed-form" and closed.to_dict()["creep"]["law"] == "linear"
    for k in ("hopf_speed", "fold_speed", "lowest_speed"):
        np.testing.assert_allclose(getattr(huge, k), getattr(closed, k), rtol=1e-7)


def test_study_default_route_is_todays_closed_form():
    vary = {"k_psi": [5e4, 5e5]}
    a = parameter_study(BASE, CONICAL, vary)
    b = parameter_study(BASE, CONICAL, vary, method="closed-form", creep="linear")
    for k in ROW_KEYS:
        np.testing.assert_array_equal(getattr(a, k), getattr(b, k))


@pytest.mark.parametrize("method", ["closed-form", "nyquist"])
def test_routes_without_saturation_refuse_it_with_the_reason(method):
    with pytest.raises(ValueError, match="cannot include creep saturation") as exc:
        parameter_study(BASE, CONICAL, {"k_y": [2e4, 5e4]}, method=method, creep="she:0.3")
    assert REFUSED_ROUTES[method] in str(exc.value)
    with pytest.raises(ValueError, match="method"):
        parameter_study(BASE, CONICAL, {"k_y": [2e4, 5e4]}, method="guess")


@pytest.mark.slow
def test_exact_speeds_with_saturation_in_the_assessment(exact_fold_03):
    a = assess(BASE, CONICAL, creep="she:0.3", conicity_df="sidf", amplitudes=AMPS, exact=True)
    e = a.exact_result
    assert e.creep.label == "she:0.3" and e.to_dict()["creep"] == describe_creep("she:0.3")
    assert "creep law she, mu = 0.3" in e.note
    # the fold of the whole branch, refined on it, is the short-branch fold of exact_fold
    assert e.fold_at == "fold" and e.fold_speed == pytest.approx(exact_fold_03.speed, abs=2e-3)
    assert e.fold_speed == pytest.approx(EXACT_FOLD_MU_03, abs=2e-3)
    # every orbit of the branch solves the saturated equations (its creep model)
    assert all(o.creep.label == "she:0.3" for o in e.branch.orbits)
    assert e.hopf_kind == "supercritical"
    # the branch has an interior minimum below the fold: the exact lowest speed (unrefined)
    assert e.lowest_speed_at == "fold" and 176.0 < e.lowest_speed < 179.0
    err = a.exact["describing_function_error"]["sidf"]
    assert abs(err["fold_speed"]) < 1e-3
    # docs/creep.md: +0.025 % and -0.7 % against the exact fold; the branch's minimum 177.82 ft/s
    assert (round(100 * err["fold_speed"], 3), round(100 * err["fold_amplitude"], 1)) == (0.025, -0.7)
    assert round(e.lowest_speed, 2) == 177.82 and round(100 * err["lowest_speed"], 1) == 0.5
    assert "exact orbits" in a.summary()


def test_numbers_quoted_in_docs_creep(she03):
    # docs/creep.md, "The stability assessment and parameter studies": what the commands print
    r, s = she03.describing_function["report"], she03.describing_function["sidf"]
    assert (round(r["fold_speed"], 3), round(s["fold_speed"], 3)) == (187.660, 187.933)
    assert (round(r["fold_amplitude"], 4), round(s["fold_amplitude"], 4)) == (0.0941, 0.0781)
    assert (round(r["lowest_speed"], 2), r["lowest_speed_at"]) == (181.12, "hopf")
    assert (round(s["lowest_speed"], 2), s["lowest_speed_at"]) == (178.54, "fold")
    # the end climbs so steeply that its speed depends on the grid: 1160 ft/s at 0.1198 ft on the
    # default 2001 points (docs), 579 ft/s at 0.1195 ft on these 371
    assert s["balance_end_speed"] > 500 and 0.119 <= s["balance_end_amplitude"] <= 0.1198
    st = parameter_study(BASE, CONICAL, {"k_psi": [5e4, 2e5]}, conicity_df="sidf", creep="she:0.3",
                         amplitudes=AMPS)
    lin = parameter_study(BASE, CONICAL, {"k_psi": [5e4, 2e5]}, conicity_df="sidf", amplitudes=AMPS)
    # k_psi = 5e4 rises from the Hopf point to the balance end: no fold speed (NaN, not 170.938)
    assert math.isnan(st.fold_speed[0]) and round(st.fold_speed[1], 3) == 205.169
    assert round(st.hopf_speed[0], 3) == 170.938
    assert list(st.fold_at) == ["balance end", "fold"]
    assert list(st.lowest_speed_at) == ["hopf", "validity limit"]
    assert round(st.lowest_speed[1], 4) == 96.6985
    soft = st.diagram(0)
    assert soft.stable[soft.valid].all() and not soft.folds          # stable from Hopf to its end
    row = st.rows[0]
    assert 0.101 <= row["balance_end_amplitude"] <= 0.1014 and row["balance_end_speed"] > 500
    stiff, stiff_lin = st.diagram(1), lin.diagram(1)
    assert stiff.valid.all() and np.nanmax(np.abs(stiff.speed - stiff_lin.speed)) < 0.6
    assert [round(v, 3) for v in lin.fold_speed] == [174.828, 205.169]


@pytest.mark.slow
def test_exact_branch_beyond_the_minimum_quoted_in_docs_creep():
    # docs/creep.md: the exact branch's minimum at 177.04 ft/s, then unstable on its climb to at
    # least 222 ft/s and stable again from about 237 ft/s at 0.128 ft, short of the flange
    from dfhunt.wheelset import orbit_branch

    br = orbit_branch(RIGID, CONICAL, (170.0, 260.0), start=(0.12, 22.0), start_speed=185.0,
                      creep="she:0.3")
    i = int(np.argmin(br.speed))
    assert round(br.speed[i], 2) == 177.04
    climb = np.arange(i + 1, len(br))
    mid = climb[(br.speed[climb] > 180.0) & (br.speed[climb] < 223.0)]
    assert mid.size >= 4 and not br.stable[mid].any()
    high = climb[br.speed[climb] > 236.0]
    assert high.size and br.stable[high].all()
    assert np.all((br.amplitude[high] > 0.127) & (br.amplitude[high] < CONICAL.max_amplitude))


def test_plot_titles_name_the_creep_law(she03):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    h = she03.plot()
    assert h.axes[0, 0].get_title().endswith("(creep she:0.3)")
    plt.close(h.figure)
    s = parameter_study(BASE, CONICAL, {"k_psi": [2e5]}, conicity_df="sidf", creep="she:0.3",
                        amplitudes=AMPS)
    for draw in (s.plot, s.plot_peaks):
        h = draw()
        assert "creep she:0.3" in h.axes[0, 0].get_title()
        plt.close(h.figure)


def test_study_started_once_after_the_checks_and_assumptions_kept():
    calls = []
    said, conv = ["r0 from the set-up"], {"--amplitudes": {"from": "mm", "to": "ft", "factor": 0.00328084}}
    s = parameter_study(BASE, CONICAL, {"k_y": [2e4, 5e4]}, conicity_df="sidf", creep="she:0.3",
                        amplitudes=AMPS[::5], started=lambda n: calls.append(("started", n)),
                        progress=lambda done, total: calls.append((done, total)),
                        assumptions=said, converted=conv)
    assert calls == [("started", 2), (1, 2), (2, 2)]
    d = s.to_dict()
    assert list(d)[-2:] == ["assumptions", "converted"] and d["assumptions"] == said and d["converted"] == conv
    closed = parameter_study(BASE, CONICAL, {"k_y": [2e4, 5e4]}, started=lambda n: calls.append(n))
    assert "assumptions" not in closed.to_dict() and len(calls) == 3  # no loop, no start
