"""Bounded memory (issue 24.5), measured in a subprocess: the peak resident memory above the
imports of the largest documented parameter family and diagram stays within 300 MB, and the
sizes beyond the documented limits are refused before anything the size of them is made.

The peak is ``ru_maxrss`` of a fresh interpreter after the imports and after the call (Linux:
kB); an independent measurement of the process, not the code's own estimate.
"""

from __future__ import annotations

import subprocess
import sys
import textwrap

import numpy as np
import pytest

from dfhunt.wheelset.quasilinear import DEFAULT_AMPLITUDE_POINTS, MAX_DIAGRAM_POINTS

BUDGET_MB = 300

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


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="ru_maxrss in kB on Linux")
@pytest.mark.parametrize("what, n", [("study", MAX_DIAGRAM_POINTS // DEFAULT_AMPLITUDE_POINTS),
                                     ("diagram", MAX_DIAGRAM_POINTS)])
def test_the_largest_documented_size_stays_within_the_budget(what, n):
    mb, outcome = peak_above_imports(what, n)
    assert outcome == "ok" and mb <= BUDGET_MB, (mb, outcome)


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="ru_maxrss in kB on Linux")
@pytest.mark.parametrize("what, n", [("study", 10_001), ("diagram", 10 ** 7)])
def test_beyond_the_limit_is_refused_before_computing(what, n):
    mb, outcome = peak_above_imports(what, n)
    assert outcome.startswith("refused") and f"{MAX_DIAGRAM_POINTS:,}" in outcome
    assert mb <= 100, mb  # refused before anything of that size: the grid itself at most


def test_a_profile_of_absurd_resolution_is_refused_with_the_way_out(tmp_path):
    from dfhunt.geometry import read_profile
    from dfhunt.geometry.profiles import MAX_PROFILE_POINTS

    y = np.linspace(-60.0, 70.0, MAX_PROFILE_POINTS + 1)
    path = tmp_path / "dense.txt"
    path.write_text("".join(f"{v!r} {0.05 * v!r}\n" for v in y.tolist()))
    with pytest.raises(ValueError, match=r"100,001 points.*Resample it"):
        read_profile(path, kind="wheel")
