"""Fuzzing the commands that write files: ``--out DIR`` and ``--output FILE`` in every state.

The output path is absent, an empty directory, a directory holding a user's file, a plain
file, or below a missing parent; the options around it are good or bad.  Invariants (besides
``check_run``): a refused command creates nothing (no ``--out`` directory, no parent), a
user's existing file is never touched without ``--force``, nothing half-written is left, and
a successful run leaves exactly the command's files.
"""

from __future__ import annotations

import os
import uuid

from hypothesis import given, settings
from hypothesis import strategies as st

FUZZ = settings.get_profile("dfhunt-fuzz")
SCALE = max(1, int(os.environ.get("DFHUNT_FUZZ_EXAMPLES", "1") or "1"))

BIFURCATION_FILES = {"bifurcation.png", "branches_report.csv", "branches_sidf.csv", "summary.json"}
REPORT_FILES = ({"curve_report.csv", "curve_sidf.csv", "summary.json"}
                | {f"{q}.png" for q in ("V_cr", "alpha_e", "K_g", "K_a", "psi")})


def n(k: int) -> int:
    return k * SCALE


def mostly(plausible, *hostile, k: int = 3):
    return st.sampled_from([plausible] * k + list(hostile)).flatmap(lambda strategy: strategy)


STATES = st.sampled_from(["absent", "empty-dir", "dir-with-user-file", "plain-file", "missing-parent"])


def prepare(workdir, state: str, fz):
    """The ``--out`` path in ``state``, its scratch root, and sentinels for what must not change."""
    root = workdir / uuid.uuid4().hex
    root.mkdir()
    out = root / "out"
    sentinels = fz.Sentinels(root / "user-notes.txt")  # beside the output: never touched
    if state == "empty-dir":
        out.mkdir()
    elif state == "dir-with-user-file":
        sentinels = fz.Sentinels(root / "user-notes.txt", out / "user-data.csv")
    elif state == "plain-file":
        sentinels = fz.Sentinels(root / "user-notes.txt", out)
    elif state == "missing-parent":
        out = root / "a" / "b" / "out"
    return root, out, sentinels


def check_outcome(code, root, out, state, sentinels, expected: set, force: bool):
    sentinels.check()
    existed_as_dir = state in ("empty-dir", "dir-with-user-file")
    if code != 0:
        if not existed_as_dir and state != "plain-file":
            assert not out.exists(), f"a refused command created {out}"
            assert not (root / "a").exists(), "a refused command created the missing parents"
        elif existed_as_dir:
            names = set(os.listdir(out))
            assert names <= {"user-data.csv"}, f"a refused command wrote {names}"
    else:
        assert state != "plain-file"
        assert state != "missing-parent", "an output below a missing directory was written"
        assert not (state == "dir-with-user-file" and not force), "a non-empty --out was written without --force"
        names = set(os.listdir(out)) - {"user-data.csv"}
        assert names == expected, names


@settings(FUZZ, max_examples=n(14))
@given(state=STATES, force=st.booleans(),
       amps=mostly(st.sampled_from(["0:0.18:0.01", "0:0.1:0.02"]),
                   st.sampled_from(["0.1", "0.05:0.18:0.01", "0:1:0.1", "0:1:1e-999999", "x"])),
       speeds=mostly(st.none(), st.sampled_from(["150,170", "100:200:10"]),
                     st.sampled_from(["0:1:1e-9", "100:200:1e-4", "-5", "nan", "1e-300,150"])),
       extra=mostly(st.just([]), st.sampled_from([["--flange", "a:b"], ["--conicity-df", "report"],
                                                  ["--profile", "cone:1e6"], ["--set", "l=1e200"],
                                                  ["--flange", ""], ["--method", "nyquist"]])))
def test_bifurcation_out_dir(fz, workdir, state, force, amps, speeds, extra):
    root, out, sentinels = prepare(workdir, state, fz)
    argv = ["bifurcation", "--out", str(out), "--amplitudes", amps, *extra]
    if speeds is not None:
        argv += ["--speeds", speeds]
    if force:
        argv.append("--force")
    code, stdout, err = fz.run(argv)
    fz.check(code, stdout, err, root=root)
    expected = {"bifurcation.png", "branches_report.csv", "summary.json"} if "report" in extra \
        else BIFURCATION_FILES
    check_outcome(code, root, out, state, sentinels, expected, force)


@settings(FUZZ, max_examples=n(5))
@given(state=STATES, force=st.booleans(),
       extra=mostly(st.just(["--amplitudes", "0.005:0.185:0.03"]),
                    st.sampled_from([["--flange", "a:b"], ["--conicity", "0"], ["--set", "f_T=1e-15"],
                                     ["--profile", "nope"], ["--amplitudes", "0:1:1e-9999999"]]), k=2))
def test_report_out_dir(fz, workdir, state, force, extra):
    root, out, sentinels = prepare(workdir, state, fz)
    argv = ["report", "--out", str(out), *extra] + (["--force"] if force else [])
    code, stdout, err = fz.run(argv)
    fz.check(code, stdout, err, root=root)
    check_outcome(code, root, out, state, sentinels, REPORT_FILES, force)


@settings(FUZZ, max_examples=n(20))
@given(exists=st.booleans(), force=st.booleans(), fmt=st.sampled_from(["csv", "json", "table"]),
       amps=mostly(st.just("0.005:0.185:0.02"), st.sampled_from(["x", "0:1:1e-999999", "0.3"])),
       name=mostly(st.just("curve.out"), st.sampled_from(["", " ", "missing-dir/curve.out"])))
def test_curve_output_file(fz, workdir, exists, force, fmt, amps, name):
    root = workdir / uuid.uuid4().hex
    root.mkdir()
    target = root / name if name.strip() else None
    sentinels = fz.Sentinels(root / "other.txt", *([target] if exists and target is not None else []))
    argv = ["curve", "--amplitudes", amps, "--format", fmt, "--output", str(target) if target else name]
    if force:
        argv.append("--force")
    code, stdout, err = fz.run(argv)
    fz.check(code, stdout, err, root=root)
    if exists and not force:
        sentinels.check()
        assert code == 2
    if code == 0:
        assert stdout == "" and target is not None and target.stat().st_size > 0
        if fmt == "csv":
            fz.check_csv(target.read_text())


# -- one rule for where an output may go (issue 24, lead's check items 5 and 6) -----------------
import errno  # noqa: E402

import pytest  # noqa: E402

MISSING_PARENT = [  # every kind of output a command writes, below a missing directory
    ("report", "--out {p}"), ("study --vary k_psi=5e4,1e5", "--out {p}"),
    ("bifurcation", "--out {p}"), ("assess", "--out {p}"),
    ("curve", "--output {p}"), ("fleet synth --count 2", "--out {p}"),
]


@pytest.mark.parametrize("command, option", MISSING_PARENT)
def test_an_output_below_a_missing_directory_is_refused_by_every_command(fz, workdir, command, option):
    """Directory outputs are created, never their parents, as for files: one rule everywhere."""
    root = workdir / uuid.uuid4().hex
    root.mkdir()
    target = root / "a" / "b" / "out"
    code, out, err = fz.run(f"{command} {option.format(p=target)}")
    assert code == 2 and len(err.splitlines()) == 1, err
    assert repr(str(root / "a" / "b")) in err and "does not exist" in err, err
    assert option.split()[0] in err, err  # the option, in the CLI's words
    assert os.listdir(root) == [], os.listdir(root)


@pytest.mark.parametrize("command, option, suffix", [
    ("curve", "--output", "x.csv"), ("report", "--out", "rep"), ("study --vary k_psi=5e4,1e5", "--out", "st"),
    ("fleet synth --count 2", "--out", "syn")])
def test_an_operating_system_error_names_the_users_path_not_a_staging_file(fz, command, option, suffix):
    target = f"/proc/{uuid.uuid4().hex}-{suffix}"  # /proc takes no new file: ENOENT on creating one
    code, out, err = fz.run(f"{command} {option} {target}")
    assert code == 2 and len(err.splitlines()) == 1, err
    assert repr(target) in err and "[Errno" not in err and ".part" not in err, err
    assert "partial" not in err and ".tmp" not in err, err


def test_a_full_disk_names_the_file_being_written(monkeypatch, tmp_path):
    """``ENOSPC`` while writing the temporary file: the error names the user's file."""
    from dfhunt.results import write_text_safely

    def full(fh):
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))

    from dfhunt import _files

    target = tmp_path / "big.csv"
    with pytest.raises(OSError, match=r"cannot write '.*big\.csv': No space left on device") as info:
        _files.atomic_write(target, full)
    assert info.value.errno == errno.ENOSPC and os.listdir(tmp_path) == []
    assert write_text_safely(target, "ok\n") == str(target)
