"""The worn wheel's assessment with its own creep coefficients, as docs/geometry.md and the README
quote it: each fold speed checked by the three speed routes at its amplitude."""

from pathlib import Path

import numpy as np
import pytest

from dfhunt.geometry import (ContactSetup, contact_geometry, get_profile, load_profile,
                             pair_creep_coefficients, pair_source, with_pair_creep_coefficients)
from dfhunt.studies import assess
from dfhunt.studies.assessment import params_for_contact
from dfhunt.wheelset import get_preset
from dfhunt.wheelset.speed_at_amplitude import critical_speed_at_amplitude

ROOT = Path(__file__).resolve().parents[2]
LBF = 4.4482216152605  # N per lbf (NIST, exact by definition of the pound and g_n)


@pytest.fixture(scope="module")
def case():
    base = params_for_contact(get_preset("garg-base"), ContactSetup())
    g = contact_geometry(load_profile("worn-high-mileage"), load_profile("uic60"), [0.0])
    pc = pair_creep_coefficients(g, base.W * LBF)
    params, _ = pc.to_params(base)
    profile = get_profile("wheel=worn-high-mileage,rail=uic60", "ft")
    return base, params, pc, profile


def test_the_sources_route_gives_the_same_vehicle(case):
    base, params, _, _ = case
    src = pair_source(load_profile("worn-high-mileage"), load_profile("uic60"))
    own, _ = with_pair_creep_coefficients(src, get_preset("garg-base"))
    vehicle, _ = own.vehicle(get_preset("garg-base"))
    assert (vehicle.f_L, vehicle.f_T, vehicle.r0, vehicle.l) == (params.f_L, params.f_T, params.r0, params.l)
    kept, _ = own.vehicle(get_preset("garg-base"), given={"f_L"})
    assert kept.f_L == 4e5 and kept.f_T == params.f_T


def test_coefficients_in_lbf(case):
    base, params, pc, _ = case
    assert params.f_L * LBF == pytest.approx(pc.f22, rel=1e-14)
    assert params.f_T * LBF == pytest.approx(pc.f11, rel=1e-14)
    assert (round(params.f_L), round(params.f_T)) == (463756, 495030)
    assert (round(pc.a, 2), round(pc.b, 2), round(pc.normal_load)) == (3.05, 1.79, 6446)


@pytest.mark.parametrize("which, df, fold, lowest", [
    ("pair", "sidf", 143.53, 92.25), ("pair", "report", 128.90, 106.47),
    ("preset", "sidf", 142.96, 91.71), ("preset", "report", 128.34, 105.91)])
def test_speeds_by_three_routes(case, which, df, fold, lowest):
    base, params, _, profile = case
    p = params if which == "pair" else base
    a = assess(p, profile, conicity_df=df)
    row = a.describing_function[df]
    assert row["lowest_speed_at"] == "fold"
    for speed, amp, quoted in ((row["fold_speed"], row["fold_amplitude"], fold),
                               (row["lowest_speed"], row["lowest_speed_amplitude"], lowest)):
        assert round(speed, 2) == quoted
        # a fold is a point of V(Y): the three routes give its speed at its amplitude
        routes = [float(np.ravel(critical_speed_at_amplitude(p, profile, [amp], conicity_df=df,
                                                             method=m).speed)[0])
                  for m in ("closed-form", "harmonic-balance", "nyquist")]
        np.testing.assert_allclose(routes, speed, rtol=1e-7)


def test_the_docs_quote_them():
    geometry = " ".join((ROOT / "docs" / "geometry.md").read_text().split())
    assert "fold speed moves from 142.96 to 143.53 ft/s (SIDF; report DF 128.34 → 128.90)" in geometry
    assert "from 91.71 to 92.25 ft/s (SIDF; report DF 105.91 → 106.47)" in geometry
    readme = " ".join((ROOT / "README.md").read_text().split())
    assert "`f_L` = 463 756 and `f_T` = 495 030 lbf" in readme
    assert "from 142.96 to 143.53 ft/s and its lowest speed from 91.71 to 92.25 ft/s" in readme


@pytest.fixture(scope="module")
def s1002_case():
    base = params_for_contact(get_preset("garg-base"), ContactSetup())
    g = contact_geometry(load_profile("s1002"), load_profile("uic60"), [0.0])
    pc = pair_creep_coefficients(g, base.W * LBF)
    params, _ = pc.to_params(base)
    return base, params, pc, g, get_profile("wheel=s1002,rail=uic60", "ft")


def test_s1002_two_point_coefficients(s1002_case):
    """S1002/UIC60 at y = 0 under garg-base's W: a two-point contact (gap 0.0113 mm below the one
    patch's vertical approach), both patches' sums (tests/geometry/test_contact_patch.py checks the
    patches by hand)."""
    from dfhunt.contact_mechanics import hertz_contact

    base, params, pc, g, _ = s1002_case
    assert pc.valid and pc.two_point and round(float(g.second_gap_right[0]), 4) == 0.0113
    A, B = (v * 1e3 for v in g.relative_curvatures("right"))  # 1/mm -> 1/m
    N = base.W * LBF / 2 / np.cos(g.contact_angle_right[0])
    one = float(hertz_contact(A, B, N).approach[0]) * 1e3 / np.cos(g.contact_angle_right[0])
    assert g.second_gap_right[0] < one
    assert (round(params.f_T), round(params.f_L)) == (713542, 585843)
    assert (round(pc.a, 2), round(pc.b, 2), round(pc.normal_load - pc.second_normal_load)) == (2.24, 4.28, 6256)
    assert (round(pc.second_a, 2), round(pc.second_b, 2), round(pc.second_normal_load)) == (0.91, 0.63, 191)


@pytest.mark.parametrize("which, df, hopf, fold, lowest", [
    ("pair", "sidf", 142.53, 142.54, 64.55), ("pair", "report", 142.53, 142.91, 72.96),
    ("preset", "sidf", 140.62, 140.62, 63.07), ("preset", "report", 140.62, 140.99, 71.35)])
def test_s1002_speeds_by_independent_routes(s1002_case, which, df, hopf, fold, lowest):
    """The Hopf point is the linear critical speed (linear_stability, eigenvalues); the fold (the
    highest speed with a cycle, just above the Hopf point) and the lowest speed, at the 12 mm end of
    the grid, are the three speed routes' at their amplitudes (notebook 05 prints them)."""
    from dfhunt.wheelset import linear_stability

    base, params, _, _, profile = s1002_case
    p = params if which == "pair" else base
    row = assess(p, profile, conicity_df=df).describing_function[df]
    linear = linear_stability(p, profile=profile).critical_speed
    assert row["hopf_speed"] == pytest.approx(linear, rel=1e-9) and round(linear, 2) == hopf
    assert row["lowest_speed_at"] == "validity limit" and row["fold_at"] == "fold"
    for speed, amp, quoted in ((row["fold_speed"], row["fold_amplitude"], fold),
                               (row["lowest_speed"], row["lowest_speed_amplitude"], lowest)):
        routes = [float(np.ravel(critical_speed_at_amplitude(p, profile, [amp], conicity_df=df,
                                                             method=m).speed)[0])
                  for m in ("closed-form", "harmonic-balance", "nyquist")]
        np.testing.assert_allclose(routes, speed, rtol=1e-7)
        assert round(speed, 2) == quoted


def test_the_docs_quote_s1002():
    geometry = " ".join((ROOT / "docs" / "geometry.md").read_text().split())
    assert "give `f_T = f11` = 713 542 lbf and `f_L = f22` = 585 843 lbf" in geometry
    assert "2.24 × 4.28 mm under 6 256 N and 0.91 × 0.63 mm under 191 N" in geometry
    assert ("140.62 to 142.53 ft/s and its lowest speed (at the 12 mm end of the contact grid) from "
            "63.07 to 64.55 ft/s (SIDF; report DF 71.35 → 72.96)") in geometry
    readme = " ".join((ROOT / "README.md").read_text().split())
    assert "`f_L` = 585 843 and `f_T` = 713 542 lbf" in readme
    assert ("Hopf point moves from 140.62 to 142.53 ft/s and its lowest speed from 63.07 to 64.55 ft/s "
            "(SIDF; report DF 71.35 → 72.96 ft/s)") in readme
