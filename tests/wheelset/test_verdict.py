"""The centred wheelset's stability and the verdict on the cycles found (issue 11, item 2).

Independent expectations: the centre's stability from the eigenvalues of the
Section 3 state matrix written out here by hand (errata item 1), with the
profile's zero-amplitude stiffnesses computed here from its coefficients
(K_g(0) = F_g'(0) = 2 W a1 / l + 2 W a2, in series with the 1e6 lbf/ft track;
K_a(0) = W l a1); the regime boundaries against the README's Hopf speed
181.124 ft/s and folds 184.094 (report DF) / 185.144 ft/s (SIDF) for
garg-base on garg-conical-new.
"""

import math

import numpy as np
import pytest

from dfhunt.wheelset import get_preset, get_profile
from dfhunt.wheelset.verdict import (
    REGIMES,
    centre_stability,
    regime_ranges,
    stability_verdict,
)


def hand_state_matrix(p, V, alpha, kg, ka):
    """x = (y, y', psi, psi'): m y'' + 2 f_L/V y' + (k_y + K_g) y - 2 f_L psi = 0,
    C psi'' + 2 f_T l^2/V psi' + (k_psi - K_a) psi + 2 f_T l alpha/r0 y = 0."""
    return np.array([
        [0.0, 1.0, 0.0, 0.0],
        [-(p.k_y + kg) / p.m, -2 * p.f_L / (p.m * V), 2 * p.f_L / p.m, 0.0],
        [0.0, 0.0, 0.0, 1.0],
        [-2 * p.f_T * p.l * alpha / (p.r0 * p.C), 0.0, -(p.k_psi - ka) / p.C,
         -2 * p.f_T * p.l**2 / (V * p.C)],
    ])


def hand_linearisation(p, prof):
    a1, a2 = prof.coefficients[1], prof.coefficients[2]
    kg0 = 2 * p.W * a1 / p.l + 2 * p.W * a2
    kg = kg0 if math.isinf(p.k_track) else kg0 * p.k_track / (kg0 + p.k_track)
    return a1, kg, p.W * p.l * a1


@pytest.mark.parametrize("k_track", [1e6, math.inf])
def test_centre_stability_against_hand_built_eigenvalues(k_track):
    p = get_preset("garg-base").replace(k_track=k_track)
    prof = get_profile("garg-conical-new")
    speeds = np.array([60.0, 100.0, 150.0, 181.0, 181.3, 183.0, 200.0, 400.0])
    alpha, kg, ka = hand_linearisation(p, prof)
    expected = [np.max(np.linalg.eigvals(hand_state_matrix(p, V, alpha, kg, ka)).real) < 0
                for V in speeds]
    c = centre_stability(p, prof, speeds)
    np.testing.assert_array_equal(c.stable, expected)
    np.testing.assert_array_equal(c.hurwitz_stable, expected)
    assert expected[:4] == [True] * 4 and expected[5:] == [False] * 3
    assert "garg-conical-new linearised at y = 0" in c.model


def test_critical_speed_of_the_centre_is_the_hopf_speed():
    p, prof = get_preset("garg-base"), get_profile("garg-conical-new")
    c = centre_stability(p, prof, 100.0)
    assert round(c.critical_speed, 3) == 181.124          # README: Hopf 181.124 ft/s
    d = c.to_dict()
    assert d["columns"]["stable"] == [True] and d["units"]["critical_speed"] == "ft/s"
    assert d["critical_speed"] == pytest.approx(c.critical_speed) and "linearised" in d["model"]


@pytest.mark.parametrize("variant,fold", [("report", 184.094), ("sidf", 185.144)])
def test_bifurcation_regimes_agree_with_hopf_and_fold(variant, fold):
    from dfhunt import bifurcation_diagram

    p, prof = get_preset("garg-base"), get_profile("garg-conical-new")
    d = bifurcation_diagram(p, prof, conicity_df=variant)
    ranges = regime_ranges(d)
    assert [r["regime"] for r in ranges] == ["stable", "stable-bounded-basin", "hunting", "unstable"]
    assert [r["centre_stable"] for r in ranges] == [True, True, False, False]
    assert ranges[0]["from"] == 0.0 and ranges[-1]["to"] == math.inf
    for a, b in zip(ranges[:-1], ranges[1:]):
        assert a["to"] == b["from"]
    assert round(ranges[2]["from"], 3) == 181.124        # Hopf: the centre loses stability
    assert round(ranges[2]["to"], 3) == fold              # fold: the stable cycle is lost
    # the lowest speed with a cycle ends the 'stable' range (the unstable cycle enters the
    # validity interval there)
    assert ranges[1]["from"] == pytest.approx(d.lowest_speed, rel=1e-12)
    for r in ranges:
        assert r["description"] == REGIMES[r["regime"]]


def test_the_four_verdicts():
    kw = dict(limit=0.185, length_unit="ft")
    r, v = stability_verdict(True, [], [], **kw)
    assert r == "stable" and v.startswith("stable:") and "no limit cycle" in v and "0.185 ft" in v
    r, v = stability_verdict(True, [0.1228], [False], **kw)
    assert r == "stable-bounded-basin" and "unstable cycle at Y = 0.1228 ft bounds the basin" in v
    assert "larger disturbances grow beyond the profile's validity" in v
    # Law & Brand with the flange: stable centre, unstable tread cycle, stable flange cycle
    r, v = stability_verdict(True, [0.2, 0.02], [True, False], limit=0.3, length_unit="ft")
    assert r == "stable-bounded-basin" and "grow to the stable cycle at Y = 0.2 ft" in v
    r, v = stability_verdict(False, [0.04879, 0.09436], [True, False], **kw)
    assert r == "hunting" and v.startswith("hunting on the stable cycle at Y = 0.04879 ft")
    assert "beyond the unstable cycle at Y = 0.09436 ft" in v
    r, v = stability_verdict(False, [], [], **kw)
    assert r == "unstable" and "no bounded cycle within the profile's validity" in v
    r, v = stability_verdict(False, [0.1], [False], what="orbit", **kw)
    assert r == "unstable" and "no bounded orbit" in v
    assert set(REGIMES) == {"stable", "stable-bounded-basin", "hunting", "unstable", "undetermined",
                            "unresolved"}


def test_centre_stability_rejects_bad_speeds():
    p, prof = get_preset("garg-base"), get_profile("garg-conical-new")
    with pytest.raises(ValueError, match="speeds > 0"):
        centre_stability(p, prof, [100.0, -1.0])


@pytest.mark.parametrize("a1", [-0.02, -1e-4])
def test_centre_with_non_positive_conicity_against_hand_built_eigenvalues(a1):
    # no kinematic oscillation: the centre is stable at every speed or at none (a0 decides)
    from dfhunt.wheelset import PolynomialProfile

    p = get_preset("garg-base")
    prof = PolynomialProfile((0.0, a1, 0.0, 1.0), (-0.2, 0.2), "ft", "negative")
    speeds = np.array([20.0, 100.0, 300.0])
    alpha, kg, ka = hand_linearisation(p, prof)
    expected = [np.max(np.linalg.eigvals(hand_state_matrix(p, V, alpha, kg, ka)).real) < 0
                for V in speeds]
    c = centre_stability(p, prof, speeds)
    np.testing.assert_array_equal(c.stable, expected)
    assert len(set(expected)) == 1 and math.isnan(c.critical_speed)
    assert "<= 0 (no kinematic oscillation)" in c.model


def test_centre_at_a_vanishing_speed_is_decided_by_the_exact_sign_tests():
    """At 1e-6 ft/s the state matrix is stiff (creep damping ~1e10 1/s) and the spectral abscissa
    sits within rounding of 0; the creep-dominated wheelset is stable (far below the critical
    speed, and every Hurwitz determinant positive), as the CLI must say (new-user test)."""
    from dfhunt.wheelset import get_preset, get_profile
    from dfhunt.wheelset.verdict import centre_stability

    c = centre_stability(get_preset("garg-base"), get_profile("garg-conical-new"), [1e-6, 1e-3, 100.0])
    assert c.hurwitz_stable.tolist() == [True, True, True]
    assert c.stable.tolist() == [True, True, True]
