"""Hunting limit cycles of the wheelset: three routes, stability, bifurcation.

Expected values come from routes independent of the code under test: the
eigenvalues of the quasi-linear state matrix (numpy), the describing functions
evaluated directly from the profile, python-control's frequency response.
"""

import math

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from dfhunt.wheelset import PolynomialProfile, Wheelset, get_preset, get_profile
from dfhunt.wheelset.bifurcation import bifurcation_diagram
from dfhunt.wheelset.hunting import HUNTING_METHODS, hunting_limit_cycles
from dfhunt.wheelset.quasilinear import QuasiLinearWheelset
from dfhunt.wheelset.report_df import series_stiffness

BASE = get_preset("garg-base")
CONICAL = get_profile("garg-conical-new")
LAW_BRAND = get_preset("law-brand")
A3_VALUES = (0.6336, 1.2672, 2.5344)


def quasi_linear_matrix(params, profile, Y, V, variant):
    """A(Y, V) built directly from the profile's describing functions (numpy only)."""
    alpha = profile.conicity_df(Y, variant)
    kg = series_stiffness(profile.gravitational_stiffness_df(Y, params.W, params.l), params.k_track)
    ka = profile.yaw_gravitational_stiffness_df(Y, params.W, params.l)
    return Wheelset(params).state_matrix(V, alpha, kg, ka)


def spectral_abscissa(params, profile, Y, V, variant):
    return np.max(np.linalg.eigvals(quasi_linear_matrix(params, profile, Y, V, variant)).real, axis=-1)


@pytest.mark.parametrize("variant", ["report", "sidf"])
@pytest.mark.parametrize("speed", [120.0, 150.0, 182.0, 183.5])
def test_closed_form_cycles_are_imaginary_eigenvalues(speed, variant):
    r = hunting_limit_cycles(BASE, CONICAL, speed, method="closed-form", conicity_df=variant)
    assert len(r.cycles) >= 1
    for c in r.cycles:
        ev = np.linalg.eigvals(quasi_linear_matrix(BASE, CONICAL, c.amplitude, speed, variant))
        crit = ev[np.argmin(np.abs(ev.real))]
        assert abs(crit.real) < 1e-9 * abs(crit)
        assert abs(abs(crit.imag) - c.frequency) < 1e-9 * c.frequency
        # stability: amplitude slightly above the cycle sees a stable quasi-linear system
        h = 1e-4
        above = spectral_abscissa(BASE, CONICAL, c.amplitude + h, speed, variant)
        below = spectral_abscissa(BASE, CONICAL, c.amplitude - h, speed, variant)
        assert c.stable == bool(above < 0 < below)
        assert c.stable != bool(below < 0 < above)


def count_crossings(params, profile, V, variant, n=4001):
    """Number of sign changes of the spectral abscissa over the validity interval (numpy only)."""
    Y = np.linspace(0.0, profile.max_amplitude, n)
    s = spectral_abscissa(params, profile, Y, V, variant)
    return int(np.sum(np.sign(s[:-1]) * np.sign(s[1:]) < 0))


def law_brand_profile(a3):
    # Appendix B: a1 = 0.05, a3 in ft^-2, Y up to 0.1 ft (errata item 12)
    return PolynomialProfile((0.0, 0.05, 0.0, a3), (-0.1, 0.1), "ft", f"law-brand a3={a3}")


CASES = [(BASE, CONICAL, V) for V in (120.0, 150.0, 182.0, 183.5, 184.5)] + [
    (LAW_BRAND, law_brand_profile(a3), V) for a3 in A3_VALUES for V in (118.0, 124.0)
]


@pytest.mark.parametrize("variant", ["report", "sidf"])
@pytest.mark.parametrize("params,profile,speed", CASES,
                         ids=[f"{p.name}-{pr.name}-{V}" for p, pr, V in CASES])
def test_three_routes_agree_and_find_every_cycle(params, profile, speed, variant):
    results = {m: hunting_limit_cycles(params, profile, speed, method=m, conicity_df=variant)
               for m in HUNTING_METHODS}
    ref = results["closed-form"]
    assert len(ref.cycles) == count_crossings(params, profile, speed, variant)
    for m, r in results.items():
        assert len(r.cycles) == len(ref.cycles), m
        for c, c0 in zip(r.cycles, ref.cycles):
            assert c.amplitude == pytest.approx(c0.amplitude, rel=1e-8, abs=0), m
            assert c.frequency == pytest.approx(c0.frequency, rel=1e-8, abs=0), m
            # Loeb (Nyquist), d Re(s)/dY (harmonic balance) and dV_cr/dY (closed form) agree
            assert c.stable == c0.stable, m
            assert c.method == m and c.speed == speed
    for c in results["nyquist"].cycles:
        assert c.residual <= 1e-12


def test_nyquist_plant_is_the_conicity_loop():
    # the Nyquist route's amplitude-dependent plant equals Wheelset.conicity_loop evaluated
    # by python-control with the same K_g*, K_a*
    prob = QuasiLinearWheelset(BASE, CONICAL, "report", ())
    V = 150.0
    plant = prob.nyquist_plant(V)
    for Y in (0.01, 0.1, 0.17):
        kg = series_stiffness(CONICAL.gravitational_stiffness_df(Y, BASE.W, BASE.l), BASE.k_track)
        ka = CONICAL.yaw_gravitational_stiffness_df(Y, BASE.W, BASE.l)
        loop = Wheelset(BASE).conicity_loop(V, float(kg), float(ka))
        for w in (5.0, 21.0, 80.0):
            assert complex(plant.frequency_response(Y, w)) == pytest.approx(
                complex(loop(1j * w)), rel=1e-11)


def test_above_all_critical_speeds_no_cycle_and_cone_has_none():
    # a straight cone: constant DFs -> a cycle only at exactly V_cr; none elsewhere
    cone = PolynomialProfile.cone(0.05, max_amplitude=0.2)
    for m in HUNTING_METHODS:
        assert hunting_limit_cycles(BASE, cone, 150.0, method=m).cycles == ()
    assert hunting_limit_cycles(BASE, CONICAL, 190.0, method="harmonic-balance").cycles == ()


def test_lateral_blocks_flow_through_every_route():
    class Spring:  # a linear extra lateral stiffness: N(Y) = k (force/length)
        def __init__(self, k):
            self.k = k

        def describing_function(self, Y):
            return np.full(np.shape(Y), self.k)

    blocks = (Spring(2e4),)
    out = {m: hunting_limit_cycles(BASE, CONICAL, 150.0, method=m, lateral_blocks=blocks)
           for m in HUNTING_METHODS}
    ref = out["closed-form"].cycles
    base = hunting_limit_cycles(BASE, CONICAL, 150.0).cycles
    assert ref and ref[0].amplitude != pytest.approx(base[0].amplitude, rel=1e-3)
    for m, r in out.items():
        assert [c.amplitude for c in r.cycles] == pytest.approx([c.amplitude for c in ref], rel=1e-8)
    # independent: the spring is the same as a larger k_y
    stiffer = BASE.replace(k_y=BASE.k_y + 2e4)
    alt = hunting_limit_cycles(stiffer, CONICAL, 150.0, method="harmonic-balance").cycles
    assert [c.amplitude for c in alt] == pytest.approx([c.amplitude for c in ref], rel=1e-10)


def test_errors_and_result_api(tmp_path):
    with pytest.raises(ValueError, match="unknown method"):
        hunting_limit_cycles(BASE, CONICAL, 150.0, method="magic")
    with pytest.raises(ValueError, match="conicity_df"):
        hunting_limit_cycles(BASE, CONICAL, 150.0, conicity_df="nope")
    with pytest.raises(ValueError, match="speed"):
        hunting_limit_cycles(BASE, CONICAL, -1.0)
    with pytest.raises(ValueError, match="validity interval"):
        hunting_limit_cycles(BASE, CONICAL, 150.0, amplitudes=[0.01, 0.19])
    with pytest.raises(ValueError, match="no finite validity"):
        hunting_limit_cycles(BASE, PolynomialProfile((0, 0.05, 0, 1.0)), 150.0)
    with pytest.raises(TypeError, match="unexpected"):
        hunting_limit_cycles(BASE, CONICAL, 150.0, bogus=1)
    r = hunting_limit_cycles(BASE, CONICAL, 182.0)
    d = r.to_dict()
    assert set(d["cycles"][0]) >= {"amplitude", "frequency", "stable", "speed", "method", "residual"}
    assert d["units"]["amplitude"] == "ft" and d["units"]["frequency"] == "rad/s"
    import json
    json.dumps(d, allow_nan=False)
    text = r.to_csv(tmp_path / "c.csv")
    assert text.startswith("# units:") and len(text.strip().splitlines()) == 2 + len(r.cycles)
    with pytest.raises(FileExistsError):
        r.to_csv(tmp_path / "c.csv", overwrite=False)
    assert r.amplitude.shape == (2,) and r.stable.dtype == bool


def test_flange_contact_flows_through_every_route():
    from dfhunt.wheelset.flange import flange_contact

    prof = law_brand_profile(2.5344)
    fl = (flange_contact(0.03, 2e5, params=LAW_BRAND),)
    out = {m: hunting_limit_cycles(LAW_BRAND, prof, 126.0, method=m, lateral_blocks=fl)
           for m in HUNTING_METHODS}
    ref = out["closed-form"].cycles
    # without the flange: one unstable cycle; with it a second, stable one beyond the clearance
    assert [c.stable for c in hunting_limit_cycles(LAW_BRAND, prof, 126.0).cycles] == [False]
    assert [c.stable for c in ref] == [False, True] and ref[1].amplitude > 0.03 > ref[0].amplitude
    for m, r in out.items():
        assert [c.amplitude for c in r.cycles] == pytest.approx([c.amplitude for c in ref], rel=1e-8)
        assert [c.stable for c in r.cycles] == [c.stable for c in ref]
    # independent: imaginary eigenvalues with K_f*(Y) from the dead-zone formula written out here
    for c in ref:
        Y, d, k = c.amplitude, 0.03, 2e5
        x = d / Y
        kf = k * (1 - (2 / np.pi) * (np.arcsin(x) + x * np.sqrt(1 - x * x))) if Y > d else 0.0
        alpha = prof.conicity_df(Y, "report")
        kg = prof.gravitational_stiffness_df(Y, LAW_BRAND.W, LAW_BRAND.l) + kf
        ka = prof.yaw_gravitational_stiffness_df(Y, LAW_BRAND.W, LAW_BRAND.l)
        ev = np.linalg.eigvals(Wheelset(LAW_BRAND).state_matrix(126.0, alpha, kg, ka))
        assert np.min(np.abs(ev.real)) < 1e-9 * np.max(np.abs(ev))
    d = bifurcation_diagram(LAW_BRAND, prof, lateral_blocks=fl, method="harmonic-balance")
    assert [f.kind for f in d.folds] == ["minimum"] and d.lowest_speed_at == "fold"
    assert d.folds[0].amplitude == pytest.approx(0.03, rel=1e-3)


@settings(max_examples=8, deadline=None)
@given(speed=st.floats(95.0, 186.0), variant=st.sampled_from(["report", "sidf"]))
def test_routes_agree_at_random_speeds(speed, variant):
    res = [hunting_limit_cycles(BASE, CONICAL, speed, method=m, conicity_df=variant).cycles
           for m in HUNTING_METHODS]
    n = count_crossings(BASE, CONICAL, speed, variant)
    for cycles in res:
        assert len(cycles) == n
        assert [c.amplitude for c in cycles] == pytest.approx([c.amplitude for c in res[0]], rel=1e-8)
        assert [c.stable for c in cycles] == [c.stable for c in res[0]]
    # stability alternates along the amplitude axis (stable, unstable, ...)
    if len(res[0]) == 2:
        assert [c.stable for c in res[0]] == [True, False]


def test_hunting_result_plot():
    import matplotlib.pyplot as plt

    r = hunting_limit_cycles(BASE, CONICAL, 183.5)
    h = r.plot()
    ax = h.axes[0, 0]
    assert sum("stable" in t.get_text() for t in ax.texts) == 2
    plt.close(h.figure)


@pytest.mark.parametrize("variant", ["report", "sidf"])
def test_frozen_conicity_loop_through_python_control_has_the_same_cycle(variant):
    # Freeze K_g*, K_a* at a cycle's amplitude: Wheelset.conicity_loop is then an ordinary
    # python-control ss, and the conicity block alone must intersect it at the same (Y, omega).
    from dfhunt.engine.limit_cycles import find_limit_cycles
    from dfhunt.nonlinearities.profile_terms import conicity_block

    V = 150.0
    c0 = hunting_limit_cycles(BASE, CONICAL, V, conicity_df=variant).cycles[0]
    Y = c0.amplitude
    kg = float(series_stiffness(CONICAL.gravitational_stiffness_df(Y, BASE.W, BASE.l), BASE.k_track))
    ka = float(CONICAL.yaw_gravitational_stiffness_df(Y, BASE.W, BASE.l))
    loop = Wheelset(BASE).conicity_loop(V, kg, ka)
    res = find_limit_cycles(loop, conicity_block(CONICAL, variant), np.linspace(0.0, 0.185, 801))
    match = [c for c in res.cycles if abs(c.amplitude - Y) < 1e-3]
    assert len(match) == 1
    assert match[0].amplitude == pytest.approx(Y, rel=1e-10)
    assert match[0].frequency == pytest.approx(c0.frequency, rel=1e-10)
    assert abs(1 + complex(loop(1j * match[0].frequency)) * conicity_block(CONICAL, variant)
               .describing_function(Y).real) < 1e-10


def test_yaw_amplitude_and_phase_are_the_mode_shape():
    # independent: the null vector of (j w I - A(Y, V)) from the SVD
    r = hunting_limit_cycles(BASE, CONICAL, 182.0, method="harmonic-balance")
    for c in r.cycles:
        M = 1j * c.frequency * np.eye(4) - quasi_linear_matrix(BASE, CONICAL, c.amplitude, 182.0, "report")
        x = np.linalg.svd(M)[2][-1].conj()
        q = x[2] / x[0]
        assert c.yaw_amplitude == pytest.approx(abs(q) * c.amplitude, rel=1e-9)
        assert c.yaw_phase == pytest.approx(np.angle(q), abs=1e-9)
    assert r.to_dict()["units"]["yaw_amplitude"] == "rad"


def test_limit_cycles_carry_their_model():
    """The cycles carry the model they were computed from (conicity DF included); its
    quasi-linear system is the one the Nyquist picture uses."""
    from dfhunt.wheelset.model import HuntingModel

    p, prof = get_preset("garg-base"), get_profile("garg-conical-new")
    r = hunting_limit_cycles(p, prof, 150.0, conicity_df="sidf")
    assert isinstance(r.model, HuntingModel)
    assert r.params is p and r.profile is prof and r.model.conicity_df.name == "sidf"
    assert r.nyquist_problem()[0] is not None
    again = hunting_limit_cycles(r.model, speed=150.0)
    assert again.model is r.model
    np.testing.assert_array_equal(again.amplitude, r.amplitude)
