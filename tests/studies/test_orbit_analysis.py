"""orbit_analysis: the exact orbits of one model at some speeds or along their branch.

Independent routes: the orbits at a speed are those `periodic_orbits` finds on its own; the
centre's verdict at a speed agrees with the eigenvalue critical speed (stable below it); on a
branch every orbit lies in the speed range asked for and the branch's centre verdict names the
same critical speed as the eigenvalues of the rigid-track linearisation.
"""

import numpy as np
import pytest

from dfhunt.studies import ORBIT_COLUMNS, OrbitAnalysis, orbit_analysis
from dfhunt.studies.formatting import orbit_text
from dfhunt.wheelset import get_preset, get_profile, periodic_orbits
from dfhunt.wheelset.linear import linear_stability
from dfhunt.wheelset.model import HuntingModel

MODEL = HuntingModel(get_preset("garg-base"), get_profile("garg-conical-new"))


def _critical_speed():
    rigid = MODEL.rigid_track()
    return linear_stability(rigid.params, profile=rigid.profile, method="eigenvalues").critical_speed


def test_orbits_at_speeds_are_those_of_periodic_orbits():
    seen = []
    a = orbit_analysis(MODEL, [150.0, 183.0], conicity_df="sidf",
                       progress=lambda stage, info: seen.append((stage, info[:3])))
    assert isinstance(a, OrbitAnalysis) and a.model is MODEL
    assert seen == [("speed", (0, 2, 150.0)), ("speed", (1, 2, 183.0))]
    alone = [o for V in (150.0, 183.0) for o in periodic_orbits(MODEL, speed=V, conicity_df="sidf").orbits]
    np.testing.assert_array_equal(a.columns()["amplitude"], [o.amplitude for o in alone])
    assert list(a.columns()) == list(ORBIT_COLUMNS)
    vc = _critical_speed()
    for v in a.verdicts:
        assert v["centre_stable"] == (v["speed"] < vc)
        assert v["centre_critical_speed"] == pytest.approx(vc, rel=1e-9)
    assert "k_track = inf" in a.note and "verdicts" in a.to_dict()
    assert orbit_text(a).startswith(f"# {len(a.orbits)} periodic orbit(s); ")


def test_a_branch_stays_in_its_range_and_names_the_critical_speed():
    a = orbit_analysis(MODEL, 182.0, branch=(181.5, 183.0))
    assert a.branch is not None and a.verdicts == ()
    assert np.all((a.speeds >= 181.5 - 1e-9) & (a.speeds <= 183.0 + 1e-9))
    assert a.branch_verdict["centre_critical_speed"] == pytest.approx(_critical_speed(), rel=1e-9)
    assert a.to_dict()["stop_reasons"] == list(a.branch.stop_reasons)
    with pytest.raises(ValueError, match="one speed"):
        orbit_analysis(MODEL, [181.0, 182.0], branch=(181.0, 183.0))
