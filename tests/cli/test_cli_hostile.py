"""What a hostile user types (issue 23): each mistake is one line on stderr, exit status 2,
saying what is wrong in the CLI's words (options, not Python arguments)."""

import os

import pytest

from dfhunt.cli import main


def error_of(args, capsys):
    code = main(list(args))
    out, err = capsys.readouterr()
    assert code == 2, (out, err)
    assert err.count("\n") == 1 and err.startswith("dfhunt: error: ")
    return err


@pytest.mark.parametrize("args", [["limit-cycles", "--speed", "-1e2"], ["limit-cycles", "--speed", "-1km/h"],
                                  ["limit-cycles", "--speed=-1e2"]])
def test_a_value_starting_with_minus_is_a_value(args, capsys):
    # argparse alone takes only plain negative numbers ('-1'); '-1e2' was "expected one argument"
    err = error_of(args, capsys)
    assert "--speed must be > 0 (ft/s)" in err and "expected one argument" not in err


def test_a_negative_range_is_a_value(capsys):
    err = error_of(["bifurcation", "--speeds", "-1:5:1", "--out", os.devnull + "-x"], capsys)
    assert "expected one argument" not in err


@pytest.mark.parametrize("typo, meant", [("--conicty", "--conicity"), ("--amplitdues", "--amplitudes")])
def test_a_misspelt_option_gets_did_you_mean(typo, meant, capsys):
    cmd = "linear" if meant == "--conicity" else "curve"
    err = error_of([cmd, typo, "0.1"], capsys)
    assert f"unrecognized arguments: {typo} 0.1 (did you mean {meant}?)" in err


def test_profile_paths_that_are_no_file_say_what_they_are(tmp_path, capsys):
    (tmp_path / "d").mkdir()
    os.symlink(tmp_path / "gone.csv", tmp_path / "link.csv")
    err = error_of(["linear", "--profile", str(tmp_path / "d")], capsys)
    assert "is a directory, not a file" in err and "unknown profile" not in err
    err = error_of(["linear", "--profile", str(tmp_path / "link.csv")], capsys)
    assert "is a symbolic link to" in err and "which does not exist" in err
    err = error_of(["linear", "--profile", os.devnull], capsys)
    assert "is a character device, not a regular file" in err
    err = error_of(["linear", "--profile", f"wheel={tmp_path / 'd'},rail=uic60"], capsys)
    assert "is a directory, not a file" in err
    err = error_of(["fleet", "--wheels", str(tmp_path / "link.csv"), "--rail", "uic60", "--out",
                    str(tmp_path / "r.csv")], capsys)
    assert err.startswith("dfhunt: error: --wheels: ") and "symbolic link" in err


def test_poly_coefficient_errors_name_the_coefficient(capsys):
    err = error_of(["linear", "--profile", "poly:0,0.05,nan"], capsys)
    assert "coefficient a2: NaN is not allowed" in err and "::" not in err


def test_resume_wording_names_the_option_once(tmp_path, capsys):
    from dfhunt.cli._wording import cli_wording

    text = cli_wording("an earlier run was interrupted. Resume it (resume=True, CLI: --resume) or delete "
                       "the journal", {"--resume"})
    assert text == "an earlier run was interrupted. Resume it (--resume) or delete the journal"
