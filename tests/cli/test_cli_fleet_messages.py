"""``dfhunt fleet`` refusals that name the user's mistake and its fix, in one line.

Truth: what the file system holds (a missing directory, a file where a directory should be,
a user's CSV that no fleet run wrote) and what the earlier run holds (one failed row, so a
``--resume --keep-failed`` keeps exactly one).
"""

from __future__ import annotations

import pytest

from dfhunt.cli import main
from dfhunt.studies import assess_fleet
from dfhunt.studies.fleet_results import read_fleet_results

RAIL = "uic60"


@pytest.fixture
def wheels(tmp_path):
    d = tmp_path / "w"
    assert main(["fleet", "synth", "--count", "2", "--seed", "3", "--out", str(d)]) == 0
    (d / "broken.prw").write_text("not a profile\n")
    return d


def fleet(wheels, out, *extra):
    return main(["fleet", "--wheels", str(wheels), "--rail", RAIL, "--out", str(out),
                 "--amplitudes", "21", "--workers", "1", *extra])


def one_line(capsys):
    out, err = capsys.readouterr()
    assert out == "" and err.count("\n") == 1 and err.startswith("dfhunt: error: "), err
    assert "Traceback" not in err and "dfhunt: error: dfhunt" not in err
    return err


def test_missing_output_directory_is_named_up_front(wheels, tmp_path, capsys):
    capsys.readouterr()
    out = tmp_path / "nonexist" / "X.csv"
    assert fleet(wheels, out) == 2
    err = one_line(capsys)
    assert f"its directory '{out.parent}' does not exist" in err and "mkdir" in err
    assert ".journal.tmp" not in err and "Errno" not in err
    assert not out.parent.exists()
    (tmp_path / "plain").write_text("x")
    assert fleet(wheels, tmp_path / "plain" / "X.csv") == 2
    assert "is not a directory" in one_line(capsys)
    with pytest.raises(FileNotFoundError, match="does not exist"):  # the Python route too
        assess_fleet(wheels, RAIL, out=out, workers=1)


@pytest.mark.parametrize("spelling", [["--creep", "she:0.3"], ["--creep=polach:0.2"]])
def test_creep_is_refused_with_the_reason(wheels, tmp_path, capsys, spelling):
    capsys.readouterr()
    assert fleet(wheels, tmp_path / "r.csv", *spelling) == 2
    err = one_line(capsys)
    assert "--creep is not an option of fleet" in err and "linear-creep" in err
    assert "dfhunt assess --wheel W --rail R --creep" in err and "invalid choice" not in err
    assert not (tmp_path / "r.csv").exists()


@pytest.mark.parametrize("text", ["a,b\n1,2\n", "a,b\n", "",
                                  # the right columns, but no provenance: not written by a fleet run
                                  "profile,status,reason,conicity_3mm,hopf_speed,hopf_kind,fold_speed,"
                                  "fold_amplitude,fold_at,lowest_speed,lowest_speed_amplitude,"
                                  "lowest_speed_at,max_amplitude\n"])
def test_resume_on_a_users_csv_never_suggests_force(wheels, tmp_path, capsys, text):
    mine = tmp_path / "mine.csv"
    mine.write_text(text)
    capsys.readouterr()
    assert fleet(wheels, mine, "--resume") == 2
    err = one_line(capsys)
    assert "is not a dfhunt fleet results file" in err and "another output path" in err
    assert "--force" not in err and "other settings" not in err
    assert mine.read_text() == text  # untouched


def test_resume_keep_failed_says_what_it_kept(wheels, tmp_path, capsys):
    out = tmp_path / "r.csv"
    assert fleet(wheels, out, "--quiet") == 0
    capsys.readouterr()
    assert fleet(wheels, out, "--quiet", "--resume", "--keep-failed") == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[:2] == ["3 profiles: 2 ok, 1 failed",
                         "kept 1 failed row(s) of the earlier run without retrying them "
                         "(--keep-failed; resume without it to compute them again)"]
    assert read_fleet_results(out).kept_failed == ()  # a fact about the run, not in the file
    assert fleet(wheels, out, "--quiet", "--resume") == 0  # retried: nothing kept
    assert "kept" not in capsys.readouterr().out
