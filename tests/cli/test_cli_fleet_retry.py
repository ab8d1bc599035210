"""``dfhunt fleet --resume`` retries the failed rows; ``--keep-failed`` keeps them."""

from __future__ import annotations

import io
import shutil

import pytest

from dfhunt.cli import main
from dfhunt.cli.fleet import ProgressBar
from dfhunt.studies.fleet import FleetProgress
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
