"""dfhunt contact / dfhunt conicity: formats, units line, reference values, one-line errors."""

import csv
import io
import json
import subprocess
import sys

import numpy as np
import pytest

from dfhunt.cli import main
from dfhunt.geometry.builtin import profile_data_path
from dfhunt.geometry import en15302_tolerance, read_delta_r_table


def run(args, capsys):
    code = main(args)
    out, err = capsys.readouterr()
    return code, out, err


def rows(out):
    return list(csv.DictReader(io.StringIO("\n".join(l for l in out.splitlines() if not l.startswith("#")))))


def test_conicity_from_reference_delta_r_csv(data_dir, capsys):
    en = data_dir / "en15302"
    code, out, err = run(["conicity", "--delta-r", str(en / "en15302_E1_delta_r.csv"),
                          "--amplitudes", "1:7.5:0.1", "--method", "en15302", "--format", "csv"], capsys)
    assert code == 0 and err == ""
    assert out.splitlines()[0].startswith("# units: amplitude=mm, conicity=1")
    r = rows(out)
    assert len(r) == 66 and list(r[0])[:2] == ["amplitude", "conicity"]
    ref = np.loadtxt(en / "en15302_E1_conicity.csv", delimiter=",", skiprows=2)
    got = np.array([float(x["conicity"]) if x["valid"] == "true" else np.nan for x in r])
    ok = ref[:, 0] <= 6.8 + 1e-9
    assert np.all(np.abs(got[ok] - ref[ok, 1]) <= en15302_tolerance(ref[ok, 1]))
    assert all(x["valid"] == "false" and "out of range" in x["reason"] for x, o in zip(r, ok) if not o)


def test_conicity_from_profiles_json_and_harmonic(capsys):
    code, out, _ = run(["conicity", "--wheel", "en15302-r-uic519-b", "--rail", "en15302-s-uic519-a",
                        "--amplitudes", "2,4", "--method", "harmonic", "--format", "json"], capsys)
    assert code == 0
    d = json.loads(out)
    assert d["method"] == "harmonic" and d["units"]["conicity"] == "1"
    assert len(d["columns"]["conicity"]) == 2 and all(d["columns"]["valid"])


def test_contact_csv_and_table(capsys):
    wheel = str(profile_data_path("en15302-r-uic519-b"))  # a file path works as well as a name
    code, out, _ = run(["contact", "--wheel", wheel, "--rail", "en15302-s-uic519-a",
                        "--y", "-2:2:0.5", "--format", "csv"], capsys)
    assert code == 0
    assert out.startswith("# units: y=mm, delta_r=mm")
    r = rows(out)
    assert len(r) == 9 and list(r[0])[:2] == ["y", "delta_r"]
    # the R-UIC519-B tread is a 1:40 cone near the measuring circle: Delta_r = 0.05 y
    np.testing.assert_allclose([float(x["delta_r"]) for x in r], 0.05 * np.linspace(-2, 2, 9), atol=1e-6)
    code, out, _ = run(["contact", "--wheel", wheel, "--rail", "en15302-s-uic519-a",
                        "--y", "0,3", "--format", "table", "--roll", "--lateral-reference", "rail"],
                       capsys)
    assert code == 0 and "delta_r" in out and "[mm]" in out


def test_simpack_worn_wheel_contact(capsys):
    code, out, _ = run(["contact", "--wheel", str(profile_data_path("worn-high-mileage")), "--normalize-wheel",
                        "--rail", str(profile_data_path("uic60")), "--y", "0:1:0.5", "--format", "json"], capsys)
    assert code == 0 and json.loads(out)["units"]["y"] == "mm"


def test_output_file_not_overwritten(data_dir, tmp_path, capsys):
    f = tmp_path / "c.csv"
    args = ["conicity", "--delta-r", str(data_dir / "en15302" / "en15302_E2_delta_r.csv"),
            "--amplitudes", "1:2:1", "--format", "csv", "--output", str(f)]
    assert run(args, capsys)[0] == 0 and f.read_text().startswith("# units:")
    code, _, err = run(args, capsys)
    assert code == 2 and "exists" in err


@pytest.mark.parametrize("args, msg", [
    (["conicity", "--amplitudes", "1:2:1"], "give --delta-r"),
    (["conicity", "--delta-r", "missing.csv"], "not found"),
    (["conicity", "--delta-r", "x.csv", "--wheel", "w", "--rail", "r"], "not both"),
    (["conicity", "--delta-r", "x.csv", "--method", "regression"], "invalid choice"),
    (["conicity", "--delta-r", "x.csv", "--amplitudes=-1,2"], ">= 0"),
    (["contact", "--wheel", "nope.prw", "--rail", "nope.prr"], "not found"),
    (["contact", "--rail", "nope.prr"], "--wheel"),
])
def test_bad_input_one_line_exit_2(args, msg, capsys):
    code, out, err = run(args, capsys)
    assert code == 2
    assert len(err.strip().splitlines()) == 1 and msg in err and "Traceback" not in err


def test_bad_rail_inclination_and_subprocess(tmp_path):
    p = subprocess.run([sys.executable, "-m", "dfhunt.cli", "contact", "--wheel", "en15302-r-uic519-a",
                        "--rail", "en15302-s-uic519-a", "--rail-inclination", "1:0"],
                       capture_output=True, text=True)
    assert p.returncode == 2 and "denominator" in p.stderr and "Traceback" not in p.stderr
    bad = tmp_path / "dup.dat"
    bad.write_text("0 0\n10 1\n10 1\n20 2\n30 3\n")
    p = subprocess.run([sys.executable, "-m", "dfhunt.cli", "contact", "--wheel", str(bad),
                        "--rail", "en15302-s-uic519-a"], capture_output=True, text=True)
    assert p.returncode == 2 and "--drop-duplicates" in p.stderr


def test_conicity_from_profiles_on_the_reference_grid(data_dir, capsys):
    en = data_dir / "en15302"
    code, out, _ = run(["conicity", "--wheel", "en15302-r-uic519-a", "--rail", "en15302-s-uic519-a",
                        "--y", "-6.8:6.8:0.1", "--amplitudes", "3,6.8,7", "--format", "csv"], capsys)
    assert code == 0
    r = rows(out)
    ref = np.loadtxt(en / "en15302_E1_conicity.csv", delimiter=",", skiprows=2)
    for x in r[:2]:
        t = ref[np.isclose(ref[:, 0], float(x["amplitude"])), 1][0]
        assert abs(float(x["conicity"]) - t) <= en15302_tolerance(t)
    assert r[2]["valid"] == "false" and "beyond y = 6.8 mm" in r[2]["reason"]


def test_builtin_names_match_the_python_route(capsys):
    from dfhunt.cli.contact import BUILTIN_RAILS, BUILTIN_WHEELS
    from dfhunt.geometry.builtin import available_profile_data, get_profile_data
    from dfhunt.geometry.contact import contact_geometry

    assert sorted(BUILTIN_WHEELS) == available_profile_data("wheel")
    assert sorted(BUILTIN_RAILS) == available_profile_data("rail")
    code, out, _ = run(["contact", "--wheel", "s1002", "--rail", "uic60", "--y", "-2:2:1", "--format",
                        "json"], capsys)
    assert code == 0
    d = json.loads(out)
    g = contact_geometry(get_profile_data("s1002"), get_profile_data("uic60"), np.linspace(-2, 2, 5))
    np.testing.assert_allclose(d["columns"]["delta_r"], g.delta_r, rtol=0, atol=1e-12)
    assert d["wheel_right"] == "s1002" and d["notes"] == []


@pytest.mark.parametrize("command", ["contact", "conicity"])
def test_wheel_in_another_frame_is_refused_naming_the_option(command, capsys):
    # the measured file's origin is at its flange back (y = 3.9 .. 143 mm): taken as it is, every
    # contact row looked valid with r ~ 495 mm and Delta_r of the wrong sign
    worn, rail = str(profile_data_path("worn-high-mileage")), str(profile_data_path("uic60"))
    code, _, err = run([command, "--wheel", worn, "--rail", rail], capsys)
    assert code == 2 and len(err.strip().splitlines()) == 1
    assert "y = 0 lies outside the data [3.934, 143.4] mm" in err and "pass --normalize-wheel" in err
    code, out, _ = run([command, "--wheel", worn, "--rail", rail, "--normalize-wheel", "--format", "csv"]
                       + (["--y", "-1:1:1"] if command == "contact" else ["--amplitudes", "3"]), capsys)
    assert code == 0
    note = out.splitlines()[1]
    assert note.startswith("# ") and "normalized_wheel: flange back at y = 3.93414 mm" in note
    code, out, _ = run([command, "--wheel", worn, "--rail", rail, "--normalize-wheel", "--format", "json"]
                       + (["--y", "0"] if command == "contact" else ["--amplitudes", "3"]), capsys)
    assert any("normalized_wheel" in n for n in json.loads(out)["notes"])


def test_a_profile_given_as_delta_r_is_refused(capsys):
    code, _, err = run(["conicity", "--delta-r", str(profile_data_path("en15302-r-uic519-a")),
                        "--amplitudes", "3"], capsys)
    assert code == 2 and "looks like a wheel profile" in err and "--wheel FILE --rail FILE" in err
    code, _, err = run(["conicity", "--delta-r", str(profile_data_path("s1002")), "--amplitudes", "3"],
                       capsys)
    assert code == 2 and "SIMPACK header" in err


def test_flat_band_delta_r_through_the_cli(tmp_path, capsys):
    # Delta_r = 0 on |y| < 2 mm, 2 * 0.1 * (|y| - 2) beyond: conicity 0 inside the band, valid
    y = np.round(np.linspace(-10, 10, 201), 10)
    f = tmp_path / "band.csv"
    f.write_text("y,delta_r\n" + "\n".join(f"{a},{0.0 if abs(a) < 2 else 0.2 * (abs(a) - 2) * np.sign(a)}"
                                           for a in y))
    code, out, _ = run(["conicity", "--delta-r", str(f), "--amplitudes", "1,3", "--format", "csv"], capsys)
    assert code == 0 and "flat band" in out.splitlines()[1]
    r = rows(out)
    assert [x["valid"] for x in r] == ["true", "true"] and float(r[0]["conicity"]) == 0.0
    assert float(r[1]["conicity"]) == pytest.approx(0.1 / (1 + 4 / np.pi) ** 2, rel=1e-6)


# -- every profile source reaches the wheelset analyses from the CLI --------------------------------
Y_FT = [0.005, 0.01, 0.02, 0.03]  # ft (garg-base works in ft; the tables are in mm)
PAIR_Y = np.round(np.arange(-120, 121) * 0.1, 10)  # mm, the grid of --profile wheel=,rail=


def curve_json(profile, capsys):
    code, out, err = run(["curve", "--profile", profile, "--amplitudes", ",".join(map(str, Y_FT)),
                          "--format", "json"], capsys)
    assert code == 0, err
    return json.loads(out)


#: r0 and l of a wheel-rail pair's contact set-up (EN 15302: wheel radius 460 mm, measuring
#: circles 1500 mm apart), converted by hand: every command takes a pair's own r0 and l (issue 19;
#: they used to keep the preset's 1.5 ft and 2.5 ft, which only ``assess``/``study``/``fleet`` did not).
PAIR_R0_L = {"r0": 460.0 / 304.8, "l": 750.0 / 304.8}


def pair_creep(contact=None):
    """The pair's own creep coefficients (every command's default on a pair, issue 21): Kalker's at
    y = 0 of the rigid contact (default S1002/UIC60) under garg-base's W (lbf -> N, NIST), f_T =
    f11, f_L = f22 in lbf."""
    from dfhunt.geometry import contact_geometry, load_profile, pair_creep_coefficients
    from dfhunt.wheelset.parameters import get_preset

    if contact is None:
        contact = contact_geometry(load_profile("s1002"), load_profile("uic60"), [0.0])
    lbf = 4.4482216152605
    pc = pair_creep_coefficients(contact, get_preset("garg-base").W * lbf)
    return {"f_T": pc.f11 / lbf, "f_L": pc.f22 / lbf}


def python_curve(profile_mm, **changes):
    from dfhunt.wheelset.closed_form import critical_speed_curve
    from dfhunt.wheelset.parameters import get_preset

    return critical_speed_curve(get_preset("garg-base").replace(**changes), profile_mm.to_length_unit("ft"),
                                Y_FT)


@pytest.fixture(scope="module")
def s1002_uic60():
    from dfhunt.geometry.builtin import get_profile_data
    from dfhunt.geometry.contact import contact_geometry

    return contact_geometry(get_profile_data("s1002"), get_profile_data("uic60"), PAIR_Y).to_profile()


def test_curve_on_a_pair_of_names_and_of_files(s1002_uic60, capsys):
    ref = python_curve(s1002_uic60, **PAIR_R0_L, **pair_creep())
    assert ref.valid.all()
    d = curve_json("wheel=s1002,rail=uic60", capsys)
    np.testing.assert_allclose(d["columns"]["V_cr"], ref.V_cr, rtol=1e-12)
    # the unit conversion is explicit: the table's 12 mm reach is 12 / 304.8 ft, and it is said
    assert d["profile"]["length_unit"] == "ft"
    assert d["profile"]["max_amplitude"] == pytest.approx(12.0 / 304.8, rel=1e-12)
    assert any("converted from mm to ft" in n for n in d["profile"]["notes"])
    assert "mm converted to ft" in d["note"] and d["profile"]["gravity_model"] == "contact-angles"
    assert "r0 is the wheel radius on the measuring circle of the contact set-up (460 mm)" in d["note"]
    files = f"wheel={profile_data_path('s1002')},rail={profile_data_path('uic60')}"
    np.testing.assert_allclose(curve_json(files, capsys)["columns"]["V_cr"], ref.V_cr, rtol=1e-12)


@pytest.mark.parametrize("fmt", ["csv", "json"])
def test_curve_on_a_contact_table_written_by_dfhunt_contact(fmt, s1002_uic60, tmp_path, capsys):
    f = tmp_path / f"pair.{fmt}"
    code, _, _ = run(["contact", "--wheel", "s1002", "--rail", "uic60", "--y", "-12:12:0.1",
                      "--format", fmt, "--output", str(f)], capsys)
    assert code == 0
    d = curve_json(str(f), capsys)
    np.testing.assert_allclose(d["columns"]["V_cr"], python_curve(s1002_uic60).V_cr, rtol=1e-9)
    assert d["profile"]["gravity_model"] == "contact-angles"


def test_curve_on_a_delta_r_table(data_dir, capsys):
    from dfhunt.geometry.tabulated import TabulatedProfile

    f = data_dir / "en15302" / "en15302_E1_delta_r.csv"
    ref = python_curve(TabulatedProfile.from_delta_r(read_delta_r_table(f)))
    d = curve_json(str(f), capsys)
    ok = np.array(d["columns"]["valid"])
    assert ok.tolist() == ref.valid.tolist() and ok.sum() == 3  # 0.03 ft = 9.1 mm > 6.8 mm
    np.testing.assert_allclose(np.array(d["columns"]["V_cr"], dtype=float)[ok], ref.V_cr[ok], rtol=1e-12)
    assert d["profile"]["gravity_model"] == "delta-r-only"  # the approximation is stated


def test_curve_on_a_measured_wheel_needs_normalisation(capsys):
    from dfhunt.geometry.builtin import get_profile_data
    from dfhunt.geometry.contact import contact_geometry
    from dfhunt.geometry.profiles import read_profile

    worn = str(profile_data_path("worn-high-mileage"))
    code, _, err = run(["curve", "--profile", f"wheel={worn},rail=uic60"], capsys)
    assert code == 2 and "add ',normalize-wheel' to --profile" in err
    g = contact_geometry(read_profile(worn).normalized_wheel(), get_profile_data("uic60"), PAIR_Y)
    d = curve_json(f"wheel={worn},rail=uic60,normalize-wheel", capsys)
    np.testing.assert_allclose(d["columns"]["V_cr"],
                               python_curve(g.to_profile(), **PAIR_R0_L, **pair_creep(g)).V_cr, rtol=1e-12)
    assert any("normalized_wheel" in n for n in d["profile"]["notes"])


def test_limit_cycles_on_a_pair_match_the_python_route(s1002_uic60, capsys):
    from dfhunt.wheelset.hunting import hunting_limit_cycles
    from dfhunt.wheelset.parameters import get_preset

    code, out, err = run(["limit-cycles", "--profile", "wheel=s1002,rail=uic60", "--speed", "90",
                          "--json"], capsys)
    assert code == 0, err
    got = [c["amplitude"] for c in json.loads(out)["cycles"]]
    ref = hunting_limit_cycles(get_preset("garg-base").replace(**PAIR_R0_L, **pair_creep()),
                               s1002_uic60.to_length_unit("ft"), 90.0)
    assert len(got) == len(ref.cycles) >= 1
    np.testing.assert_allclose(got, [c.amplitude for c in ref.cycles], rtol=1e-10)


@pytest.mark.parametrize("profile, msg", [
    ("s1002", "is a built-in wheel profile, not a wheel-rail pair: give both, e.g. --profile "
              "wheel=s1002,rail=uic60"),
    ("uic60", "e.g. --profile wheel=s1002,rail=uic60"),
    ("s1002/uic60", "write a wheel-rail pair as --profile wheel=s1002,rail=uic60"),
    ("wheel=s1002", "needs wheel= and rail="),
    ("wheel=s1002,rail=uic60,gauge=1435", "unknown key 'gauge'"),
    ("wheel=uic60,rail=uic60", "built-in rail profile; a wheel is needed"),
    ("missing.csv", "not found"),
    ("s1003", "unknown profile 's1003'"),
])
def test_profile_source_errors(profile, msg, capsys):
    code, _, err = run(["curve", "--profile", profile], capsys)
    assert code == 2 and len(err.strip().splitlines()) == 1 and msg in err


def test_a_single_profile_file_is_not_a_pair(capsys):
    for name in ("en15302-r-uic519-a", "s1002"):
        code, _, err = run(["curve", "--profile", str(profile_data_path(name))], capsys)
        assert code == 2 and "--profile wheel=FILE,rail=FILE" in err
