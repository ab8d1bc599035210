"""Rigid contact geometry: reproduction of the EN 15302 reference Delta_r from the reference profiles."""

import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from dfhunt.geometry import en15302_tolerance, read_delta_r_table
from dfhunt.geometry.contact import ContactSetup, contact_geometry, gauge_point
from dfhunt.geometry.contact._search import ContactSide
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


# -- the sparse contact search against a brute-force evaluation of its definition ----------------
#
# The contact search is defined on wheel samples every `resolution` mm: the sample with the smallest
# vertical gap wins (first one on ties), the parabola through it and its neighbours refines it, the
# lowest other local minimum of the sampled gap farther than `jump_threshold` along the wheel is the
# competing contact.  `_brute_force_side` evaluates exactly that on every sample of every row, one row
# at a time.  The turned wheel point is computed with the same floating-point operations as the
# package (rail y = cos(phi) (d + y_w) - sin(phi) zeta - d + d_w + u): the parabola amplifies a
# 1e-13 mm change of a gap sample into up to 1.7e-9 mm of contact position on these profiles
# (measured without roll with the equally valid order y_w + (d_w + u)), so any other order would
# test rounding rather than the search.

COLUMNS = ("delta_r", "r_right", "r_left", "contact_angle_right", "contact_angle_left",
           "y_wheel_right", "y_wheel_left", "y_rail_right", "y_rail_left", "roll",
           "second_gap_right", "second_gap_left", "y_wheel2_right", "y_wheel2_left")
FLAGS = ("jump_right", "jump_left", "valid")


def _brute_force_side(wheel, rail, u, setup, radius, ph=None):
    """Contact of one wheel on its rail for outward displacements ``u`` and wheel rotations ``ph``
    (rad, + raises the wheel's outer side), every sample."""
    zw, zr = wheel.spline(), rail.spline()
    ys, _ = wheel.graph()
    yr_graph, _ = rail.graph()
    lo, hi = yr_graph[0], yr_graph[-1]
    h = setup.resolution
    yw = ys[0] + h * np.arange(int(math.floor((ys[-1] - ys[0]) / h)) + 1)
    zeta = zw(yw) - radius
    d = 0.5 * (setup.flange_back_spacing + 2.0 * setup.measuring_distance)
    dw = d - (0.5 * setup.gauge - gauge_point(rail, setup.gauge_depth)[0])
    n = yw.size
    out = {key: np.empty(len(u)) for key in ("y_wheel", "y_rail", "gap", "sep", "y2")}
    edge = np.zeros(len(u), dtype=bool)
    ph = np.zeros(len(u)) if ph is None else ph
    for i, ui in enumerate(u):
        cs, sn = np.cos(ph[i]), np.sin(ph[i])
        yr = cs * (d + yw) - sn * zeta - d + dw + ui
        g = np.full(n, np.inf)
        on = (yr >= lo) & (yr <= hi)
        g[on] = (sn * (d + yw) + cs * zeta)[on] - zr(yr[on])
        k = int(np.argmin(g))
        m = min(max(k, 1), n - 2)
        g0, g1, g2 = g[m - 1], g[m], g[m + 1]
        with np.errstate(invalid="ignore"):
            den = g0 - 2.0 * g1 + g2
        off = min(max(0.5 * (g0 - g2) / den, -0.5), 0.5) if np.isfinite(den) and den > 0 else 0.0
        out["y_wheel"][i] = yw[m] + off * h
        out["y_rail"][i] = yr[m] + abs(off) * (yr[m + 1 if off >= 0 else m - 1] - yr[m])
        edge[i] = k in (0, n - 1) or not (np.isfinite(g0) and np.isfinite(g2))
        j = 1 + np.flatnonzero((g[1:-1] < g[:-2]) & (g[1:-1] <= g[2:]))  # local minima
        j = j[np.abs(yw[j] - yw[k]) > setup.jump_threshold]
        if j.size and np.isfinite(g[k]):
            j2 = j[np.argmin(g[j])]  # the first of the lowest
            out["sep"][i], out["y2"][i] = g[j2] - g[k], yw[j2]
        else:
            out["sep"][i] = out["y2"][i] = np.nan
        out["gap"][i] = g1 - 0.125 * (g0 - g2) * off * 2 if np.isfinite(den) and den > 0 else g1
    out["edge"] = edge
    return out, zw


def _brute_force(wheel, rail, y, setup, roll=None):
    """All columns by brute force; with ``roll`` (rad, per y: the package's solution) the gap
    difference of the two wheels, which the roll must make vanish, too."""
    y = np.asarray(y, dtype=float)
    phi = np.zeros(y.size) if roll is None else roll
    r0 = 0.5 * (setup.radius_right + setup.radius_left)
    u = y - r0 * np.sin(phi) if setup.lateral_reference == "rail" else y  # the axle's displacement
    R, zR = _brute_force_side(wheel, rail, u, setup, setup.radius_right, phi)
    L, zL = _brute_force_side(wheel, rail, -u, setup, setup.radius_left, -phi)
    r_right = setup.radius_right - zR(R["y_wheel"])
    r_left = setup.radius_left - zL(L["y_wheel"])
    jump = {s: np.r_[False, np.abs(np.diff(S["y_wheel"])) > setup.jump_threshold]
            for s, S in (("right", R), ("left", L))}
    return {
        "delta_r": r_right - r_left, "r_right": r_right, "r_left": r_left,
        "contact_angle_right": np.arctan(zR(R["y_wheel"], 1)) + phi,
        "contact_angle_left": np.arctan(zL(L["y_wheel"], 1)) - phi,
        "y_wheel_right": R["y_wheel"], "y_wheel_left": L["y_wheel"],
        "y_rail_right": R["y_rail"], "y_rail_left": L["y_rail"], "roll": phi,
        "gap_difference": R["gap"] - L["gap"] if roll is not None else None,
        "second_gap_right": R["sep"], "second_gap_left": L["sep"],
        "y_wheel2_right": R["y2"], "y_wheel2_left": L["y2"],
        "jump_right": jump["right"], "jump_left": jump["left"], "valid": ~(R["edge"] | L["edge"]),
        "edge_right": R["edge"], "edge_left": L["edge"],
    }


def _assert_equals_brute_force(wheel, rail, y, **kw):
    g = contact_geometry(wheel, rail, y, **kw)
    ref = _brute_force(wheel, rail, g.y, g.setup, g.roll if g.setup.roll else None)
    if g.setup.roll:  # both wheels touch: the roll closes the gap difference
        assert np.max(np.abs(ref["gap_difference"])) < 1e-8
    for col in COLUMNS:
        a, b = getattr(g, col), ref[col]
        assert np.array_equal(np.isnan(a), np.isnan(b)), col
        np.testing.assert_allclose(a, b, rtol=0, atol=1e-9, equal_nan=True, err_msg=col)
    for col in FLAGS:
        assert np.array_equal(getattr(g, col), ref[col]), col
    for side in ("right", "left"):
        flagged = np.char.find(g.reason.astype(str), side + ": contact at the end") >= 0
        assert np.array_equal(flagged, ref["edge_" + side]), side
    return g


@pytest.fixture(scope="module")
def real_pairs():
    uic60 = get_profile_data("uic60")
    s1002 = get_profile_data("s1002")
    en_rail = get_profile_data("en15302-s-uic519-a")
    return {
        "S1002/UIC60": (s1002, uic60, {}),
        "worn/UIC60": (get_profile_data("worn-high-mileage"), uic60, {}),
        "E1": (get_profile_data("en15302-r-uic519-a"), en_rail, {}),
        "E2": (get_profile_data("en15302-r-uic519-b"), en_rail, {}),
        "S1002/upright UIC60 canted": (s1002, get_profile_data("uic60-upright"),
                                       {"rail_inclination": math.atan(1 / 40)}),
    }


@pytest.mark.parametrize("pair", ["S1002/UIC60", "worn/UIC60", "E1", "E2", "S1002/upright UIC60 canted"])
def test_sparse_search_equals_brute_force_on_real_profiles(real_pairs, pair):
    wheel, rail, kw = real_pairs[pair]
    if "rail_inclination" in kw:  # the brute force takes the rail as installed
        rail = rail.rotated(kw.pop("rail_inclination"))
    # the default grid (y on the sample spacing: rail points repeat between rows), a grid off it,
    # and another resolution and jump threshold
    _assert_equals_brute_force(wheel, rail, None, **kw)
    g = _assert_equals_brute_force(wheel, rail, np.linspace(-11.3, 12.7, 97), **kw)
    _assert_equals_brute_force(wheel, rail, np.linspace(-9.05, 9.05, 41), resolution=0.007,
                               jump_threshold=2.0, **kw)
    assert g.valid[np.abs(g.y) < 6].all()
    # with the roll solved, y at the axle and at rail level
    r = _assert_equals_brute_force(wheel, rail, np.linspace(-8.5, 8.5, 35), roll=True, **kw)
    assert np.abs(r.roll).max() > 1e-4
    _assert_equals_brute_force(wheel, rail, np.linspace(-7.7, 7.3, 16), roll=True,
                               lateral_reference="rail", resolution=0.013, **kw)


def _rippled_pair(lam, ripple, wavelength, R, cant, spacing, rail_ripple=None):
    yw = np.arange(-70.0, 60.0 + 1e-9, spacing)
    wheel = ProfileData(yw, lam * yw + ripple * np.sin(2 * np.pi * yw / wavelength), "wheel", "rippled")
    yr = np.linspace(-0.99 * R, 0.99 * R, 721)
    rail_ripple = 0.5 * ripple if rail_ripple is None else rail_ripple
    rail = ProfileData(yr, np.sqrt(R**2 - yr**2) - R + rail_ripple * np.cos(2 * np.pi * yr / 3.1),
                       "rail", "rippled head").rotated(cant)
    return wheel, rail


@settings(max_examples=15, deadline=None)
@given(lam=st.floats(-0.2, 0.2), ripple=st.floats(0.0, 0.05), wavelength=st.floats(0.3, 8.0),
       R=st.floats(12.0, 60.0), cant=st.floats(-0.05, 0.05), spacing=st.floats(0.05, 0.6),
       resolution=st.floats(0.004, 0.05), threshold=st.floats(0.2, 5.0),
       y=st.lists(st.one_of(st.floats(-12.0, 12.0), st.floats(-100.0, 100.0)), min_size=1,
                  max_size=25, unique=True))
def test_property_sparse_search_equals_brute_force(lam, ripple, wavelength, R, cant, spacing,
                                                   resolution, threshold, y):
    # rippled cones on rippled, canted circular heads: many local minima of the gap, contact-point
    # jumps, competing contacts, displacements off the sample grid; radii falling or growing
    # outboard and displacements up to 100 mm put the contact at an end of the wheel or rail data
    wheel, rail = _rippled_pair(lam, ripple, wavelength, R, cant, spacing)
    _assert_equals_brute_force(wheel, rail, np.sort(y), resolution=resolution,
                               jump_threshold=threshold, gauge_depth=0.2 * R)


@settings(max_examples=30, deadline=None)
@given(lam=st.floats(-0.2, 0.2), ripple=st.floats(0.0, 4.0), wavelength=st.floats(1.0, 15.0),
       R=st.floats(12.0, 60.0), spacing=st.floats(0.05, 3.0), resolution=st.floats(0.004, 0.05),
       rows=st.lists(st.tuples(st.floats(-12.0, 12.0), st.one_of(st.just(0.0), st.floats(-0.06, 0.06))),
                     min_size=1, max_size=40))
def test_property_search_with_any_roll_equals_brute_force(lam, ripple, wavelength, R, spacing,
                                                          resolution, rows):
    # one side at arbitrary roll angles, zero and nonzero mixed, against every sample; wheels with
    # waves up to 4 mm deep on knots up to 3 mm apart: long, steep spline pieces, turned far
    wheel, rail = _rippled_pair(lam, ripple, wavelength, R, 0.0, spacing, rail_ripple=0.02)
    setup = ContactSetup(resolution=resolution, jump_threshold=1.5, gauge_depth=0.2 * R)
    u, ph = (np.array(v) for v in zip(*rows))
    steepest = np.max(np.abs(wheel.spline()(np.linspace(-70, 60, 130001), 1)))
    assume(np.min(np.cos(ph) - np.abs(np.sin(ph)) * steepest) > 0.01)  # else refused: vertical
    out = ContactSide(wheel, rail, setup, 460.0).solve(u, ph, 1.0)
    ref, _ = _brute_force_side(wheel, rail, u, setup, 460.0, ph)
    for got, key in zip(out[:3] + out[4:], ("y_wheel", "y_rail", "gap", "sep", "y2")):
        np.testing.assert_allclose(got, ref[key], rtol=0, atol=1e-9, equal_nan=True, err_msg=key)
    assert np.array_equal(out[3] != "", ref["edge"])


def test_roll_that_turns_the_wheel_vertical_is_refused():
    # turned by more than atan(1 / steepest slope) the flange overhangs: no longer a graph over the rail
    yw = np.linspace(-70, 60, 1301)
    wheel = ProfileData(yw, 0.05 * yw + 8 / (1 + np.exp((yw + 32) / 1.5)), "wheel", "steep flange")
    yr = np.linspace(-30, 30, 601)
    rail = ProfileData(yr, np.sqrt(40.0**2 - yr**2) - 40.0, "rail")
    side = ContactSide(wheel, rail, ContactSetup(gauge_depth=5.0), 460.0)
    steepest = np.max(np.abs(wheel.spline()(np.linspace(-70, 60, 130001), 1)))
    side.solve(np.zeros(2), np.full(2, 0.9 * math.atan(1 / steepest)), 1.0)  # steep, still a graph
    with pytest.raises(ValueError, match="vertical.*roll"):
        side.solve(np.zeros(2), np.full(2, math.atan(1 / steepest) + 0.01), 1.0)


def test_sparse_search_on_a_flat_gap_and_off_the_rail():
    # a cone on a rail whose top is straight with the cone's slope: the gap is flat over 50 mm, every
    # sample there is a local minimum at the rounding level, and all of them must be looked at;
    # +-60 mm leave only an end of the wheel over the rail, +-200 mm none of it (flagged, no
    # competing contact)
    yw = np.linspace(-70, 60, 1301)
    cone = ProfileData(yw, 0.05 * yw, "wheel")
    yr = np.linspace(-36, 36, 721)
    # (the field side falls away beyond 30 mm, so the rail head's top lies inside the data, as the
    # frame check of contact_geometry requires of a rail)
    flat = ProfileData(yr, np.where(yr < -20, -1 + 2 * (yr + 20),
                                    np.where(yr > 30, 1.5 - 0.5 * (yr - 30), 0.05 * yr)), "rail")
    g = _assert_equals_brute_force(cone, flat, [-200.0, -60.0, -3.0, -0.5, 0.0, 1.0, 3.0, 60.0, 200.0],
                                   gauge_depth=5.0)
    assert not g.valid[0] and not g.valid[-1] and g.valid[1:-1].all()
    assert np.all(g.second_gap_right[1:-1] >= 0) and np.isnan(g.second_gap_right[[0, -1]]).all()
    # the same with roll: a rail top of slope 0.06 under the cone turned by atan(0.06) - atan(0.05)
    steeper = ProfileData(yr, np.where(yr < -20, -1.2 + 2 * (yr + 20), 0.06 * yr), "rail")
    setup = ContactSetup(gauge_depth=5.0, jump_threshold=2.0)
    u = np.array([-3.0, -0.5, 0.0, 1.0, 3.0])
    ph = np.full(u.size, math.atan(0.06) - math.atan(0.05))
    out = ContactSide(cone, steeper, setup, 460.0).solve(u, ph, 1.0)
    ref, _ = _brute_force_side(cone, steeper, u, setup, 460.0, ph)
    for got, key in zip(out[:3] + out[4:], ("y_wheel", "y_rail", "gap", "sep", "y2")):
        np.testing.assert_allclose(got, ref[key], rtol=0, atol=1e-9, equal_nan=True, err_msg=key)


def test_sparse_search_at_the_wheel_ends_and_at_the_jump_threshold():
    # samples on a binary grid (0.125 mm, threshold 1 mm) and a rippled cone (wavelength 1 mm): local
    # minima exactly jump_threshold away from the contact, which the definition does not count as
    # competing; a plain cone whose outer end turns down a little: the gap falls towards the last
    # wheel sample, which the definition does not count as a local minimum either
    yw = np.arange(-70.0, 60.0 + 1e-9, 0.25)
    rippled = ProfileData(yw, 0.05 * yw + 0.02 * np.sin(2 * np.pi * yw), "wheel", "rippled")
    turned = ProfileData(yw, 0.05 * yw - np.where(yw > 55, 0.05 * (yw - 55) ** 2, 0.0), "wheel",
                         "down-turned end")
    yr = np.linspace(-35.6, 35.6, 713)
    rail = ProfileData(yr, np.sqrt(36.0**2 - yr**2) - 36.0, "rail", "circle")
    y = np.arange(-100.0, 100.0 + 1e-9, 0.5)
    for wheel in (rippled, turned):
        g = _assert_equals_brute_force(wheel, rail, y, resolution=0.125, jump_threshold=1.0,
                                       gauge_depth=10.0)
        assert (~g.valid).any() and g.valid.any()


@pytest.mark.parametrize("y", [np.round(np.arange(-120, 121) * 0.1, 10), np.array([-3.3, 0.0, 1.05, 11.9])])
def test_symmetric_pair_shares_one_search_with_the_same_numbers(y):
    # one wheel and rail both sides: the left side's search is the right one's at -y, computed
    # once; the same pair given as distinct left profiles searches each side on its own
    import dataclasses

    wheel, rail = get_profile_data("s1002"), get_profile_data("uic60")
    shared = contact_geometry(wheel, rail, y)
    apart = contact_geometry(wheel, rail, y, left_wheel=dataclasses.replace(wheel),
                             left_rail=dataclasses.replace(rail))
    for f in dataclasses.fields(shared):
        a, b = getattr(shared, f.name), getattr(apart, f.name)
        if isinstance(a, np.ndarray):
            assert np.array_equal(a, b, equal_nan=a.dtype.kind == "f"), f.name


def test_names_and_files_are_read_as_the_profile_they_name(tmp_path):
    """``contact_geometry('s1002', 'uic60')`` is the contact of the built-in profiles (a file path
    reads the file); a profile of the wrong kind or an object that is none is refused by name."""
    from dfhunt.geometry import get_profile_data, profile_data_path

    y = [-3.0, 0.0, 2.5]
    by_data = contact_geometry(get_profile_data("s1002"), get_profile_data("uic60"), y)
    by_name = contact_geometry("s1002", "uic60", y)
    by_file = contact_geometry(profile_data_path("s1002"), "uic60", y)
    for g in (by_name, by_file):
        assert np.array_equal(g.delta_r, by_data.delta_r)
        assert np.array_equal(g.contact_angle_right, by_data.contact_angle_right)
    with pytest.raises(ValueError, match="a wheel is needed"):
        contact_geometry("uic60", "uic60", y)
    with pytest.raises(TypeError, match="`left_rail` must be a ProfileData, a built-in profile name or a file"):
        contact_geometry("s1002", "uic60", y, left_rail=60)
