"""EN 15302 and harmonic equivalent conicity, validated on the standard's reference results."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate import quad

from dfhunt.geometry.conicity import (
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
    # ... and in fact equal to the published three-decimal values up to their rounding
    assert err.max() <= 0.0006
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
        r.to_csv(tmp_path / "c.csv")
