"""Atomic writing: a file is the old one or the complete new one, never a truncated one.

``atomic_write`` is interrupted at random points (hypothesis), and a real ``dfhunt report``
gets SIGINT at several moments (subprocesses): exit 130 with one line, and the output
directory is absent or complete, never blocking the rerun.
"""

from __future__ import annotations

import os
import pathlib
import signal
import subprocess
import sys
import time

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from dfhunt.cli._outdir import STAGING_PREFIX, OutputDirectory
from dfhunt.results import atomic_write, write_text_safely

FUZZ = settings.get_profile("dfhunt-fuzz")
SCALE = max(1, int(os.environ.get("DFHUNT_FUZZ_EXAMPLES", "1") or "1"))
BIN = pathlib.Path(sys.executable).parent / "dfhunt"
DFHUNT = [str(BIN)] if BIN.exists() else [sys.executable, "-m", "dfhunt.cli"]
REPORT_FILES = 8  # two CSV tables, summary.json, five figures


class Boom(BaseException):
    """Stands for SIGINT (KeyboardInterrupt) or any failure in the middle of writing."""


@settings(FUZZ, max_examples=30 * SCALE)
@given(existed=st.booleans(), overwrite=st.booleans(), pieces=st.lists(st.text(min_size=1, max_size=50),
                                                                        min_size=1, max_size=8),
       fail_at=st.one_of(st.none(), st.integers(0, 8)), interrupt=st.booleans())
def test_atomic_write_is_all_or_nothing(tmp_path_factory, existed, overwrite, pieces, fail_at, interrupt):
    d = tmp_path_factory.mktemp("atomic")
    path = d / "table.csv"
    if existed:
        path.write_text("old content\n")

    def writer(fh):
        for i, p in enumerate(pieces):
            if fail_at == i:
                raise (KeyboardInterrupt if interrupt else Boom)()
            fh.write(p)

    try:
        atomic_write(path, writer, overwrite=overwrite)
        outcome = "written"
    except FileExistsError:
        outcome = "refused"
    except (KeyboardInterrupt, Boom):
        outcome = "interrupted"
    assert [p.name for p in d.iterdir()] == (["table.csv"] if existed or outcome == "written" else [])
    if outcome == "written":
        assert path.read_bytes().decode("utf-8") == "".join(pieces)  # no newline translation
    elif existed:
        assert path.read_text() == "old content\n"  # untouched
    assert outcome != "refused" or (existed and not overwrite)


def test_atomic_write_mode_follows_the_umask(tmp_path):
    old = os.umask(0o027)
    try:
        path = write_text_safely(tmp_path / "a.txt", "x")
    finally:
        os.umask(old)
    assert os.stat(path).st_mode & 0o777 == 0o640  # as open() would make it, not mkstemp's 0600


def test_atomic_write_into_a_missing_directory(tmp_path):
    with pytest.raises(FileNotFoundError, match="its directory .* does not exist"):
        write_text_safely(tmp_path / "nope" / "a.txt", "x")
    assert list(tmp_path.iterdir()) == []


def test_stale_staging_directories_do_not_block_and_are_removed(tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    # a run killed outright (no cleanup possible) left its staging directory: pid 2**22 + 1 is
    # above Linux's default pid_max and belongs to no process
    stale = out / f"{STAGING_PREFIX}{2**22 + 1}-abc"
    stale.mkdir()
    (stale / "half.png").write_bytes(b"\x89PNG")
    od = OutputDirectory(out, force=False)  # not refused as "not empty"
    with od.writing() as stage:
        (stage / "summary.json").write_text("{}\n")
    assert sorted(p.name for p in out.iterdir()) == ["summary.json"]


def _report(out, *extra):
    return subprocess.Popen(DFHUNT + ["report", "--out", str(out), "--amplitudes", "0.005:0.185:0.03", *extra],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            env=dict(os.environ, MPLBACKEND="Agg"))


def test_sigint_at_any_moment_of_a_report(tmp_path):
    # how long a whole run takes here, then SIGINT at fractions of it: during start-up, the
    # computation, the figures (the files), and after the end
    out0 = tmp_path / "timing"
    t = time.perf_counter()
    proc = _report(out0)
    _, err = proc.communicate(timeout=600)
    total = time.perf_counter() - t
    assert proc.returncode == 0, err
    for k, frac in enumerate((0.15, 0.5, 0.8, 0.95)):
        out = tmp_path / f"run{k}"
        proc = _report(out)
        time.sleep(frac * total)
        proc.send_signal(signal.SIGINT)
        stdout, err = proc.communicate(timeout=600)
        assert "Traceback" not in err
        if proc.returncode == 130:
            assert err.splitlines()[-1] == "dfhunt: interrupted", err
            assert err.count("\n") == 1
        else:  # it finished before the signal arrived
            assert proc.returncode == 0, err
        leftovers = [p for p in tmp_path.rglob("*") if p.name.startswith((STAGING_PREFIX, "."))]
        assert not leftovers, leftovers
        if out.exists():  # complete, or absent: never half-written
            assert len(list(out.iterdir())) == REPORT_FILES
        else:  # and the rerun is not refused
            proc = _report(out)
            _, err = proc.communicate(timeout=600)
            assert proc.returncode == 0, err
            assert len(list(out.iterdir())) == REPORT_FILES


SWALLOWED = """
import sys, time, weakref
from dfhunt import cli
cli._redeliver_swallowed_interrupts()
class A: pass
def callback(_):
    raise KeyboardInterrupt     # what a Ctrl-C landing inside a weakref callback does
a = A(); r = weakref.ref(a, callback)
try:
    del a
    for _ in range(2000):
        time.sleep(0.001)
    print("lost")
except KeyboardInterrupt:
    print("delivered")
"""


def test_a_ctrl_c_swallowed_by_a_callback_is_delivered_again():
    """The traceback ``test_sigint_at_any_moment_of_a_report`` met once: a SIGINT inside a weakref
    callback is 'ignored' by Python (traceback, interrupt lost); the dfhunt process re-delivers it."""
    res = subprocess.run([sys.executable, "-c", SWALLOWED], capture_output=True, text=True, timeout=60)
    assert res.stdout.strip() == "delivered", res.stderr
    assert "Exception ignored" not in res.stderr and "Traceback" not in res.stderr
