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
import uuid

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from dfhunt.studies.fleet import _run as fleet_mod
from dfhunt.studies.fleet import FleetProgress, assess_fleet
from dfhunt.studies.fleet._journal import JournalMismatch, RunLock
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
                           "--creep-coefficients", "preset"])  # the Python default of the first run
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
                           "--creep-coefficients", "preset"])  # the Python default of the first run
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
