"""Rigid contact geometry: reproduction of the EN 15302 reference Delta_r from the reference profiles."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from dfhunt.geometry import en15302_tolerance, read_delta_r_table
from dfhunt.geometry.contact import ContactSetup, contact_geometry, gauge_point
from dfhunt.geometry.builtin import get_profile_data
from dfhunt.geometry.profiles import ProfileData
from dfhunt.wheelset.profile import PolynomialProfile

CASES = {"E1": "en15302-r-uic519-a", "E2": "en15302-r-uic519-b"}
#: Achieved agreement with the reference Delta_r (mm) on |y| <= 6.2 mm (max, rms) and the lateral
#: offset (mm) of the steep flange part beyond: the bounds asserted, and the values measured (as
#: printed in docs/geometry.md, asserted to their last digit).
TOLERANCE = {"E1": (0.17, 0.05, 0.11), "E2": (0.06, 0.02, 0.08)}
MEASURED = {"E1": (0.166, 0.046, 0.104), "E2": (0.055, 0.017, 0.075)}
TREAD = 6.2


@pytest.fixture(scope="module")
def en(data_dir):
    d = data_dir / "en15302"
    rail = get_profile_data("en15302-s-uic519-a")
    out = {}
    for case, wheel in CASES.items():
        w = get_profile_data(wheel)
        ref = read_delta_r_table(d / f"en15302_{case}_delta_r.csv")
        con = np.loadtxt(d / f"en15302_{case}_conicity.csv", delimiter=",", skiprows=2)
        out[case] = (w, rail, ref, con)
    return out


@pytest.mark.parametrize("case", sorted(CASES))
def test_reproduces_reference_delta_r(en, case):
    w, rail, ref, _ = en[case]
    g = contact_geometry(w, rail, ref.y)
    assert g.valid.all()
    tread = np.abs(ref.y) <= TREAD
    err = np.abs(g.delta_r - ref.delta_r)[tread]
    max_tol, rms_tol, lat_tol = TOLERANCE[case]
    assert err.max() <= max_tol
    assert math.sqrt(np.mean(err**2)) <= rms_tol
    m_max, m_rms, m_lat = MEASURED[case]
    assert err.max() == pytest.approx(m_max, abs=5e-4)
    assert math.sqrt(np.mean(err**2)) == pytest.approx(m_rms, abs=5e-4)
    # beyond, on the flange, Delta_r rises up to 17 mm per mm of y: compare laterally instead
    yf = np.round(np.arange(6.0, 7.0001, 0.01), 10)
    gf = contact_geometry(w, rail, yf)
    flange = ref.y > TREAD
    y_at = np.interp(ref.delta_r[flange], np.maximum.accumulate(gf.delta_r), yf)
    assert np.max(np.abs(y_at - ref.y[flange])) <= lat_tol
    assert np.max(np.abs(y_at - ref.y[flange])) == pytest.approx(m_lat, abs=5e-4)
    # (the reference Delta_r rises up to 19.4 / 16.3 mm per mm of y there: E1 / E2)
    on_flange = ref.y[:-1] >= TREAD
    slope = (np.diff(ref.delta_r) / np.diff(ref.y))[on_flange].max()
    assert slope == pytest.approx({"E1": 19.4, "E2": 16.3}[case], abs=0.05)
    # antisymmetry of the symmetric set-up
    np.testing.assert_allclose(g.delta_r, -g.delta_r[::-1], atol=1e-9)


@pytest.mark.parametrize("case", sorted(CASES))
def test_conicity_from_own_delta_r_within_en15302_tolerance(en, case):
    w, rail, ref, con = en[case]
    g = contact_geometry(w, rail, ref.y)
    amp, tref = con[:, 0], con[:, 1]
    r = g.equivalent_conicity(amp)
    supported = amp <= 6.8 + 1e-12
    assert r.valid[supported].all() and not r.valid[~supported].any()
    err = np.abs(r.conicity[supported] - tref[supported])
    assert np.all(err <= en15302_tolerance(tref[supported]))
    # worst error / tolerance (docs/geometry.md): 0.62 (E1), 0.45 (E2)
    worst = np.max(err / en15302_tolerance(tref[supported]))
    assert worst == pytest.approx({"E1": 0.62, "E2": 0.45}[case], abs=5e-3)


#: max |Delta_r - reference| (mm) on the tread of the alternatives to the documented conventions,
#: E1 / E2, as printed in docs/geometry.md ("Conventions"), each asserted to its last digit.
ALTERNATIVES = {
    "cant added (1:40 more)": (dict(rail_inclination=math.atan(1 / 40)), (4.4, 3.7)),
    "cant removed, gauge depth 13 mm": (dict(rail_inclination=-math.atan(1 / 40), gauge_depth=13.0),
                                        (1.2, 2.5)),
    "gauge point at the first data point": (None, (0.47, 1.81)),
    "flange backs 1360.4 mm": (dict(flange_back_spacing=1360.4), (1.24, 1.85)),
    "roll, y at the axle": (dict(roll=True), (2.0, 2.5)),
}


@pytest.mark.parametrize("alternative", sorted(ALTERNATIVES))
def test_documented_conventions_are_the_ones_that_fit(en, alternative):
    # The conventions were established from the data: every alternative does markedly worse.
    kw, measured = ALTERNATIVES[alternative]
    for case, value in zip(("E1", "E2"), measured):
        w, rail, ref, _ = en[case]
        tread = np.abs(ref.y) <= TREAD
        if kw is None:  # gauge measured from the rail's first data point y = -32.5 instead of the
            y_gp, _ = gauge_point(rail)  # gauge point (-32.403): the rails move 0.097 mm inwards
            kw = dict(gauge=1435.16 - 2 * (y_gp + 32.5))
        err = np.abs(contact_geometry(w, rail, ref.y, **kw).delta_r - ref.delta_r)[tread].max()
        base = MEASURED[case][0]
        assert err > 2.5 * base
        digits = len(str(value).split(".")[1])
        assert err == pytest.approx(value, abs=0.5 * 10 ** -digits)


def test_finer_contact_search_changes_nothing_at_the_reported_digits(en):
    # the wheel is sampled every 0.01 mm (ContactSetup.resolution); 0.005 moves Delta_r by < 2e-4 mm
    for case in ("E1", "E2"):
        w, rail, ref, _ = en[case]
        a = contact_geometry(w, rail, ref.y)
        b = contact_geometry(w, rail, ref.y, resolution=0.005)
        assert np.max(np.abs(a.delta_r - b.delta_r)) < 2e-4


def test_gauge_point_of_reference_rail(en):
    _, rail, _, _ = en["E1"]
    y, z = gauge_point(rail)
    assert z == pytest.approx(rail.z.max() - 14.0, abs=2e-3)  # spline top vs data top
    assert y == pytest.approx(-32.403, abs=5e-4) and rail.y[0] == -32.5


def test_knife_edge_reproduces_report_polynomial_map():
    # the report's knife-edge model: r_right = r0 + g(y) - g(0), Delta_r = g(y) - g(-y)
    prof = PolynomialProfile((0.0, 0.05, 2e-4, 3e-5, 0.0, 1e-7), length_unit="mm")
    yw = np.linspace(-60, 60, 2401)
    wheel = ProfileData(yw, -prof.g(-yw), "wheel", "poly")  # dfhunt frame: z(y_w) = -g(-y_w)
    y = np.linspace(-10, 10, 41)
    g = contact_geometry(wheel, None, y, knife_edge=True, radius_right=450, radius_left=450)
    np.testing.assert_allclose(g.delta_r, prof.delta_r(y), atol=1e-9)
    np.testing.assert_allclose(g.r_right, 450 + prof.g(y), atol=1e-9)
    np.testing.assert_allclose(np.tan(g.contact_angle_right), prof.dg(y), atol=1e-6)
    np.testing.assert_allclose(np.tan(g.contact_angle_left), prof.dg(-y), atol=1e-6)


def test_cone_on_circular_head_exact():
    # a 1:20 cone on a rail head that is a circle of radius 40 mm (not canted, no roll): contact
    # where the rail slope equals the cone's, so r_right - r_left = 2 * 0.05 * y exactly and the
    # rail contact point is fixed at y = -0.05 R / sqrt(1 + 0.05^2)
    R = 40.0
    yw = np.linspace(-70, 60, 2601)
    cone = ProfileData(yw, 0.05 * yw, "wheel", "cone")
    yr = np.linspace(-36, 36, 1441)
    rail = ProfileData(yr, np.sqrt(R**2 - yr**2) - R, "rail", "circle")
    y = np.linspace(-5, 5, 21)
    g = contact_geometry(cone, rail, y)
    np.testing.assert_allclose(g.delta_r, 0.1 * y, atol=2e-6)
    np.testing.assert_allclose(g.contact_angle_right, math.atan(0.05), atol=1e-6)
    np.testing.assert_allclose(g.y_rail_right, -0.05 * R / math.sqrt(1 + 0.05**2), atol=2e-3)


def test_asymmetric_radii_shift_delta_r(en):
    w, rail, ref, _ = en["E2"]
    g = contact_geometry(w, rail, [0.0, 1.0], radius_right=460.5)
    np.testing.assert_allclose(g.delta_r, [0.5, 0.5 + 0.05], atol=1e-6)


def test_roll_option_runs_and_is_small(en):
    w, rail, ref, _ = en["E1"]
    g = contact_geometry(w, rail, ref.y[::10], roll=True)
    assert g.valid.all()
    assert np.all(np.abs(g.roll) < 1e-2) and np.all(np.sign(g.roll[ref.y[::10] != 0]) ==
                                                    np.sign(ref.y[::10][ref.y[::10] != 0]))


def test_jumps_reported(en):
    w, rail, ref, _ = en["E2"]
    g = contact_geometry(w, rail, ref.y)
    j = [x for x in g.jumps if x["side"] == "right"]
    assert j and j[0]["y_from"] == pytest.approx(2.9) and j[0]["wheel_to"] < -10


def test_setup_validation():
    with pytest.raises(ValueError, match="gauge"):
        ContactSetup(gauge=-1)
    with pytest.raises(ValueError, match="rail_inclination"):
        ContactSetup(rail_inclination=2.5)
    with pytest.raises(TypeError, match="wheel_base"):
        ContactSetup().replace(wheel_base=2)
    yw = np.linspace(-70, 60, 131)
    cone = ProfileData(yw, -0.05 * yw, "wheel")
    with pytest.raises(TypeError, match="bogus"):
        contact_geometry(cone, cone, [0.0], bogus=1)
    with pytest.raises(ValueError, match="rail profile is needed|a rail is needed"):
        contact_geometry(cone, cone, [0.0])
    with pytest.raises(ValueError, match="increasing"):
        contact_geometry(cone, cone, [1.0, 0.0], knife_edge=True)


def test_real_profiles_s1002_uic60_and_worn():
    rail = get_profile_data("uic60")
    s1002 = get_profile_data("s1002")
    worn = get_profile_data("worn-high-mileage")  # normalised on loading
    y = np.round(np.arange(-80, 81) * 0.1, 10)
    for w in (s1002, worn):
        g = contact_geometry(w, rail, y)
        lo, hi = g.valid_range()
        assert lo <= -8 and hi >= 8
        np.testing.assert_allclose(g.delta_r, -g.delta_r[::-1], atol=1e-9)
        # flange contact: Delta_r at 8 mm well above the tread's
        assert g.delta_r[-1] > 3.0
        # the two conicity definitions agree to the EN tolerance's order on the tread
        amp = np.array([2.0, 3.0, 4.0])
        a = g.equivalent_conicity(amp, "en15302").conicity
        b = g.equivalent_conicity(amp, "harmonic").conicity
        assert np.all(np.abs(a - b) < 0.05)
    # S1002 on UIC60 1:40: tan(gamma_e) at 3 mm in the range known for this pair (0.1 .. 0.3)
    r = contact_geometry(s1002, rail, y).equivalent_conicity([3.0])
    assert 0.1 < float(r.conicity[0]) < 0.3


def test_real_profiles_as_documented():
    # the numbers of docs/geometry.md ("Real profiles") and notebook 05, on y = -10 .. 10 mm
    rail = get_profile_data("uic60")
    y = np.round(np.arange(-100, 101) * 0.1, 10)
    s1002 = contact_geometry(get_profile_data("s1002"), rail, y)
    worn = contact_geometry(get_profile_data("worn-high-mileage"), rail, y)
    jumps = lambda g: [(j["y_from"], j["y_to"]) for j in g.jumps if j["side"] == "right"]  # noqa: E731
    assert jumps(s1002) == [(0.2, 0.3), (5.1, 5.2), (6.6, 6.7)]
    assert jumps(worn) == [(0.3, 0.4), (0.5, 0.6), (7.8, 7.9)]
    assert round(float(s1002.equivalent_conicity([3.0]).conicity[0]), 3) == 0.178
    assert round(float(worn.equivalent_conicity([3.0]).conicity[0]), 3) == 0.132
    # the worn wheel is hollow: centred, Delta_r falls with y (an unstable centre)
    i = int(np.flatnonzero(y == 0)[0])
    assert worn.delta_r[i + 1] < 0 < worn.delta_r[i - 1]


@settings(max_examples=12, deadline=None)
@given(lam=st.floats(0.01, 0.1), R=st.floats(30.0, 60.0), cant=st.floats(-0.03, 0.03))
def test_property_cone_on_any_convex_head(lam, R, cant):
    # whatever the head radius and cant, a cone touches where the slopes match: Delta_r = 2 lam y
    yw = np.linspace(-70, 60, 1301)
    cone = ProfileData(yw, lam * yw, "wheel")
    yr = np.linspace(-0.99 * R, 0.99 * R, 801)
    rail = ProfileData(yr, np.sqrt(R**2 - yr**2) - R, "rail")
    y = np.array([-3.0, -1.0, 0.5, 2.0])
    g = contact_geometry(cone, rail, y, rail_inclination=cant, gauge_depth=0.3 * R)
    assert g.valid.all()
    np.testing.assert_allclose(g.delta_r, 2 * lam * y, atol=1e-5)


def test_left_wheel_different_and_exports(en, tmp_path):
    wA, rail, _, _ = en["E1"]
    wB, _, _, _ = en["E2"]
    y = np.linspace(-3, 3, 13)
    g = contact_geometry(wA, rail, y, left_wheel=wB)
    gA = contact_geometry(wA, rail, y)
    gB = contact_geometry(wB, rail, y)
    # each side is independent without roll: right radii from A, left radii from B
    np.testing.assert_allclose(g.r_right, gA.r_right, atol=1e-12)
    np.testing.assert_allclose(g.r_left, gB.r_left, atol=1e-12)
    assert g.wheel_left == "en15302-r-uic519-b"
    d = g.to_dict()
    assert d["units"]["delta_r"] == "mm" and d["setup"]["gauge"] == 1435.16
    assert g.to_csv(tmp_path / "g.csv").startswith("# units: y=mm, delta_r=mm")
    # asymmetric Delta_r: the EN 15302 cycle is centred on the equilibrium, not on y = 0
    r = g.equivalent_conicity([1.0, 2.0])
    assert r.valid.all() and np.all(r.bias != 0)


def test_roll_with_rail_level_displacement_close_to_reference(en):
    # with the roll solved and y measured at rail level, the reference Delta_r is also reproduced
    # (a little less closely than without roll: 0.195 / 0.099 mm max on the tread, conicity
    # within 0.70 / 0.53 of the tolerance; docs/geometry.md)
    for case, tol, measured, worst in (("E1", 0.2, 0.195, 0.70), ("E2", 0.1, 0.099, 0.53)):
        w, rail, ref, con = en[case]
        g = contact_geometry(w, rail, ref.y, roll=True, lateral_reference="rail")
        tread = np.abs(ref.y) <= TREAD
        assert np.abs(g.delta_r - ref.delta_r)[tread].max() <= tol
        assert np.abs(g.delta_r - ref.delta_r)[tread].max() == pytest.approx(measured, abs=5e-4)
        r = g.equivalent_conicity(con[:, 0])
        v = r.valid
        assert v.sum() == 59
        assert np.all(np.abs(r.conicity[v] - con[v, 1]) <= en15302_tolerance(con[v, 1]))
        assert np.max(np.abs(r.conicity[v] - con[v, 1]) / en15302_tolerance(con[v, 1])) == \
            pytest.approx(worst, abs=5e-3)
        # at the end of the reference range the roll moves the wheels' rail-level points by
        # r0 sin(roll) = 2.2 / 2.3 mm when y is the axle's (why lateral_reference matters)
        a = contact_geometry(w, rail, ref.y[-1:], roll=True)
        assert 460.0 * math.sin(abs(a.roll[0])) == pytest.approx({"E1": 2.2, "E2": 2.3}[case], abs=0.05)


def test_roll_kinematics_cone_on_circular_heads():
    # cones (lam) on circular heads (R): the roll is ~ Delta_r / (2 e), and rotating the wheel by
    # the roll relative to the rail moves the rail contact point by R phi / (1 + lam^2)^(3/2), which
    # adds 2 lam times that to Delta_r (y at rail level); with y at the axle the wheels also shift
    # by r0 phi at rail level, adding 2 lam r0 phi
    lam, R = 0.05, 20.0
    yw = np.linspace(-70, 60, 2601)
    cone = ProfileData(yw, lam * yw, "wheel")
    yr = np.linspace(-0.99 * R, 0.99 * R, 2001)
    rail = ProfileData(yr, np.sqrt(R**2 - yr**2) - R, "rail")
    y = np.array([1.0, 3.0, 5.0])
    kw = dict(roll=True, gauge_depth=0.3 * R)
    g = contact_geometry(cone, rail, y, lateral_reference="rail", **kw)
    np.testing.assert_allclose(g.roll, g.delta_r / 1500.0, rtol=0.05)
    extra = (g.delta_r - 2 * lam * y) / (2 * lam)
    np.testing.assert_allclose(extra, R * g.roll / (1 + lam**2) ** 1.5, rtol=0.1)
    a = contact_geometry(cone, rail, y, lateral_reference="axle", **kw)
    extra_a = (a.delta_r - 2 * lam * y) / (2 * lam)
    np.testing.assert_allclose(extra_a, (R / (1 + lam**2) ** 1.5 + 460.0) * a.roll, rtol=0.05)


def test_competing_contact_closes_at_the_reference_jump(en):
    # E2's reference Delta_r jumps between y = 2.9 and 3.0 mm; the separation at the competing
    # (flange-root) contact point falls to zero there and reopens on the other side
    w, rail, ref, _ = en["E2"]
    y = np.round(np.arange(25, 36) * 0.1, 10)
    g = contact_geometry(w, rail, y)
    before = y <= 2.9
    sep = g.second_gap_right
    assert np.all(np.diff(sep[before]) < 0) and np.all(sep > 0)
    # linear extrapolation of the closing separation crosses zero inside the reference's jump step
    i = int(np.flatnonzero(before)[-1])
    y0 = y[i] - sep[i] * (y[i] - y[i - 1]) / (sep[i] - sep[i - 1])
    assert 2.9 < y0 < 3.0
    assert g.y_wheel2_right[i] < -10 and g.y_wheel_right[i] > 5  # tread contact, flange-root competitor
