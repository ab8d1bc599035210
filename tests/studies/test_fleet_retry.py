"""``assess_fleet(..., resume=True)`` finishes the job: failed rows are computed again.

A small fleet (three worn S1002 wheels and a file that is no profile) runs to the end with one
``failed`` row; the file is then fixed (given the points of one of the good wheels, so that the
new row must equal that wheel's row: an independent check of what the retry computed) or left
broken, and the run is resumed — from the results file of the finished run, or from the journal
of an interrupted one.  A counter around ``assess_profile`` tells which rows were computed.
"""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
import textwrap

import pytest

from dfhunt.geometry import profile_data_path
from dfhunt.studies.fleet import _run as fleet_mod
from dfhunt.studies.fleet import _journal as journal_mod
from dfhunt.studies.fleet import FleetProgress, assess_fleet, expand_wheel_paths
from dfhunt.studies.fleet._results import read_fleet_results
from dfhunt.studies.fleet._journal import Journal, JournalMismatch
from dfhunt.studies.fleet._synth import synthetic_fleet

RAIL = "uic60"
AMPLITUDES = 21
N_WORN = 3
TWIN = "wheel_0001.prw"        # the good wheel whose points repair the broken file


def canonical(rows) -> str:
    """Rows as text; floats by ``repr`` (exact), NaN as NaN: equal text is equal bits."""
    return json.dumps(sorted(rows, key=lambda r: r["profile"]), sort_keys=True)


def stop_after(k):
    def callback(p: FleetProgress):
        if p.done == k:
            raise KeyboardInterrupt
    return callback


@pytest.fixture(scope="module")
def pristine(tmp_path_factory):
    d = tmp_path_factory.mktemp("retry") / "wheels"
    synthetic_fleet(N_WORN, 31, d)
    return d


@pytest.fixture
def fleet(pristine, tmp_path):
    """A fresh copy of the fleet with ``broken.prw`` (sorted first) that is no profile."""
    d = tmp_path / "wheels"
    shutil.copytree(pristine, d)
    (d / "broken.prw").write_text("this is not a profile\n")
    return d


@pytest.fixture
def calls(monkeypatch):
    """The paths ``assess_profile`` was called with, in order (serial runs)."""
    seen = []
    real = fleet_mod.assess_profile

    def counting(path, rail, settings):
        seen.append(path)
        return real(path, rail, settings)

    monkeypatch.setattr(fleet_mod, "assess_profile", counting)
    return seen


def run(fleet, out, **kw):
    return assess_fleet(fleet, RAIL, out=out, amplitudes=AMPLITUDES, workers=1, **kw)


def by_profile(res):
    return {r["profile"]: r for r in res.rows()}


def repair(fleet):
    shutil.copy(fleet / TWIN, fleet / "broken.prw")


@pytest.mark.parametrize("suffix", [".csv", ".parquet"])
def test_fixed_file_is_retried_the_rest_kept_bit_for_bit(fleet, calls, tmp_path, suffix):
    out = tmp_path / f"r{suffix}"
    broken = str(fleet / "broken.prw")
    first = run(fleet, out)
    assert first.summary()["failed"] == 1 and by_profile(first)[broken]["status"] == "failed"
    assert len(calls) == N_WORN + 1
    repair(fleet)
    seen = []
    res = run(fleet, out, resume=True, progress=seen.append)
    assert calls[N_WORN + 1:] == [broken]                    # only the failed row recomputed
    rows = by_profile(res)
    assert rows[broken]["status"] == "ok"
    twin = dict(rows[str(fleet / TWIN)], profile=broken)      # same points, same numbers
    assert json.dumps(rows[broken], sort_keys=True) == json.dumps(twin, sort_keys=True)
    others = [r for p, r in rows.items() if p != broken]
    assert canonical(others) == canonical(r for p, r in by_profile(first).items() if p != broken)
    back = read_fleet_results(out)
    assert list(back.profile) == expand_wheel_paths(fleet)   # each profile once, input order
    assert canonical(back.rows()) == canonical(res.rows())
    assert not out.with_name(out.name + ".journal").exists()
    # the progress counts: three kept, one retried; done never passes the total
    assert [(p.done, p.failed, p.resumed, p.retried, p.recovered) for p in seen] == [
        (3, 0, 3, 1, 0), (4, 0, 3, 1, 1)]
    s = res.summary()
    assert (s["profiles"], s["ok"], s["failed"], s["retried"], s["recovered"]) == (4, 4, 0, 1, 1)
    assert "retried 1 failed row(s) of the earlier run: 1 now ok, 0 failed again" in res.summary_text()
    assert res.retried == (broken,) and read_fleet_results(out).retried == ()


def test_still_broken_fails_again_with_its_new_reason(fleet, calls, tmp_path):
    out = tmp_path / "r.csv"
    broken = str(fleet / "broken.prw")
    first = run(fleet, out)
    assert "no points" in by_profile(first)[broken]["reason"]
    shutil.copy(profile_data_path(RAIL), fleet / "broken.prw")      # broken another way: a rail
    seen = []
    res = run(fleet, out, resume=True, progress=seen.append)
    assert calls[N_WORN + 1:] == [broken]
    row = by_profile(res)[broken]
    assert row["status"] == "failed" and "rail" in row["reason"] and "no points" not in row["reason"]
    assert list(read_fleet_results(out).profile) == expand_wheel_paths(fleet)   # no duplicate
    assert (seen[-1].done, seen[-1].failed, seen[-1].retried, seen[-1].recovered) == (4, 1, 1, 0)
    s = res.summary()
    assert (s["failed"], s["retried"], s["recovered"]) == (1, 1, 0)
    assert "1 failed row(s) of the earlier run: 0 now ok, 1 failed again" in res.summary_text()


def test_keep_failed_keeps_the_old_failure_without_computing(fleet, calls, tmp_path):
    out = tmp_path / "r.csv"
    first = run(fleet, out)
    before = out.read_bytes()
    repair(fleet)
    n = len(calls)
    seen = []
    res = run(fleet, out, resume=True, retry_failed=False, progress=seen.append)
    assert len(calls) == n                                              # nothing computed
    assert canonical(res.rows()) == canonical(first.rows())             # the old reason too
    assert out.read_bytes() == before and res.retried == ()
    assert [(p.done, p.failed, p.resumed, p.retried) for p in seen] == [(4, 1, 4, 0)]
    assert "retried" not in res.summary_text()
    with pytest.raises(ValueError, match="applies to `resume=True` only"):
        run(fleet, tmp_path / "new.csv", retry_failed=False)


def test_failed_row_in_the_journal_of_an_interrupted_run_is_retried(fleet, calls, tmp_path):
    out = tmp_path / "r.csv"
    journal = tmp_path / "r.csv.journal"
    broken = str(fleet / "broken.prw")
    with pytest.raises(KeyboardInterrupt):
        run(fleet, out, progress=stop_after(2))                # broken.prw (failed), wheel_0000
    assert len(journal.read_text().splitlines()) == 3
    repair(fleet)
    seen = []
    res = run(fleet, out, resume=True, progress=seen.append)
    assert calls[2:] == [broken, str(fleet / "wheel_0001.prw"), str(fleet / "wheel_0002.prw")]
    assert (seen[0].done, seen[0].resumed, seen[0].retried) == (1, 1, 1)
    assert [p.done for p in seen] == [1, 2, 3, 4] and seen[-1].failed == 0
    rows = by_profile(res)
    assert all(r["status"] == "ok" for r in rows.values()) and len(rows) == N_WORN + 1
    assert canonical([dict(rows[str(fleet / TWIN)], profile=broken)]) == canonical([rows[broken]])


KILL_DURING_RETRY = textwrap.dedent("""
    import os, sys
    from dfhunt.studies.fleet import _run as fleet_mod
    from dfhunt.studies.fleet import assess_fleet

    wheels, out, broken = sys.argv[1:4]
    real = fleet_mod.assess_profile

    def killed_after_computing(path, rail, settings):
        row = real(path, rail, settings)
        if path == broken:
            os._exit(9)          # killed: the retried row computed, never written
        return row

    fleet_mod.assess_profile = killed_after_computing
    assess_fleet(wheels, "uic60", out=out, amplitudes=21, workers=1, resume=True)
    sys.exit(3)                  # not reached
""")


def test_a_kill_between_retry_and_write_leaves_a_resumable_journal(fleet, calls, tmp_path):
    out = tmp_path / "r.csv"
    journal = tmp_path / "r.csv.journal"
    broken = str(fleet / "broken.prw")
    first = run(fleet, out)
    finished = out.read_bytes()
    repair(fleet)
    proc = subprocess.run([sys.executable, "-c", KILL_DURING_RETRY, str(fleet), str(out), broken],
                          capture_output=True, text=True, timeout=300)
    assert proc.returncode == 9, proc.stderr
    # the new journal was seeded with the finished run's rows; the results file is untouched
    assert out.read_bytes() == finished
    lines = journal.read_text().splitlines()
    assert len(lines) == 1 + N_WORN + 1
    journaled = [json.loads(ln) for ln in lines[1:]]
    assert all(len(r.pop("input_sha256")) == 16 for r in journaled)  # each row's wheel digest
    assert canonical(journaled) == canonical(first.rows())
    # and a kill in the middle of writing the retried row leaves a torn line behind
    with open(journal, "a") as fh:
        fh.write(json.dumps({"profile": broken, "status": "ok"})[:25])
    seen = []
    res = run(fleet, out, resume=True, progress=seen.append)
    assert calls[N_WORN + 1:] == [broken]
    assert (seen[0].resumed, seen[0].retried, seen[-1].recovered) == (N_WORN, 1, 1)
    rows = by_profile(res)
    assert rows[broken]["status"] == "ok" and len(rows) == N_WORN + 1
    assert canonical([dict(rows[str(fleet / TWIN)], profile=broken)]) == canonical([rows[broken]])
    assert list(read_fleet_results(out).profile) == expand_wheel_paths(fleet)
    assert not journal.exists()


def test_resume_from_a_results_file_checks_its_settings(fleet, tmp_path):
    out = tmp_path / "r.csv"
    run(fleet, out)
    with pytest.raises(JournalMismatch, match=r"settings\.conicity_df"):
        run(fleet, out, resume=True, conicity_df="report")
    assert not (tmp_path / "r.csv.journal").exists()
    mine = tmp_path / "mine.csv"
    mine.write_text("a,b\n1,2\n")
    with pytest.raises(ValueError, match="cannot resume from"):
        run(fleet, mine, resume=True)
    assert mine.read_text() == "a,b\n1,2\n"
    with pytest.raises(FileExistsError, match="--resume"):     # the hint names the resumption
        run(fleet, out)


# -- the journal: supersession and whole-or-nothing creation --------------------------------
def test_a_later_entry_supersedes_and_the_file_stays_append_only(tmp_path):
    path = tmp_path / "j"
    with Journal.create(path, {"a": 1}) as j:
        assert j.append({"profile": "x", "status": "failed", "reason": "old"})
        assert not j.append({"profile": "x", "status": "ok"})                 # not without asking
        assert j.append({"profile": "x", "status": "failed", "reason": "new"}, supersede=True)
        assert j.rows["x"]["reason"] == "new"
    lines = path.read_text().splitlines()
    assert [json.loads(ln).get("reason") for ln in lines[1:]] == ["old", "new"]   # both kept
    with Journal.resume(path, {"a": 1}) as again:
        assert again.rows == {"x": {"profile": "x", "status": "failed", "reason": "new"}}


def test_create_with_rows_is_whole_or_nothing(tmp_path, monkeypatch):
    path = tmp_path / "j"
    rows = [{"profile": "x", "v": 0.1}, {"profile": "y", "v": float("nan")}]

    def killed(src, dst):
        raise KeyboardInterrupt

    with monkeypatch.context() as m:
        m.setattr(journal_mod.os, "link", killed)
        with pytest.raises(KeyboardInterrupt):
            Journal.create(path, {"a": 1}, rows=rows)
    assert list(tmp_path.iterdir()) == []                  # no journal, no temporary file
    with Journal.create(path, {"a": 1}, rows=rows) as j:
        assert set(j.rows) == {"x", "y"}
        with pytest.raises(OSError, match="another run .*is writing"):  # held open: in use
            Journal.create(path, {"a": 1})
    with pytest.raises(FileExistsError, match="exists"):                 # closed: interrupted
        Journal.create(path, {"a": 1})
    with Journal.resume(path, {"a": 1}) as again:
        assert again.rows["x"] == {"profile": "x", "v": 0.1} and again.rows["y"]["v"] != again.rows["y"]["v"]


def test_retry_on_a_local_cluster(fleet, tmp_path):
    """The default engine: the retried row runs on a worker; progress counts one computed row."""
    pytest.importorskip("dask.distributed")
    out = tmp_path / "r.parquet"
    broken = str(fleet / "broken.prw")
    first = run(fleet, out)                                      # serial; the same rows (test_fleet)
    repair(fleet)
    seen = []
    res = assess_fleet(fleet, RAIL, out=out, amplitudes=AMPLITUDES, workers=2, resume=True,
                       progress=seen.append)
    assert [(p.done, p.resumed, p.retried, p.recovered) for p in seen] == [(3, 3, 1, 0), (4, 3, 1, 1)]
    rows = by_profile(res)
    assert canonical([dict(rows[str(fleet / TWIN)], profile=broken)]) == canonical([rows[broken]])
    assert canonical(r for p, r in rows.items() if p != broken) == \
        canonical(r for p, r in by_profile(first).items() if p != broken)
    assert list(read_fleet_results(out).profile) == expand_wheel_paths(fleet)


def test_a_kill_after_the_results_file_before_the_journal_goes(fleet, calls, tmp_path, monkeypatch):
    """Killed between writing the results file and removing the journal: the next resume
    finds the journal (with the superseding row), computes nothing and writes the same file."""
    out = tmp_path / "r.csv"
    run(fleet, out)
    repair(fleet)

    def killed(self):
        raise KeyboardInterrupt

    with monkeypatch.context() as m:               # (the counter of `calls` stays in place)
        m.setattr(Journal, "remove", killed)
        with pytest.raises(KeyboardInterrupt):
            run(fleet, out, resume=True)
    assert calls[-1] == str(fleet / "broken.prw")
    journal = tmp_path / "r.csv.journal"
    written = out.read_bytes()
    entries = [json.loads(ln)["profile"] for ln in journal.read_text().splitlines()[1:]]
    assert entries.count(str(fleet / "broken.prw")) == 2          # the old line and the new one
    n = len(calls)
    res = run(fleet, out, resume=True)
    assert len(calls) == n and all(res.ok) and out.read_bytes() == written
    assert not journal.exists()


def test_create_without_hard_links_writes_in_place(tmp_path, monkeypatch):
    def no_links(src, dst):
        raise PermissionError(1, "Operation not permitted")

    monkeypatch.setattr(journal_mod.os, "link", no_links)
    path = tmp_path / "j"
    with Journal.create(path, {"a": 1}, rows=[{"profile": "x", "v": 2.5}]) as j:
        assert j.append({"profile": "y", "v": 1.0})
    assert sorted(p.name for p in tmp_path.iterdir()) == ["j"]
    with Journal.resume(path, {"a": 1}) as again:
        assert again.rows == {"x": {"profile": "x", "v": 2.5}, "y": {"profile": "y", "v": 1.0}}
