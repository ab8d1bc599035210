"""A curve with no valid row is an error naming the validity and the unit (issue 23, item 3)."""

from dfhunt.cli import main


def test_millimetres_given_to_the_ft_preset_are_refused_with_the_unit(capsys):
    assert main(["curve", "--amplitudes", "5:60:5"]) == 2
    err = capsys.readouterr()
    assert err.out == "" and len(err.err.strip().splitlines()) == 1
    assert "no valid row (outside the profile's validity interval |y| <= 0.185 ft" in err.err
    # 5 mm = 5 / 304.8 ft = 0.0164 ft; 60 mm = 0.1969 ft
    assert "in the preset's length unit, ft; as millimetres they would be 0.0164 .. 0.1969 ft" in err.err


def test_no_millimetre_hint_for_feet_beyond_the_validity(capsys):
    assert main(["curve", "--amplitudes", "0.5:0.6:0.05"]) == 2
    err = capsys.readouterr().err
    assert "no valid row" in err and "millimetres" not in err


def test_a_run_with_a_valid_row_still_prints(capsys):
    assert main(["curve", "--amplitudes", "0.05,0.5"]) == 0
    assert "outside the profile's validity" in capsys.readouterr().out
