"""Numbers stated in README.md and docs/flange.md, asserted exactly as stated (issue 11, item 7).

* README, "How the results compare with the report": ``K_a*`` and ``K_g*`` (where
  ``|K_g*| > 10`` lbf/ft) agree with the printed Appendix C output to 0.3 % and
  0.1 % for ``Y1 <= 0.175`` ft; at the flange-tip row ``Y1 = 0.185`` ft the
  deviations are 1.7 % and 7.3 %; ``psi`` and the creep forces agree to 0.05 % and
  0.2 % up to 0.185 ft.  Expected values: the report's printed table.
* docs/flange.md, "Time domain": Law & Brand a3 = 2.5344 with the flange at
  200 ft/s, released from ``y = 0.225`` ft, climbs: ``|y|`` first passes 0.29 ft at
  t = 0.8199 s (a transversal crossing, ~2.9 ft/s: every tolerance and method agrees
  to 1e-8 s) and reaches the 0.3 ft validity limit at t = 0.8247 s on a peak that
  overshoots it by only 1.4e-4 ft (0.04 mm) (a grazing crossing, 1.3 ms beyond the limit).  That
  time is a fact only when the call resolves the graze (``max_step=5e-4`` here, in the
  call); at the default step size whether DOP853 steps over it depends on the
  floating-point path (0.886 s, the next crossing, on numpy 2.4 / scipy 1.17), so no
  test pins the default-step event time.  From ``y = 0.25`` ft it leaves at t = 0.302 s
  (transversal, 4.2 ft/s).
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


def _first_crossing(s, level):
    """Time at which ``|y|`` first reaches ``level`` (linear interpolation of the samples)."""
    y = np.abs(s.y)
    i = int(np.flatnonzero(y >= level)[0])
    return s.t[i - 1] + (level - y[i - 1]) * (s.t[i] - s.t[i - 1]) / (y[i] - y[i - 1])


@pytest.fixture(scope="module")
def law_brand_flange():
    from dfhunt.studies import law_brand_profile
    from dfhunt.wheelset.flange import flange_contact

    p = get_preset("law-brand")
    return p, law_brand_profile(2.5344), [flange_contact(0.03, 2e5, params=p)]


@pytest.mark.slow
@pytest.mark.parametrize("method", ["DOP853", "LSODA"])
def test_flange_doc_climb_passes_029_ft(law_brand_flange, method):
    # The crossing of a level with margin below the limit is well conditioned: two
    # integrators (explicit Runge-Kutta, Adams/BDF) agree; samples every 1e-4 s.
    p, prof, fl = law_brand_flange
    s = simulate(p, prof, 200.0, {"y": 0.225}, 0.9, lateral_blocks=fl, samples=9001,
                 method=method)
    assert s.termination == "left-profile"
    assert _first_crossing(s, 0.29) == pytest.approx(0.8199, abs=5e-5)       # "0.820 s"


@pytest.mark.slow
@pytest.mark.parametrize("method", ["DOP853", "LSODA"])
def test_flange_doc_climb_time_with_the_graze_resolved(law_brand_flange, method):
    # Steps of at most 0.5 ms cannot jump the 1.3 ms the peak spends beyond 0.3 ft.
    p, prof, fl = law_brand_flange
    s = simulate(p, prof, 200.0, {"y": 0.225}, 0.9, lateral_blocks=fl, samples=9001,
                 method=method, max_step=5e-4)
    assert s.termination == "left-profile"
    assert s.event_time == pytest.approx(0.8247, abs=5e-5)                  # "0.8247 s"
    # a graze: the wheelset reaches 0.3 ft almost at rest laterally (|y_dot| = 0.45 ft/s,
    # against 2.9 ft/s at 0.29 ft), so the peak overshoots the limit by only
    # y_dot**2 / (2 |y_ddot|) ~ 1.4e-4 ft
    assert s.t[-1] == s.event_time and abs(s.y_dot[-1]) < 0.6


@pytest.mark.slow
def test_flange_doc_climb_from_025_ft(law_brand_flange):
    p, prof, fl = law_brand_flange
    for method in ("DOP853", "LSODA"):
        s = simulate(p, prof, 200.0, {"y": 0.25}, 2.0, lateral_blocks=fl, samples=201,
                     method=method)
        assert s.termination == "left-profile" and round(s.event_time, 3) == 0.302
        assert abs(s.y_dot[-1]) > 3.0                      # transversal, not a graze
