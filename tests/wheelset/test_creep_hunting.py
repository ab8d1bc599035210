"""The wheelset's harmonic balance and bifurcation diagram with creep saturation.

Independent checks: linear creep through the vector balance against the report's
closed form and today's determinant route; mu -> infinity against linear creep; the
fixed-speed route (sign changes of the perturbed growth rate in amplitude) against the
fixed-amplitude route (the speed at each amplitude) — two different solves of one balance.
"""

import math

import numpy as np
import pytest

from dfhunt.wheelset import (
    QuasiLinearWheelset,
    bifurcation_diagram,
    critical_speed_at_amplitude,
    critical_speed_curve,
    get_preset,
    get_profile,
    hunting_limit_cycles,
)
from dfhunt.wheelset.creep import creep_model
from dfhunt.wheelset.creep._balance import creep_hunting_route, creep_speed_route
from dfhunt.wheelset.speed_at_amplitude import SPEED_BRACKET_FACTORS

P = get_preset("garg-base")
PROF = get_profile("garg-conical-new")
GRID = np.linspace(0.0, 0.185, 371)


@pytest.fixture(scope="module")
def problem():
    return QuasiLinearWheelset(P, PROF, "sidf", ())


def test_linear_creep_through_the_vector_balance_is_the_closed_form(problem):
    Y = np.linspace(0.0, 0.18, 13)
    V, W, valid, _ = creep_speed_route(creep_model("linear"), SPEED_BRACKET_FACTORS)(problem, Y)
    curve = critical_speed_curve(P, PROF, Y, conicity_df="sidf")
    assert valid.all()
    np.testing.assert_allclose(V, curve.V_cr, rtol=1e-11)
    np.testing.assert_allclose(W, curve.frequency, rtol=1e-11)


def test_linear_creep_at_a_speed_is_the_determinant_route(problem):
    got = creep_hunting_route(creep_model("linear"))(problem, 150.0, GRID)
    ref = hunting_limit_cycles(P, PROF, 150.0, method="harmonic-balance", conicity_df="sidf",
                               amplitudes=GRID).cycles
    assert len(got) == len(ref) == 1
    assert got[0]["amplitude"] == pytest.approx(ref[0].amplitude, rel=1e-12)
    assert got[0]["frequency"] == pytest.approx(ref[0].frequency, rel=1e-12)
    assert got[0]["stable"] == ref[0].stable
    assert got[0]["yaw_amplitude"] == pytest.approx(ref[0].yaw_amplitude, rel=1e-10)
    assert got[0]["yaw_phase"] == pytest.approx(ref[0].yaw_phase, rel=1e-10)


def test_large_friction_coefficient_tends_to_linear_creep():
    lin = critical_speed_curve(P, PROF, [0.05, 0.12], conicity_df="sidf").V_cr
    for mu, tol in ((1e3, 2e-4), (1e6, 2e-7)):
        got = critical_speed_at_amplitude(P, PROF, [0.05, 0.12], conicity_df="sidf", creep=f"she:{mu:g}")
        # the saturation factor is 1 - u/3 + ..., u ~ 1/mu
        np.testing.assert_allclose(got.speed, lin, rtol=tol)
        assert not np.allclose(got.speed, lin, rtol=tol / 1e3)
    inf = critical_speed_at_amplitude(P, PROF, [0.05, 0.12], conicity_df="sidf", creep=("she", math.inf))
    np.testing.assert_allclose(inf.speed, lin, rtol=1e-12)


def test_default_linear_creep_changes_nothing():
    a = hunting_limit_cycles(P, PROF, 150.0)
    b = hunting_limit_cycles(P, PROF, 150.0, creep="linear")
    assert a.cycles == b.cycles and a.method == b.method == "closed-form"
    assert b.to_dict()["creep"]["law"] == "linear"


@pytest.mark.parametrize("method", ["closed-form", "nyquist"])
def test_routes_that_cannot_include_saturation_refuse_it(method):
    with pytest.raises(ValueError, match=f"method '{method}' cannot include creep saturation.*harmonic-balance"):
        hunting_limit_cycles(P, PROF, 150.0, method=method, creep="she:0.3")
    with pytest.raises(ValueError, match="cannot include creep saturation"):
        bifurcation_diagram(P, PROF, method=method, creep="she:0.3")


def test_saturated_cycles_at_a_speed_agree_with_the_speed_at_their_amplitude():
    res = hunting_limit_cycles(P, PROF, 150.0, conicity_df="sidf", creep="she:0.5", amplitudes=GRID)
    assert res.method == "harmonic-balance" and len(res) >= 2
    Y = res.amplitude
    back = critical_speed_at_amplitude(P, PROF, Y[:2], conicity_df="sidf", creep="she:0.5")
    # the first two cycles lie on the lowest-speed branch V(Y): it returns 150 ft/s there
    np.testing.assert_allclose(back.speed, 150.0, rtol=1e-9)
    np.testing.assert_allclose(back.frequency, res.frequency[:2], rtol=1e-9)
    assert back.to_dict()["creep"]["mu"] == 0.5
    d = res.to_dict()
    assert d["creep"] == {"law": "she", "mu": 0.5, "mu_defaulted": False, "parameters": {},
                          "note": "creep law she, mu = 0.5"}
    with pytest.raises(ValueError, match="Nyquist picture.*bifurcation_diagram"):
        res.plot()


def test_saturation_moves_the_unstable_cycle_outwards_with_decreasing_friction():
    amps = []
    for mu in ("linear", "she:3", "she:1"):
        r = hunting_limit_cycles(P, PROF, 150.0, conicity_df="sidf", creep=mu, method="harmonic-balance",
                                 amplitudes=GRID)
        amps.append(r.cycles[0].amplitude)
        assert not r.cycles[0].stable
    assert amps[0] < amps[1] < amps[2]


def test_bifurcation_with_saturation_stability_and_speed_table_agree():
    Y = np.linspace(0.0, 0.185, 186)
    d = bifurcation_diagram(P, PROF, conicity_df="sidf", creep="she:0.5", amplitudes=Y, speeds=[150.0])
    assert d.method == "harmonic-balance" and d.to_dict()["creep"]["mu"] == 0.5
    # the Hopf point does not feel the saturation (zero amplitude, zero creepage)
    lin = bifurcation_diagram(P, PROF, conicity_df="sidf", amplitudes=Y)
    assert d.hopf_speed == pytest.approx(lin.hopf_speed, rel=1e-12)
    # the speed table's cycles are those of the fixed-speed route
    at = hunting_limit_cycles(P, PROF, 150.0, conicity_df="sidf", creep="she:0.5", amplitudes=GRID)
    row = d.speed_table[0]
    np.testing.assert_allclose(row["amplitude"], at.amplitude[:len(row["amplitude"])], rtol=1e-9)
    assert row["stable"] == list(at.stable[:len(row["stable"])])
    kinds = [f.kind for f in d.folds]
    assert kinds == ["maximum", "minimum"]


def test_peak_modulus_is_the_largest_input_over_the_cycle():
    from dfhunt.wheelset.creep._balance import peak_modulus

    rng = np.random.default_rng(2)
    t = np.linspace(0.0, 2 * np.pi, 200001)
    for V in rng.normal(size=(5, 2)) + 1j * rng.normal(size=(5, 2)):
        brute = np.max(np.linalg.norm(np.real(V[:, None] * np.exp(1j * t)), axis=0))
        assert peak_modulus(V) == pytest.approx(brute, rel=1e-9)
