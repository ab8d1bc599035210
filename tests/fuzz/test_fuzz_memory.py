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

import subprocess
import sys
import textwrap

import numpy as np
import pytest

from dfhunt.wheelset.quasilinear import (DEFAULT_AMPLITUDE_POINTS, MAX_DIAGRAM_AMPLITUDES,
                                         MAX_DIAGRAM_POINTS)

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
    try:
        if what == "study":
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
@pytest.mark.parametrize("what, n", [("study", 10_001), ("grid", 100), ("diagram", 10 ** 7)])
def test_beyond_what_a_result_can_keep_is_refused_before_computing(what, n):
    mb, outcome = peak_above_imports(what, n)
    assert outcome.startswith("refused"), outcome
    limit = MAX_DIAGRAM_AMPLITUDES if what == "diagram" else MAX_DIAGRAM_POINTS
    assert f"{limit:,}" in outcome and "give" in outcome
    assert mb <= 100, mb  # refused before anything of that size: the input grid itself at most


@pytest.mark.parametrize("argv", [["--vary", "k_psi=5e4:1.5e5:10"],
                                  ["--vary", "k_psi=1e4:1.99e5:1.9e3", "--vary", "k_y=1e4:1.99e5:1.9e3",
                                   "--grid"]])
def test_the_cli_refuses_what_no_study_can_keep_in_its_options_words(argv):
    from .conftest import run_cli

    code, out, err = run_cli(["study", *argv])
    assert code == 2 and out == "" and len(err.splitlines()) == 1, err
    assert "--vary" in err and "--amplitudes" in err and f"{MAX_DIAGRAM_POINTS:,}" in err
    assert "`" not in err  # no Python argument names on the CLI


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
