"""Bounded memory (issue 24.5), measured in a subprocess: the families and the diagram are
computed in chunks, so the peak resident memory above the imports of the largest documented
family and diagram stays within 300 MB; only what a result would have to keep beyond that
(the curves of more rows than :data:`MAX_DIAGRAM_POINTS`) is refused, before anything of that
size is made, with the way to fit.

The peak is ``ru_maxrss`` of a fresh interpreter after the imports and after the call (Linux:
kB); an independent measurement of the process, not the code's own estimate.  The family's
bound is shown at two small sizes (a few seconds each) and extrapolated linearly to the limit:
the chunks make the working memory constant, so what grows is what the result keeps, linearly
in its rows (the direct measurement at the limit, 5,997 members x 2,001 amplitudes, is
259 MB, in 20 s: too slow for a unit test).
"""

from __future__ import annotations

import os
import subprocess
import sys
import textwrap

import numpy as np
import pytest

from dfhunt.wheelset.quasilinear import (DEFAULT_AMPLITUDE_POINTS, MAX_DIAGRAM_AMPLITUDES,
                                         MAX_DIAGRAM_POINTS, MAX_STUDY_MEMBERS)

BUDGET_MB = 300
linux = pytest.mark.skipif(not sys.platform.startswith("linux"), reason="ru_maxrss in kB on Linux")

MEASURE = textwrap.dedent("""
    import resource, sys
    import numpy as np
    from dfhunt.wheelset import get_preset, get_profile, bifurcation_diagram
    from dfhunt.studies import parameter_study
    p, prof = get_preset("garg-base"), get_profile("garg-conical-new")
    base = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    what, n = sys.argv[1], int(sys.argv[2])
    if what == "speeds":  # the route of a study too large to keep its curves, at any size
        from dfhunt.wheelset import quasilinear
        quasilinear.MAX_DIAGRAM_POINTS, what = 100 * 2001, "study"  # 100 members' curves
    try:
        if what == "family":
            from dfhunt.wheelset import bifurcation_family
            bifurcation_family(p.sweep(k_psi=np.linspace(5e4, 1.5e5, n)), prof)
        elif what == "study":
            parameter_study(p, prof, {"k_psi": np.linspace(5e4, 1.5e5, n)})
        elif what == "grid":
            parameter_study(p, prof, {"k_psi": np.linspace(5e4, 1.5e5, n),
                                      "k_y": np.linspace(1e4, 1e5, n)}, grid=True)
        else:
            bifurcation_diagram(p, prof, amplitudes=np.linspace(0, 0.185, n))
        outcome = "ok"
    except ValueError as exc:
        outcome = "refused " + str(exc)
    print((resource.getrusage(resource.RUSAGE_SELF).ru_maxrss - base) / 1024, outcome)
""")


def peak_above_imports(what: str, n: int) -> tuple[float, str]:
    proc = subprocess.run([sys.executable, "-c", MEASURE, what, str(n)], capture_output=True,
                          text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr
    mb, outcome = proc.stdout.split(" ", 1)
    return float(mb), outcome.strip()


@linux
def test_a_family_keeps_only_its_rows_so_the_limit_stays_within_the_budget():
    small, large = 300, 1200  # members at 2001 amplitudes: 0.6 and 2.4 million rows
    (mb_small, ok_small), (mb_large, ok_large) = (peak_above_imports("study", n) for n in (small, large))
    assert ok_small == ok_large == "ok"
    per_row = (mb_large - mb_small) / ((large - small) * DEFAULT_AMPLITUDE_POINTS)
    at_limit = mb_large + per_row * (MAX_DIAGRAM_POINTS - large * DEFAULT_AMPLITUDE_POINTS)
    assert per_row * 2**20 < 25, per_row * 2**20  # bytes a row: what is kept, not 0.65 kB
    assert at_limit <= BUDGET_MB, (mb_small, mb_large, at_limit)


@linux
def test_the_largest_documented_diagram_stays_within_the_budget():
    mb, outcome = peak_above_imports("diagram", MAX_DIAGRAM_AMPLITUDES)
    assert outcome == "ok" and mb <= BUDGET_MB, (mb, outcome)


@linux
def test_a_study_too_large_for_its_curves_keeps_its_speeds_within_the_budget():
    """10,001 values or a 100 x 100 grid at 2001 amplitudes: the speeds-only route (forced here at
    small sizes), whose memory grows only with the members' speeds and folds; extrapolated from
    two sizes to MAX_STUDY_MEMBERS (measured directly through the CLI: ``dfhunt study --vary
    k_psi=5e4:1.5e5:10``, 10,001 members, 123 MB above the imports in 48 s; 20,001 members 245 MB)."""
    small, large = 400, 2000
    (mb_small, ok_small), (mb_large, ok_large) = (peak_above_imports("speeds", n) for n in (small, large))
    assert ok_small == ok_large == "ok"
    per_member = max(0.0, (mb_large - mb_small) / (large - small))
    assert mb_large + per_member * (MAX_STUDY_MEMBERS - large) <= BUDGET_MB, (mb_small, mb_large, per_member)


@linux
@pytest.mark.parametrize("what, n", [("family", 10_001), ("diagram", 10 ** 7),
                                     ("study", MAX_STUDY_MEMBERS + 1)])
def test_beyond_what_a_result_can_keep_is_refused_before_computing(what, n):
    mb, outcome = peak_above_imports(what, n)
    assert outcome.startswith("refused"), outcome
    limit = {"diagram": MAX_DIAGRAM_AMPLITUDES, "family": MAX_DIAGRAM_POINTS, "study": MAX_STUDY_MEMBERS}[what]
    assert f"{limit:,}" in outcome and "give" in outcome
    assert mb <= 100, mb  # refused before anything of that size: the input grid itself at most


@pytest.mark.parametrize("argv", [["--vary", "k_psi=5e4:1.5e5:10"],
                                  ["--vary", "k_psi=1e4:1.99e5:1.9e3", "--vary", "k_y=1e4:1.99e5:1.9e3",
                                   "--grid"],
                                  ["--vary", "k_psi=5e4:1.5e5:1e3", "--creep", "she:0.3"],
                                  ["--vary", "k_psi=1:20002:1"]])
def test_the_cli_refuses_curves_no_study_can_keep_in_its_options_words(argv, tmp_path):
    """--out writes every curve (and a looped route keeps every diagram): refused before computing."""
    from .conftest import run_cli

    out = (["--amplitudes", "0:0.185:1e-6"] if "--creep" in argv else [] if "1:20002:1" in argv[1]
           else ["--out", str(tmp_path / "st")])
    code, stdout, err = run_cli(["study", *argv, *out])
    assert code == 2 and stdout == "" and len(err.splitlines()) == 1, err
    limit = MAX_STUDY_MEMBERS if "1:20002:1" in argv[1] else MAX_DIAGRAM_POINTS
    assert "--vary" in err and f"{limit:,}" in err, err
    assert "`" not in err and os.listdir(tmp_path) == []  # no Python argument names on the CLI


def test_the_chunks_change_no_number(monkeypatch):
    """A family computed in chunks of one member is the family computed at once, bit for bit,
    and its reason codes decode to the strings of the closed form's own table
    (:func:`critical_speed_curve`, which formats them without codes)."""
    from dfhunt.wheelset import bifurcation_family, critical_speed_curve, get_preset, get_profile
    from dfhunt.wheelset import family_diagrams, quasilinear

    fam = get_preset("garg-base").sweep(k_psi=[5e4, 1e5, 5e5, 1e6])
    prof = get_profile("garg-conical-new")
    Y = np.linspace(0.0, 0.25, 301)[:-60]  # some rows beyond the validity: reasons
    whole = bifurcation_family(fam, prof, amplitudes=np.r_[Y[Y <= prof.max_amplitude]])
    monkeypatch.setattr(quasilinear, "CHUNK_POINTS", 1)
    monkeypatch.setattr(family_diagrams, "member_chunks",
                        lambda F, n: quasilinear.member_chunks(F, n, size=1))
    chunked = bifurcation_family(fam, prof, amplitudes=np.r_[Y[Y <= prof.max_amplitude]])
    for name in ("speed", "frequency", "stable", "branch", "valid", "fold_speed", "hopf_speed",
                 "lowest_speed", "reason_code"):
        assert np.array_equal(getattr(whole, name), getattr(chunked, name), equal_nan=name != "reason_code"
                              and getattr(whole, name).dtype.kind == "f"), name
    assert whole.folds == chunked.folds
    curve = critical_speed_curve(fam, prof, whole.amplitude)
    assert whole.reason.tolist() == curve.reason.tolist()
    assert whole.reason_code.dtype == np.uint8 and whole.reason.dtype == object


def test_a_long_diagram_in_chunks_is_the_diagram_at_once(monkeypatch):
    from dfhunt.wheelset import bifurcation_diagram, get_preset, get_profile, quasilinear

    p, prof = get_preset("garg-base"), get_profile("garg-conical-new")
    Y = np.linspace(0.0, prof.max_amplitude, 1001)
    whole = bifurcation_diagram(p, prof, amplitudes=Y)
    monkeypatch.setattr(quasilinear, "CHUNK_POINTS", 7)
    chunked = bifurcation_diagram(p, prof, amplitudes=Y)
    for name in ("speed", "frequency", "stable", "branch", "valid"):
        assert np.array_equal(getattr(whole, name), getattr(chunked, name), equal_nan=True), name
    assert whole.folds == chunked.folds and whole.reason.tolist() == chunked.reason.tolist()


def test_a_profile_of_absurd_resolution_is_refused_with_the_way_out(tmp_path):
    from dfhunt.geometry import read_profile
    from dfhunt.geometry.profiles import MAX_PROFILE_POINTS

    y = np.linspace(-60.0, 70.0, MAX_PROFILE_POINTS + 1)
    path = tmp_path / "dense.txt"
    path.write_text("".join(f"{v!r} {0.05 * v!r}\n" for v in y.tolist()))
    with pytest.raises(ValueError, match=r"100,001 points.*Resample it"):
        read_profile(path, kind="wheel")


def test_a_study_beyond_the_curves_kept_gives_the_same_speeds(monkeypatch):
    """A closed-form study of more rows than MAX_DIAGRAM_POINTS keeps its speeds only, computed
    in chunks: every speed and fold is the one of the study that keeps its curves."""
    from dfhunt.studies import SpeedsOnlyFamily, parameter_study
    from dfhunt.studies import parameter_studies
    from dfhunt.wheelset import get_preset, get_profile, quasilinear

    p, prof = get_preset("garg-base"), get_profile("garg-conical-new")
    Y = np.linspace(0.0, prof.max_amplitude, 201)
    vary = {"k_psi": [5e4, 1e5, 2e5, 5e5], "k_y": [1e4, 5e4]}
    kept = parameter_study(p, prof, vary, grid=True, amplitudes=Y)
    monkeypatch.setattr(quasilinear, "MAX_DIAGRAM_POINTS", 3 * Y.size)
    monkeypatch.setattr(parameter_studies, "SPEEDS_CHUNK_POINTS", 2 * Y.size)  # two members a chunk
    only = parameter_study(p, prof, vary, grid=True, amplitudes=Y)
    assert isinstance(only.diagrams, SpeedsOnlyFamily) and only.speed is None
    assert only.rows == kept.rows and only.to_csv() == kept.to_csv()
    assert only.diagrams.folds == kept.diagrams.folds
    one = only.diagram(5)
    assert np.array_equal(one.speed, kept.diagram(5).speed, equal_nan=True)
    with pytest.raises(ValueError, match=r"keeps its speeds only.*diagram\(i\)"):
        only.curves_to_csv()
    with pytest.raises(ValueError, match="keeps its speeds only"):
        only.plot()
