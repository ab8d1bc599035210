"""dfhunt contact --load (patches, units, stated material, one-line errors) and
--creep-coefficients pair|preset on assess and study."""

import csv
import io
import json
import math

import pytest

from dfhunt.cli import main
from dfhunt.cli._choices import CREEP_COEFFICIENT_SOURCES
from dfhunt.cli.contact import LOAD_COLUMNS, STEEL_DEFAULTS
from dfhunt.contact_mechanics import STEEL_POISSON, STEEL_YOUNGS_MODULUS
from dfhunt.geometry import CREEP_COEFFICIENT_SOURCES as SOURCES
from dfhunt.geometry import contact_geometry, load_profile, pair_creep_coefficients
from dfhunt.wheelset import get_preset

WORN = "wheel=worn-high-mileage,rail=uic60"
LBF = 4.4482216152605  # N per lbf (NIST)


def run(args, capsys):
    code = main(args)
    out, err = capsys.readouterr()
    return code, out, err


def test_literals_mirror_their_sources():
    assert CREEP_COEFFICIENT_SOURCES == tuple(sorted(SOURCES))
    assert STEEL_DEFAULTS == (STEEL_YOUNGS_MODULUS, STEEL_POISSON)


def test_contact_load_csv(capsys):
    code, out, _ = run(["contact", "--wheel", "worn-high-mileage", "--rail", "uic60", "--y", "-1,0,1",
                        "--load", "160e3", "--format", "csv"], capsys)
    assert code == 0
    lines = out.splitlines()
    units = dict(kv.split("=") for kv in lines[0][len("# units: "):].split(", "))
    assert units["a_right"] == "mm" and units["p0_left"] == "MPa" and units["f11_right"] == "N"
    assert units["f23_left"] == "N m" and units["normal_load_right"] == "N"
    assert "Young's modulus 2.1e+11 Pa, Poisson's ratio 0.28" in lines[1]
    rows = list(csv.DictReader(io.StringIO("\n".join(l for l in lines if not l.startswith("#")))))
    assert set(LOAD_COLUMNS) <= set(rows[0])
    mid = rows[1]
    assert float(mid["y"]) == 0.0 and mid["patch_valid"] == "true"
    # symmetric pair at y = 0: both wheels alike; vertical balance N cos(gamma) = W/2
    assert float(mid["f11_right"]) == pytest.approx(float(mid["f11_left"]), rel=1e-12)
    n = float(mid["normal_load_right"]) * math.cos(float(mid["contact_angle_right"]))
    assert n == pytest.approx(80e3, rel=1e-12)


def test_contact_without_load_unchanged(capsys):
    code, out, _ = run(["contact", "--wheel", "s1002", "--rail", "uic60", "--y", "0", "--format", "csv"],
                       capsys)
    assert code == 0 and "a_right" not in out and "curvature" not in out


def test_contact_two_point_row_shared(capsys):
    """S1002/UIC60 at y = 0 is a two-point contact: two patches per wheel, their loads' vertical
    components W/2, the sharing stated (multi-Hertzian; tests/geometry/test_contact_patch.py
    checks the split against Hertz's own approaches)."""
    code, out, _ = run(["contact", "--wheel", "s1002", "--rail", "uic60", "--y", "0", "--load", "160e3",
                        "--format", "json"], capsys)
    d = json.loads(out)
    c = d["columns"]
    assert code == 0 and c["patch_valid"] == [True] and c["f11_right"][0] > 0
    assert c["second_normal_load_right"][0] > 0 and c["second_a_left"][0] > 0
    g = contact_geometry(load_profile("s1002"), load_profile("uic60"), [0.0])
    vertical = (c["normal_load_right"][0] * math.cos(g.contact_angle_right[0])
                + c["second_normal_load_right"][0] * math.cos(g.contact_angle2_right[0]))
    assert vertical == pytest.approx(80e3, rel=1e-12)
    assert any("two-point contact (multi-Hertzian" in t for t in d["assumptions"])
    assert d["units"]["second_a_right"] == "mm" and d["units"]["second_f23_left"] == "N m"


@pytest.mark.parametrize("extra, words", [
    (["--load", "0"], "--load"), (["--load", "-3"], "--load"), (["--load", "abc"], "--load"),
    (["--load", "1e5", "--poisson", "0.55"], "--poisson"),
    (["--load", "1e5", "--youngs-modulus", "210"], "--youngs-modulus"),
    (["--poisson", "0.3"], "need --load"),
])
def test_contact_load_errors_one_line(extra, words, capsys):
    code, out, err = run(["contact", "--wheel", "s1002", "--rail", "uic60", "--y", "0", *extra], capsys)
    assert code == 2 and words in err and len(err.strip().splitlines()) == 1 and not out


def test_assess_pair_uses_its_own_creep_coefficients(capsys):
    code, out, _ = run(["assess", "--profile", WORN, "--conicity-df", "sidf", "--json"], capsys)
    assert code == 0
    pair = json.loads(out)
    code, out, _ = run(["assess", "--profile", WORN, "--conicity-df", "sidf", "--json",
                        "--creep-coefficients", "preset"], capsys)
    preset = json.loads(out)
    # the pair's: Kalker at y = 0 under the preset's W (lbf -> N), f_T = f11, f_L = f22, in lbf
    p = get_preset("garg-base")
    g = contact_geometry(load_profile("worn-high-mileage"), load_profile("uic60"), [0.0])
    pc = pair_creep_coefficients(g, p.W * LBF)
    said = " ".join(pair["assumptions"])
    assert f"f_L = {pc.f22 / LBF:g}, f_T = {pc.f11 / LBF:g} lbf" in said
    assert "creep coefficients of the pair" in said
    assert "creep coefficients of the pair" not in " ".join(preset["assumptions"])
    assert "f_L = 400000, f_T = 400000 lbf" in " ".join(preset["assumptions"])
    assert pair["describing_function"] != preset["describing_function"]


def test_assess_set_keeps_its_value(capsys):
    code, out, _ = run(["assess", "--profile", WORN, "--conicity-df", "sidf", "--json", "--set",
                        "f_L=3e5"], capsys)
    said = " ".join(json.loads(out)["assumptions"])
    assert code == 0 and "f_L = 300000" in said and "f_L from --set" in said


def test_assess_two_point_pair_uses_both_patches(capsys):
    """S1002/UIC60 (a two-point contact at y = 0) gets its own, finite creep coefficients: the sums
    of its two patches' (was refused)."""
    code, out, err = run(["assess", "--profile", "wheel=s1002,rail=uic60", "--conicity-df", "sidf",
                          "--json"], capsys)
    assert code == 0, err
    said = " ".join(json.loads(out)["assumptions"])
    g = contact_geometry(load_profile("s1002"), load_profile("uic60"), [0.0])
    pc = pair_creep_coefficients(g, get_preset("garg-base").W * LBF)
    assert pc.valid and pc.two_point and math.isfinite(pc.f11)
    assert f"f_L = {pc.f22 / LBF:g}, f_T = {pc.f11 / LBF:g} lbf" in said
    assert "two patches per wheel" in said


def test_study_pair(capsys):
    code, out, _ = run(["study", "--profile", WORN, "--vary", "k_y=50000"], capsys)
    assert code == 0 and "creep coefficients of the pair" in out


def test_fleet_rows_carry_the_patch_either_way(tmp_path):
    from dfhunt.studies import assess_fleet, synthetic_fleet

    paths = synthetic_fleet(1, 3, tmp_path)
    pre = assess_fleet(paths, "uic60", amplitudes=21, workers=1, creep_coefficients="preset").rows()[0]
    own = assess_fleet(paths, "uic60", amplitudes=21, workers=1).rows()[0]  # 'pair', as dfhunt fleet
    for k in ("f11", "f22", "a", "b", "normal_load"):
        assert pre[k] == own[k] and pre[k] > 0
    g = contact_geometry(load_profile(paths[0]), load_profile("uic60"), [0.0])
    pc = pair_creep_coefficients(g, get_preset("garg-base").W * LBF)
    assert own["f11"] == pytest.approx(pc.f11, rel=1e-12) and own["a"] == pytest.approx(pc.a, rel=1e-12)
    assert own["hopf_speed"] != pre["hopf_speed"]
    with pytest.raises(ValueError, match="creep_coefficients"):
        assess_fleet(paths, "uic60", workers=1, creep_coefficients="kalker")


def test_linear_on_a_bogie_puts_the_pairs_creep_on_every_wheelset(capsys):
    """linear --preset cooperrider-dytsi on a pair: f11, f22 of the pair (Kalker at y = 0 under the
    bogie's axle load W, N) on every wheelset, as the vehicle route given them by hand."""
    from dfhunt.geometry import get_profile
    from dfhunt.vehicle import get_vehicle, vehicle_linear_cross_check

    pair = "wheel=s1002,rail=uic60"
    code, out, err = run(["linear", "--preset", "cooperrider-dytsi", "--profile", pair, "--json"], capsys)
    assert code == 0, err
    d = json.loads(out)
    bogie = get_vehicle("cooperrider-dytsi")
    g = contact_geometry(load_profile("s1002"), load_profile("uic60"), [0.0])
    pc = pair_creep_coefficients(g, bogie.parameters["W"])
    assert pc.two_point and d["parameters"]["f11"] == pc.f11 and d["parameters"]["f22"] == pc.f22
    by_hand = bogie.replace(r0=0.46, l=0.75, f11=pc.f11, f22=pc.f22)
    r = vehicle_linear_cross_check(by_hand, profile=get_profile(pair, "m"))["eigenvalues"]
    assert d["critical_speed"] == pytest.approx(r.critical_speed, rel=1e-10)
    assert any("f11, f22 on every wheelset" in s for s in d["assumptions"])
    code, out, _ = run(["linear", "--preset", "cooperrider-dytsi", "--profile", pair, "--json",
                        "--creep-coefficients", "preset"], capsys)
    assert json.loads(out)["parameters"]["f11"] == bogie.parameters["f11"]  # DYTSI's 23.49 MN


@pytest.mark.parametrize("argv", [
    ["limit-cycles", "--speed", "90", "--json"],
    ["orbit", "--speed", "60", "--json"],  # below the Hopf speed: a short run
    ["bifurcation", "--conicity-df", "sidf", "--out", "{tmp}"],
])
def test_every_command_on_a_pair_states_its_creep(argv, capsys, tmp_path):
    for which in ("pair", "preset"):
        args = [a.replace("{tmp}", str(tmp_path / which)) for a in argv]
        code, out, err = run(args + ["--profile", WORN, "--creep-coefficients", which], capsys)
        assert code == 0, err
        said = "creep coefficients of the pair worn-high-mileage on uic60" in out
        assert said == (which == "pair")


def test_saturated_creep_takes_the_pairs_normal_load(capsys):
    """With a saturating creep law the Coulomb limit's N is the pair's normal load per wheel (both
    patches' on a two-point contact), in lbf."""
    code, out, err = run(["limit-cycles", "--profile", "wheel=s1002,rail=uic60", "--speed", "90",
                          "--creep", "polach", "--json"], capsys)
    assert code == 0, err
    g = contact_geometry(load_profile("s1002"), load_profile("uic60"), [0.0])
    pc = pair_creep_coefficients(g, get_preset("garg-base").W * LBF)
    assert pc.two_point
    assert f"{pc.normal_load / LBF:.6g}" in out
