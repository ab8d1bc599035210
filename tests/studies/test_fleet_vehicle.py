"""``fleet --preset cooperrider-dytsi``: every wheelset of the bogie on each measured wheel.

A row's Hopf speed is the linear critical speed of the bogie on the pair's contact table with
the pair's r0, l and creep coefficients (eigenvalue bracketing: another route than the balance);
a wheel with a negative centred conicity has no Hopf point (NaN in an ok row, with the reason)."""

from __future__ import annotations

import math

import pytest

from dfhunt.cli import main
from dfhunt.geometry import pair_creep_coefficients, pair_source, read_profile
from dfhunt.studies.fleet import read_rail
from dfhunt.studies import read_fleet_results
from dfhunt.vehicle import get_vehicle, vehicle_linear_stability


@pytest.fixture(scope="module")
def rows(tmp_path_factory):
    d = tmp_path_factory.mktemp("fleet_vehicle")
    assert main(["fleet", "synth", "--count", "3", "--out", str(d / "w")]) == 0
    assert main(["fleet", "--preset", "cooperrider-dytsi", "--wheels", str(d / "w"), "--rail", "uic60",
                 "--amplitudes", "41", "--workers", "1", "--out", str(d / "r.csv"), "--quiet"]) == 0
    return read_fleet_results(d / "r.csv").rows()


def test_rows_against_the_linear_route(rows):
    rail = read_rail("uic60")
    checked = 0
    for row in rows:
        assert row["status"] == "ok"
        if not math.isfinite(row["hopf_speed"]):
            assert row["hopf_kind"] == "none" and "no Hopf point" in row["reason"]
            continue
        src = pair_source(read_profile(row["profile"], kind="wheel"), rail, length_unit="m")
        bogie = get_vehicle("cooperrider-dytsi")
        pc = pair_creep_coefficients(src.contact, bogie.parameters["W"])
        bogie = bogie.replace(r0=src.r0, l=src.l, f11=pc.f11, f22=pc.f22)
        lin = vehicle_linear_stability(bogie, profile=src.profile)
        assert row["hopf_speed"] == pytest.approx(lin.critical_speed, rel=1e-9)
        assert row["f11"] == pytest.approx(pc.f11, rel=1e-12)
        checked += 1
    assert checked >= 1
