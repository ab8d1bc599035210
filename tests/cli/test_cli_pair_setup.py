"""``study`` and ``assess`` on a wheel-rail pair use the same ``r0`` and ``l``: the contact set-up's.

Truth: the Hopf speed of the closed form computed in Python on parameters built by hand
(``r0 = 460 mm``, ``l = 750 mm`` converted with 304.8 mm/ft, the EN 15302 reference set-up
of the pair's contact), not through the CLI's helper; and, for ``--set``, the preset's values.
"""

import json

import pytest

from dfhunt.cli import main
from dfhunt.geometry import get_profile
from dfhunt.wheelset import bifurcation_diagram, get_preset

PAIR = "wheel=s1002,rail=uic60"


def run(args, capsys):
    code = main(args)
    out, err = capsys.readouterr()
    return code, out, err


@pytest.fixture(scope="module")
def pair_profile():
    return get_profile(PAIR, "ft")


def hopf(pair_profile, **changes):
    return bifurcation_diagram(get_preset("garg-base").replace(**changes), pair_profile).hopf_speed


def test_study_on_a_pair_uses_the_contact_setup_like_assess(pair_profile, capsys):
    by_hand = hopf(pair_profile, r0=460.0 / 304.8, l=750.0 / 304.8)
    preset = hopf(pair_profile)  # r0 = 1.5 ft, l = 2.5 ft: what study used to take
    assert round(by_hand, 3) == 140.622 and round(preset, 3) == 141.686
    code, out, _ = run(["study", "--profile", PAIR, "--creep-coefficients", "preset", "--vary", "k_y=50000", "--json"], capsys)
    assert code == 0
    d = json.loads(out)
    assert d["rows"][0]["hopf_speed"] == pytest.approx(by_hand, rel=1e-12)
    assert d["params"]["r0"] == pytest.approx(460.0 / 304.8) and d["params"]["l"] == pytest.approx(750.0 / 304.8)
    assert any("measuring circle of the contact set-up (460 mm)" in s for s in d["assumptions"])
    code, out, _ = run(["assess", "--profile", PAIR, "--creep-coefficients", "preset", "--conicity-df", "report", "--json"], capsys)
    assert code == 0 and json.loads(out)["hopf_speed"] == pytest.approx(d["rows"][0]["hopf_speed"], rel=1e-12)
    # the text header says which r0 and l it took
    code, out, _ = run(["study", "--profile", PAIR, "--creep-coefficients", "preset", "--vary", "k_y=50000"], capsys)
    assert code == 0
    assert "# r0 is the wheel radius on the measuring circle of the contact set-up (460 mm)" in out
    assert "# l is half the distance between the measuring circles (750 mm)" in out


def test_set_r0_and_l_win_and_are_said(pair_profile, capsys):
    code, out, _ = run(["study", "--profile", PAIR, "--creep-coefficients", "preset", "--vary", "k_y=50000", "--set", "r0=1.5",
                        "--set", "l=2.5", "--json"], capsys)
    assert code == 0
    d = json.loads(out)
    assert d["rows"][0]["hopf_speed"] == pytest.approx(hopf(pair_profile), rel=1e-12)
    assert sorted(s.split(" from --set")[0] for s in d["assumptions"]) == ["l = 2.5 ft", "r0 = 1.5 ft"]
    code, out, _ = run(["study", "--profile", PAIR, "--creep-coefficients", "preset", "--vary", "k_y=50000", "--set", "l=2.5"], capsys)
    assert code == 0 and "# l = 2.5 ft from --set (the contact set-up's is 750 mm)" in out
    assert "# r0 is the wheel radius on the measuring circle" in out


def test_a_table_keeps_the_presets_and_says_so(tmp_path, capsys):
    table = tmp_path / "dr.csv"
    table.write_text("y,delta_r\n" + "".join(f"{y:g},{0.2 * y:g}\n" for y in range(-10, 11)))
    code, out, err = run(["study", "--profile", str(table), "--vary", "k_y=50000", "--json"], capsys)
    assert code == 0, err
    d = json.loads(out)
    assert d["params"]["r0"] == 1.5 and d["params"]["l"] == 2.5
    assert any("r0 and l are the preset's (garg-base)" in s for s in d["assumptions"])


@pytest.mark.parametrize("command", ["assess", "study"])
def test_help_no_longer_says_the_presets_are_kept_for_a_pair(command, capsys):
    with pytest.raises(SystemExit):
        main([command, "--help"])
    text = " ".join(capsys.readouterr().out.split())
    assert "the preset's r0 and l are kept" not in text
    assert "measuring circle of the contact set-up (460 mm)" in text


def test_a_varied_l_is_the_rows_not_the_setups(pair_profile, capsys):
    code, out, _ = run(["study", "--profile", PAIR, "--creep-coefficients", "preset", "--vary", "l=2.5", "--json"], capsys)
    assert code == 0
    d = json.loads(out)
    assert d["rows"][0]["hopf_speed"] == pytest.approx(hopf(pair_profile, r0=460.0 / 304.8, l=2.5), rel=1e-12)
    assert [s.split(" (")[0] for s in d["assumptions"]] == [
        "r0 is the wheel radius on the measuring circle of the contact set-up"]
