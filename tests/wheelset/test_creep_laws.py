"""Creep laws: their closed forms and limits, the registry, and the creep model parser.

Expected values are the laws' own formulas evaluated by hand (or by an independent
route: finite differences of the force, a Taylor series, the numeric describing-function
engine against the closed form), never the code's output.
"""

import importlib.metadata
import math

import numpy as np
import pytest

from dfhunt.engine.registry import get_block
from dfhunt.wheelset.creep import _laws as cr
from dfhunt.wheelset.creep import (
    DEFAULT_FRICTION_COEFFICIENT,
    FunctionCreepLaw,
    available_creep_laws,
    creep_model,
    get_creep_law,
    register_creep_law,
    unregister_creep_law,
)

LAWS = ("linear", "she", "polach")


def test_builtins_register_through_the_entry_point_group():
    names = {ep.name for ep in importlib.metadata.entry_points(group=cr.CREEP_LAW_GROUP)}
    assert set(LAWS) <= names
    assert set(LAWS) <= set(available_creep_laws())


def test_she_closed_form_by_hand():
    law = get_creep_law("she")
    # u - u^2/3 + u^3/27: 1.5 - 0.75 + 0.125; 1 - 1/3 + 1/27 = 19/27; full sliding from u = 3
    np.testing.assert_allclose(law.force([0.0, 1.0, 1.5, 3.0, 4.0, 1e6]),
                               [0.0, 19 / 27, 0.875, 1.0, 1.0, 1.0], rtol=0, atol=1e-15)
    np.testing.assert_allclose(law.slope([0.0, 1.5, 3.0, 5.0]), [1.0, 0.25, 0.0, 0.0], atol=1e-15)
    np.testing.assert_allclose(law.ratio([0.0, 1.5, 6.0]), [1.0, 0.875 / 1.5, 1 / 6], rtol=1e-15)


def test_she_is_twice_continuously_differentiable_at_full_sliding():
    law = get_creep_law("she")
    h = 1e-4
    u = np.array([3 - 2 * h, 3 - h, 3.0, 3 + h, 3 + 2 * h])
    s = law.force(u)
    second_left = (s[0] - 2 * s[1] + s[2]) / h**2
    second_right = (s[2] - 2 * s[3] + s[4]) / h**2
    assert abs(second_left) < 1e-3 and abs(second_right) < 1e-12
    assert law.breakpoints.tolist() == [3.0]


@pytest.mark.parametrize("name", LAWS)
def test_unit_slope_and_slope_against_differences_of_the_force(name):
    law = get_creep_law(name)
    h = 1e-6
    assert abs((law.force(h) - 0.0) / h - 1.0) < 1e-5          # S'(0) = 1: the creep coefficients
    u = np.array([0.2, 0.9, 2.2, 4.0, 7.5])
    fd = (law.force(u + h) - law.force(u - h)) / (2 * h)
    np.testing.assert_allclose(law.slope(u), fd, rtol=1e-7, atol=1e-9)
    np.testing.assert_allclose(law.ratio(u), law.force(u) / u, rtol=1e-14)


@pytest.mark.parametrize("name", ("she", "polach"))
def test_saturating_laws_reach_the_coulomb_limit_and_never_exceed_it(name):
    law = get_creep_law(name)
    u = np.linspace(0.0, 60.0, 6001)
    s = law.force(u)
    assert np.all(s <= 1.0 + 1e-15) and np.all(s <= u + 1e-15)
    assert abs(law.force(1e9) - 1.0) < 1e-8


def test_polach_taylor_series_and_limits():
    law = get_creep_law("polach")
    # e = pi u / 4:  2/pi (e/(1+e^2) + arctan e) = 2/pi (2 e - 4/3 e^3 + ...) = u - pi^2/24 u^3 + ...
    u = np.array([1e-3, 5e-3, 1e-2])
    np.testing.assert_allclose(law.force(u), u - math.pi**2 / 24 * u**3, rtol=0, atol=2 * u.max() ** 5)
    # u = 4/pi gives e = 1: 2/pi (1/2 + pi/4) = 1/pi + 1/2
    assert law.force(4 / math.pi) == pytest.approx(1 / math.pi + 0.5, rel=1e-15)
    # monotone for k_A = k_S: the slope 2/pi * c * 2/(1+e^2)^2 > 0
    assert np.all(law.slope(np.linspace(0, 100, 1001)) > 0)


def test_polach_with_equal_reduction_factors_is_the_original_method():
    # k_A = k_S = k: k e = pi u / 4 whatever k, so the law does not change
    u = np.linspace(0, 20, 81)
    np.testing.assert_allclose(get_creep_law("polach", k_A=0.4, k_S=0.4).force(u),
                               get_creep_law("polach").force(u), rtol=1e-15, atol=1e-16)


def test_polach_reduction_factors_keep_unit_slope_and_are_checked():
    law = get_creep_law("polach", k_A=1.0, k_S=0.4)
    assert law.slope(0.0) == pytest.approx(1.0, rel=1e-15)
    # the adhesion term dies away: the law approaches 2/pi arctan(k_S e) -> 1 from below
    assert 0.9 < law.force(200.0) < 1.0
    with pytest.raises(ValueError, match="k_S <= k_A <= 1"):
        get_creep_law("polach", k_A=0.3, k_S=0.5)


def test_she_describing_function_closed_form_by_hand_and_against_the_engine():
    law = get_creep_law("she")
    A = np.array([0.5, 1.0, 2.9])
    # for A <= 3 the cubic alone: 1 - 8 A / (9 pi) + A^2 / 36 (means of sin^2, sin^3, sin^4)
    np.testing.assert_allclose(law.describing_function(A).real, 1 - 8 * A / (9 * np.pi) + A**2 / 36,
                               rtol=1e-14)
    A = np.array([0.3, 2.0, 3.0, 3.5, 8.0, 40.0])
    np.testing.assert_allclose(law.describing_function(A).real,
                               law.describing_function(A, method="numeric").real, rtol=1e-12)
    # full sliding: a relay of height 1 gives 4 / (pi A) for large A
    assert law.describing_function(1e4).real == pytest.approx(4 / (np.pi * 1e4), rel=2e-3)


def test_linear_law_is_exactly_linear():
    law = get_creep_law("linear")
    u = np.array([0.0, 0.3, 7.0, 1e8])
    assert np.array_equal(law.force(u), u)
    assert np.array_equal(law.ratio(u), np.ones(4))
    assert not law.saturates


def test_negative_or_nan_input_is_refused():
    law = get_creep_law("she")
    with pytest.raises(ValueError, match=">= 0"):
        law.force(-0.1)
    with pytest.raises(ValueError, match="NaN"):
        law.ratio(np.nan)


# -- the registry ------------------------------------------------------------------------------
def test_unknown_law_lists_the_available_ones():
    with pytest.raises(ValueError, match="unknown creep law 'kalker'.*linear, polach, she"):
        get_creep_law("kalker")


def test_user_law_from_a_block_joins_the_registry():
    # Coulomb-limited linear creep: the saturation block with upper limit 1
    register_creep_law("coulomb", lambda: FunctionCreepLaw(get_block("saturation", upper=1.0)))
    try:
        assert "coulomb" in available_creep_laws()
        m = creep_model("coulomb:0.2")
        assert m.mu == 0.2 and m.law.name == "saturation"
        np.testing.assert_allclose(m.law.force([0.5, 1.0, 3.0]), [0.5, 1.0, 1.0])
        np.testing.assert_allclose(m.law.slope([0.5, 3.0]), [1.0, 0.0], atol=1e-9)
        assert m.law.breakpoints.tolist() == [1.0]
        with pytest.raises(ValueError, match="already registered"):
            register_creep_law("coulomb", lambda: None)
    finally:
        unregister_creep_law("coulomb")
    assert "coulomb" not in available_creep_laws()


def test_a_law_without_unit_slope_is_refused_with_the_fix():
    with pytest.raises(ValueError, match="slope S'\\(0\\) = 2.*divide S by its slope"):
        FunctionCreepLaw(lambda u: np.tanh(2 * u))
    with pytest.raises(ValueError, match="S\\(0\\)"):
        FunctionCreepLaw(lambda u: u + 1.0)


def test_factory_returning_something_else_is_a_type_error():
    register_creep_law("bogus", lambda: 42)
    try:
        with pytest.raises(TypeError, match="not a dfhunt.wheelset.creep.CreepLaw"):
            get_creep_law("bogus")
    finally:
        unregister_creep_law("bogus")


# -- the creep model -------------------------------------------------------------------------------
def test_creep_model_spellings():
    assert creep_model(None).is_linear and creep_model("linear").is_linear
    m = creep_model("she:0.15")
    assert (m.law.name, m.mu, m.mu_defaulted, m.label) == ("she", 0.15, False, "she:0.15")
    assert creep_model(("polach", 0.5)).mu == 0.5
    assert creep_model("polach", mu=0.05).mu == 0.05
    d = creep_model("she")
    assert d.mu == DEFAULT_FRICTION_COEFFICIENT == 0.3 and d.mu_defaulted
    assert "mu = 0.3 (default" in d.note
    assert creep_model("she", mu=math.inf).is_linear
    assert creep_model(m) is m


def test_creep_model_records_law_and_mu():
    d = creep_model("polach:0.05").to_dict()
    assert d["law"] == "polach" and d["mu"] == 0.05 and d["parameters"] == {"k_A": 1.0, "k_S": 1.0}
    assert creep_model("linear").to_dict()["mu"] is None


@pytest.mark.parametrize("spec, match", [
    ("she:abc", "not a friction coefficient"),
    ("she:-0.3", "must be > 0"),
    ("she:nan", "positive number"),
    (("she",), "must be \\(law, mu\\)"),
    (3.0, "`creep` must be"),
    ("wet:0.1", "unknown creep law"),
    ("she:1e300", "outside its working range"),
    ("polach:1e-9", "outside its working range"),
])
def test_creep_model_bad_input(spec, match):
    with pytest.raises(ValueError, match=match):
        creep_model(spec)


def test_coulomb_limit_uses_half_the_axle_load():
    from dfhunt.wheelset import get_preset

    p = get_preset("garg-base")
    m = creep_model("she:0.3")
    assert m.normal_load(p) == p.W / 2
    assert m.coulomb_limit(p) == pytest.approx(0.3 * 32.2 * 90 / 2, rel=1e-15)


def test_friction_range_ends_are_linear_creep_and_accepted():
    """mu at the top of the working range is linear creep to double precision (the vector balance
    then gives the closed form's diagram); beyond it the balance broke down (no cycle at all at
    mu = 1e200), which is why larger values are refused and ``inf`` is the way to say linear."""
    from dfhunt.wheelset import bifurcation_diagram, get_preset, get_profile
    from dfhunt.wheelset.creep import FRICTION_COEFFICIENT_RANGE

    lo, hi = FRICTION_COEFFICIENT_RANGE
    assert creep_model(f"she:{lo!r}").mu == lo and creep_model(f"she:{hi!r}").mu == hi
    p, prof = get_preset("garg-base"), get_profile("garg-conical-new")
    Y = np.linspace(0.0, 0.185, 41)
    linear = bifurcation_diagram(p, prof, conicity_df="sidf", amplitudes=Y)  # the closed form
    top = bifurcation_diagram(p, prof, conicity_df="sidf", amplitudes=Y, creep=f"she:{hi!r}")
    assert top.method == "harmonic-balance" and top.valid.all()
    np.testing.assert_allclose(top.speed, linear.speed, rtol=1e-8)
    assert top.hopf_kind == linear.hopf_kind == "supercritical"
