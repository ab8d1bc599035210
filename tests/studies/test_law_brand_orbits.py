"""The Law & Brand study against exact orbit branches (dfhunt.studies.law_brand_orbits).

Truth sources: one period of direct time integration from each exact orbit (it returns
to its start), the describing-function cycles of :func:`hunting_limit_cycles` at the
orbit's speed, and a synthetic branch whose fold is a known parabola vertex.
(Fixtures ``params``, ``study``, ``fl`` in ``conftest.py``.)
"""

import json

import numpy as np
import pytest

from dfhunt.studies.law_brand import law_brand_profile
from dfhunt.studies.law_brand_orbits import (
    FlangeBranchComparison,
    compare_flange_branch,
    exact_flange_branch,
)
from dfhunt.wheelset.hunting import hunting_limit_cycles
from dfhunt.wheelset.time_domain import simulate


# -- exact branch against the describing functions ----------------------------------------------
@pytest.fixture(scope="module")
def short_branch(study):
    return exact_flange_branch(study, 2.5344, start_speed=200.0, speed_range=(150.0, 250.0),
                               max_points=2)


def test_compare_flange_branch(params, study, short_branch, fl):
    c = compare_flange_branch(study, 2.5344, short_branch)
    assert len(short_branch) == c.speed.size == 3
    assert np.all(c.stable) and np.all(c.max_nontrivial_modulus < 1)  # the stable flange branch
    prof = law_brand_profile(2.5344)
    for i in range(c.speed.size):
        # each exact orbit is periodic: integrating one period from its initial state returns
        o = short_branch.orbits[i]
        s = simulate(params, prof, o.speed, o.initial_state, o.period, lateral_blocks=[fl],
                     rtol=1e-10, atol=1e-12, samples=2)
        assert s.y[-1] == pytest.approx(o.initial_state[0], rel=1e-6)
        for v in ("report", "sidf"):
            (cyc,) = [k for k in hunting_limit_cycles(params, prof, c.speed[i], conicity_df=v,
                                                     lateral_blocks=[fl]) if k.stable]
            assert c.predicted_amplitude[v][i] == pytest.approx(cyc.amplitude, rel=1e-9)
            assert c.amplitude_error[v][i] == pytest.approx(cyc.amplitude / o.amplitude - 1, rel=1e-6)
            assert c.frequency_error[v][i] == pytest.approx(cyc.frequency / o.frequency - 1, rel=1e-6)
    summ = c.summary()
    assert summ["sidf"]["stable"]["compared"] == 3 and summ["sidf"]["unstable"]["compared"] == 0
    # on this stretch (V = 195..205 ft/s, Y < 0.05 ft) the SIDF is within 1.5 %, the report's
    # variant errs by more (measured against the exact orbits)
    assert summ["sidf"]["stable"]["max_amplitude_error"] < 0.015
    assert summ["report"]["stable"]["max_amplitude_error"] > summ["sidf"]["stable"]["max_amplitude_error"]
    assert c.exact_loss()[2] == "end of branch"  # the fold is not on this short stretch
    json.dumps(c.to_dict())
    assert c.to_csv().startswith("# units: speed=ft/s")
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    h = c.plot()
    # amplitude errors above frequency errors, one line per variant (stable orbits only)
    assert h.axes.shape == (2, 1) and [len(h.lines[i, 0]) for i in (0, 1)] == [2, 2]
    plt.close("all")


def test_exact_loss_is_the_parabola_vertex(study):
    """exact_loss on a synthetic branch: V = 300 - 1e4 (Y - 0.1)^2 sampled at 3 interior points."""
    Y = np.array([0.05, 0.08, 0.11, 0.14, 0.2])
    V = 300 - 1e4 * (Y - 0.1) ** 2
    z = np.zeros(5)
    c = FlangeBranchComparison(speed=V, amplitude=Y, frequency=z + 1, stable=Y < 0.1,
                               max_nontrivial_modulus=z, predicted_amplitude={}, predicted_frequency={},
                               amplitude_error={}, frequency_error={}, reason=np.array([""] * 5),
                               variants=(), a3=1.0, clearance=0.03)
    v, y, where = c.exact_loss()
    assert where == "fold" and v == pytest.approx(300.0, rel=1e-12) and y == pytest.approx(0.1, rel=1e-12)


def test_exact_flange_branch_refuses_a_speed_without_flange_cycle(study):
    with pytest.raises(ValueError, match="no stable flange-contact cycle at start_speed=100"):
        exact_flange_branch(study, 2.5344, start_speed=100.0)
