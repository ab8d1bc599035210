"""``dfhunt fleet`` and ``dfhunt fleet synth``: files, progress, summary, errors, Ctrl-C and --resume."""

from __future__ import annotations

import io
import json
import os
import signal
import subprocess
import sys
import time

import pytest

from dfhunt.cli import main
from dfhunt.cli.fleet import ProgressBar
from dfhunt.studies.fleet import FleetProgress, assess_fleet
from dfhunt.studies.fleet._results import read_fleet_results

RAIL = "uic60"                                   # built-in: UIC60 as installed (1:40)
AMPLITUDES = "21"


def canonical(rows) -> str:
    return json.dumps(sorted(rows, key=lambda r: r["profile"]), sort_keys=True)


@pytest.fixture(scope="module")
def wheels(tmp_path_factory):
    d = tmp_path_factory.mktemp("cli_fleet") / "w"
    assert main(["fleet", "synth", "--count", "5", "--seed", "7", "--out", str(d)]) == 0
    return d


@pytest.fixture(scope="module")
def api_rows(wheels):
    """The rows of the same fleet through the Python API, serially (with the CLI's default
    ``--creep-coefficients pair``; the Python default is ``'preset'``, today's rows)."""
    return canonical(assess_fleet(wheels, RAIL, amplitudes=int(AMPLITUDES), workers=1,
                                  creep_coefficients="pair").rows())


def test_synth_writes_profiles_and_refuses_to_overwrite(wheels, capsys):
    assert sorted(os.listdir(wheels)) == ["manifest.json"] + [f"wheel_{i:04d}.prw" for i in range(5)]
    capsys.readouterr()
    assert main(["fleet", "synth", "--count", "2", "--out", str(wheels)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "already holds a synthetic fleet" in err


def test_fleet_serial_csv_summary_progress_and_plot(wheels, api_rows, tmp_path, capsys):
    out, png = tmp_path / "r.csv", tmp_path / "h.png"
    status = main(["fleet", "--wheels", str(wheels), "--rail", RAIL, "--out", str(out),
                   "--amplitudes", AMPLITUDES, "--workers", "1", "--plot", str(png)])
    cap = capsys.readouterr()
    assert status == 0
    assert cap.out.startswith("5 profiles: 5 ok, 0 failed")
    assert "conicity_3mm: min" in cap.out and "lowest_speed [ft/s]" in cap.out
    progress = [ln for ln in cap.err.splitlines() if ln.startswith("fleet: ")]
    assert progress[0].startswith("fleet: 0/5 done") and progress[-1].startswith("fleet: 5/5 done, 0 failed")
    assert out.read_text().startswith("# units: profile=")
    assert png.stat().st_size > 0
    assert canonical(read_fleet_results(out).rows()) == api_rows
    # the same command again: refuses to replace the results (and would refuse the plot)
    assert main(["fleet", "--wheels", str(wheels), "--rail", RAIL, "--out", str(out),
                 "--workers", "1"]) == 2
    assert "refusing to overwrite" in capsys.readouterr().err


@pytest.mark.parametrize("argv, match", [
    (["fleet", "--rail", RAIL, "--out", "x.csv"], "--wheels"),
    (["fleet", "--wheels", "nowhere/*.prw", "--rail", RAIL, "--out", "x.csv"], "matches no file"),
    (["fleet", "--wheels", ".", "--rail", "no_rail.prr", "--out", "x.csv"], "not found"),
    (["fleet", "--wheels", ".", "--rail", "s1002", "--out", "x.csv"], "a rail is needed"),
    (["fleet", "--wheels", ".", "--rail", RAIL, "--out", "x.xlsx"], "suffix"),
    (["fleet", "--wheels", ".", "--rail", RAIL, "--out", "x.csv", "--set", "mass=3"], "unknown parameter"),
    (["fleet", "--wheels", ".", "--rail", RAIL, "--out", "x.csv", "--amplitudes", "1:2:0.5"], "starting at 0"),
    (["fleet", "--wheels", ".", "--rail", RAIL, "--out", "x.csv", "--workers", "0"], "workers"),
])
def test_errors_are_one_line_exit_2(argv, match, wheels, tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(wheels)
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("dfhunt: error:") and match in err


def test_without_dask_one_line_says_what_to_install(wheels, tmp_path, capsys, monkeypatch):
    monkeypatch.setitem(sys.modules, "dask.distributed", None)
    assert main(["fleet", "--wheels", str(wheels), "--rail", RAIL, "--out",
                 str(tmp_path / "r.csv"), "--workers", "2", "--quiet"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "pip install 'dfhunt[fleet]'" in err


#: Amplitudes of the Ctrl-C test: rows slow enough (a few tenths of a second each) that the
#: SIGINT sent after the second row reaches the run before the fifth (at 21 amplitudes a row
#: takes tens of milliseconds and the whole fleet could end between two polls).
SLOW_AMPLITUDES = "2001"


def test_ctrl_c_then_resume(wheels, tmp_path):
    """SIGINT to a running ``dfhunt fleet``; the rerun with --resume computes only the rest."""
    api_rows = canonical(assess_fleet(wheels, RAIL, amplitudes=int(SLOW_AMPLITUDES), workers=1,
                                      creep_coefficients="pair").rows())
    out = tmp_path / "r.parquet"
    journal = tmp_path / "r.parquet.journal"
    cmd = [sys.executable, "-m", "dfhunt.cli", "fleet", "--wheels", str(wheels), "--rail", RAIL,
           "--out", str(out), "--amplitudes", SLOW_AMPLITUDES, "--workers", "1"]
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and proc.poll() is None:
        if journal.exists() and len(journal.read_text().splitlines()) >= 3:   # header + 2 rows
            break
        time.sleep(0.01)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, err
    assert "--resume" in err and not out.exists()
    done = len(journal.read_text().splitlines()) - 1
    assert 2 <= done < 5
    rerun = subprocess.run(cmd + ["--resume"], capture_output=True, text=True, timeout=300)
    assert rerun.returncode == 0, rerun.stderr
    assert f"({done} from the journal)" in rerun.stderr
    res = read_fleet_results(out)
    assert sorted(res.profile) == sorted(str(wheels / f"wheel_{i:04d}.prw") for i in range(5))
    assert canonical(res.rows()) == api_rows
    assert not journal.exists()


def test_progress_bar_on_a_terminal_and_off_it():
    buf = io.StringIO()
    bar = ProgressBar(buf, tty=True)
    bar(FleetProgress(total=200, done=50, failed=3, resumed=0, elapsed=10.0))
    bar.close()
    text = buf.getvalue()
    assert text.startswith("\r[" + "#" * 7 + "." * 21 + "] 50/200 done, 3 failed, 5.00 profiles/s, ETA 0:00:30")
    assert text.endswith("\n")
    plain = io.StringIO()
    bar = ProgressBar(plain, tty=False)
    for done in range(0, 11):
        bar(FleetProgress(total=10, done=done, failed=0, resumed=0, elapsed=0.1 * done + 1e-9))
    lines = plain.getvalue().splitlines()
    assert lines[0].startswith("fleet: 0/10 done") and lines[-1].startswith("fleet: 10/10 done")
    assert len(lines) == 2           # plain lines are rate-limited: first and last here


#: Not imported to show the help of fleet or to refuse its arguments (parsing only).
NOT_FOR_PARSING = ("numpy", "scipy", "control", "matplotlib", "dask", "distributed", "pyarrow",
                   "dfhunt.studies", "dfhunt.geometry", "dfhunt.wheelset")


@pytest.mark.parametrize("args, status", [
    (["fleet", "--help"], 0), (["fleet", "synth", "--help"], 0),
    (["fleet", "--workers", "many"], 2), (["fleet", "synth", "--count", "3"], 2),
])
def test_parsing_fleet_imports_nothing_heavy(args, status, cli_probe):
    got, modules, err = cli_probe(args, timeout=120)
    assert got == status, err
    loaded = [n for n in NOT_FOR_PARSING
              if any(m == n or m.startswith(n + ".") for m in modules)]
    assert loaded == []


def test_a_fleet_row_is_the_assessment_of_dfhunt_assess(wheels, tmp_path, capsys):
    """One assessment: the row of a wheel equals ``dfhunt assess --wheel W --rail R --json`` with
    the fleet's settings (a fleet row does not check its folds against finer contact tables)."""
    wheel = str(wheels / "wheel_0002.prw")
    assert main(["assess", "--wheel", wheel, "--rail", RAIL, "--conicity-df", "sidf", "--no-check-folds",
                 "--json"]) == 0
    a = json.loads(capsys.readouterr().out)
    assert main(["fleet", "--wheels", wheel, "--rail", RAIL, "--out", str(tmp_path / "one.csv"),
                 "--workers", "1", "--quiet"]) == 0
    row = read_fleet_results(tmp_path / "one.csv").rows()[0]
    sidf = dict(a["describing_function"]["sidf"])
    # the fold-resolution flags are the assessment's own (unchecked here, as in a fleet row)
    flags = {k: sidf.pop(k) for k in ("fold_speed_resolved", "lowest_speed_resolved", "fold_resolution")}
    assert flags == {"fold_speed_resolved": None, "lowest_speed_resolved": None, "fold_resolution": {}}
    expected = dict(sidf,
                    conicity_3mm=a["geometry"]["equivalent_conicity_3mm"],
                    max_amplitude=a["geometry"]["max_amplitude"])
    for key, value in expected.items():
        assert (row[key] == value) or (value is None and row[key] != row[key]), key   # None: NaN
