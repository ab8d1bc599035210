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
