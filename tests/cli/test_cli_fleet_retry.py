"""``dfhunt fleet --resume`` retries the failed rows; ``--keep-failed`` keeps them; refusals name
the user's mistake and its fix, in one line.

Truth: what the file system holds (a missing directory, a file where a directory should be,
a user's CSV that no fleet run wrote) and what the earlier run holds (one failed row, so a
``--resume --keep-failed`` keeps exactly one).
"""

from __future__ import annotations

import io
import shutil

import pytest

from dfhunt.cli import main
from dfhunt.cli.fleet import ProgressBar
from dfhunt.studies import assess_fleet
from dfhunt.studies.fleet import FleetProgress
from dfhunt.studies.fleet._results import read_fleet_results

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


def test_resume_retries_the_failed_row_and_says_so(wheels, tmp_path, capsys):
    out = tmp_path / "r.csv"
    assert fleet(wheels, out, "--quiet") == 0
    assert capsys.readouterr().out.startswith("3 profiles: 2 ok, 1 failed")
    shutil.copy(wheels / "wheel_0000.prw", wheels / "broken.prw")
    assert fleet(wheels, out, "--resume") == 0
    cap = capsys.readouterr()
    lines = cap.out.splitlines()
    assert lines[:2] == ["3 profiles: 3 ok, 0 failed",
                         "retried 1 failed row(s) of the earlier run: 1 now ok, 0 failed again"]
    progress = [ln for ln in cap.err.splitlines() if ln.startswith("fleet: ")]
    kept = "2 from the journal; 1 failed retried"
    assert progress[0].startswith(f"fleet: 2/3 done ({kept}, 0 now ok), 0 failed")
    assert progress[-1].startswith(f"fleet: 3/3 done ({kept}, 1 now ok), 0 failed")
    res = read_fleet_results(out)
    assert sorted(res.profile) == sorted(str(p) for p in wheels.glob("*.prw")) and all(res.ok)


def test_keep_failed_keeps_the_failure_and_needs_resume(wheels, tmp_path, capsys):
    out = tmp_path / "r.csv"
    assert fleet(wheels, out, "--quiet") == 0
    before = out.read_bytes()
    shutil.copy(wheels / "wheel_0000.prw", wheels / "broken.prw")
    capsys.readouterr()
    assert fleet(wheels, out, "--resume", "--keep-failed") == 0
    cap = capsys.readouterr()
    assert cap.out.startswith("3 profiles: 2 ok, 1 failed\n") and "retried" not in cap.out
    assert "fleet: 3/3 done (3 from the journal), 1 failed" in cap.err
    assert out.read_bytes() == before
    assert fleet(wheels, tmp_path / "other.csv", "--keep-failed") == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "--keep-failed applies to --resume only" in err


def test_resume_from_a_results_file_of_other_settings_is_one_line(wheels, tmp_path, capsys):
    out = tmp_path / "r.csv"
    assert fleet(wheels, out, "--quiet") == 0
    capsys.readouterr()
    assert fleet(wheels, out, "--quiet", "--resume", "--conicity-df", "report") == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "settings.conicity_df" in err and "--force" in err


def test_progress_text_with_retried_rows():
    buf = io.StringIO()
    ProgressBar(buf, tty=False)(FleetProgress(total=10, done=9, failed=1, resumed=7, elapsed=4.0,
                                              retried=3, recovered=1))
    # rate: 2 rows computed by this run in 4 s; 1 row left
    assert buf.getvalue() == ("fleet: 9/10 done (7 from the journal; 3 failed retried, 1 now ok), "
                              "1 failed, 0.50 profiles/s, ETA 0:00:02\n")


# -- refusals and what --keep-failed kept ----------------------------------------------------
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
