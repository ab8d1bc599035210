"""The S1002-on-UIC60 assessment numbers of docs/studies.md and the README.

Each printed speed is checked by a second route: the lowest speed (a cycle at the end of the
contact grid) by the closed form, the harmonic balance and the Nyquist route at that amplitude,
the lowest interior minimum of V(Y) by the diagram's refined folds; then the docs must quote them.
"""

from pathlib import Path

import numpy as np
import pytest

from dfhunt.geometry import get_profile
from dfhunt.geometry import ContactSetup
from dfhunt.studies import assess
from dfhunt.studies.assessment import params_for_contact
from dfhunt.wheelset import get_preset
from dfhunt.wheelset.speed_at_amplitude import critical_speed_at_amplitude

ROOT = Path(__file__).resolve().parents[2]
MM = 304.8  # mm per ft (exact)


@pytest.fixture(scope="module")
def case():
    params = params_for_contact(get_preset("garg-base"), ContactSetup())
    profile = get_profile("wheel=s1002,rail=uic60", "ft")
    return params, profile, assess(params, profile)


@pytest.mark.parametrize("df, lowest, first_min, at_mm", [("report", 71.35, 75.74, 0.61),
                                                          ("sidf", 63.07, 66.08, 0.36)])
def test_lowest_speed_and_lowest_fold(case, df, lowest, first_min, at_mm):
    params, profile, a = case
    row = a.describing_function[df]
    ymax = profile.max_amplitude
    assert row["lowest_speed_at"] == "validity limit" and row["lowest_speed_amplitude"] == ymax
    assert round(ymax * MM, 6) == 12.0
    by_route = [float(np.ravel(critical_speed_at_amplitude(params, profile, [ymax], conicity_df=df,
                                                           method=m).speed)[0])
                for m in ("closed-form", "harmonic-balance", "nyquist")]
    np.testing.assert_allclose(by_route, row["lowest_speed"], rtol=1e-8)
    assert round(row["lowest_speed"], 2) == lowest
    low = min((f for f in a.diagrams[df].folds if f.kind == "minimum"), key=lambda f: f.speed)
    assert (round(low.speed, 2), round(low.amplitude * MM, 2)) == (first_min, at_mm)
    assert low.speed > row["lowest_speed"]  # why the grid's end is the lowest speed


def test_the_docs_quote_them():
    studies = (ROOT / "docs" / "studies.md").read_text()
    assert "| 71.35 ft/s (78.3 km/h) at 12 mm, the grid's end | 63.07 ft/s (69.2 km/h) at 12 mm" in studies
    assert "| 75.74 ft/s (83.1 km/h) at 0.61 mm | 66.08 ft/s (72.5 km/h) at 0.36 mm |" in studies
    readme = " ".join((ROOT / "README.md").read_text().split())
    assert "lowest speeds 63.1 (SIDF) / 71.4 ft/s at the 12 mm end of the contact grid" in readme
    assert "(interior minima of `V(Y)` 66.1 / 75.7 ft/s below 1 mm)" in readme
