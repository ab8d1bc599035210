"""The Law & Brand flange study (issue 7), checked by routes independent of the closed form.

(Fixtures ``params``, ``study``, ``fl`` in ``conftest.py``; the comparison with exact
orbit branches is in ``test_law_brand_orbits.py``.)

Truth sources:

* the describing functions of the cubic ``g = a1 v + a3 v^3`` typed here from
  the report's formulas (Section 4, errata items 4-6):
  ``K_g* = (W/l)(2 a1 + 3 a3 Y^2)``, ``K_a* = W l (a1 + 3/2 a3 Y^2)``,
  ``alpha_e* = a1 + a3 Y^2 / 2`` (report) or ``a1 + 3/4 a3 Y^2`` (SIDF), and
  the flange's dead-zone DF (Gelb & Vander Velde), fed to the *eigenvalue*
  route of :func:`linear_stability` (not the closed form);
* Floquet multipliers of exact periodic orbits (shooting) for the stability labels;
* direct time integration for the basin of the stable flange-contact cycle.
"""

import json
import math

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st
from scipy.optimize import minimize_scalar

from dfhunt.studies.law_brand import (
    LAW_BRAND_A3,
    FlangeStudy,
    flange_branch_speeds,
    flange_study,
    law_brand_profile,
)
from dfhunt.wheelset.closed_form import critical_speed_curve
from dfhunt.wheelset.hunting import hunting_limit_cycles
from dfhunt.wheelset.linear import linear_stability
from dfhunt.wheelset.orbits import periodic_orbit
from dfhunt.wheelset.parameters import get_preset
from dfhunt.wheelset.time_domain import simulate

DELTA, KF, A1 = 0.03, 2e5, 0.05
#: Loose shooting/integration tolerances: amplitudes to ~1e-7, far below what is checked.
ORB = dict(rtol=1e-8, atol=1e-10)


def gelb_dead_zone(A, delta=DELTA, k=KF):
    """Dead-zone DF: k [1 - (2/pi)(asin(d/A) + (d/A) sqrt(1 - (d/A)^2))] for A > d, else 0."""
    if A <= delta:
        return 0.0
    r = delta / A
    return k * (1.0 - 2.0 / math.pi * (math.asin(r) + r * math.sqrt(1.0 - r * r)))


def eigen_speed(p, a3, Y, variant="sidf", flange=True):
    """Speed of a cycle of amplitude Y by the eigenvalue route with hand-typed DFs (ft/s)."""
    W, l = p.W, p.l
    alpha = A1 + (0.75 if variant == "sidf" else 0.5) * a3 * Y * Y
    kg = W / l * (2 * A1 + 3 * a3 * Y * Y) + (gelb_dead_zone(Y) if flange else 0.0)
    ka = W * l * (A1 + 1.5 * a3 * Y * Y)
    return linear_stability(p, alpha, method="eigenvalues", lateral_stiffness=kg,
                            yaw_stiffness=ka).critical_speed


# -- the profile --------------------------------------------------------------------------------
def test_law_brand_profile_is_the_appendix_b_cubic():
    p = law_brand_profile(1.2672)
    y = np.linspace(-0.3, 0.3, 13)
    np.testing.assert_allclose(p.g(y), 0.05 * y + 1.2672 * y**3, rtol=0, atol=1e-15)
    assert p.max_amplitude == 0.3 and p.validity == (-0.3, 0.3)
    assert law_brand_profile(0.0, max_amplitude=0.2).max_amplitude == 0.2
    assert LAW_BRAND_A3 == (0.0, 0.6336, 1.2672, 2.5344)
    # Law & Brand's nondimensional curvatures 0, 3.96, 7.92, 15.84 times 1/l^2 (l = 2.5 ft)
    np.testing.assert_allclose(LAW_BRAND_A3, np.array([0, 3.96, 7.92, 15.84]) / 2.5**2, rtol=1e-12)


@pytest.mark.parametrize("kwargs, text", [
    (dict(a3=-1.0), "`a3` must be >= 0"),
    (dict(a3=1.0, max_amplitude=0.0), "max_amplitude"),
    (dict(a3=1.0, a1=-0.05), "a1"),
])
def test_law_brand_profile_refuses_bad_values(kwargs, text):
    with pytest.raises(ValueError, match=text):
        law_brand_profile(**kwargs)


# -- closed form against the eigenvalue route with hand-typed describing functions ---------------
def test_cone_with_flange_branch_is_the_linear_boundary_with_the_dead_zone_stiffness(params, study):
    """a3 = 0: V(Y) = linear_stability(a1, k = 2 W a1/l + K_f*(Y), K_a = W l a1) by eigenvalues."""
    for v in ("report", "sidf"):
        c = study.case(0.0, flange=True, conicity_df=v)
        Y = c.curve.Y1
        pick = np.searchsorted(Y, [0.01, 0.031, 0.05, 0.1, 0.2, 0.29])
        for i in pick:
            kg = 2 * params.W * A1 / params.l + gelb_dead_zone(Y[i])
            ref = linear_stability(params, A1, method="eigenvalues", lateral_stiffness=kg,
                                   yaw_stiffness=params.W * params.l * A1).critical_speed
            assert c.curve.V_cr[i] == pytest.approx(ref, rel=1e-10)
            assert c.diagram.speed[i] == pytest.approx(ref, rel=1e-10)
    c = study.case(0.0, flange=True, conicity_df="sidf")
    hopf = linear_stability(params, A1, lateral_stiffness=2 * params.W * A1 / params.l,
                            yaw_stiffness=params.W * params.l * A1).critical_speed
    # the branch appears at the clearance at the Hopf speed and stays stable to |y| = 0.3 ft
    assert c.contact_amplitude == DELTA and c.contact_speed == pytest.approx(hopf, rel=1e-10)
    assert c.climb_at == "validity limit" and c.climb_amplitude == pytest.approx(0.3)
    assert c.climb_speed == pytest.approx(eigen_speed(params, 0.0, 0.3), rel=1e-10)
    assert study.case(0.0, flange=False, conicity_df="sidf").climb_at == "none"


@pytest.mark.parametrize("variant", ["report", "sidf"])
def test_cubic_flange_branch_matches_the_eigenvalue_route(params, study, variant):
    c = study.case(2.5344, flange=True, conicity_df=variant)
    Y = c.curve.Y1
    for i in np.searchsorted(Y, [0.02, 0.04, 0.08, 0.15, 0.25]):
        ref = eigen_speed(params, 2.5344, Y[i], variant)
        assert c.curve.V_cr[i] == pytest.approx(ref, rel=1e-10)
        assert c.diagram.speed[i] == pytest.approx(ref, rel=1e-10)
    # without the flange the tread branch decreases monotonically (subcritical, no fold)
    free = study.case(2.5344, flange=False, conicity_df=variant)
    assert free.diagram.hopf_kind == "subcritical" and free.diagram.folds == ()
    assert free.diagram.lowest_speed == pytest.approx(eigen_speed(params, 2.5344, 0.3, variant,
                                                                  flange=False), rel=1e-10)


@pytest.mark.parametrize("a3", [0.6336, 2.5344])
def test_contact_and_climb_speeds_are_the_extrema_of_the_eigenvalue_route(params, study, a3):
    """The flange branch appears at the minimum of V(Y) just above the clearance and is lost at
    the maximum of V(Y) (the fold): both located here by a scalar optimiser on the eigenvalue
    route, independently of the diagram's fold finder."""
    for v in ("report", "sidf"):
        c = study.case(a3, conicity_df=v)
        lo = minimize_scalar(lambda y: eigen_speed(params, a3, y, v), bounds=(0.02, 0.05),
                             method="bounded", options={"xatol": 1e-9})
        hi = minimize_scalar(lambda y: -eigen_speed(params, a3, y, v), bounds=(0.05, 0.25),
                             method="bounded", options={"xatol": 1e-9})
        # the contact fold sits 2e-8 .. 7e-7 ft above the clearance: K_f* grows like
        # (Y - delta)^(3/2), faster than the centred difference of the diagram's fold
        # finder (step 3e-7 ft) can resolve, hence the looser tolerances here
        assert c.contact_speed == pytest.approx(lo.fun, rel=1e-7)
        assert c.contact_amplitude == pytest.approx(lo.x, abs=1e-6)
        assert DELTA - 1e-6 <= c.contact_amplitude < DELTA + 1e-5
        assert c.climb_at == "fold"
        assert c.climb_speed == pytest.approx(-hi.fun, rel=1e-9)
        assert c.climb_amplitude == pytest.approx(hi.x, rel=1e-4)


def test_study_rows_and_branches(study):
    assert len(study.cases) == 4 * 2 * 2
    assert study.a3_values == LAW_BRAND_A3 and study.variants == ("report", "sidf")
    for c in study.cases:
        if not c.flange:
            assert math.isnan(c.contact_speed) and c.climb_at == "none"
            continue
        # contact below the Hopf speed (a3 > 0) or at it (cone), climb far above
        assert c.contact_speed <= c.diagram.hopf_speed * (1 + 1e-12)
        assert c.climb_speed > 1.5 * c.diagram.hopf_speed
    # the stable flange-contact branch shrinks (lower loss speed) with the tread curvature
    climb = [study.case(a, conicity_df="sidf").climb_speed for a in LAW_BRAND_A3]
    assert climb == sorted(climb, reverse=True)


# -- stability labels against Floquet multipliers -------------------------------------------------
@pytest.fixture(scope="module")
def orbits200(law_brand_flange_orbits_200):
    """The SIDF cycles at 200 ft/s on a3 = 2.5344 and the exact orbits shot from them (at the
    default shooting tolerances, tighter than ``ORB``): ``tests/conftest.py``, shared with
    ``tests/wheelset/test_orbit_minimal_period.py``.  The stable one is the cycle the
    simulations below converge to, the unstable one the threshold between return and climb."""
    return law_brand_flange_orbits_200


def test_df_stability_labels_agree_with_floquet_multipliers(orbits200):
    cycles, orbits = orbits200
    assert [c.stable for c in cycles] == [True, False]
    for c, o in zip(cycles, orbits):
        assert o.trivial_multiplier_error < 1e-6
        assert o.stable == c.stable
        assert (o.max_nontrivial_modulus < 1) == c.stable
        # the SIDF cycle is within 2 % of the exact one in amplitude and frequency
        assert o.amplitude == pytest.approx(c.amplitude, rel=0.02)
        assert o.frequency == pytest.approx(c.frequency, rel=0.025)
        assert o.amplitude > DELTA  # both cycles ride on the flange


def test_cone_flange_cycle_is_floquet_stable(params, fl):
    prof = law_brand_profile(0.0)
    (c,) = hunting_limit_cycles(params, prof, 160.0, conicity_df="sidf", lateral_blocks=[fl]).cycles
    assert c.stable
    o = periodic_orbit(params, prof, 160.0, guess=c, lateral_blocks=[fl], **ORB)
    assert o.stable and o.max_nontrivial_modulus < 0.9
    # the cone's only nonlinearity is the deadband: the describing function is within 0.1 %
    assert o.amplitude == pytest.approx(c.amplitude, rel=1e-3)


# -- time domain ------------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def exact_stable(orbits200):
    """The stable exact flange orbit at 200 ft/s (0.0457 ft, 22.2 rad/s)."""
    o = orbits200[1][0]                      # shot from the stable SIDF cycle
    assert o.amplitude == pytest.approx(0.0457, abs=5e-4)
    return o


@pytest.mark.parametrize("y0, t_end", [(0.01, 7.0), (0.15, 6.0)])
def test_simulation_converges_to_the_stable_flange_cycle(params, fl, exact_stable, y0, t_end):
    """From a small and from a large disturbance, both inside the unstable cycle (0.217 ft)."""
    s = simulate(params, law_brand_profile(2.5344), 200.0, {"y": y0}, t_end, lateral_blocks=[fl],
                 rtol=1e-6, atol=1e-9, samples=201)
    assert s.termination == "completed"
    assert s.final_amplitude == pytest.approx(exact_stable.amplitude, rel=1e-3)


def test_the_unstable_flange_orbit_separates_return_from_climb(params, fl, orbits200):
    """Just inside (0.21 ft) and just outside (0.225 ft) the exact unstable orbit (0.2173 ft)."""
    prof = law_brand_profile(2.5344)
    unstable = orbits200[1][1]                # shot from the unstable SIDF cycle
    assert not unstable.stable and 0.21 < unstable.amplitude < 0.225
    kw = dict(lateral_blocks=[fl], rtol=1e-7, atol=1e-10, samples=201)
    inside = simulate(params, prof, 200.0, {"y": 0.21}, 4.0, **kw)
    outside = simulate(params, prof, 200.0, {"y": 0.225}, 4.0, **kw)
    assert inside.termination == "completed" and inside.final_amplitude < 0.06
    assert outside.termination == "left-profile"


def test_disturbance_beyond_the_unstable_cycle_climbs_the_flange(params, fl):
    prof = law_brand_profile(2.5344)
    s = simulate(params, prof, 200.0, {"y": 0.25}, 5.0, lateral_blocks=[fl], rtol=1e-6,
                 atol=1e-9, samples=201)
    assert s.termination == "left-profile" and s.amplitude_trend == "left-profile"
    assert abs(s.y[-1]) == pytest.approx(prof.max_amplitude, rel=1e-9)
    assert s.event_time < 1.0


# -- the result object --------------------------------------------------------------------------
def test_study_result_api(study, tmp_path):
    assert isinstance(study, FlangeStudy)
    d = json.loads(json.dumps(study.to_dict()))
    assert d["units"]["contact_speed"] == "ft/s" and d["clearance"] == DELTA
    assert len(d["columns"]["a3"]) == 16 and len(d["cases"]) == 16
    text = study.to_csv()
    assert text.startswith("# units: a3=ft^-2") and len(text.strip().splitlines()) == 18
    path = tmp_path / "study.csv"
    study.to_csv(path)
    with pytest.raises(FileExistsError):
        study.to_csv(path, overwrite=False)
    with pytest.raises(ValueError, match="no case a3=9"):
        study.case(9.0)


def test_flange_branch_speeds(study):
    c = study.case(2.5344, conicity_df="sidf")
    v = flange_branch_speeds(c, 3)
    assert v.shape == (3,) and c.contact_speed < v[0] < v[-1] < c.climb_speed
    with pytest.raises(ValueError, match="no stable flange-contact branch"):
        flange_branch_speeds(study.case(2.5344, flange=False, conicity_df="sidf"))


@pytest.mark.parametrize("kwargs, text", [
    (dict(bogus=1), "bogus"),
    (dict(clearance=-0.03), "clearance"),
    (dict(clearance=0.5), "below `max_amplitude`"),
    (dict(variants=["kb"]), "variants"),
    (dict(a3_values=[]), "a3_values"),
])
def test_flange_study_refuses_bad_input(kwargs, text):
    with pytest.raises((ValueError, TypeError), match=text):
        flange_study(**kwargs)


def test_flange_study_refuses_si_parameters():
    with pytest.raises(ValueError, match="feet"):
        flange_study(get_preset("law-brand").to_si(), [0.0])


def test_study_plots(study):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from dfhunt.plotting.flange import flange_accuracy_plot

    h = study.plot()
    assert h.axes.shape == (2, 2) and all(len(h.lines[i]) > 0 for i in np.ndindex(h.lines.shape))
    h2 = study.plot("curves")
    assert h2.axes[0, 0].get_xlabel().startswith("amplitude")
    with pytest.raises(ValueError, match="kind"):
        study.plot("nyquist")
    with pytest.raises(ValueError, match="empty"):
        flange_accuracy_plot({})
    plt.close("all")


@pytest.mark.parametrize("method", ["harmonic-balance", "nyquist"])
def test_study_by_the_other_routes(study, method):
    s = flange_study(a3_values=[2.5344], variants=["sidf"], method=method,
                     amplitudes=np.linspace(0.0, 0.3, 301))
    ref = study.case(2.5344, conicity_df="sidf")
    c = s.case(2.5344, conicity_df="sidf")
    assert c.climb_at == "fold" and s.method == method
    assert c.climb_speed == pytest.approx(ref.climb_speed, rel=1e-9)
    assert c.contact_speed == pytest.approx(ref.contact_speed, rel=1e-7)


# -- property: any cubic, any clearance ---------------------------------------------------------
@settings(max_examples=12, deadline=None)
@given(a3=st.floats(0.2, 3.0), delta=st.floats(0.01, 0.08), frac=st.floats(0.05, 0.95),
       variant=st.sampled_from(["report", "sidf"]))
def test_flange_branch_property(params, a3, delta, frac, variant):
    """For any cubic and clearance: the branch appears within 1e-3 ft above the clearance, below
    the Hopf speed, and every point of the stable flange branch is on the eigenvalue route."""
    s = flange_study(params, [a3], clearance=delta, variants=[variant],
                     amplitudes=np.linspace(0.0, 0.3, 601))
    c = s.case(a3, conicity_df=variant)
    assert delta - 1e-6 <= c.contact_amplitude <= delta + 1e-3
    assert c.contact_speed < c.diagram.hopf_speed < c.climb_speed
    assert c.climb_at in ("fold", "validity limit")
    y = c.contact_amplitude + frac * (c.climb_amplitude - c.contact_amplitude)
    W, l = params.W, params.l
    r = delta / y
    kf = KF * (1 - 2 / math.pi * (math.asin(r) + r * math.sqrt(1 - r * r)))
    alpha = A1 + (0.75 if variant == "sidf" else 0.5) * a3 * y * y
    ref = linear_stability(params, alpha, lateral_stiffness=W / l * (2 * A1 + 3 * a3 * y * y) + kf,
                           yaw_stiffness=W * l * (A1 + 1.5 * a3 * y * y)).critical_speed
    v = float(critical_speed_curve(params, c.profile, [y], conicity_df=variant,
                                   lateral_blocks=s.lateral_blocks).V_cr[0])
    assert v == pytest.approx(ref, rel=1e-10)
    assert c.contact_speed <= v * (1 + 1e-12) and v <= c.climb_speed * (1 + 1e-12)
