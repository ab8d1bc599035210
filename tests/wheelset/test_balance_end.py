"""Where a saturated-creep harmonic balance stops finding cycles inside the validity.

The balance end is where the computation stopped, not a speed of the wheelset: the diagram
carries it (``balance_end``), its regimes beyond it are 'undetermined', and the stable cycles
of its large-amplitude branch carry a caveat.  Every expected value here comes from another
route: the rows of the diagram themselves, the centre's eigenvalues, the limit cycles at one
speed, or the linear-creep diagram.
"""

import math

import numpy as np
import pytest

from dfhunt.wheelset import (
    bifurcation_diagram,
    centre_stability,
    creep_model,
    get_preset,
    get_profile,
    hunting_limit_cycles,
)
from dfhunt.wheelset.bifurcation import OUTSIDE_VALIDITY_REASON
from dfhunt.wheelset.verdict import REGIMES, saturation_caveat

BASE = get_preset("garg-base")
CONICAL = get_profile("garg-conical-new")
GRID = np.linspace(0.0, 0.185, 75)


@pytest.fixture(scope="module")
def she():
    return bifurcation_diagram(BASE, CONICAL, creep="she:0.3", amplitudes=GRID)


def test_the_balance_end_is_the_last_valid_row_inside_the_validity(she):
    end = she.balance_end
    assert end is not None
    k = int(np.flatnonzero(she.valid)[-1])
    # from the rows: the next row is inside the validity, invalid for another reason
    assert k + 1 < GRID.size and GRID[k + 1] <= CONICAL.max_amplitude
    assert not str(she.reason[k + 1]).startswith(OUTSIDE_VALIDITY_REASON)
    assert end["amplitude"] == GRID[k] and end["speed"] == she.speed[k]
    assert end["amplitude"] < 0.7 * CONICAL.max_amplitude  # well inside 0.185 ft
    assert end["stable"] and she.speed[k] > she.speed[k - 1]  # the branch climbs to it
    assert she.to_dict()["balance_end"]["amplitude"] == end["amplitude"]


def test_linear_creep_has_no_balance_end_and_no_undetermined_range():
    d = bifurcation_diagram(BASE, CONICAL, amplitudes=GRID)
    assert d.balance_end is None and d.to_dict()["balance_end"] is None
    assert "undetermined" not in {r["regime"] for r in d.regimes}
    # linear creep: the regimes are those of the rows and the centre, unchanged
    assert d.regimes[0]["regime"] == "stable" and d.regimes[-1]["regime"] == "unstable"


def test_regimes_beyond_the_balance_end_are_undetermined_not_unstable(she):
    end = she.balance_end
    last = she.regimes[-1]
    assert last["regime"] == "undetermined" and last["to"] == math.inf
    assert last["from"] == pytest.approx(end["speed"], rel=1e-12)
    assert last["description"] == REGIMES["undetermined"]
    # the centre is unstable there (eigenvalues), but no range claims 'no bounded cycle'
    assert not bool(centre_stability(BASE, CONICAL, 2.0 * end["speed"]).stable)
    assert last["centre_stable"] is False
    assert "unstable" not in {r["regime"] for r in she.regimes}
    # below the end the balance has the cycles: a stable one at a speed inside 'hunting'
    hunting = [r for r in she.regimes if r["regime"] == "hunting"]
    assert hunting and hunting[-1]["to"] == pytest.approx(end["speed"], rel=1e-12)
    v = 0.5 * (hunting[-1]["from"] + hunting[-1]["to"])
    cycles = hunting_limit_cycles(BASE, CONICAL, v, creep="she:0.3", amplitudes=GRID)
    assert any(c.stable for c in cycles)


def test_the_lowest_speed_is_never_the_balance_end(she):
    assert she.lowest_speed_at != "validity limit"
    assert she.lowest_speed < she.balance_end["speed"]


def test_the_large_stable_cycle_of_the_balance_carries_a_caveat():
    r = hunting_limit_cycles(BASE, CONICAL, 183.0, conicity_df="sidf", creep="she:0.3",
                             amplitudes=np.linspace(0.0, 0.185, 371))
    amp, st = np.array([c.amplitude for c in r]), np.array([c.stable for c in r])
    # stable, unstable, stable (docs/creep.md: the last is not in the exact equations)
    assert st.tolist() == [True, False, True]
    assert "Caveat (she:0.3)" in r.verdict and f"Y = {amp[2]:.4g} ft" in r.verdict.split("Caveat")[1]
    assert "dfhunt orbit --speed 183 --creep she:0.3" in r.verdict
    # the small stable cycle alone (below the unstable one) needs no caveat, nor linear creep
    assert saturation_caveat(creep_model("she:0.3"), amp[:2], st[:2], speed=183.0, length_unit="ft") == ""
    lin = hunting_limit_cycles(BASE, CONICAL, 183.0, conicity_df="sidf")
    assert "Caveat" not in lin.verdict
