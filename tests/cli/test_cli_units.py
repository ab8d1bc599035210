"""Units on every CLI quantity, stated in the output; speeds in km/h too (issue 23, items 3 and 7).

Expected values are computed here from the definitions (1 ft = 0.3048 m, 1 km/h = 1/3.6 m/s,
1 ft = 304.8 mm), never copied from the program's output: a run with a unit must equal the
run with the numbers converted by hand.
"""

import json
import re
import warnings

import numpy as np
import pytest

from dfhunt.cli import main
from dfhunt.wheelset import get_preset, get_profile, hunting_limit_cycles
from dfhunt.wheelset.closed_form import critical_speed_curve
from dfhunt.wheelset.plausibility import ImplausibleValueWarning

KMH_TO_FTS = 1 / 3.6 / 0.3048        # ft/s per km/h
FTS_TO_KMH = 0.3048 * 3.6            # km/h per ft/s
MM_TO_FT = 1 / 304.8


def run(args, capsys):
    code = main(args)
    out, err = capsys.readouterr()
    return code, out, err


def test_bifurcation_speeds_in_kmh_equal_the_run_in_fts(tmp_path, capsys):
    code, out, err = run(["bifurcation", "--speeds", "180:200:10km/h", "--conicity-df", "sidf",
                          "--out", str(tmp_path / "kmh")], capsys)
    assert code == 0, err
    by_hand = ",".join(repr(v * KMH_TO_FTS) for v in (180, 190, 200))
    code, out_fts, err = run(["bifurcation", "--speeds", by_hand, "--conicity-df", "sidf",
                              "--out", str(tmp_path / "fts")], capsys)
    assert code == 0, err
    kmh = json.loads((tmp_path / "kmh" / "summary.json").read_text())
    fts = json.loads((tmp_path / "fts" / "summary.json").read_text())
    a, b = kmh["sidf"]["speed_table"], fts["sidf"]["speed_table"]
    assert [r["speed"] for r in a] == pytest.approx([r["speed"] for r in b], rel=1e-14)
    assert [r["verdict"] for r in a] == [r["verdict"] for r in b]
    assert [r["regime"] for r in a] == [r["regime"] for r in b]
    # the conversion is in the output: JSON and a text line, not only on stderr
    assert kmh["converted"]["--speeds"]["from"] == "km/h" and kmh["converted"]["--speeds"]["to"] == "ft/s"
    assert kmh["converted"]["--speeds"]["factor"] == pytest.approx(KMH_TO_FTS, rel=1e-14)
    assert "converted" not in fts
    assert "units: --speeds given in km/h, converted to ft/s" in out
    assert "units:" not in out_fts
    # every speed of the text in ft/s and in km/h: the table's speeds are 180, 190, 200 km/h
    for v in (180, 190, 200):
        assert f"  V = {v * KMH_TO_FTS:g} ft/s ({v:.1f} km/h): " in out
    hopf = kmh["sidf"]["hopf_speed"]                        # the unrounded value
    assert f"sidf: Hopf {hopf:.4f} ft/s ({hopf * FTS_TO_KMH:.1f} km/h)" in out


def test_orbit_speed_in_kmh_equals_the_run_in_fts(capsys):
    code, out, err = run(["orbit", "--speed", "200km/h", "--conicity-df", "sidf", "--json"], capsys)
    assert code == 0, err
    code, out2, err = run(["orbit", "--speed", repr(200 * KMH_TO_FTS), "--conicity-df", "sidf",
                           "--json"], capsys)
    assert code == 0, err
    a, b = json.loads(out), json.loads(out2)
    assert a["speeds"] == pytest.approx(b["speeds"], rel=1e-14)
    assert [o["amplitude"] for o in a["orbits"]] == pytest.approx([o["amplitude"] for o in b["orbits"]],
                                                                 rel=1e-9)
    assert a["converted"]["--speed"]["factor"] == pytest.approx(KMH_TO_FTS, rel=1e-14)
    assert "converted" not in b
    code, out, _ = run(["orbit", "--speed", "200km/h", "--conicity-df", "sidf"], capsys)
    assert "units: --speed given in km/h, converted to ft/s" in out
    assert f"# V = {200 * KMH_TO_FTS:g} ft/s (200.0 km/h): centred wheelset" in out


def test_max_amplitude_with_a_unit(capsys):
    # 56.388 mm = 0.185 ft exactly (0.185 * 304.8)
    code, out, err = run(["curve", "--profile", "cone:0.05", "--max-amplitude", "56.388mm",
                          "--amplitudes", "0.05,0.2", "--format", "json"], capsys)
    assert code == 0, err
    code, out2, err = run(["curve", "--profile", "cone:0.05", "--max-amplitude", "0.185",
                           "--amplitudes", "0.05,0.2", "--format", "json"], capsys)
    a, b = json.loads(out), json.loads(out2)
    assert a["profile"]["validity"] == pytest.approx([-0.185, 0.185], rel=1e-14)
    assert a["columns"]["valid"] == b["columns"]["valid"] == [True, False]
    assert "units: --max-amplitude 56.388mm = 0.185 ft (given in mm" in a["note"]
    assert "units:" not in b["note"]


def test_max_amplitude_with_a_wrong_unit_is_one_line(capsys):
    code, _, err = run(["curve", "--profile", "cone:0.05", "--max-amplitude", "5km/h"], capsys)
    assert code == 2
    assert err.strip().splitlines() == [err.strip()]
    assert "--max-amplitude: unit 'km/h' is not a unit of ft" in err
    code, _, err = run(["curve", "--profile", "cone:0.05", "--max-amplitude", "abc"], capsys)
    assert code == 2 and "--max-amplitude" in err


def test_report_and_study_amplitudes_in_mm(tmp_path, capsys):
    # 15.24 mm = 0.05 ft, 30.48 mm = 0.1 ft
    code, out, err = run(["report", "--amplitudes", "15.24,30.48mm", "--out", str(tmp_path / "r")], capsys)
    assert code == 0, err
    code, out2, err = run(["report", "--amplitudes", "0.05,0.1", "--out", str(tmp_path / "r2")], capsys)
    assert code == 0, err
    s = json.loads((tmp_path / "r" / "summary.json").read_text())
    s2 = json.loads((tmp_path / "r2" / "summary.json").read_text())
    assert s["converted"]["--amplitudes"]["factor"] == pytest.approx(MM_TO_FT, rel=1e-14)
    assert "units: --amplitudes given in mm, converted to ft" in out
    lines = [ln for ln in out.splitlines() if ln.startswith("  report ")]
    assert lines and lines == [ln for ln in out2.splitlines() if ln.startswith("  report ")]
    # the report's speeds in km/h too: the Section 3 cone's critical speed
    m = re.search(r"critical speed +([0-9.]+) ft/s \(([0-9.]+) km/h\)", out)
    assert float(m.group(2)) == pytest.approx(float(m.group(1)) * FTS_TO_KMH, abs=0.06)
    code, out, err = run(["study", "--vary", "k_psi=5e4,5e5", "--amplitudes", "0:56.388:3.048mm",
                          "--json"], capsys)
    assert code == 0, err
    code, out2, err = run(["study", "--vary", "k_psi=5e4,5e5", "--amplitudes", "0:0.185:0.01",
                           "--json"], capsys)
    a, b = json.loads(out), json.loads(out2)
    assert a["converted"]["--amplitudes"]["from"] == "mm"
    assert [r["hopf_speed"] for r in a["rows"]] == pytest.approx([r["hopf_speed"] for r in b["rows"]],
                                                                 rel=1e-12)


def test_study_text_gives_speeds_in_kmh(capsys):
    code, out, err = run(["study", "--vary", "k_psi=5e4,5e5"], capsys)
    assert code == 0, err
    lines = [ln.split() for ln in out.splitlines() if not ln.startswith("#")]
    head = lines[0]
    # the km/h columns come last (the columns before them keep their places)
    assert head[-3:] == ["hopf_speed_km_h", "fold_speed_km_h", "lowest_speed_km_h"]
    assert lines[1][-3:] == ["[km/h]"] * 3
    for row in lines[2:]:
        for name, k in zip(("hopf_speed", "fold_speed", "lowest_speed"), row[-3:]):
            assert float(k) == pytest.approx(float(row[head.index(name)]) * FTS_TO_KMH, rel=1e-5)


def test_fleet_amplitudes_take_a_unit():
    from dfhunt.cli.fleet import _amplitudes

    conv = {}
    got = _amplitudes("0:3.048:1.524mm", get_preset("garg-base"), conv)
    assert got == pytest.approx([0.0, 0.005, 0.01], rel=1e-14, abs=0)
    assert conv["--amplitudes"]["from"] == "mm"
    assert _amplitudes("200", get_preset("garg-base"), {}) == 200           # a point count


def test_conicity_amplitudes_in_metres_equal_millimetres(data_dir, capsys):
    table = str(data_dir / "en15302" / "en15302_E1_delta_r.csv")
    code, out, err = run(["conicity", "--delta-r", table, "--amplitudes", "0.002,0.003m",
                          "--format", "json"], capsys)
    assert code == 0, err
    code, out2, _ = run(["conicity", "--delta-r", table, "--amplitudes", "2,3", "--format", "json"], capsys)
    a, b = json.loads(out), json.loads(out2)
    assert a["columns"]["conicity"] == pytest.approx(b["columns"]["conicity"], rel=1e-12)
    assert "units: --amplitudes given in m, converted to mm (x 1000)" in a["note"]


def test_curve_table_blanks_the_numbers_of_an_invalid_row(capsys):
    code, out, _ = run(["curve", "--amplitudes", "0.05,0.5"], capsys)
    assert code == 0
    rows = [ln.split() for ln in out.splitlines() if ln[:1] != "#"]
    head = rows[0]
    valid_row = next(r for r in rows[2:] if r[0] == "0.05")
    bad_row = next(r for r in rows[2:] if r[0] == "0.5")
    # the invalid row: its amplitude, '-' for every number, 'no' and the reason
    n = head.index("valid")
    assert bad_row[1:n] == ["-"] * (n - 1) and bad_row[n] == "no"
    assert "outside the profile's validity interval" in " ".join(bad_row[n + 1:])
    # the valid row keeps its numbers, with V_cr in km/h too
    v, k = float(valid_row[head.index("V_cr")]), float(valid_row[head.index("V_cr_km_h")])
    assert k == pytest.approx(v * FTS_TO_KMH, rel=1e-5)
    # the CSV keeps the row's numbers (valid = False says they mean nothing)
    code, out, _ = run(["curve", "--amplitudes", "0.05,0.5", "--format", "csv"], capsys)
    assert [ln.split(",")[0] for ln in out.splitlines() if ln[:1].isdigit()] == ["0.05", "0.5"]
    assert "V_cr_km_h" not in out


def test_python_curve_with_no_valid_row_warns():
    p, prof = get_preset("garg-base"), get_profile("garg-conical-new")
    with pytest.warns(UserWarning, match=r"no valid row .* \|y\| <= 0\.185 ft.*length_factor\('mm', 'ft'\)"):
        c = critical_speed_curve(p, prof, [5.0, 60.0])        # millimetres given to a preset in ft
    assert not np.any(c.valid)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        critical_speed_curve(p, prof, [0.05, 0.5])            # one valid row: no warning


def test_the_cli_curve_still_refuses_a_run_with_no_valid_row(capsys):
    code, _, err = run(["curve", "--amplitudes", "5:60:5"], capsys)
    assert code == 2 and "no valid row" in err and err.count("\n") == 1


def test_plausibility_names_the_option_on_the_cli_and_the_argument_in_python(capsys):
    # 1100 km/h > 1080 km/h, the limit
    code, _, err = run(["limit-cycles", "--speed", "1100km/h"], capsys)
    assert code == 0
    line = [ln for ln in err.splitlines() if "far outside" in ln]
    assert len(line) == 1
    assert line[0].startswith(f"dfhunt: warning: --speed 1100km/h: {1100 * KMH_TO_FTS:.3g} ft/s "
                              "(1.1e+03 km/h) is far outside")
    code, _, err = run(["linear", "--conicity", "5"], capsys)
    assert "warning: --conicity 5: 5 is far outside" in err
    with pytest.warns(ImplausibleValueWarning, match=r"^speed = 1e\+09 ft/s"):
        hunting_limit_cycles(get_preset("garg-base"), get_profile("garg-conical-new"), 1e9)


def test_linear_text_gives_the_speed_in_kmh(capsys):
    code, out, _ = run(["linear", "--json"], capsys)
    vc = json.loads(out)["critical_speed"]                  # the unrounded value
    code, out, _ = run(["linear"], capsys)
    assert f"{vc:.3f} ft/s ({vc * FTS_TO_KMH:.2f} km/h)" in out


def test_limit_cycles_and_set_state_their_conversions_in_the_output(capsys):
    code, out, err = run(["limit-cycles", "--speed", "200km/h", "--set", "k_y=5e4N/m", "--json"], capsys)
    assert code == 0, err
    d = json.loads(out)
    assert d["converted"]["--speed"]["factor"] == pytest.approx(KMH_TO_FTS, rel=1e-14)
    # 1 N/m = (1 / 4.4482216152605) lbf / (1 / 0.3048) ft
    k_y = 5e4 * 0.3048 / 4.4482216152605
    said = [s for s in d["assumptions"] if s.startswith("units: --set k_y=5e4N/m")]
    assert said == [f"units: --set k_y=5e4N/m = {k_y:.6g} lbf/ft (given in N/m, x {k_y / 5e4:.6g})"]
    code, out, _ = run(["limit-cycles", "--speed", "200km/h"], capsys)
    assert "# units: --speed given in km/h, converted to ft/s" in out


def test_orbit_branch_takes_a_speed_unit(capsys):
    code, _, err = run(["orbit", "--speed", "183", "--branch", "180:190N"], capsys)
    assert code == 2 and "--branch: unit 'N' is not a unit of ft/s" in err


def test_assess_max_amplitude_in_mm_equals_the_run_in_ft(capsys):
    # 91.44 mm = 0.3 ft exactly (0.3 * 304.8)
    args = ["assess", "--profile", "poly:0,0.05,0,2.5344", "--json"]
    code, out, err = run(args + ["--max-amplitude", "91.44mm"], capsys)
    assert code == 0, err
    code, out2, err = run(args + ["--max-amplitude", "0.3"], capsys)
    assert code == 0, err
    a, b = json.loads(out), json.loads(out2)
    assert a["geometry"]["max_amplitude"] == pytest.approx(0.3, rel=1e-14)
    assert a["hopf_speed"] == b["hopf_speed"]
    assert [a["describing_function"][v]["lowest_speed"] for v in ("report", "sidf")] == pytest.approx(
        [b["describing_function"][v]["lowest_speed"] for v in ("report", "sidf")], rel=1e-9)
    assert "units: --max-amplitude 91.44mm = 0.3 ft (given in mm, x 0.00328084)" in a["assumptions"]
    assert not any(s.startswith("units:") for s in b["assumptions"])


def test_curve_json_states_the_conversion(capsys):
    code, out, err = run(["curve", "--amplitudes", "15.24,30.48mm", "--format", "json"], capsys)
    assert code == 0, err
    d = json.loads(out)
    assert d["columns"]["Y1"] == pytest.approx([0.05, 0.1], rel=1e-14)     # 15.24 mm = 0.05 ft
    assert d["converted"] == {"--amplitudes": {"from": "mm", "to": "ft", "factor": pytest.approx(MM_TO_FT)}}
    code, out, _ = run(["curve", "--amplitudes", "0.05,0.1", "--format", "json"], capsys)
    assert "converted" not in json.loads(out)


def test_fleet_amplitudes_in_mm_and_the_summary_in_kmh(tmp_path, capsys):
    from dfhunt.studies.fleet._results import read_fleet_results

    wheels = tmp_path / "w"
    assert main(["fleet", "synth", "--count", "2", "--seed", "3", "--out", str(wheels)]) == 0
    by_hand = ",".join(repr(i * 0.5 * MM_TO_FT) for i in range(25))      # 0 .. 12 mm in ft
    code, out, err = run(["fleet", "--wheels", str(wheels), "--rail", "uic60", "--workers", "1",
                          "--quiet", "--amplitudes", "0:12:0.5mm", "--out", str(tmp_path / "mm.csv")],
                         capsys)
    assert code == 0, err
    code, out2, err = run(["fleet", "--wheels", str(wheels), "--rail", "uic60", "--workers", "1",
                           "--quiet", "--amplitudes", by_hand, "--out", str(tmp_path / "ft.csv")], capsys)
    assert code == 0, err
    a, b = read_fleet_results(tmp_path / "mm.csv"), read_fleet_results(tmp_path / "ft.csv")
    assert list(a.lowest_speed) == pytest.approx(list(b.lowest_speed), rel=1e-12, nan_ok=True)
    assert "units: --amplitudes given in mm, converted to ft" in out
    assert "units:" not in out2
    d = a.summary(0)["lowest_speed"]
    assert d["count"] == 2
    assert f"lowest_speed [km/h]: min {d['min'] * FTS_TO_KMH:.1f}" in out
    assert f"max {d['max'] * FTS_TO_KMH:.1f}" in out


def test_bifurcation_amplitudes_in_mm_equal_the_grid_in_ft(tmp_path, capsys):
    # 0.3048 mm = 0.001 ft, 56.388 mm = 0.185 ft: the same 186 points
    code, out, err = run(["bifurcation", "--amplitudes", "0:56.388:0.3048mm", "--conicity-df", "sidf",
                          "--out", str(tmp_path / "mm")], capsys)
    assert code == 0, err
    code, _, err = run(["bifurcation", "--amplitudes", "0:0.185:0.001", "--conicity-df", "sidf",
                        "--out", str(tmp_path / "ft")], capsys)
    assert code == 0, err
    a = json.loads((tmp_path / "mm" / "summary.json").read_text())
    b = json.loads((tmp_path / "ft" / "summary.json").read_text())
    assert a["sidf"]["hopf_speed"] == pytest.approx(b["sidf"]["hopf_speed"], rel=1e-12)
    assert a["sidf"]["lowest_speed"] == pytest.approx(b["sidf"]["lowest_speed"], rel=1e-9)
    assert len(a["sidf"]["folds"]) >= 1
    assert [f["speed"] for f in a["sidf"]["folds"]] == pytest.approx([f["speed"] for f in b["sidf"]["folds"]],
                                                                     rel=1e-9)
    assert a["converted"]["--amplitudes"]["factor"] == pytest.approx(MM_TO_FT, rel=1e-14)
    assert "units: --amplitudes given in mm, converted to ft" in out
