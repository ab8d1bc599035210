"""Fuzzing the fleet's bookkeeping: resumes after an input changed, ``--force`` onto what is no
output file, two runs on one ``--out``, damaged journals and results files (issue 24).

Invariants (besides ``check_run``): a resume never mixes rows computed on other inputs (it is
refused naming what changed); nothing that is not a regular output file is replaced, nor an
input of the run; a second run on the same ``--out`` is told that another runs, and never
removes the first one's journal; a damaged journal or results file is refused with exit 2
naming the file and the line, before anything is computed, and is left as it was; a refused
run leaves no journal and no lock.
"""

from __future__ import annotations

import json
import os
import shutil
import stat
import subprocess
import sys
import time
import uuid

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from dfhunt.studies.fleet import _run as fleet_mod
from dfhunt.studies.fleet import FleetProgress, assess_fleet
from dfhunt.studies.fleet._journal import JournalMismatch, RunLock
from dfhunt.studies.fleet._results import read_fleet_results
from dfhunt.studies.fleet._synth import synthetic_fleet

FUZZ = settings.get_profile("dfhunt-fuzz")
AMPLITUDES = 21


def stop_after(k):
    def callback(p: FleetProgress):
        if p.done == k:
            raise KeyboardInterrupt
    return callback


@pytest.fixture(scope="module")
def pristine(tmp_path_factory):
    d = tmp_path_factory.mktemp("fleet-state") / "wheels"
    synthetic_fleet(2, 5, d)
    rail = d.parent / "rail.txt"
    from dfhunt.geometry import load_profile

    r = load_profile("uic60", kind="rail")
    rail.write_text("".join(f"{float(y)!r} {float(z)!r}\n" for y, z in zip(r.y, r.z)))
    return d, rail


@pytest.fixture
def fleet(pristine, tmp_path):
    d, rail = pristine
    shutil.copytree(d, tmp_path / "wheels")
    shutil.copy(rail, tmp_path / "rail.txt")
    return tmp_path / "wheels", tmp_path / "rail.txt"


@pytest.fixture
def interrupted(fleet, tmp_path):
    """A run on (wheels, rail.txt) interrupted after its first row: its journal is on disk."""
    wheels, rail = fleet
    out = tmp_path / "r.csv"
    with pytest.raises(KeyboardInterrupt):
        assess_fleet(wheels, rail, out=out, amplitudes=AMPLITUDES, workers=1, progress=stop_after(1))
    journal = tmp_path / "r.csv.journal"
    assert len(journal.read_text().splitlines()) == 2 and not (tmp_path / "r.csv.lock").exists()
    return wheels, rail, out, journal


def _never_computed(monkeypatch):
    def boom(*a, **k):
        raise AssertionError("computed a row")
    monkeypatch.setattr(fleet_mod, "assess_profile", boom)


# -- 1. a resume after an input's content changed -----------------------------------------
def test_resume_after_the_rail_changed_is_refused_naming_it(interrupted, monkeypatch):
    wheels, rail, out, journal = interrupted
    before = journal.read_bytes()
    text = rail.read_text().splitlines()
    rail.write_text("\n".join(text[:-1]) + "\n")  # one point fewer: another rail, same name
    _never_computed(monkeypatch)
    with pytest.raises(JournalMismatch, match=r"rail_sha256: .* on disk, .* now"):
        assess_fleet(wheels, rail, out=out, amplitudes=AMPLITUDES, workers=1, resume=True)
    assert journal.read_bytes() == before and not out.exists()


def test_resume_after_a_wheel_changed_in_place_is_refused_naming_it(interrupted, monkeypatch):
    wheels, rail, out, journal = interrupted
    done = json.loads(journal.read_text().splitlines()[1])["profile"]
    with open(done, "a") as fh:
        fh.write("! edited\n")  # same name, other content
    _never_computed(monkeypatch)
    with pytest.raises(JournalMismatch, match=f"wheel file.*{os.path.basename(done)}.*changed"):
        assess_fleet(wheels, rail, out=out, amplitudes=AMPLITUDES, workers=1, resume=True)


def test_resume_with_other_settings_names_the_setting(interrupted, monkeypatch):
    wheels, rail, out, _ = interrupted
    _never_computed(monkeypatch)
    with pytest.raises(JournalMismatch, match=r"settings\.overrides\.k_y: absent on disk, 20000"):
        assess_fleet(wheels, rail, out=out, amplitudes=AMPLITUDES, workers=1, resume=True,
                     overrides={"k_y": 2e4})


def test_one_file_by_three_spellings_is_one_row_and_own_outputs_are_skipped(fleet, tmp_path,
                                                                            monkeypatch):
    wheels, rail = fleet
    monkeypatch.chdir(tmp_path)
    names = ["wheels/wheel_0000.prw", "./wheels/wheel_0000.prw", "wheels//wheel_0000.prw"]
    (wheels / "gone.prw").symlink_to(tmp_path / "nowhere.prw")
    out = wheels / "r.csv"  # the results file inside the wheel folder
    out.write_text("x\n")
    paths, skipped = fleet_mod.wheel_inputs([*names, "wheels"], exclude=[out])
    assert paths[0] == "wheels/wheel_0000.prw" and len(paths) == 2
    assert ("wheels/gone.prw", "dangling symbolic link") in skipped
    assert ("wheels/r.csv", "an output of this run") in skipped


# -- 2. --force onto what is no output file ---------------------------------------------
@pytest.mark.parametrize("kind", ["fifo", "symlink", "wheel", "rail", "device"])
@pytest.mark.parametrize("option", ["--out", "--plot"])
def test_force_never_replaces_what_is_no_output_file(fz, fleet, tmp_path, kind, option):
    wheels, rail = fleet
    wheel = wheels / "wheel_0000.prw"
    suffix = ".csv" if option == "--out" else ".png"
    target = {"fifo": tmp_path / f"p{suffix}", "symlink": tmp_path / f"l{suffix}",
              "wheel": wheel, "rail": rail, "device": "/dev/null"}[kind]
    if kind == "fifo":
        os.mkfifo(target)
    elif kind == "symlink":
        (tmp_path / "elsewhere").write_text("precious\n")
        os.symlink(tmp_path / "elsewhere", target)
    watched = [p for p in (wheel, rail, tmp_path / "elsewhere") if os.path.exists(p)]
    before = {p: open(p, "rb").read() for p in watched}
    argv = ["fleet", "--wheels", str(wheels), str(wheel), "--rail", str(rail), "--workers", "1",
            "--amplitudes", str(AMPLITUDES), "--force"]
    argv += ["--out", str(target)] if option == "--out" else ["--out", str(tmp_path / "r.csv"),
                                                               "--plot", str(target)]
    code, out, err = fz.run(argv)
    fz.check(code, out, err, root=tmp_path)
    assert code == 2, err
    assert {p: open(p, "rb").read() for p in watched} == before
    if kind == "fifo":
        assert stat.S_ISFIFO(os.lstat(target).st_mode)
    if kind == "symlink":
        assert os.path.islink(target)
    if kind == "device":
        assert stat.S_ISCHR(os.stat("/dev/null").st_mode)
    assert not any(n.endswith((".journal", ".lock")) for n in os.listdir(tmp_path))  # nothing left
    assert not (tmp_path / "r.csv").exists()                                       # nothing computed


# -- 3. two runs on one --out ------------------------------------------------------------
def test_a_second_run_is_told_another_is_running_and_leaves_its_journal(fz, interrupted):
    wheels, rail, out, journal = interrupted
    before = journal.read_bytes()
    lock = RunLock.acquire(out.with_name(out.name + ".lock"))  # run A, alive (this process)
    try:
        for extra in ([], ["--resume"], ["--force"]):
            code, o, err = fz.run(["fleet", "--wheels", str(wheels), "--rail", str(rail), "--out",
                                   str(out), "--workers", "1", "--amplitudes", str(AMPLITUDES), *extra])
            fz.check(code, o, err)
            assert code == 2 and "another run (pid" in err and str(os.getpid()) in err, err
        assert journal.read_bytes() == before and lock.path.exists()
    finally:
        lock.release()
    assert not lock.path.exists()


def test_a_lock_left_by_a_dead_run_is_taken_over(tmp_path):
    proc = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"],
                          capture_output=True, text=True, check=True)
    dead = int(proc.stdout)
    import socket

    path = tmp_path / "r.csv.lock"
    path.write_text(json.dumps({"pid": dead, "host": socket.gethostname(), "started": 0}) + "\n")
    lock = RunLock.acquire(path)
    assert json.loads(path.read_text())["pid"] == os.getpid()
    lock.release()
    path.write_text(json.dumps({"pid": 1, "host": "another-machine"}) + "\n")
    with pytest.raises(OSError, match="another-machine.*delete the lock file"):
        RunLock.acquire(path)


TAKEOVER = """
import json, os, sys, time
from dfhunt.studies.fleet import _journal as journal
alive = journal._pid_alive
path, go, index = sys.argv[1], float(sys.argv[2]), int(sys.argv[3])

def slow_alive(pid):  # widen the window between judging the lock stale and unlinking it,
    time.sleep(0.3 + 0.3 * index)  # run 0 first: the others judged the same stale file
    return alive(pid)

journal._pid_alive = slow_alive
time.sleep(max(0.0, go - time.time()))
try:
    lock = journal.RunLock.acquire(path)
except OSError as exc:
    print("refused", exc)
else:
    print("took", json.loads(open(path).read())["pid"] == os.getpid())
    time.sleep(1.5)
    lock.release()
"""


@pytest.mark.parametrize("runs", [2, 3])
def test_two_runs_finding_the_same_stale_lock_do_not_both_take_it(tmp_path, runs):
    """Concurrent takeovers of one stale lock: exactly one run takes it, the others are told
    another run is writing (the takeover holds the stale file's flock; the new lock appears
    complete and locked, by a hard link)."""
    import socket

    dead = int(subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"],
                              capture_output=True, text=True, check=True).stdout)
    for round_ in range(2):
        path = tmp_path / f"r{round_}.csv.lock"
        path.write_text(json.dumps({"pid": dead, "host": socket.gethostname(), "started": 0}) + "\n")
        go = time.time() + 1.5  # every run starts its takeover at the same moment
        procs = [subprocess.Popen([sys.executable, "-c", TAKEOVER, str(path), repr(go), str(i)],
                                  stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
                 for i in range(runs)]
        outs = [p.communicate(timeout=60) for p in procs]
        assert all(p.returncode == 0 for p in procs), outs
        lines = [o.strip() for o, _ in outs]
        assert sorted(x.split()[0] for x in lines) == ["refused"] * (runs - 1) + ["took"], lines
        assert "took True" in lines
        assert all("another run" in x for x in lines if x.startswith("refused")), lines
        assert not path.exists() and os.listdir(tmp_path) == [], os.listdir(tmp_path)


def test_a_file_created_at_out_during_the_run_is_not_overwritten(fleet, tmp_path):
    wheels, rail = fleet
    out = tmp_path / "r.csv"

    def intruder(p: FleetProgress):
        if p.done == 1 and not out.exists():
            out.write_text("someone else's\n")

    with pytest.raises(FileExistsError, match="created or changed by someone else"):
        assess_fleet(wheels, rail, out=out, amplitudes=AMPLITUDES, workers=1, progress=intruder)
    assert out.read_text() == "someone else's\n"
    journal = tmp_path / "r.csv.journal"
    assert len(journal.read_text().splitlines()) == 3  # every row kept for the resume
    out.unlink()
    res = assess_fleet(wheels, rail, out=out, amplitudes=AMPLITUDES, workers=1, resume=True)
    assert len(res) == 2 and not journal.exists()


# -- 4. a run that computed nothing leaves nothing -----------------------------------------
def test_a_run_whose_cluster_cannot_start_leaves_no_journal(fleet, tmp_path, monkeypatch):
    wheels, rail = fleet

    def unreachable(*a, **k):
        raise OSError("Timed out trying to connect to tcp://127.0.0.1:1 after 30 s")

    monkeypatch.setattr(fleet_mod, "_run_on_dask", unreachable)
    with pytest.raises(OSError, match="Timed out"):
        assess_fleet(wheels, rail, out=tmp_path / "r.csv", amplitudes=AMPLITUDES,
                     scheduler="tcp://127.0.0.1:1")
    assert sorted(os.listdir(tmp_path)) == ["rail.txt", "wheels"]


def test_workers_beyond_the_cores_are_capped_with_a_warning():
    cores = fleet_mod._usable_cores()
    with pytest.warns(UserWarning, match=f"capped at {cores}"):
        assert fleet_mod._checked_workers(10 ** 20, False) == cores
    assert fleet_mod._checked_workers(cores + 1, True) == cores + 1
    with pytest.raises(ValueError, match="per usable core"):
        fleet_mod._checked_workers(10 ** 20, True)


# -- 8. damaged state --------------------------------------------------------------------
DAMAGE = {
    "binary": b"\xff\xfe\x00garbage\n",
    "a list": b"[1, 2, 3]\n",
    "a number": b"42\n",
    "missing field": None,  # the first row without its conicity
    "string for a number": None,
}


@pytest.mark.parametrize("kind", sorted(DAMAGE))
def test_a_damaged_journal_is_refused_naming_the_line(fz, interrupted, kind):
    wheels, rail, out, journal = interrupted
    lines = journal.read_bytes().split(b"\n")
    row = json.loads(lines[1])
    if kind == "missing field":
        del row["conicity_3mm"]
        lines[1] = json.dumps(row).encode()
    elif kind == "string for a number":
        row["hopf_speed"] = "fast"
        lines[1] = json.dumps(row).encode()
    else:
        lines.insert(2, DAMAGE[kind].rstrip(b"\n"))
    journal.write_bytes(b"\n".join(lines))
    before = journal.read_bytes()
    code, o, err = fz.run(["fleet", "--wheels", str(wheels), "--rail", str(rail), "--out", str(out),
                           "--workers", "1", "--amplitudes", str(AMPLITUDES), "--resume",
                           "--creep-coefficients", "pair"])  # the Python default of the first run (the CLI's too)
    fz.check(code, o, err)
    line = 2 if kind in ("missing field", "string for a number") else 3
    assert code == 2 and str(journal) in err and f"line {line}" in err, err
    assert journal.read_bytes() == before and not out.exists()


@given(value=st.recursive(st.none() | st.booleans() | st.floats(allow_nan=False) | st.text(max_size=5),
                          lambda c: st.lists(c, max_size=3) | st.dictionaries(st.text(max_size=5), c,
                                                                               max_size=3),
                          max_leaves=6))
@settings(FUZZ, max_examples=40)
def test_any_json_line_in_a_journal_is_a_row_or_a_refusal(tmp_path_factory, value):
    from dfhunt.studies.fleet._journal import Journal

    path = tmp_path_factory.mktemp("j") / "r.csv.journal"
    Journal.create(path, {"a": 1}).close()
    with open(path, "a") as fh:
        fh.write(json.dumps(value) + "\n")
    try:
        with Journal.resume(path, {"a": 1}, check_row=fleet_mod._row_problem) as j:
            assert all(fleet_mod._row_problem(r) is None for r in j.rows.values())
    except ValueError as exc:
        assert "line 2" in str(exc)


def test_a_results_file_truncated_mid_row_is_refused_naming_the_line(fz, fleet, tmp_path):
    wheels, rail = fleet
    out = tmp_path / "r.csv"
    assess_fleet(wheels, rail, out=out, amplitudes=AMPLITUDES, workers=1)
    text = out.read_text()
    cut = text[:text.rindex("\n", 0, len(text) - 1) + 30]  # the last row cut after 30 characters
    out.write_text(cut)
    code, o, err = fz.run(["fleet", "--wheels", str(wheels), "--rail", str(rail), "--out", str(out),
                           "--workers", "1", "--amplitudes", str(AMPLITUDES), "--resume",
                           "--creep-coefficients", "pair"])  # the Python default of the first run (the CLI's too)
    fz.check(code, o, err)
    n_lines = cut.count("\n") + 1
    assert code == 2 and f"line {n_lines}" in err and "truncated" in err, err
    assert out.read_text() == cut and not (tmp_path / "r.csv.journal").exists()


def test_every_refusal_above_left_no_lock(tmp_path):
    # a lock is released on every path: the tests above check the directory; this one the
    # helper's own promise, that a release is idempotent and leaves no file
    lock = RunLock.acquire(tmp_path / f"{uuid.uuid4().hex}.lock")
    lock.release()
    lock.release()
    assert os.listdir(tmp_path) == []


@pytest.mark.parametrize("target", ["/dev/null", "fifo", "link"])
def test_output_onto_a_device_fifo_or_link_is_refused_before_computing(fz, tmp_path, target):
    if target == "fifo":
        target = tmp_path / "o.csv"
        os.mkfifo(target)
    elif target == "link":
        (tmp_path / "real.csv").write_text("mine\n")
        target = tmp_path / "o.csv"
        os.symlink(tmp_path / "real.csv", target)
    code, out, err = fz.run(["curve", "--output", str(target), "--force"])
    fz.check(code, out, err, root=tmp_path)
    assert code == 2 and "--output" in err and ("not a regular file" in err or "symbolic link" in err), err
    if str(target) != "/dev/null":
        assert os.path.islink(target) or stat.S_ISFIFO(os.lstat(target).st_mode)


def test_fleet_synth_refuses_an_absurd_count_and_leaves_no_folder(fz, tmp_path):
    out = tmp_path / "fl"
    code, o, err = fz.run(["fleet", "synth", "--count", "100000000", "--out", str(out)])
    fz.check(code, o, err)
    assert code == 2 and "more than 1,000,000 profiles" in err and not out.exists()


def test_a_fleet_whose_every_row_failed_says_so_and_keeps_the_rows(tmp_path):
    """Exit status 1 with one line, the results kept; reasons in the user's words, not Python's."""
    from .conftest import run_cli

    wheels = tmp_path / "wheels"
    wheels.mkdir()
    (wheels / "empty.prw").write_text("")
    (wheels / "binary.prw").write_bytes(b"\xff\xfe\x00 not a profile")
    out = tmp_path / "r.csv"
    code, stdout, err = run_cli(["fleet", "--wheels", str(wheels), "--rail", "uic60", "--out", str(out),
                                 "--workers", "1", "--quiet"])
    assert code == 1 and len(err.splitlines()) == 1, err
    assert err.startswith("dfhunt: error: every one of the 2 profile(s) failed") and str(out) in err
    assert "--resume" in err and "2 failed" in stdout
    from dfhunt.studies import read_fleet_results

    rows = read_fleet_results(out).rows()
    assert [r["status"] for r in rows] == ["failed", "failed"]
    for r in rows:
        assert not r["reason"].split(":")[0].endswith(("Error", "Exception")), r["reason"]
        assert "empty.prw" in r["reason"] or "binary.prw" in r["reason"], r["reason"]


def test_a_fleet_with_one_row_ok_exits_0(fleet, tmp_path):
    from .conftest import run_cli

    wheels, rail = fleet
    (wheels / "zz_broken.prw").write_text("")
    code, stdout, err = run_cli(["fleet", "--wheels", str(wheels), "--rail", str(rail), "--out",
                                 str(tmp_path / "r.csv"), "--workers", "1", "--quiet",
                                 "--amplitudes", str(AMPLITUDES)])
    assert code == 0 and err == "", err
    assert stdout.startswith("3 profiles: ") and ": 0 ok" not in stdout, stdout


@pytest.mark.parametrize("exc, words", [
    (ValueError("w.prw: no points"), "w.prw: no points"),
    (FileNotFoundError(2, "No such file or directory", "/data/w.prw"),
     "cannot read '/data/w.prw': No such file or directory"),
    (MemoryError(), "out of memory"),
    (type("KilledWorker", (Exception,), {})("Attempted to run task ... on 3 different workers"),
     "every worker process that ran this profile died"),
    (KeyError("hopf_speed"), "internal error (KeyError: 'hopf_speed'); please report it"),
])
def test_a_failed_rows_reason_is_in_the_users_words(exc, words):
    from dfhunt.studies.fleet._profile import failure_reason

    assert failure_reason(exc).startswith(words), failure_reason(exc)


# -- Ctrl-C on the embedded Dask cluster (issue 24.7) ------------------------------------------
@pytest.fixture(scope="module")
def eight_wheels(tmp_path_factory):
    d = tmp_path_factory.mktemp("ctrl-c") / "w"
    synthetic_fleet(8, 11, d)
    return d


def _fleet_in_its_own_group(wheels, out):
    """``dfhunt fleet`` on two Dask workers in a new process group: a SIGINT to the group is what
    a terminal's Ctrl-C sends (to the command and every worker process it started)."""
    import signal

    cmd = [sys.executable, "-m", "dfhunt.cli", "fleet", "--wheels", str(wheels), "--rail", "uic60",
           "--out", str(out), "--amplitudes", str(AMPLITUDES), "--workers", "2"]
    env = {**os.environ, "PYTHONWARNINGS": "ignore"}
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            start_new_session=True, env=env)
    return proc, lambda: os.killpg(proc.pid, signal.SIGINT)


def _not_progress(err: str) -> list:
    return [ln for ln in err.splitlines() if not ln.startswith("fleet: ")]


def test_ctrl_c_mid_run_on_the_cluster_is_one_line_and_the_journal_resumes(eight_wheels, tmp_path):
    out = tmp_path / "r.csv"
    journal = tmp_path / "r.csv.journal"
    proc, ctrl_c = _fleet_in_its_own_group(eight_wheels, out)
    deadline = time.monotonic() + 180
    while time.monotonic() < deadline and proc.poll() is None:
        if journal.exists() and len(journal.read_text().splitlines()) >= 2:  # header + a row
            break
        time.sleep(0.05)
    assert proc.poll() is None, "the run ended before it could be interrupted"
    ctrl_c()
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 130, err
    assert _not_progress(err) == [f"dfhunt: interrupted; the finished rows are journaled in {journal} — "
                                  "rerun the same command with --resume to continue"], err
    assert journal.exists() and not out.exists()
    done = len(journal.read_text().splitlines()) - 1
    rerun = subprocess.run(proc.args + ["--resume"], capture_output=True, text=True, timeout=300)
    assert rerun.returncode == 0, rerun.stderr
    # the journaled rows are kept (ok) or computed again (failed): either way the resume says so
    assert ("from the journal" in rerun.stderr or f"{done} failed retried" in rerun.stderr), rerun.stderr
    assert not journal.exists()
    assert len(read_fleet_results(out).rows()) == 8


def test_ctrl_c_while_the_cluster_starts_is_one_line_and_never_lost(eight_wheels, tmp_path):
    """A Ctrl-C during the imports or the cluster's start is held, not ignored: the run stops."""
    out = tmp_path / "r.csv"
    proc, ctrl_c = _fleet_in_its_own_group(eight_wheels, out)
    time.sleep(2.5)
    ctrl_c()
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 130, err
    assert len(_not_progress(err)) == 1 and _not_progress(err)[0].startswith("dfhunt: interrupted"), err
    assert not out.exists()
