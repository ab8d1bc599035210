"""EN 15302 and harmonic equivalent conicity, validated on the standard's reference results."""

import math
import re

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate import quad

from dfhunt.geometry import (
    CONICITY_METHODS,
    DeltaRTable,
    en15302_tolerance,
    equivalent_conicity,
    read_delta_r_table,
)

CASES = ("E1", "E2")


@pytest.mark.parametrize("case", CASES)
def test_en15302_method_within_tolerance_on_reference_tables(en15302_reference, case):
    table, amp, ref = en15302_reference[case]
    res = equivalent_conicity(table, amp, "en15302")
    supported = amp <= table.y_range[1] + 1e-12
    # every amplitude from 1 mm to the largest the table supports (6.8 mm) is valid ...
    assert np.all(res.valid[supported])
    assert supported.sum() == 59 and amp[supported].max() == pytest.approx(6.8)
    err = np.abs(res.conicity[supported] - ref[supported])
    assert np.all(err <= en15302_tolerance(ref[supported]))
    # ... and in fact equal to the published three-decimal values up to their rounding: the worst
    # error is 5.26e-4 (E1) / 4.84e-4 (E2), as docs/geometry.md says
    assert err.max() <= 0.0006
    assert err.max() == pytest.approx({"E1": 5.26e-4, "E2": 4.84e-4}[case], abs=5e-7)
    # beyond the table: refused, with a reason, never extrapolated
    assert not np.any(res.valid[~supported])
    assert np.all(np.isnan(res.conicity[~supported]))
    assert all("out of range" in r for r in res.reason[~supported])


@pytest.mark.parametrize("case, bound", [("E1", 0.035), ("E2", 0.045)])
def test_harmonic_method_departure_from_reference_is_bounded(en15302_reference, case, bound):
    # harmonic linearisation is a different definition: it departs from the standard's values
    # (measured: E1 0.034, E2 0.043 at most; the E2 departure exceeds the tolerance at the jump)
    table, amp, ref = en15302_reference[case]
    res = equivalent_conicity(table, amp, "harmonic")
    v = res.valid
    dep = np.abs(res.conicity[v] - ref[v])
    assert 0.01 < dep.max() <= bound
    assert round(dep.max(), 3) == {"E1": 0.034, "E2": 0.043}[case]
    # E2 leaves the EN 15302 tolerance band just after its contact jump (2.9 -> 3.0 mm), E1 never
    outside = amp[v][dep > en15302_tolerance(ref[v])]
    assert outside.tolist() == ([3.0] if case == "E2" else [])


@pytest.mark.parametrize("method", sorted(CONICITY_METHODS))
def test_cone_gives_its_conicity_at_every_amplitude(method):
    t = DeltaRTable.cone(0.2, 7.0)
    res = equivalent_conicity(t, np.array([[0.5, 3.0], [6.9, 7.0]]), method)
    assert res.conicity.shape == (2, 2)
    np.testing.assert_allclose(res.conicity, 0.2, rtol=1e-9)
    # Klingel's wavelength for the default r0 = 460, e = 750 mm
    np.testing.assert_allclose(res.wavelength, 2 * math.pi * math.sqrt(460 * 750 / 0.2), rtol=1e-9)


def test_harmonic_of_cubic_matches_exact_sidf_factor():
    y = np.linspace(-6, 6, 6001)
    t = DeltaRTable(y, 2 * (0.05 * y + 0.01 * y**3))
    A = np.array([1.0, 2.0, 3.0])
    res = equivalent_conicity(t, A, "harmonic")
    np.testing.assert_allclose(res.conicity, 0.05 + 0.75 * 0.01 * A**2, rtol=2e-5)


def test_en15302_of_cubic_matches_adaptive_quadrature():
    # independent route: scipy.quad on the analytic potential of Delta_r = 2 (a y + b y^3)
    a, b = 0.05, 0.01
    y = np.linspace(-6, 6, 12001)
    t = DeltaRTable(y, 2 * (a * y + b * y**3))
    for A in (1.0, 3.5, 5.5):
        F = lambda s: a * s * s + 0.5 * b * s**4  # noqa: E731
        I, _ = quad(lambda th: A * math.cos(th) / math.sqrt(F(A) - F(A * math.sin(th))),
                    0, math.pi / 2, limit=200)
        expected = (math.pi / (2 * I)) ** 2
        got = float(equivalent_conicity(t, A).conicity)
        assert got == pytest.approx(expected, rel=1e-5)


def test_asymmetric_table_bias_and_shift_invariance():
    # a cone shifted by a rolling-radius offset: Delta_r = 2 g (y - 1); the cycle is centred at y = 1
    y = np.linspace(-6, 8, 1401)
    t = DeltaRTable(y, 2 * 0.15 * (y - 1.0))
    for method in CONICITY_METHODS:
        r = equivalent_conicity(t, [2.0, 4.0], method)
        np.testing.assert_allclose(r.conicity, 0.15, rtol=1e-8)
        np.testing.assert_allclose(r.bias, 1.0, atol=1e-9)
        np.testing.assert_allclose(r.y_max - r.y_min, [4.0, 8.0], rtol=1e-9)
    # amplitude 6 would need y down to -5 and up to 7: fits; 7 does not (needs -6 .. 8 exactly: edge)
    r = equivalent_conicity(t, [6.0, 7.5], "en15302")
    assert list(r.valid) == [True, False]


@settings(max_examples=30, deadline=None)
@given(g=st.floats(0.01, 0.5), A=st.floats(0.2, 5.0), shift=st.floats(-0.5, 0.5))
def test_property_cone_any_amplitude_any_offset(g, A, shift):
    y = np.linspace(-7, 7, 141)
    t = DeltaRTable(y, 2 * g * (y - shift))
    for method in CONICITY_METHODS:
        r = equivalent_conicity(t, A, method)
        assert bool(r.valid)
        assert float(r.conicity) == pytest.approx(g, rel=1e-7)


def test_errors_name_the_parameter(tmp_path):
    t = DeltaRTable.cone(0.1, 5)
    with pytest.raises(ValueError, match="method"):
        equivalent_conicity(t, 1.0, "linear-regression")
    with pytest.raises(ValueError, match="amplitudes"):
        equivalent_conicity(t, -1.0)
    with pytest.raises(TypeError, match="bogus"):
        equivalent_conicity(t, 1.0, bogus=1)
    with pytest.raises(ValueError, match="strictly increasing"):
        DeltaRTable([0, 1, 1, 2], [0, 1, 1, 2])
    bad = tmp_path / "bad.csv"
    bad.write_text("y,dr\n0,0\n1,abc\n")
    with pytest.raises(ValueError, match="line 3"):
        read_delta_r_table(bad)
    with pytest.raises(ValueError, match="not found"):
        read_delta_r_table(tmp_path / "missing.csv")


def test_no_equilibrium_is_flagged():
    y = np.linspace(-5, 5, 11)
    r = equivalent_conicity(DeltaRTable(y, y + 10.0), [1.0, 2.0])
    assert not r.valid.any() and "no rising zero" in r.reason[0]


def test_result_exports(tmp_path):
    r = equivalent_conicity(DeltaRTable.cone(0.1, 5), [1.0, 6.0])
    d = r.to_dict()
    assert d["units"]["amplitude"] == "mm" and d["columns"]["conicity"][1] is None
    text = r.to_csv(tmp_path / "c.csv")
    assert text.startswith("# units: amplitude=mm, conicity=1")
    with pytest.raises(FileExistsError):
        r.to_csv(tmp_path / "c.csv", overwrite=False)


# -- flat bands of Delta_r = 0: a neutral equilibrium, not a missing one --------------------------
#
# Delta_r = 0 for |y| < b and 2 lam (|y| - b) sign(y) beyond (a wheel with a flat tread band).
#
# EN 15302 (the standard integrates the free wheelset's y'' = -Delta_r(y) / (2 r0 e)): inside the
# band there is no restoring force, the wheelset drifts at constant slope; with the first integral
# (y')^2 = (E - F(y)) / (r0 e), F = lam (|y| - b)^2 beyond the band, a cycle of amplitude A > b has
# E = lam (A - b)^2 and the wavelength 2 sqrt(r0 e) I with
#   I = int_{-A}^{A} dy / sqrt(E - F) = 2b / sqrt(E) + 2 int_b^A dy / sqrt(lam ((A-b)^2 - (y-b)^2))
#     = (2b / (A - b) + pi) / sqrt(lam),
# so tan(gamma_e) = (2 pi)^2 r0 e / lambda^2 = (pi / I)^2 = lam / (1 + 2b / (pi (A - b)))^2,
# and 0 for A <= b (the cycle stays in the band: no oscillation, infinite wavelength).
#
# Harmonic linearisation (first harmonic of Delta_r / 2, B = 0 by symmetry), theta_b = asin(b/A):
#   N = (4 lam / (pi A)) int_{theta_b}^{pi/2} (A sin(t) - b) sin(t) dt
#     = lam [1 - (2/pi) (theta_b + (b/A) sqrt(1 - (b/A)^2))]   for A > b, and 0 for A <= b.

LAM, BAND = 0.1, 2.0
Y_BAND = np.round(np.linspace(-10, 10, 201), 10)  # +-BAND are nodes: the interpolant is exact


def _band_table(shift=0.0):
    y = Y_BAND
    dr = np.where(np.abs(y) < BAND, 0.0, 2 * LAM * (np.abs(y) - BAND) * np.sign(y))
    return DeltaRTable(y + shift, dr)


def _band_en15302(A):
    A = np.asarray(A, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(A <= BAND, 0.0, LAM / (1 + 2 * BAND / (math.pi * (A - BAND))) ** 2)


def _band_harmonic(A):
    A = np.asarray(A, dtype=float)
    r = np.minimum(BAND / A, 1.0)
    return np.where(A <= BAND, 0.0, LAM * (1 - 2 / math.pi * (np.arcsin(r) + r * np.sqrt(1 - r * r))))


AMPS = np.array([0.5, 1.0, 2.0, 2.05, 2.5, 3.0, 5.0, 8.0])


def test_flat_band_en15302_closed_form():
    r = equivalent_conicity(_band_table(), AMPS, "en15302")
    assert r.valid.all() and (r.reason == "").all()
    np.testing.assert_allclose(r.conicity, _band_en15302(AMPS), rtol=1e-6, atol=1e-15)
    inside = AMPS <= BAND
    assert np.all(r.conicity[inside] == 0.0) and np.all(np.isinf(r.wavelength[inside]))
    assert np.all(np.diff(r.conicity[~inside]) > 0)  # it rises beyond the band
    assert "flat band" in r.notes[0] and "[-2, 2] mm" in r.notes[0]
    assert r.to_dict()["notes"] == list(r.notes)


def test_flat_band_en15302_against_direct_integration_of_the_kinematic_equation():
    # the standard's route: integrate y'' = -Delta_r(y)/(2 r0 e) from a turning point and time the
    # half wavelength to the next turning point (scipy, independent of the first-integral code)
    from scipy.integrate import solve_ivp

    r0, e = 460.0, 750.0

    def dr(y):
        return 0.0 if abs(y) < BAND else 2 * LAM * (abs(y) - BAND) * math.copysign(1.0, y)

    turn = lambda x, s: s[1]  # noqa: E731
    turn.terminal, turn.direction = True, 1  # y' rises back through 0 at y = -A
    for A in (2.5, 4.0, 7.0):
        sol = solve_ivp(lambda x, s: [s[1], -dr(s[0]) / (2 * r0 * e)], (0, 1e6), [A, 0.0],
                        events=turn, rtol=1e-11, atol=1e-12, max_step=200.0)
        half = float(sol.t_events[0][0])
        assert sol.y_events[0][0][0] == pytest.approx(-A, abs=1e-6)
        expected = (2 * math.pi) ** 2 * r0 * e / (2 * half) ** 2
        got = equivalent_conicity(_band_table(), A, "en15302", r0=r0, e=e)
        assert float(got.conicity) == pytest.approx(expected, rel=1e-6)
        assert float(got.wavelength) == pytest.approx(2 * half, rel=1e-6)


def test_flat_band_harmonic_closed_form():
    r = equivalent_conicity(_band_table(), AMPS, "harmonic")
    assert r.valid.all()
    np.testing.assert_allclose(r.conicity, _band_harmonic(AMPS), rtol=1e-4, atol=1e-7)
    assert np.all(r.conicity[AMPS <= BAND] == 0.0) and "flat band" in r.notes[0]


@pytest.mark.parametrize("method", sorted(CONICITY_METHODS))
def test_flat_band_anywhere_is_centred_on_the_band(method):
    # the band moved to [-1, 3] (unequal wheel radii): same conicities, cycles centred at y = 1
    r = equivalent_conicity(_band_table(shift=1.0), AMPS, method)
    assert r.valid.all()
    ref = _band_en15302(AMPS) if method == "en15302" else _band_harmonic(AMPS)
    np.testing.assert_allclose(r.conicity, ref, rtol=1e-4 if method == "harmonic" else 1e-6, atol=1e-7)
    np.testing.assert_allclose(r.bias, 1.0, atol=1e-9)
    np.testing.assert_allclose(r.y_max - r.y_min, 2 * AMPS, rtol=1e-9)


def test_flat_band_with_unequal_flanks_en15302():
    # slopes lam1 left, lam2 right: F = lam1 (y + b)^2 left, lam2 (y - b)^2 right, turning points
    # at b + sqrt(E/lam2) and -b - sqrt(E/lam1), so A = b + (sqrt(E/lam1) + sqrt(E/lam2))/2 and
    # I = 2b/sqrt(E) + pi/(2 sqrt(lam1)) + pi/(2 sqrt(lam2)); tan(gamma_e) = (pi/I)^2
    l1, l2, b = 0.05, 0.2, 1.5
    y = np.round(np.linspace(-12, 12, 241), 10)
    t = DeltaRTable(y, np.where(y < -b, 2 * l1 * (y + b), np.where(y > b, 2 * l2 * (y - b), 0.0)))
    A = np.array([1.0, 2.0, 4.0, 6.0])
    sqrtE = 2 * (A - b) / (1 / math.sqrt(l1) + 1 / math.sqrt(l2))
    with np.errstate(divide="ignore"):
        I = 2 * b / sqrtE + math.pi / 2 * (1 / math.sqrt(l1) + 1 / math.sqrt(l2))
    expected = np.where(A <= b, 0.0, (math.pi / I) ** 2)
    r = equivalent_conicity(t, A, "en15302")
    assert r.valid.all()
    np.testing.assert_allclose(r.conicity, expected, rtol=1e-6)
    np.testing.assert_allclose(r.y_max[1:], b + sqrtE[1:] / math.sqrt(l2), rtol=1e-8)


@pytest.mark.parametrize("method", sorted(CONICITY_METHODS))
def test_cylindrical_wheelset_has_conicity_zero(method):
    # Delta_r = 0 everywhere: conicity 0 and an infinite wavelength wherever the cycle fits the table
    t = DeltaRTable(Y_BAND, np.zeros_like(Y_BAND))
    r = equivalent_conicity(t, [0.5, 4.0, 10.0, 10.5], method)
    assert r.valid.tolist() == [True, True, True, False]
    assert np.all(r.conicity[:3] == 0.0) and np.all(np.isinf(r.wavelength[:3]))
    assert "out of range" in r.reason[3]


def test_flat_band_reaching_the_table_end():
    # Delta_r = 0 from the table's left end to y = 1, rising beyond: cycles that fit the band have
    # conicity 0; wider ones need Delta_r left of the table, which is unknown: out of range
    y = np.round(np.linspace(-5, 5, 101), 10)
    t = DeltaRTable(y, np.where(y > 1, 0.2 * (y - 1), 0.0))
    r = equivalent_conicity(t, [2.0, 3.0, 3.5], "en15302")
    assert r.valid.tolist() == [True, True, False] and np.all(r.conicity[:2] == 0)
    assert "out of range" in r.reason[2]


# -- a file that is not a Delta_r table is refused, saying what it looks like ------------------------
def test_profiles_are_not_delta_r_tables():
    from dfhunt.geometry.builtin import profile_data_path
    from dfhunt.geometry.delta_r import NotADeltaRTable

    for name, looks in (("en15302-r-uic519-a", "looks like a wheel profile"),
                        ("en15302-s-uic519-a", "looks like a rail profile"),
                        ("s1002", "looks like a wheel profile (SIMPACK header"),
                        ("uic60", "looks like a rail profile (SIMPACK header")):
        with pytest.raises(NotADeltaRTable, match=r"not a Delta_r table: it " + re.escape(looks)) as exc:
            read_delta_r_table(profile_data_path(name))
        assert "--wheel FILE --rail FILE" in str(exc.value)


def test_delta_r_of_a_hollow_wheel_is_still_a_table(tmp_path):
    # small wiggles near the centre (a hollow worn wheel, Delta_r'(0) < 0) and steep flanks
    y = np.round(np.linspace(-10, 10, 201), 10)
    dr = -0.05 * np.sin(y) + 0.002 * y**3 + 0.01 * y
    f = tmp_path / "hollow.csv"
    f.write_text("y_mm,delta_r_mm\n" + "\n".join(f"{a},{b}" for a, b in zip(y, dr)))
    t = read_delta_r_table(f)
    np.testing.assert_allclose(t.delta_r, dr, rtol=1e-12)


@settings(max_examples=25, deadline=None)
@given(seed=st.integers(0, 2**31 - 1), band=st.booleans())
def test_property_energy_level_is_the_root_of_the_cycle_width(seed, band):
    # the level E of an amplitude solves y_hi(E) - y_lo(E) = 2A exactly (no iteration): it
    # must be what a 200-step bisection on the width converges to, and give that width
    from dfhunt.geometry.conicity import _equilibrium, _PotentialF

    rng = np.random.default_rng(seed)
    y = np.linspace(-8.0, 8.0, 161)
    d = np.cumsum(rng.uniform(0.0, 0.08, y.size)) + rng.normal(0.0, 0.01, y.size)
    d = d - np.interp(rng.uniform(-1.0, 1.0), y, d)
    if band:
        d = np.where(np.abs(y) <= 0.5, 0.0, d - np.sign(y) * np.interp(0.5 * np.sign(y), y, d))
    table = DeltaRTable(y, d, "mm")
    eq = _equilibrium(table)
    if eq is None:
        return
    P = _PotentialF(table, 0.5 * (eq[0] + eq[1]))
    E_max = P.energy_limit
    width = 2.0 * np.array([0.3, 1.0, 2.5, 4.0])
    E = P.level_of_width(width, E_max)
    lo, hi = np.zeros(width.size), np.full(width.size, E_max)
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        big = P.turning_point(mid, +1) - P.turning_point(mid, -1) > width
        lo, hi = np.where(big, lo, mid), np.where(big, mid, hi)
    np.testing.assert_allclose(E, 0.5 * (lo + hi), rtol=1e-13, atol=1e-15 * E_max)
    G = P.turning_point(E, +1) - P.turning_point(E, -1)
    ok = width < G.max() + 1.0  # inside the table's range of widths
    jump = np.abs(G - width) > 1e-9  # a width inside a jump of G: no such cycle, either way
    assert np.all(np.abs(G - width)[ok & ~jump] <= 1e-11)
