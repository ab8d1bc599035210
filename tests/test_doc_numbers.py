"""Numbers stated in README.md and docs/flange.md, asserted exactly as stated (issue 11, item 7).

* README, "How the results compare with the report": ``K_a*`` and ``K_g*`` (where
  ``|K_g*| > 10`` lbf/ft) agree with the printed Appendix C output to 0.3 % and
  0.1 % for ``Y1 <= 0.175`` ft; at the flange-tip row ``Y1 = 0.185`` ft the
  deviations are 1.7 % and 7.3 %; ``psi`` and the creep forces agree to 0.05 % and
  0.2 % up to 0.185 ft.  Expected values: the report's printed table.
* docs/flange.md, "Time domain": Law & Brand a3 = 2.5344 with the flange at
  200 ft/s, released from ``y = 0.225`` ft, leaves the profile at t = 0.825 s
  (converged: the default tolerances and rtol = 1e-11 agree to 1e-8 s; the loose
  rtol = 1e-7 steps over a grazing approach of |y| = 0.3 ft at that time and
  reports the next crossing, 0.886 s); from ``y = 0.25`` ft at t = 0.302 s.
"""

import numpy as np
import pytest

from dfhunt.wheelset import get_preset, get_profile, simulate
from dfhunt.wheelset.appendix_c import APPENDIX_C
from dfhunt.wheelset.closed_form import critical_speed_curve


@pytest.fixture(scope="module")
def deviations():
    c = critical_speed_curve(get_preset("garg-base"), get_profile("garg-conical-new"),
                             APPENDIX_C["Y"], conicity_df="report")
    rel = {q: np.abs(getattr(c, q) / APPENDIX_C[col] - 1.0)
           for q, col in (("K_a", "KA_STAR"), ("K_g", "KG_STAR"), ("psi", "SI"),
                          ("F_cT", "CFT"), ("F_cL", "CFL"))}
    return APPENDIX_C["Y"], rel


def test_readme_stiffness_claims_hold_up_to_0175_ft(deviations):
    Y, rel = deviations
    tread = Y <= 0.175 + 1e-12
    big = np.abs(APPENDIX_C["KG_STAR"]) > 10
    assert rel["K_a"][tread].max() <= 3e-3                 # "<= 0.3 %"
    assert rel["K_g"][tread & big].max() <= 1e-3           # "<= 0.1 % (where |K_g*| > 10 lbf/ft)"


def test_readme_stiffness_deviation_at_the_flange_tip_row(deviations):
    Y, rel = deviations
    i = int(np.flatnonzero(np.isclose(Y, 0.185))[0])
    assert round(100 * rel["K_a"][i], 1) == 1.7            # "1.7 %"
    assert round(100 * rel["K_g"][i], 1) == 7.3            # "7.3 %"


def test_readme_yaw_and_creep_claims_hold_up_to_0185_ft(deviations):
    Y, rel = deviations
    valid = Y <= 0.185 + 1e-12
    assert rel["psi"][valid].max() <= 5e-4                 # "<= 0.05 %"
    assert max(rel["F_cT"][valid].max(), rel["F_cL"][valid].max()) <= 2e-3   # "<= 0.2 %"


@pytest.mark.slow
def test_flange_doc_climb_times():
    from dfhunt.studies import law_brand_profile
    from dfhunt.wheelset.flange import flange_contact

    p = get_preset("law-brand")
    prof = law_brand_profile(2.5344)
    fl = [flange_contact(0.03, 2e5, params=p)]
    s = simulate(p, prof, 200.0, {"y": 0.225}, 2.0, lateral_blocks=fl, samples=201)
    assert s.termination == "left-profile" and round(s.event_time, 3) == 0.825
    tight = simulate(p, prof, 200.0, {"y": 0.225}, 2.0, lateral_blocks=fl, samples=201,
                     rtol=1e-11, atol=1e-14)
    assert tight.event_time == pytest.approx(s.event_time, abs=1e-6)
    s = simulate(p, prof, 200.0, {"y": 0.25}, 2.0, lateral_blocks=fl, samples=201)
    assert s.termination == "left-profile" and round(s.event_time, 3) == 0.302
