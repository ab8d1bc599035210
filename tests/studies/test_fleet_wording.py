"""The fleet's words: which conicity a 'no Hopf point' means, no rate of nothing (issue 23, item 5)."""

import numpy as np

from dfhunt.cli.fleet import ProgressBar
from dfhunt.geometry import TabulatedProfile
from dfhunt.studies.fleet import FleetProgress
from dfhunt.studies.fleet._profile import no_hopf_note


def test_no_hopf_note_names_the_centred_conicity_and_the_3mm_one():
    # Delta_r = -2 * 0.02 y near the centre: the centred effective conicity is -0.02 exactly
    y = np.linspace(-10.0, 10.0, 201)
    prof = TabulatedProfile(y, -2 * 0.02 * y, name="reversed cone")
    text = no_hopf_note("effective conicity <= 0", prof, "sidf", 0.298)
    assert text.startswith("no Hopf point: effective conicity <= 0 (the centred effective conicity")
    assert "Delta_r'(0)/2 = -0.02," in text and "conicity_3mm 0.298 is EN 15302's at 3 mm" in text
    assert "conicity_3mm" not in no_hopf_note("x", prof, "sidf", None)


def test_a_resume_that_computed_nothing_gives_no_rate():
    text = ProgressBar.text(FleetProgress(total=6, done=6, failed=0, resumed=6, elapsed=0.01))
    assert text == "6/6 done (6 from the journal), 0 failed, none computed by this run"
    busy = ProgressBar.text(FleetProgress(total=6, done=4, failed=0, resumed=2, elapsed=1.0))
    assert "2.00 profiles/s" in busy
