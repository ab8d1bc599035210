"""The report's computational scheme against its printed Appendix C output and the Appendix B program.

Expected values come from the report: the transcribed table in tests/data/report and the FORTRAN
listing of Appendix B re-typed literally below. Errata items 7-12 each have a test here.
"""

import csv
import math

import numpy as np
import pytest

from dfhunt.wheelset.appendix_c import APPENDIX_C, APPENDIX_C_COLUMNS
from dfhunt.wheelset.closed_form import critical_speed_curve, hunting_condition
from dfhunt.wheelset.linear import linear_stability, spectral_abscissa
from dfhunt.wheelset.parameters import get_preset
from dfhunt.wheelset.profile import PolynomialProfile, get_profile


@pytest.fixture(scope="module")
def printed(data_dir):
    with open(data_dir / "report" / "appendix_c_conical_new.csv") as fh:
        rows = list(csv.DictReader(fh))
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}


@pytest.fixture(scope="module")
def curve(printed):
    return critical_speed_curve(get_preset("garg-base"), get_profile("garg-conical-new"), printed["Y"])


def test_shipped_table_is_the_transcription(printed):
    # errata 11: the package's copy equals the transcription in tests/data, misprints kept
    assert tuple(printed) == APPENDIX_C_COLUMNS
    for k in printed:
        np.testing.assert_array_equal(APPENDIX_C[k], printed[k])


def test_critical_speed_reproduced(printed, curve):
    ok = printed["Y"] <= 0.175
    np.testing.assert_allclose(curve.V_cr[ok], printed["VCR"][ok], rtol=1e-3)
    # over the conical range (the tread, Y <= 0.095 ft) to about 1e-6 (errata item 8)
    tread = printed["Y"] <= 0.095
    np.testing.assert_allclose(curve.V_cr[tread], printed["VCR"][tread], rtol=1e-6)


def test_describing_functions_reproduced(printed, curve):
    Y = printed["Y"]
    # alpha_e*, beta_e to the printed digits; towards the flange the 6-digit printed coefficients
    # (the program used FITIT's full-precision ones) cost at most one unit of the last digit.
    a = Y <= 0.165
    np.testing.assert_array_equal(np.round(curve.alpha_e[a], 4), printed["ALPHA_E"][a])
    np.testing.assert_allclose(curve.alpha_e[Y <= 0.185], printed["ALPHA_E"][Y <= 0.185], atol=1.5e-4)
    b = Y <= 0.125
    np.testing.assert_array_equal(np.round(curve.beta_e[b], 4), printed["BETA_E"][b])
    ok = Y <= 0.175
    np.testing.assert_allclose(curve.beta_e[ok], printed["BETA_E"][ok], rtol=5e-4)
    np.testing.assert_allclose(curve.K_a[ok], printed["KA_STAR"][ok], rtol=5e-3)
    big = ok & (np.abs(printed["KG_STAR"]) > 10)
    np.testing.assert_allclose(curve.K_g[big], printed["KG_STAR"][big], rtol=1e-2)
    np.testing.assert_allclose(curve.psi[ok], printed["SI"][ok], rtol=2e-3)
    np.testing.assert_allclose(curve.omega_k[ok], printed["W_K"][ok], rtol=2e-5)
    np.testing.assert_allclose(curve.omega_psi_e[ok], printed["W_SI"][ok], rtol=1e-4)
    np.testing.assert_allclose(curve.F_cT[ok], printed["CFT"][ok], rtol=2e-3)
    np.testing.assert_allclose(curve.F_cL[ok], printed["CFL"][ok], rtol=2e-3)


def test_row_0195_flagged(curve):
    assert curve.valid[:-1].all()
    assert not curve.valid[-1]
    assert "validity interval" in curve.reason[-1]
    assert "negative squared frequency" in curve.reason[-1]  # the program's sqrt of a negative arg


def test_errata_8_printed_A4_does_not_reproduce(printed):
    p = get_profile("garg-conical-new")
    coeffs = list(p.coefficients)
    coeffs[4] = 0.198724e02  # as printed
    misread = PolynomialProfile(tuple(coeffs), p.validity, "ft", "misread")
    ok = printed["Y"] <= 0.175
    c = critical_speed_curve(get_preset("garg-base"), misread, printed["Y"][ok])
    assert np.max(np.abs(c.V_cr / printed["VCR"][ok] - 1)) > 1e-3


def test_errata_7_series_track_stiffness_is_needed(printed):
    ok = (printed["Y"] <= 0.175) & (np.abs(printed["KG_STAR"]) > 10)
    rigid = critical_speed_curve(get_preset("garg-base").replace(k_track=math.inf),
                                 get_profile("garg-conical-new"), printed["Y"][ok])
    assert np.max(np.abs(rigid.K_g / printed["KG_STAR"][ok] - 1)) > 1e-2


def test_errata_9_W_T_misprint(printed, curve):
    ratio = printed["W_T"] / printed["W_L"]
    i = int(np.argmin(np.abs(printed["Y"] - 0.065)))
    others = np.delete(ratio, i)
    np.testing.assert_allclose(others, 1.25, atol=2e-5)  # W_T/W_L = sqrt(f_T l^2 m/(f_L C)) = 1.25
    assert abs(ratio[i] - 1.25) > 10 * np.max(np.abs(others - 1.25))  # the printed 40.0658
    assert curve.omega_T[i] == pytest.approx(40.0858, abs=1e-4)
    assert math.sqrt(4e5 * 2.5**2 * 90 / (4e5 * 360)) == 1.25


def test_finding_F_g_misprint_at_0075(printed, curve):
    # Not in the errata: the printed FG at Y = 0.075 (0.1388E+02) is a misprint of 0.1888E+02;
    # neighbouring rows agree to 0.2 %, this one only in the second digit.
    i = int(np.argmin(np.abs(printed["Y"] - 0.075)))
    ok = (printed["Y"] <= 0.175) & (np.arange(printed["Y"].size) != i)
    np.testing.assert_allclose(curve.F_g[ok], printed["FG"][ok], rtol=2e-3)
    assert curve.F_g[i] == pytest.approx(18.88, abs=0.01)


def test_frequency_at_boundary_is_an_eigenvalue(curve):
    # The quasi-linear system at (Y1, V_cr(Y1)) has an imaginary pair +-j*frequency.
    from dfhunt.wheelset.plant import Wheelset

    p = get_preset("garg-base")
    v = curve.valid
    A = Wheelset(p).state_matrix(curve.V_cr[v], curve.alpha_e[v], curve.K_g[v], curve.K_a[v])
    ev = np.linalg.eigvals(A)
    k = np.argmax(ev.real, axis=-1)
    crit = ev[np.arange(ev.shape[0]), k]
    np.testing.assert_allclose(crit.real, 0.0, atol=1e-8)
    np.testing.assert_allclose(np.abs(crit.imag), curve.frequency[v], rtol=1e-10)


def appendix_b_program(a1, a3, Y):
    """Appendix B (Figure B-2) re-typed literally, D0 = 0, A2 = A4 = A5 = 0."""
    D0 = A0 = A2 = A4 = A5 = 0.0
    A1, A3 = a1, a3
    R0, AL, AKY, AKS, AM, C = 1.75, 2.5, 10000.0, 105992.0, 90.0, 360.0
    FT = 3000000.0
    FL = FT
    W = AM * 32.2
    WY = math.sqrt(AKY / AM)
    AKAS = W * AL * ((A1 + 2. * A2 * D0 + 3. * A3 * D0**2 + 4. * A4 * D0**3 + 5. * A5 * D0**4)
                     + .5 * (3. * A3 + 12. * A4 * D0 + 30. * A5 * D0**2) * Y**2 + .375 * (5. * A5) * Y**4)
    COMP1 = A1 + 2. * D0 * A2 + 3. * D0**2 * A3 + 4. * D0**3 * A4 + 5. * D0**4 * A5
    COMP2 = A1 - 2. * D0 * A2 - 4. * A2 * D0 - 6. * A3 * D0**2
    COMP3 = 9. * A3 * D0**2 - 12. * A4 * D0**3 + 16. * A4 * D0**3 - 20. * A5 * D0**4
    COMP4 = 25. * A5 * D0**4 + 2. * A2 * AL + 6. * A3 * D0 * AL + 12. * A4 * D0**2 * AL
    COMP5 = 20. * A5 * D0**3 * AL
    C1 = COMP1 + COMP2 + COMP3 + COMP4 + COMP5
    COMP6 = A3 + 4. * A4 * D0 + 10. * A5 * D0**2 + 3. * A3 - 4. * A4 * D0
    COMPB = 16. * A4 * D0 - 20. * A5 * D0**2 + 50. * A5 * D0**2 + 4. * A4 * AL
    COMPC = 20. * A5 * D0 * AL
    C3 = COMP6 + COMPB + COMPC
    C5 = 6. * A5
    KGS = (C1 + .75 * C3 * Y**2 + .625 * C5 * Y**4) * W / AL
    ALPHAE = (A1 + 2. * A2 * D0 + 3. * A3 * D0**2 + 4. * A4 * D0**3 + 5. * A5 * D0**4) \
        + .5 * (A3 + 4. * A4 * D0 + 10. * A5 * D0**2) * Y**2 + .375 * A5 * Y**4
    BETAE = math.sqrt((R0 * AL) / ALPHAE)
    WSE = math.sqrt((AKS - AKAS) / C)
    WT = math.sqrt((2. * FT * AL**2) / (C * BETAE))
    WL = math.sqrt((2. * FL) / (AM * BETAE))
    WGF2 = KGS / AM
    WG2 = WGF2 + WY**2
    WG = math.sqrt(WG2)
    X = WSE**2 + ((WT / WL)**2) * WG**2
    R = WSE**4 - 2. * (WSE**2) * (WG**2) + WG**4
    S = 1. + (WT**2 / WL**2)
    T = WL**4 + 2. * (WT**2) * (WL**2) + WT**4
    Z = 1. - R / T
    WKS = X / (S * Z)
    WK = math.sqrt(WKS)
    return BETAE * WK, ALPHAE, KGS, AKAS


@pytest.mark.parametrize("a3", [0.0, 0.6336, 1.2672, 2.5344])
def test_appendix_b_curves(a3):
    Y = np.round(np.arange(1, 21) * 0.005, 10)  # Y from 0.005 to 0.1 ft (Figure B-2's loop)
    prof = PolynomialProfile((0.0, 0.05, 0.0, a3), name=f"poly:0,0.05,0,{a3}")
    c = critical_speed_curve(get_preset("law-brand"), prof, Y)
    ref = np.array([appendix_b_program(0.05, a3, y) for y in Y])
    np.testing.assert_allclose(c.V_cr, ref[:, 0], rtol=1e-12)
    np.testing.assert_allclose(c.alpha_e, ref[:, 1], rtol=1e-13)
    np.testing.assert_allclose(c.K_g, ref[:, 2], rtol=1e-12)
    np.testing.assert_allclose(c.K_a, ref[:, 3], rtol=1e-12)
    assert c.valid.all()
    if a3 == 0.0:
        # a straight cone: V_cr does not depend on amplitude and equals the linear critical speed
        # with the cone's gravitational stiffnesses K_g = 2 W a1 / l, K_a = W l a1 (eigenvalue route)
        p = get_preset("law-brand")
        lin = linear_stability(p, 0.05, lateral_stiffness=2 * p.W * 0.05 / p.l,
                               yaw_stiffness=p.W * p.l * 0.05, method="eigenvalues")
        np.testing.assert_allclose(c.V_cr, lin.critical_speed, rtol=1e-10)
    else:
        # curvature lowers the critical speed as the amplitude grows (Figure B-1)
        assert np.all(np.diff(c.V_cr) < 0)


def test_hunting_condition_is_routh_boundary():
    p = get_preset("garg-base")
    alpha = np.array([0.02, 0.05, 0.1, 0.2])
    hc = hunting_condition(p, alpha, 300.0, 150.0)
    sa = spectral_abscissa(p, hc["critical_speed"], alpha, 300.0, 150.0)
    np.testing.assert_allclose(sa, 0.0, atol=1e-9)


def test_outputs(curve, tmp_path):
    d = curve.to_dict()
    assert d["units"]["V_cr"] == "ft/s" and d["units"]["K_g"] == "lbf/ft"
    assert d["columns"]["V_cr"][-1] is None or isinstance(d["columns"]["V_cr"][-1], float)
    text = curve.to_csv(tmp_path / "c.csv")
    assert text.startswith("# units: Y1=ft,")
    with pytest.raises(FileExistsError, match="overwrite"):
        curve.to_csv(tmp_path / "c.csv", overwrite=False)
    import json

    json.dumps(d, allow_nan=False)
    h = curve.plot()
    assert h.figure is not None


def test_errors():
    p = get_preset("garg-base")
    with pytest.raises(ValueError, match="length unit"):
        critical_speed_curve(p, get_profile("garg-conical-new").to_length_unit("mm"), [0.01])
    with pytest.raises(ValueError, match="conicity_df"):
        critical_speed_curve(p, get_profile("garg-conical-new"), [0.01], conicity_df="foo")
    with pytest.raises(ValueError, match="amplitudes"):
        critical_speed_curve(p, get_profile("garg-conical-new"), [-0.01])
    with pytest.raises(TypeError, match="unexpected"):
        critical_speed_curve(p, get_profile("garg-conical-new"), [0.01], flange=3)


def test_finding_K_g_at_0015(printed, curve):
    # K_g* agrees with the printed table to ~1e-5 on the tread, except the row Y = 0.015, printed
    # -56.0355 where the scheme gives -56.0854 (0.09 %): most likely another misprint (V_cr and psi
    # of that row, which depend on K_g*, agree to 1e-7 and 2e-4).
    Y = printed["Y"]
    tread = (Y <= 0.125) & ~np.isclose(Y, 0.015)
    np.testing.assert_allclose(curve.K_g[tread], printed["KG_STAR"][tread], rtol=3e-5)
    i = int(np.argmin(np.abs(Y - 0.015)))
    assert abs(curve.K_g[i] / printed["KG_STAR"][i] - 1) > 5e-4


@pytest.mark.parametrize("profile", ["garg-conical-new", "tabulated"])
def test_lean_speed_is_the_columns_bit_for_bit(profile):
    # what the fold refinement evaluates (closed_form_speed: two of the hunting condition's
    # entries) is the V_cr and frequency of the full columns, to the last bit
    from dfhunt.geometry import contact_geometry, get_profile_data
    from dfhunt.wheelset.closed_form import closed_form_columns, closed_form_speed

    p = get_preset("garg-base")
    if profile == "tabulated":
        g = contact_geometry(get_profile_data("s1002"), get_profile_data("uic60"),
                             np.round(np.arange(-60, 61) * 0.1, 10))
        prof = g.to_profile().to_length_unit(p.units.length)
    else:
        prof = get_profile(profile)
    Y = np.linspace(0.0, 0.9 * prof.max_amplitude, 37)
    V, w = closed_form_speed(p, prof, Y, "sidf", ())
    cols = closed_form_columns(p, prof, Y, "sidf", ())
    np.testing.assert_array_equal(V, cols["V_cr"])
    np.testing.assert_array_equal(w, cols["frequency"])
    assert np.isfinite(V).sum() > 10
