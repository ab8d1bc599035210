"""``assess(progress_df=...)``: each conicity DF's diagram announced as it starts and ends.

Truth: the callback only observes, so the assessment is bit for bit the one without it; the
seconds reported are bounded by the wall clock around the call.
"""

import time

from dfhunt.studies import assess
from dfhunt.wheelset import get_preset, get_profile


def test_progress_df_is_called_before_and_after_each_diagram():
    params, profile = get_preset("garg-base"), get_profile("garg-conical-new")
    seen = []
    start = time.perf_counter()
    a = assess(params, profile, progress_df=lambda name, s: seen.append((name, s)))
    wall = time.perf_counter() - start
    assert [(n, s is None) for n, s in seen] == [("report", True), ("report", False),
                                                 ("sidf", True), ("sidf", False)]
    assert all(0 < s <= wall for _, s in seen if s is not None)
    assert a.to_dict() == assess(params, profile).to_dict()
    assert round(a.hopf_speed, 3) == 181.124  # the report's base case
