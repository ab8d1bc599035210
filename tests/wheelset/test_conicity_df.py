"""The registry of conicity describing functions, and a user-supplied one through every route.

Truth sources: the factors printed in the report (errata item 5) and their
first-harmonic counterparts; the engine's quadrature of ``Delta_r/2`` against the
exact factor rule (two routes through the math, for every registered describing
function); and, for a user's describing function (the secant conicity at the
amplitude, ``alpha = Delta_r(Y)/(2Y)``, exactly ``a1 + a3 Y^2`` on a cubic), the
eigenvalue route of :func:`linear_stability` with describing functions typed here.
"""

from fractions import Fraction

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from dfhunt.geometry import TabulatedProfile
from dfhunt.nonlinearities.profile_terms import conicity_block
from dfhunt.wheelset import (
    CONICITY_DF_VARIANTS,
    CONICITY_DFS,
    DEFAULT_CONICITY_DF,
    ConicityDF,
    PolynomialProfile,
    critical_speed_curve,
    effective_conicity,
    get_conicity_df,
    get_preset,
    hunting_limit_cycles,
    linear_stability,
)
from dfhunt.wheelset.hunting import HUNTING_METHODS

LAW_BRAND = get_preset("law-brand")  # rigid track
A1, A3 = 0.05, 2.5344
CUBIC = PolynomialProfile((0.0, A1, 0.0, A3), (-0.3, 0.3), "ft", "cubic")


class SecantAtAmplitude:
    """A user's conicity DF written from the contract alone (no dfhunt base class)."""

    name = "secant-at-amplitude"
    description = "the secant conicity Delta_r(Y)/(2Y) at the amplitude itself"
    describing_function_kind = "secant"

    def from_coefficients(self, coefficients, amplitude):
        Y = np.asarray(amplitude, dtype=float)
        return sum(a * Y ** (n - 1) for n, a in enumerate(coefficients) if n % 2)

    def from_map(self, conicity_map, amplitude, slope_at_origin):
        Y = np.asarray(amplitude, dtype=float)
        safe = np.where(Y == 0, 1.0, Y)
        return np.where(Y == 0, slope_at_origin, conicity_map(safe) / safe)


def test_registry_names_default_and_factors():
    assert tuple(CONICITY_DFS) == CONICITY_DF_VARIANTS == ("report", "sidf")
    assert DEFAULT_CONICITY_DF == "report"
    report, sidf = CONICITY_DFS["report"], CONICITY_DFS["sidf"]
    # errata item 5: the report's factors 1/2, 3/8, 15/48 (cycle means of sin^(n-1)) ...
    assert [report.factor(n) for n in (3, 5, 7)] == [Fraction(1, 2), Fraction(3, 8), Fraction(15, 48)]
    # ... and the first harmonic's 3/4, 5/8, 35/64
    assert [sidf.factor(n) for n in (3, 5, 7)] == [Fraction(3, 4), Fraction(5, 8), Fraction(35, 64)]
    assert report.describing_function_kind == "cycle-mean"
    assert sidf.describing_function_kind == "first-harmonic"
    for name, df in CONICITY_DFS.items():
        assert isinstance(df, ConicityDF) and df.name == name and get_conicity_df(name) is df
        assert name in repr(df) and df.to_dict()["name"] == name


def test_get_conicity_df_errors_name_the_choices_and_the_missing_parts():
    with pytest.raises(ValueError, match="unknown conicity_df 'kb'; available: report, sidf"):
        get_conicity_df("kb")

    class Half:
        name = "half"
        description = "no methods"

    with pytest.raises(TypeError, match="lacking describing_function_kind, from_coefficients, from_map"):
        get_conicity_df(Half())
    user = SecantAtAmplitude()
    assert get_conicity_df(user) is user


coeff = st.floats(-30, 30, allow_nan=False)


@pytest.mark.parametrize("name", list(CONICITY_DFS))
@settings(max_examples=15, deadline=None)
@given(coeffs=st.lists(coeff, min_size=2, max_size=10))
def test_quadrature_of_the_map_equals_the_factor_rule(name, coeffs):
    """For every registered DF: from_map (engine quadrature) == from_coefficients (exact factors)."""
    df = CONICITY_DFS[name]
    p = PolynomialProfile(tuple(coeffs))
    Y = np.array([0.0, 0.02, 0.09, 0.15])
    slope0 = coeffs[1]
    exact = df.from_coefficients(p.coefficients, Y)
    numeric = df.from_map(p.conicity_map, Y, slope0)
    scale = max(1.0, float(np.max(np.abs(exact))))
    assert np.max(np.abs(numeric - exact)) <= 1e-11 * scale


def test_user_df_in_the_closed_form_matches_the_eigenvalue_route():
    user = SecantAtAmplitude()
    Y = np.array([0.0, 0.05, 0.1, 0.2])
    curve = critical_speed_curve(LAW_BRAND, CUBIC, Y, conicity_df=user)
    np.testing.assert_allclose(curve.alpha_e, A1 + A3 * Y**2, rtol=1e-15)
    assert curve.conicity_df == "secant-at-amplitude" and curve.valid.all()
    W, l = LAW_BRAND.W, LAW_BRAND.l
    for y, v in zip(Y, curve.V_cr):
        ref = linear_stability(LAW_BRAND, A1 + A3 * y * y, method="eigenvalues",
                               lateral_stiffness=W / l * (2 * A1 + 3 * A3 * y * y),
                               yaw_stiffness=W * l * (A1 + 1.5 * A3 * y * y)).critical_speed
        assert v == pytest.approx(ref, rel=1e-10)


def test_user_df_through_every_hunting_route():
    user = SecantAtAmplitude()
    V = 110.0  # below the Hopf speed 126.6 ft/s of the subcritical cubic: one unstable cycle
    out = {m: hunting_limit_cycles(LAW_BRAND, CUBIC, V, method=m, conicity_df=user)
           for m in HUNTING_METHODS}
    ref = out["closed-form"]
    assert len(ref) == 1 and not ref[0].stable and ref.conicity_df == "secant-at-amplitude"
    for m, r in out.items():
        assert [c.amplitude for c in r] == pytest.approx([c.amplitude for c in ref], rel=1e-8), m
        assert r.model.conicity_df is user
    # the cycle is where the eigenvalue route's speed is V, with alpha = a1 + a3 Y^2
    y = ref[0].amplitude
    W, l = LAW_BRAND.W, LAW_BRAND.l
    v = linear_stability(LAW_BRAND, A1 + A3 * y * y, lateral_stiffness=W / l * (2 * A1 + 3 * A3 * y * y),
                         yaw_stiffness=W * l * (A1 + 1.5 * A3 * y * y)).critical_speed
    assert v == pytest.approx(V, rel=1e-9)
    plant, block, _ = ref.nyquist_problem()
    assert block.conicity_df is user and block.name.startswith("conicity[secant-at-amplitude]")


class DuckProfile:
    """No coefficients, no describing functions: a cone of conicity 0.02 plus a cubic bulge."""

    name = "duck"
    length_unit = "m"
    max_amplitude = 0.01

    def conicity_map(self, y):
        return 0.02 * y + 40.0 * y**3


def test_user_df_on_profiles_without_closed_forms():
    user = SecantAtAmplitude()
    Y = np.array([0.0, 0.004, 0.01])
    blk = conicity_block(DuckProfile(), conicity_df=user)
    assert not blk.has_closed_form and blk.describing_function_kind == "secant"
    np.testing.assert_allclose(blk.describing_function(Y).real, 0.02 + 40.0 * Y**2, rtol=1e-12)
    np.testing.assert_allclose(effective_conicity(DuckProfile(), Y, user), 0.02 + 40.0 * Y**2,
                               rtol=1e-9)
    # a tabulated cone (Delta_r = 2 * 0.2 y, mm): a user DF goes through the map; the
    # registered ones through the profile's own quadrature, all equal to the cone's 0.2
    y = np.linspace(-8, 8, 161)
    tab = TabulatedProfile(y, 2 * 0.2 * y)
    for df in (user, "report", "sidf"):
        np.testing.assert_allclose(effective_conicity(tab, [1.0, 3.0, 7.5], df), 0.2, rtol=1e-9)
