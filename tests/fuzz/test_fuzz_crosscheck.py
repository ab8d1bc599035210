"""Fuzzing ``study --out`` and ``assess --out`` with parameters the cross-checks refuse.

Hostile members on purpose: a creep coefficient near zero (the linear routes disagree by
orders of magnitude), a half gauge beyond the scale limits, next to good values.  Invariants
(besides ``check_run``): a refused run writes nothing (no ``--out`` directory, no parent, no
file in an existing directory), a user's file is never touched, and the rerun with the
offending values dropped works and leaves exactly the command's files.  Also: a family's
scale check refuses exactly when one of its members alone is refused.
"""

from __future__ import annotations

import os
import uuid

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from dfhunt.wheelset import get_preset

FUZZ = settings.get_profile("dfhunt-fuzz")
SCALE = max(1, int(os.environ.get("DFHUNT_FUZZ_EXAMPLES", "1") or "1"))

STUDY_FILES = {"family.png", "peaks.png", "study.csv", "curves.csv", "study.json"}
ASSESS_FILES = {"assessment.png", "assessment.json"}
#: A coarse amplitude grid: the runs stay short, the checks are the same.
AMPLITUDES = "0:0.185:0.005"
STATES = st.sampled_from(["absent", "empty-dir", "dir-with-user-file", "missing-parent"])


def n(k: int) -> int:
    return k * SCALE


def prepare(workdir, state: str, fz):
    """The ``--out`` path in ``state``, its scratch root, and sentinels for what must not change."""
    root = workdir / uuid.uuid4().hex
    root.mkdir()
    out = root / "out"
    sentinels = fz.Sentinels(root / "user-notes.txt")
    if state == "empty-dir":
        out.mkdir()
    elif state == "dir-with-user-file":
        sentinels = fz.Sentinels(root / "user-notes.txt", out / "user-data.csv")
    elif state == "missing-parent":
        out = root / "a" / "b" / "out"
    return root, out, sentinels


def check_refused_then_rerun(fz, root, out, state, sentinels, refused_argv, good_argv, files):
    """``refused_argv`` exits 2 writing nothing; ``good_argv`` (the values dropped) then writes ``files``."""
    force = ["--force"] if state == "dir-with-user-file" else []
    if state == "missing-parent":
        # a missing parent directory is refused before anything is computed, both runs alike
        for argv in (refused_argv, good_argv):
            code, stdout, err = fz.run(argv + force)
            fz.check(code, stdout, err, root=root)
            assert code == 2 and "does not exist" in err and "--out" in err, err
            assert not out.exists() and not (root / "a").exists()
        sentinels.check()
        return
    code, stdout, err = fz.run(refused_argv + force)
    fz.check(code, stdout, err, root=root)
    assert code == 2, err
    assert "disagree" in err or "is too " in err, err
    sentinels.check()
    if state in ("empty-dir", "dir-with-user-file"):
        assert set(os.listdir(out)) <= {"user-data.csv"}, os.listdir(out)
    else:
        assert not out.exists() and not (root / "a").exists()
    code, stdout, err = fz.run(good_argv + force)
    fz.check(code, stdout, err, root=root)
    assert code == 0, err
    sentinels.check()
    assert set(os.listdir(out)) - {"user-data.csv"} == files


#: Values of one varied parameter: (offending, good) pairs, and which is refused why.
BAD_STUDY_VALUES = st.sampled_from([("f_T", "1e-15"), ("f_T", "1e-12"), ("f_T", "3e-14"), ("l", "1e200"),
                                    ("l", "1e-40")])
GOOD = {"f_T": ["4e5", "2e5"], "l": ["2.5", "2.4"]}


@settings(FUZZ, max_examples=n(6))
@given(state=STATES, bad=BAD_STUDY_VALUES, position=st.integers(0, 2), grid=st.booleans(),
       method=st.sampled_from(["closed-form"] * 3 + ["harmonic-balance"]))
def test_study_out_refused_members_leave_nothing(fz, workdir, state, bad, position, grid, method):
    name, value = bad
    good = GOOD[name]
    values = good[:position] + [value] + good[position:]
    root, out, sentinels = prepare(workdir, state, fz)
    extra = ["--vary", "k_y=5e4,2e4", "--grid"] if grid else []
    common = ["study", "--amplitudes", AMPLITUDES, "--method", method, "--out", str(out), *extra]
    check_refused_then_rerun(fz, root, out, state, sentinels,
                             common + ["--vary", f"{name}={','.join(values)}"],
                             common + ["--vary", f"{name}={','.join(good)}"], STUDY_FILES)


@settings(FUZZ, max_examples=n(5))
@given(state=STATES, bad=st.sampled_from(["f_T=1e-15", "f_T=1e-12", "f_L=1e-15", "l=1e200"]),
       df=st.sampled_from(["both", "report", "sidf"]))
def test_assess_out_refused_sets_leave_nothing(fz, workdir, state, bad, df):
    root, out, sentinels = prepare(workdir, state, fz)
    common = ["assess", "--conicity-df", df, "--out", str(out)]
    check_refused_then_rerun(fz, root, out, state, sentinels, common + ["--set", bad], common, ASSESS_FILES)


# -- a family's scales are its members' scales ---------------------------------------------------

TYPICAL = {"m": 90.0, "C": 360.0, "k_y": 5e4, "k_psi": 1e5, "f_L": 4e5, "f_T": 4e5, "r0": 1.5, "l": 2.5,
           "W": 2898.0, "k_track": 1e6}


def _refused(make) -> str | None:
    try:
        make()
    except ValueError as exc:
        return str(exc)
    return None


@settings(FUZZ, max_examples=n(60))
@given(names=st.lists(st.sampled_from(sorted(TYPICAL)), min_size=1, max_size=2, unique=True),
       decades=st.lists(st.lists(st.integers(-60, 60), min_size=1, max_size=3), min_size=2, max_size=2),
       grid=st.booleans())
def test_family_scale_check_is_member_wise(names, decades, grid):
    base = get_preset("garg-base")
    values = {k: [TYPICAL[k] * 10.0 ** d for d in ds] for k, ds in zip(names, decades)}
    if not grid and len({len(v) for v in values.values()}) > 1:
        values = {k: v[:min(len(u) for u in values.values())] for k, v in values.items()}
    fam_error = _refused(lambda: base.grid(**values) if grid else base.sweep(**values))
    if grid:
        import itertools
        combos = [dict(zip(values, c)) for c in itertools.product(*values.values())]
    else:
        combos = [dict(zip(values, c)) for c in zip(*values.values())]
    member_errors = [e for e in (_refused(lambda c=c: base.replace(**c)) for c in combos) if e]
    assert (fam_error is None) == (not member_errors), (values, fam_error, member_errors)
    if fam_error is not None:
        culprit = fam_error.split("`")[1]
        assert "(in the family's worst member, " in fam_error and "members out of range" in fam_error
        assert any(e.split("`")[1] == culprit for e in member_errors) or culprit in values
        count, size = (int(x) for x in fam_error.split("; ")[1].split(" members out of range")[0].split(" of "))
        assert 1 <= count <= len(member_errors) and size == len(combos)


@pytest.mark.parametrize("argv", [["study", "--vary", "l=1,1e200"], ["study", "--vary", "f_T=1e-15,4e5"],
                                  ["assess", "--set", "f_T=1e-15"]])
def test_regression_refusals_are_one_line(fz, argv):
    code, stdout, err = fz.run(argv)
    assert code == 2 and stdout == "" and err.count("\n") == 1 and err.startswith("dfhunt: error: ")
    assert "Traceback" not in err
