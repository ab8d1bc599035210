"""Profile sources (:mod:`dfhunt.geometry.sources`): one reader, one pair path, same numbers everywhere.

Truth: the pair's ``r0`` and ``l`` computed by hand from the EN 15302 reference set-up (wheel
radius 460 mm, measuring circles 1500 mm apart, 304.8 mm per ft), put into the parameters
explicitly and run through :func:`linear_stability` / :func:`critical_speed_curve` — not
through the source's own :meth:`~ProfileSource.vehicle`; the polynomial forms against
:class:`PolynomialProfile` built directly; unit hints against the same table written in mm.
"""

import json

import numpy as np
import pytest

import dfhunt
from dfhunt.cli import main
from dfhunt.geometry import get_profile, profile_source
from dfhunt.geometry.builtin import get_profile_data
from dfhunt.wheelset import PolynomialProfile, get_preset, linear_stability

PAIR = "wheel=s1002,rail=uic60"
BY_HAND = {"r0": 460.0 / 304.8, "l": 750.0 / 304.8}


def run(args, capsys):
    code = main(args)
    out, err = capsys.readouterr()
    return code, out, err


@pytest.fixture(scope="module")
def pair():
    return profile_source(PAIR)


LBF = 4.4482216152605  # N per lbf (NIST)


@pytest.fixture(scope="module")
def preset_hopf_by_hand(pair):
    """The pair's r0 and l by hand, the preset's creep coefficients (--creep-coefficients preset)."""
    return linear_stability(get_preset("garg-base").replace(**BY_HAND), profile=pair.profile).critical_speed


@pytest.fixture(scope="module")
def hopf_by_hand(pair):
    """The pair's r0 and l by hand and its own creep coefficients (every command's default on a
    pair): Kalker's at y = 0 of its own rigid contact under the preset's W (lbf -> N), f_T = f11,
    f_L = f22 (S1002/UIC60 is a two-point contact there: both patches' sums)."""
    from dfhunt.geometry import contact_geometry, load_profile, pair_creep_coefficients

    base = get_preset("garg-base")
    g = contact_geometry(load_profile("s1002"), load_profile("uic60"), [0.0])
    pc = pair_creep_coefficients(g, base.W * LBF)
    own = base.replace(**BY_HAND, f_T=pc.f11 / LBF, f_L=pc.f22 / LBF)
    return linear_stability(own, profile=pair.profile).critical_speed


def test_the_forms_the_error_message_suggests_work_in_python(pair):
    assert get_profile("cone:0.05") == PolynomialProfile.cone(0.05, name="cone:0.05")
    assert get_profile("poly:0,0.05,0,2.5").coefficients == (0.0, 0.05, 0.0, 2.5)
    assert dfhunt.get_profile("garg-conical-new") == dfhunt.wheelset.get_profile("garg-conical-new")
    prof = dfhunt.get_profile(PAIR)
    np.testing.assert_array_equal(prof.y_grid, pair.profile.y_grid)
    assert prof.length_unit == "ft" and prof.max_amplitude == pytest.approx(12.0 / 304.8, rel=1e-12)
    assert get_profile(PAIR, "mm").max_amplitude == pytest.approx(12.0)


def test_a_pair_implies_the_setups_r0_and_l(pair):
    assert pair.kind == "pair" and (pair.r0, pair.l) == pytest.approx((BY_HAND["r0"], BY_HAND["l"]), rel=1e-15)
    params, said = pair.vehicle(get_preset("garg-base"))
    assert (params.r0, params.l) == (pair.r0, pair.l)
    assert said == ["r0 is the wheel radius on the measuring circle of the contact set-up (460 mm)",
                    "l is half the distance between the measuring circles (750 mm)"]
    kept, said = pair.vehicle(get_preset("garg-base").replace(r0=1.5), given={"r0"})
    assert kept.r0 == 1.5 and kept.l == pair.l and "r0 = 1.5 ft from `params`" in said[-1]
    assert any("EN 15302 set-up" in a for a in pair.assumptions)
    assert "r0=1.50919 ft" in repr(pair) and len(repr(pair)) < 200


def test_tables_and_polynomials_imply_nothing(tmp_path):
    table = tmp_path / "dr.csv"
    table.write_text("y,delta_r\n" + "".join(f"{y:g},{0.2 * y:g}\n" for y in range(-10, 11)))
    src = profile_source(table)
    assert src.kind == "delta-r-table" and src.r0 is None and src.l is None
    params, said = src.vehicle(get_preset("garg-base"))
    assert params == get_preset("garg-base") and "a Delta_r or contact table does not give them" in said[0]
    assert profile_source("cone:0.05").vehicle(get_preset("garg-base")) == (get_preset("garg-base"), [])


def test_creep_coefficients_have_a_slot_applied_like_r0_and_l(pair):
    src = pair.with_creep_coefficients({"f_L": 2.0e5, "f_T": 1.5e5}, "creep: computed for the test")
    params, _ = src.vehicle(get_preset("garg-base"))
    assert (params.f_L, params.f_T) == (2.0e5, 1.5e5) and src.assumptions[-1] == "creep: computed for the test"
    params, _ = src.vehicle(get_preset("garg-base"), given={"f_T"})
    assert (params.f_L, params.f_T) == (2.0e5, get_preset("garg-base").f_T)
    assert pair.creep_coefficients is None and src.to_dict()["creep_coefficients"] == {"f_L": 2.0e5, "f_T": 1.5e5}


@pytest.mark.parametrize("argv, key", [
    (["linear", "--profile", PAIR, "--json"], "critical_speed"),
    (["curve", "--profile", PAIR, "--amplitudes", "0", "--format", "json"], "V_cr"),
])
@pytest.mark.parametrize("which", ["pair", "preset"])
def test_every_command_takes_the_pairs_r0_and_l(argv, key, which, hopf_by_hand, preset_hopf_by_hand, capsys):
    code, out, err = run(argv + ["--creep-coefficients", which], capsys)
    assert code == 0, err
    d = json.loads(out)
    got = d[key] if key in d else d["columns"][key][0]
    expected, quoted = (hopf_by_hand, 142.529) if which == "pair" else (preset_hopf_by_hand, 140.622)
    assert got == pytest.approx(expected, rel=1e-10) and round(expected, 3) == quoted
    said = " ".join(d.get("assumptions", [])) + d.get("note", "")
    assert "measuring circle of the contact set-up (460 mm)" in said
    assert ("creep coefficients of the pair s1002 on uic60" in said) == (which == "pair")


def test_bifurcation_and_report_on_a_pair_say_and_use_it(hopf_by_hand, tmp_path, capsys):
    code, out, err = run(["bifurcation", "--profile", PAIR, "--conicity-df", "sidf", "--out",
                          str(tmp_path / "b")], capsys)
    assert code == 0, err
    s = json.loads((tmp_path / "b" / "summary.json").read_text())
    assert s["sidf"]["hopf_speed"] == pytest.approx(hopf_by_hand, rel=1e-9)
    assert "assumes: l is half the distance between the measuring circles (750 mm)" in out
    code, out, err = run(["report", "--profile", PAIR, "--amplitudes", "0.005:0.03:0.005", "--out",
                          str(tmp_path / "r")], capsys)
    assert code == 0, err
    assert f"{hopf_by_hand:.3f} ft/s" in out and "assumes: r0 is the wheel radius" in out
    assert json.loads((tmp_path / "r" / "summary.json").read_text())["parameters"]["r0"] == BY_HAND["r0"]


@pytest.mark.parametrize("spec, field", [("poly:0,0.05,,1", "a2"), ("poly:,0,0.05", "a0"),
                                         ("poly:0,0.05,", "a2"), ("poly:", "a0")])
def test_an_empty_poly_coefficient_is_an_error(spec, field, capsys):
    with pytest.raises(ValueError, match=f"`source` '{spec}': empty coefficient {field}"):
        get_profile(spec)
    code, out, err = run(["curve", "--profile", spec], capsys)
    assert code == 2 and out == "" and err.count("\n") == 1
    assert f"--profile '{spec}': empty coefficient {field}" in err


def test_a_long_poly_string_is_read_not_looked_up_as_a_file(capsys):
    spec = "poly:0,0.05," + ",".join(["0.0"] * 100)  # 312 characters: beyond a file name's 255
    assert len(spec) > 255 and get_profile(spec).degree == 1
    code, out, err = run(["linear", "--profile", spec, "--json"], capsys)
    assert code == 0, err
    cone = linear_stability(get_preset("garg-base"), profile=PolynomialProfile.cone(0.05)).critical_speed
    assert json.loads(out)["critical_speed"] == pytest.approx(cone, rel=1e-12)
    code, _, err = run(["curve", "--profile", "x" * 300], capsys)
    assert code == 2 and "Errno" not in err and "unknown profile" in err and err.count("\n") == 1


def _write_in_metres(tmp_path, name, y, z):
    f = tmp_path / name
    f.write_text("".join(f"{a / 1000:.9g} {b / 1000:.9g}\n" for a, b in zip(y, z)))
    return f


def test_a_delta_r_table_in_metres_gets_a_unit_hint(tmp_path, capsys):
    y = np.arange(-10.0, 10.5, 0.5)
    mm, m = tmp_path / "mm.csv", _write_in_metres(tmp_path, "m.csv", y, 0.1 * y)
    mm.write_text("".join(f"{a:g} {0.1 * a:g}\n" for a in y))
    with pytest.raises(ValueError, match="look like metres; pass unit='m'"):
        profile_source(m)
    np.testing.assert_allclose(profile_source(m, unit="m").profile.y_grid, profile_source(mm).profile.y_grid,
                               rtol=1e-12)
    code, _, err = run(["curve", "--profile", str(m)], capsys)
    assert code == 2 and "give --profile-unit m" in err and "unit='m'" not in err
    amps = ["--amplitudes", "0.005,0.01,0.02", "--format", "json"]
    a = run(["curve", "--profile", str(m), "--profile-unit", "m", *amps], capsys)
    b = run(["curve", "--profile", str(mm), *amps], capsys)
    assert a[0] == b[0] == 0
    np.testing.assert_allclose(json.loads(a[1])["columns"]["V_cr"], json.loads(b[1])["columns"]["V_cr"],
                               rtol=1e-12)
    code, _, err = run(["conicity", "--delta-r", str(m)], capsys)
    assert code == 2 and "give --profile-unit m" in err


def test_a_wheel_file_in_metres_in_a_pair(tmp_path, capsys):
    s1002 = get_profile_data("s1002")
    f = _write_in_metres(tmp_path, "wheel.txt", s1002.y, s1002.z)
    code, _, err = run(["linear", "--profile", f"wheel={f},rail=uic60"], capsys)
    assert code == 2 and "give --profile-unit m" in err and err.count("\n") == 1
    with pytest.raises(ValueError, match="pass unit='m'"):
        profile_source(f"wheel={f},rail=uic60")
    code, _, err = run(["contact", "--wheel", str(f), "--rail", "uic60"], capsys)  # one unit option everywhere
    assert code == 2 and "give --profile-unit m" in err
    ref = run(["linear", "--profile", PAIR, "--json"], capsys)
    got = run(["linear", "--profile", f"wheel={f},rail=uic60", "--profile-unit", "m", "--json"], capsys)
    assert got[0] == 0, got[2]
    assert json.loads(got[1])["critical_speed"] == pytest.approx(json.loads(ref[1])["critical_speed"], rel=1e-6)


from hypothesis import given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402


@settings(max_examples=60, deadline=None)
@given(coeffs=st.lists(st.floats(-1.0, 1.0, allow_nan=False), min_size=2, max_size=8),
       data=st.data())
def test_any_empty_poly_field_is_refused_and_a_full_one_is_read_exactly(coeffs, data):
    text = ",".join(repr(c) for c in coeffs)
    assert get_profile("poly:" + text).coefficients == tuple(coeffs)
    fields = text.split(",")
    i = data.draw(st.integers(0, len(fields)), label="where the empty field goes")
    holed = ",".join(fields[:i] + [" "] + fields[i:])
    with pytest.raises(ValueError, match=f"empty coefficient a{i}"):
        get_profile("poly:" + holed)
