"""The CLI where a saturated-creep balance ends inside the validity, and without a Hopf point."""

import csv
import json
import math

import pytest

from dfhunt.cli import main
from dfhunt.wheelset import get_preset
from dfhunt.wheelset.linear import profile_linearisation

GRID = "0:0.185:0.0025"


def run(args, capsys):
    code = main(args)
    out, err = capsys.readouterr()
    return code, out, err


def test_bifurcation_notes_the_balance_end_and_records_it(tmp_path, capsys):
    out = tmp_path / "bif"
    code, stdout, err = run(["bifurcation", "--creep", "she:0.3", "--conicity-df", "sidf",
                             "--amplitudes", GRID, "--out", str(out)], capsys)
    assert code == 0, err
    summary = json.loads((out / "summary.json").read_text())
    end = summary["sidf"]["balance_end"]
    lines = (out / "branches_sidf.csv").read_text().splitlines()
    assert lines[0].startswith("# units:") and lines[1] == "# creep: creep law she, mu = 0.3"
    rows = list(csv.DictReader(lines[2:]))
    valid = [r for r in rows if r["valid"] == "true"]
    # the end is the CSV's last valid row, and the row after it is inside the validity
    assert float(valid[-1]["amplitude"]) == end["amplitude"] and float(valid[-1]["speed"]) == end["speed"]
    nxt = rows[rows.index(valid[-1]) + 1]
    assert float(nxt["amplitude"]) < 0.185 and "outside the profile's validity" not in nxt["reason"]
    note = [ln for ln in stdout.splitlines() if "note: the harmonic balance ends" in ln]
    assert len(note) == 1 and f"Y = {end['amplitude']:.5g} ft" in note[0]
    last = summary["sidf"]["regimes"][-1]
    assert last["regime"] == "undetermined" and last["from"] == pytest.approx(end["speed"], rel=1e-12)
    assert "no bounded cycle" not in stdout
    assert ": undetermined (centre unstable)" in stdout


def test_linear_bifurcation_csv_has_no_creep_line(tmp_path, capsys):
    out = tmp_path / "lin"
    code, _, err = run(["bifurcation", "--conicity-df", "sidf", "--amplitudes", GRID, "--out", str(out)],
                       capsys)
    assert code == 0, err
    assert not (out / "branches_sidf.csv").read_text().splitlines()[1].startswith("#")
    assert json.loads((out / "summary.json").read_text())["sidf"]["balance_end"] is None


def test_limit_cycles_caveat_on_the_large_stable_cycle(capsys):
    code, out, err = run(["limit-cycles", "--speed", "183", "--creep", "she:0.3", "--conicity-df", "sidf",
                          "--amplitudes", "0:0.185:0.0005"], capsys)
    assert code == 0, err
    verdict = next(ln for ln in out.splitlines() if ln.startswith("# verdict:"))
    assert "disturbances grow to the stable cycle at Y = 0.1156 ft" in verdict  # docs/creep.md's case
    assert "Caveat (she:0.3): the stable cycle at Y = 0.1156 ft" in verdict
    assert "dfhunt orbit --speed 183 --creep she:0.3" in verdict


@pytest.fixture(scope="module")
def hollow(tmp_path_factory):
    out = tmp_path_factory.mktemp("fleet") / "W"
    assert main(["fleet", "synth", "--count", "6", "--seed", "1", "--out", str(out)]) == 0
    return out / "wheel_0001.prw"


def test_assess_without_a_linear_critical_speed_says_why(hollow, capsys):
    code, out, err = run(["assess", "--wheel", str(hollow), "--rail", "uic60"], capsys)
    assert code == 0, err
    assert "nan" not in out.split("assumes:")[0]
    line = out.split("linear critical speed (Hopf, Y1 -> 0):")[1].split("\n\n")[0]
    assert line.startswith(" none (centred conicity")
    assert "<= 0" in line and "every speed" in line
    assert "above it the centred running is unstable;" not in out
    code, out, err = run(["assess", "--wheel", str(hollow), "--rail", "uic60", "--json"], capsys)
    d = json.loads(out)
    assert d["hopf_speed"] is None
    assert d["hopf_note"] == d["checks"]["linear_routes"]["skipped"]
    # another route: the centred conicity of the profile the assessment used is <= 0
    alpha = float(d["hopf_note"].split("centred conicity ")[1].split(" ")[0])
    assert alpha <= 0 and math.isfinite(alpha)


def test_the_hollow_wheel_really_has_no_centred_conicity(hollow):
    # another route than the assessment's check: the rigid contact of the same pair, the slope of
    # its rolling-radius difference at y = 0 (half of it is the centred conicity)
    from dfhunt.geometry.builtin import load_profile
    from dfhunt.geometry.contact import contact_geometry

    g = contact_geometry(load_profile(str(hollow), kind="wheel"), load_profile("uic60", kind="rail"))
    prof = g.to_profile()
    h = 1e-3  # mm
    slope = (float(prof.delta_r(h)) - float(prof.delta_r(-h))) / (2 * h)
    assert slope <= 0
    params = get_preset("garg-base")
    assert params.units.length == "ft"
    assert profile_linearisation(params, prof.to_length_unit("ft"), ())[0] <= 0
