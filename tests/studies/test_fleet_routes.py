"""A fleet row by the fast route equals the row by the unoptimised, independent one.

The fast route: the tabulated pair's describing functions by their exact closed forms summed by
parts over the knots (:mod:`dfhunt.geometry._piecewise_df`), the symmetric pair's one contact
search, EN 15302's energy level solved exactly.  The reference: the same row with the describing
functions by the engine's breakpoint-exact quadrature (``quadrature='engine'``, the default before
the closed forms; other code, same mathematics).  Both at the default grid of 2001 amplitudes.
"""

from __future__ import annotations

import dataclasses
import math

import pytest

from dfhunt.geometry import TabulatedProfile, get_profile_data
from dfhunt.studies.fleet._profile import STRING_COLUMNS, assess_profile, fleet_settings
from dfhunt.studies.fleet._synth import synthetic_fleet

#: Relative agreement of the speeds, conicity and validity limit (the task's bound).
RTOL = 1e-9
#: The fold and lowest-speed amplitudes are roots of a central-difference derivative of a flat
#: maximum (xtol 1e-10): rounding of 1e-14 in V moves them by ~1e-9, so 1e-8 here.
AMPLITUDE_RTOL = 1e-8


@pytest.mark.parametrize("conicity_df", ["sidf", "report"])
def test_fast_row_equals_the_engine_quadrature_row(tmp_path, monkeypatch, conicity_df):
    wheel = synthetic_fleet(2, 11, tmp_path / "w")[1]
    rail, settings = get_profile_data("uic60"), fleet_settings("uic60", conicity_df=conicity_df)
    fast = assess_profile(wheel, rail, settings)
    original = TabulatedProfile.__dict__["from_contact"]

    def engine(cls, contact, *, name=None):
        return dataclasses.replace(original.__func__(cls, contact, name=name), quadrature="engine")

    monkeypatch.setattr(TabulatedProfile, "from_contact", classmethod(engine))
    slow = assess_profile(wheel, rail, settings)
    assert fast["status"] == slow["status"] == "ok", (fast["reason"], slow["reason"])
    for k, v in fast.items():
        if k in STRING_COLUMNS:
            assert v == slow[k], k
        elif math.isfinite(v) or math.isfinite(slow[k]):
            tol = AMPLITUDE_RTOL if k.endswith("amplitude") and k != "max_amplitude" else RTOL
            assert v == pytest.approx(slow[k], rel=tol, abs=0.0), k
