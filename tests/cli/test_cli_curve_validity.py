"""A curve with no valid row is an error naming the validity and the unit (issue 23, item 3)."""

import pytest

from dfhunt.cli import main


def test_millimetres_given_to_the_ft_preset_are_refused_with_the_unit(capsys):
    assert main(["curve", "--amplitudes", "5:60:5"]) == 2
    err = capsys.readouterr()
    assert err.out == "" and len(err.err.strip().splitlines()) == 1
    assert "no valid row (outside the profile's validity interval |y| <= 0.185 ft" in err.err
    # 5 mm = 5 / 304.8 ft = 0.0164 ft; 60 mm = 0.1969 ft
    assert "in the preset's length unit, ft; as millimetres they would be 0.0164 .. 0.1969 ft" in err.err
    assert "give the unit, --amplitudes 5:60:5mm" in err.err


def test_no_millimetre_hint_for_feet_beyond_the_validity(capsys):
    assert main(["curve", "--amplitudes", "0.5:0.6:0.05"]) == 2
    err = capsys.readouterr().err
    assert "no valid row" in err and "millimetres" not in err


def test_a_run_with_a_valid_row_still_prints(capsys):
    assert main(["curve", "--amplitudes", "0.05,0.5"]) == 0
    assert "outside the profile's validity" in capsys.readouterr().out


def test_amplitudes_with_a_unit_are_converted_and_said(capsys):
    # 1.524 mm = 0.005 ft, 3.048 mm = 0.01 ft (exactly: 1 ft = 304.8 mm)
    assert main(["curve", "--amplitudes", "1.524,3.048mm", "--format", "csv"]) == 0
    out = capsys.readouterr()
    assert "--amplitudes: mm converted to ft (x 0.00328084)" in out.err
    rows = [line.split(",")[0] for line in out.out.splitlines() if line[:1].isdigit()]
    assert [float(v) for v in rows] == [pytest.approx(0.005, rel=1e-12), pytest.approx(0.01, rel=1e-12)]


def test_speeds_and_set_values_with_units(capsys):
    assert main(["limit-cycles", "--speed", "200km/h"]) == 0
    out = capsys.readouterr().out
    assert "at V = 182.269 ft/s (200.0 km/h)" in out          # 200 / 3.6 / 0.3048 ft/s
    assert main(["limit-cycles", "--speed", "183.5", "--set", "k_y=5e4N/m", "--json"]) == 0
    assert "--set k_y: N/m converted to lbf/ft (x 0.0685218)" in capsys.readouterr().err
    assert main(["limit-cycles", "--speed", "200N"]) == 2
    assert "--speed: unit 'N' is not a unit of ft/s" in capsys.readouterr().err


def test_split_unit_keeps_exponents_in_the_number():
    from dfhunt.cli._numbers import split_unit

    assert split_unit("1e9") == ("1e9", "") and split_unit("1E-3mm") == ("1E-3", "mm")
    assert split_unit("1e9km/h") == ("1e9", "km/h") and split_unit("5e4N/m") == ("5e4", "N/m")
    assert split_unit("inf") == ("inf", "") and split_unit("1:10:0.5mm") == ("1:10:0.5", "mm")
