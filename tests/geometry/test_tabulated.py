"""Tabulated wheel-rail pairs as profile-protocol objects feeding the wheelset analyses."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from dfhunt.geometry.contact import contact_geometry
from dfhunt.geometry.builtin import get_profile_data
from dfhunt.geometry.profiles import ProfileData
from dfhunt.geometry.tabulated import GRAVITY_MODELS, TabulatedProfile
from dfhunt.wheelset.closed_form import critical_speed_curve
from dfhunt.wheelset.parameters import get_preset
from dfhunt.wheelset.profile import PolynomialProfile, get_profile


@pytest.fixture(scope="module")
def garg_tabulated():
    # the report's polynomial sampled as a knife-edge contact table: independent exact DFs exist
    pp = get_profile("garg-conical-new")
    y = np.linspace(-0.19, 0.19, 3801)
    return pp, TabulatedProfile(y, pp.delta_r(y), pp.dg(y), pp.dg(-y), "ft", "garg tab")


def test_describing_functions_match_exact_polynomial_ones(garg_tabulated):
    pp, tp = garg_tabulated
    p = get_preset("garg-base")
    Y = np.linspace(0.005, 0.185, 10).reshape(2, 5)
    for variant in ("report", "sidf"):
        got = tp.conicity_df(Y, variant)
        assert got.shape == (2, 5)
        np.testing.assert_allclose(got, pp.conicity_df(Y, variant), rtol=1e-5)
    kg = pp.gravitational_stiffness_df(Y, p.W, p.l)  # crosses zero: compare to its scale
    np.testing.assert_allclose(tp.gravitational_stiffness_df(Y, p.W, p.l), kg, rtol=1e-4,
                               atol=1e-4 * np.abs(kg).max())
    np.testing.assert_allclose(tp.yaw_gravitational_stiffness_df(Y, p.W, p.l),
                               pp.yaw_gravitational_stiffness_df(Y, p.W, p.l), rtol=3e-4)
    yy = np.linspace(-0.18, 0.18, 7)
    np.testing.assert_allclose(tp.gravitational_force(yy, p.W, p.l), pp.gravitational_force(yy, p.W, p.l),
                               rtol=1e-3, atol=1e-3 * p.W * 0.01)


def test_critical_speed_curve_runs_on_tabulated_and_matches_polynomial(garg_tabulated):
    pp, tp = garg_tabulated
    p = get_preset("garg-base")
    Y = np.linspace(0.005, 0.185, 19)
    a = critical_speed_curve(p, tp, Y)
    b = critical_speed_curve(p, pp, Y)
    np.testing.assert_allclose(a.V_cr, b.V_cr, rtol=1e-5)
    c = critical_speed_curve(p, tp, [0.1, 0.25])
    assert c.valid.tolist() == [True, False] and "validity" in c.reason[1]


def test_cone_table_delta_r_only_model_is_exact_for_a_cone():
    y = np.linspace(-10, 10, 201)
    cone = TabulatedProfile(y, 2 * 0.1 * y)
    assert cone.gravity == "delta-r-only" and "APPROXIMATION" in cone.to_dict()["gravity_note"]
    ref = PolynomialProfile.cone(0.1, length_unit="mm")
    Y = np.array([1.0, 5.0])
    np.testing.assert_allclose(cone.gravitational_stiffness_df(Y, 100.0, 750.0),
                               ref.gravitational_stiffness_df(Y, 100.0, 750.0), rtol=1e-9)
    np.testing.assert_allclose(cone.yaw_gravitational_stiffness_df(Y, 100.0, 750.0),
                               ref.yaw_gravitational_stiffness_df(Y, 100.0, 750.0), rtol=1e-9)


@settings(max_examples=25, deadline=None)
@given(a1=st.floats(0.01, 0.3), a3=st.floats(0, 1e-3), Y=st.floats(0.5, 9.5))
def test_property_sidf_of_cubic(a1, a3, Y):
    y = np.linspace(-10, 10, 2001)
    t = TabulatedProfile(y, 2 * (a1 * y + a3 * y**3))
    assert float(t.conicity_df(Y, "sidf")) == pytest.approx(a1 + 0.75 * a3 * Y**2, rel=1e-5)
    assert float(t.conicity_df(Y, "report")) == pytest.approx(a1 + 0.5 * a3 * Y**2, rel=1e-5)


def test_unit_conversion_and_domain():
    y = np.linspace(-8, 8, 161)
    t = TabulatedProfile(y, 2 * 0.2 * y)
    f = t.to_length_unit("ft")
    assert f.length_unit == "ft" and f.max_amplitude == pytest.approx(8e-3 / 0.3048)
    assert float(f.conicity_df(3e-3 / 0.3048, "sidf")) == pytest.approx(0.2)
    assert np.isnan(t.conicity_df(9.0)) and not t.in_domain(9.0)
    assert np.isnan(t.delta_r(9.0))
    with pytest.raises(ValueError, match="variant"):
        t.conicity_df(1.0, "mean")
    with pytest.raises(ValueError, match="both"):
        TabulatedProfile(y, y, tan_delta_right=y)
    with pytest.raises(ValueError, match="contact-angles"):
        TabulatedProfile(y, y, gravity="contact-angles")
    with pytest.raises(ValueError, match="unit"):
        t.to_length_unit("furlong")
    assert set(GRAVITY_MODELS) == {"contact-angles", "delta-r-only"}


def test_s1002_and_worn_wheel_critical_speed():
    rail = get_profile_data("uic60")
    params = get_preset("garg-base").replace(r0=0.46 / 0.3048 * 1.0, l=0.75 / 0.3048)
    y = np.round(np.arange(-100, 101) * 0.1, 10)
    for wheel in (get_profile_data("s1002"), get_profile_data("worn-high-mileage")):
        prof = contact_geometry(wheel, rail, y).to_profile().to_length_unit("ft")
        assert prof.gravity == "contact-angles"
        Y = np.linspace(1, 12, 12) * 1e-3 / 0.3048
        c = critical_speed_curve(params, prof, Y)
        inside = Y <= prof.max_amplitude
        assert not c.valid[~inside].any()
        ok = c.valid & inside
        assert ok.sum() >= 6
        assert np.all(c.V_cr[ok] > 0) and np.all(np.isfinite(c.V_cr[ok]))


def test_knife_edge_contact_of_report_wheel_reproduces_report_curve():
    # end to end: the report's Appendix C wheel drawn as a profile (mm), knife-edge contact,
    # tabulated, converted to ft — the report's own critical-speed curve comes back
    pp = get_profile("garg-conical-new")
    g_mm = pp.to_length_unit("mm")
    yw = np.linspace(-57.0, 57.0, 11401)
    wheel = ProfileData(yw, -g_mm.g(-yw), "wheel", "garg conical new")
    y = np.round(np.linspace(-56.0, 56.0, 1121), 10)
    prof = contact_geometry(wheel, None, y, knife_edge=True).to_profile().to_length_unit("ft")
    params = get_preset("garg-base")
    Y = np.array([0.005, 0.05, 0.1, 0.15])
    np.testing.assert_allclose(critical_speed_curve(params, prof, Y).V_cr,
                               critical_speed_curve(params, pp, Y).V_cr, rtol=2e-4)


def test_limit_cycles_on_real_pairs_two_routes_agree():
    from dfhunt.wheelset.hunting import hunting_limit_cycles

    rail = get_profile_data("uic60")
    params = get_preset("garg-base").replace(r0=0.46 / 0.3048, l=0.75 / 0.3048)
    y = np.round(np.arange(-100, 101) * 0.1, 10)
    # speeds inside each pair's V_cr(Y) range (S1002: 73..154 km/h, worn: 101..157 km/h)
    for wheel, kmh in ((get_profile_data("s1002"), 100.0),
                       (get_profile_data("worn-high-mileage"), 130.0)):
        V = kmh / 3.6 / 0.3048  # ft/s
        prof = contact_geometry(wheel, rail, y).to_profile().to_length_unit("ft")
        grid = np.linspace(0, prof.max_amplitude, 60)
        a = hunting_limit_cycles(params, prof, V, amplitudes=grid)
        b = hunting_limit_cycles(params, prof, V, amplitudes=grid, method="harmonic-balance")
        assert len(a.cycles) >= 1 and len(a.cycles) == len(b.cycles)
        np.testing.assert_allclose([c.amplitude for c in a.cycles], [c.amplitude for c in b.cycles],
                                   rtol=1e-6)
        assert all(0 < c.amplitude <= prof.max_amplitude for c in a.cycles)


def test_read_tabulated_profile_from_written_contact_tables(tmp_path):
    import json

    from dfhunt.geometry.tabulated import read_tabulated_profile

    g = contact_geometry(get_profile_data("s1002"), get_profile_data("uic60"),
                         np.round(np.arange(-60, 61) * 0.1, 10))
    direct = g.to_profile()
    g.to_csv(tmp_path / "c.csv")
    (tmp_path / "c.json").write_text(json.dumps(g.to_dict()))
    Y = np.array([0.5, 2.0, 5.0])
    for f in ("c.csv", "c.json"):
        p = read_tabulated_profile(tmp_path / f)
        assert p.gravity == "contact-angles" and p.length_unit == "mm" and p.name == "c"
        np.testing.assert_allclose(p.y_grid, direct.y_grid, rtol=0, atol=0)
        np.testing.assert_allclose(p.tan_delta_right, direct.tan_delta_right, rtol=1e-15)
        np.testing.assert_allclose(p.conicity_df(Y, "sidf"), direct.conicity_df(Y, "sidf"), rtol=1e-14)
        assert "valid rows around y = 0" in p.notes[0]
    # rows flagged invalid end the table (the valid run around y = 0 is kept)
    text = (tmp_path / "c.csv").read_text().splitlines()
    i = next(k for k, line in enumerate(text) if line.startswith("5.0,"))
    text[i] = text[i].replace(",true,", ",false,")
    (tmp_path / "cut.csv").write_text("\n".join(text))
    assert read_tabulated_profile(tmp_path / "cut.csv").y_grid[-1] == pytest.approx(4.9)
    (tmp_path / "bad.csv").write_text("# units: y=mm\ny,delta_r,r_right\n0,0,460\n")
    with pytest.raises(ValueError, match="missing contact_angle_right"):
        read_tabulated_profile(tmp_path / "bad.csv")
    with pytest.raises(ValueError, match="not found"):
        read_tabulated_profile(tmp_path / "none.csv")


def test_read_tabulated_profile_from_a_delta_r_table(tmp_path):
    from dfhunt.geometry.builtin import profile_data_path
    from dfhunt.geometry.delta_r import NotADeltaRTable
    from dfhunt.geometry.tabulated import read_tabulated_profile

    y = np.linspace(-8, 8, 161)
    (tmp_path / "cone.csv").write_text("y,delta_r\n" + "\n".join(f"{a},{0.3 * a}" for a in y))
    p = read_tabulated_profile(tmp_path / "cone.csv")
    assert p.gravity == "delta-r-only" and "approximation" in p.notes[0]
    assert float(p.conicity_df(4.0, "sidf")) == pytest.approx(0.15, rel=1e-12)
    with pytest.raises(NotADeltaRTable, match="wheel profile"):
        read_tabulated_profile(profile_data_path("en15302-r-uic519-b"))
