"""Contact patches of real pairs: a hand computation for S1002/UIC60 at y = 0, symmetry, the
vertical balance, the flags (two-point, conformal, knife edge) and bad input."""

import math

import numpy as np
import pytest

from dfhunt.contact_mechanics import hertz_contact
from dfhunt.geometry import contact_geometry, contact_patches, load_profile

E, NU = 2.1e11, 0.28
Y = np.round(np.arange(-80, 81, 5) * 0.1, 10)


@pytest.fixture(scope="module")
def s1002():
    return contact_geometry(load_profile("s1002"), load_profile("uic60"), Y)


@pytest.fixture(scope="module")
def worn():
    return contact_geometry(load_profile("worn-high-mileage"), load_profile("uic60"), Y)


def hand_curvature(profile, y0, half_width=2.0):
    """Curvature (1/mm) of a least-squares parabola through the profile's points within +-2 mm."""
    y, z = profile.graph()
    m = np.abs(y - y0) <= half_width
    c2, c1, _ = np.polyfit(y[m] - y0, z[m], 2)
    return 2 * c2 / (1 + c1**2) ** 1.5


def test_s1002_uic60_centred_by_hand(s1002):
    """Curvatures from the profile points, then Hertz and Kalker's table by hand, at y = 0."""
    wheel, rail = load_profile("s1002"), load_profile("uic60")
    i = int(np.flatnonzero(Y == 0.0)[0])
    yw, yr = s1002.y_wheel_right[i], s1002.y_rail_right[i]
    kw, kr = hand_curvature(wheel, yw), hand_curvature(rail, yr)
    assert kr == pytest.approx(-1 / 300, rel=2e-3)  # UIC60's 300 mm crown
    yy, zz = wheel.graph()
    r = 460.0 - np.interp(yw, yy, zz)
    slope = np.polyfit(yy[np.abs(yy - yw) <= 2] - yw, zz[np.abs(yy - yw) <= 2], 2)[1]
    A, B = math.cos(math.atan(slope)) / (2 * r), (kw - kr) / 2
    gA, gB = s1002.relative_curvatures("right")
    assert gA[i] == pytest.approx(A, rel=1e-4)
    assert gB[i] == pytest.approx(B, rel=1e-2)
    # 8 kN axle load: a single patch (its approach, ~0.01 mm, is below the 0.011 mm gap of the
    # competing point near the flange root)
    W = 8e3
    p = contact_patches(s1002, W, E, NU).at(0.0)
    N = W / (2 * math.cos(s1002.contact_angle_right[i]))
    assert p["normal_load_right"] == pytest.approx(N, rel=1e-12)
    h = hertz_contact(A * 1e3, B * 1e3, N, E, NU)  # 1/mm -> 1/m
    a, b = float(h.a[0]), float(h.b[0])
    assert p["a_right"] == pytest.approx(a * 1e3, rel=5e-3)
    assert p["b_right"] == pytest.approx(b * 1e3, rel=5e-3)
    # Kalker by hand: g = b/a or a/b between two nodes, linear in g, then Lagrange in 1/C
    ratio = a / b
    g, case = (ratio, "a_le_b") if ratio <= 1 else (1 / ratio, "a_gt_b")
    from dfhunt.contact_mechanics import kalker_table

    tab = kalker_table()[case]
    j = int(math.floor(10 * g)) - 1
    w = 10 * g - (j + 1)
    c = (1 - w) * tab[j] + w * tab[j + 1]
    lag = [8 * (NU - 0.25) * (NU - 0.5), -16 * NU * (NU - 0.5), 8 * NU * (NU - 0.25)]
    C11, C22 = (1 / sum(lag[k] / c[k, q] for k in range(3)) for q in (0, 1))
    G = E / (2 * (1 + NU))
    assert p["f11_right"] == pytest.approx(G * a * b * C11, rel=1e-2)
    assert p["f22_right"] == pytest.approx(G * a * b * C22, rel=1e-2)


def hand_mean_curvature(profile, y0, half_width=2.0):
    """Curvature (1/mm) as the module defines it, z'' averaged over +-2 mm: the difference of the
    slopes at y0 +- 2 mm, each from a least-squares parabola through the points within 1 mm (a
    window across a junction of the rail head's arcs, where a parabola over +-2 mm is not it)."""
    y, z = profile.graph()

    def slope(yc):
        m = np.abs(y - yc) <= 1.0
        return np.polyfit(y[m] - yc, z[m], 2)[1]

    return (slope(y0 + half_width) - slope(y0 - half_width)) / (2 * half_width) / (1 + slope(y0) ** 2) ** 1.5


def vertical_load(p, g, side):
    """``N1 cos(gamma1) + N2 cos(gamma2)`` of one wheel (N): what it carries vertically."""
    second = p.values[f"second_normal_load_{side}"]
    return (p.values[f"normal_load_{side}"] * np.cos(getattr(g, f"contact_angle_{side}"))
            + np.where(second > 0, second * np.cos(getattr(g, f"contact_angle2_{side}")), 0.0))


@pytest.mark.parametrize("W", [12.9e3, 160e3])
def test_two_point_contact_shared(s1002, W):
    """S1002/UIC60 at y = 0 is a two-point contact (the flange-root point 0.0113 mm away): both
    patches from the profile points by hand, the split meeting Hertz's own approaches."""
    from dfhunt.contact_mechanics import creep_coefficients

    i = int(np.flatnonzero(Y == 0.0)[0])
    p = contact_patches(s1002, W, E, NU)
    r = p.at(0.0)
    assert r["patch_valid"] and r["second_normal_load_right"] > 0 and math.isfinite(r["f11_right"])
    wheel, rail = load_profile("s1002"), load_profile("uic60")
    yy, zz = wheel.graph()
    g = s1002
    loads, approaches, angles = [], [], []
    for yw, yr, angle, N, key in ((g.y_wheel_right[i], g.y_rail_right[i], g.contact_angle_right[i],
                                   r["normal_load_right"], ""),
                                  (g.y_wheel2_right[i], g.y_rail2_right[i], g.contact_angle2_right[i],
                                   r["second_normal_load_right"], "second_")):
        near = np.abs(yy - yw) <= 2
        slope = np.polyfit(yy[near] - yw, zz[near], 2)[1]
        assert math.atan(slope) == pytest.approx(angle, rel=5e-3)  # no roll: the slope's angle
        A = math.cos(math.atan(slope)) / (2 * (460.0 - np.interp(yw, yy, zz)))
        B = (hand_mean_curvature(wheel, yw) - hand_mean_curvature(rail, yr)) / 2
        h = hertz_contact(A * 1e3, B * 1e3, N, E, NU)
        assert r[f"{key}a_right"] == pytest.approx(h.a[0] * 1e3, rel=3e-3)
        assert r[f"{key}b_right"] == pytest.approx(h.b[0] * 1e3, rel=3e-3)
        loads.append(N)
        angles.append(angle)
        approaches.append(r[f"{key}approach_right"])
    # one rigid vertical approach: delta1/cos(g1) - delta2/cos(g2) = the second point's gap
    dz1, dz2 = (d / math.cos(a) for d, a in zip(approaches, angles))
    assert dz1 - dz2 == pytest.approx(g.second_gap_right[i], rel=1e-9)
    assert sum(n * math.cos(a) for n, a in zip(loads, angles)) == pytest.approx(W / 2, rel=1e-13)
    # the wheel's f11, f22: the sums of the two patches' (Kalker from each patch's a, b)
    f = [creep_coefficients(r[f"{k}a_right"] / 1e3, r[f"{k}b_right"] / 1e3, E, NU) for k in ("", "second_")]
    assert r["f11_right"] == pytest.approx(float(f[0][0] + f[1][0]), rel=1e-12)
    assert r["f22_right"] == pytest.approx(float(f[0][1] + f[1][1]), rel=1e-12)
    assert r["f23_right"] == pytest.approx(float(f[0][2]), rel=1e-12)
    assert r["second_f23_right"] == pytest.approx(float(f[1][2]), rel=1e-12)
    assert any("two-point contact (multi-Hertzian" in t for t in p.assumptions)


def test_one_point_rows_unchanged_by_the_split(s1002):
    """Where no second point is within reach, the patch is the one-point one, N = W/(2 cos gamma)."""
    p = contact_patches(s1002, 160e3, E, NU)
    one = p.patch_valid & (p.second_normal_load_right == 0)
    assert one.sum() > 10
    N = 160e3 / (2 * np.cos(s1002.contact_angle_right[one]))
    np.testing.assert_array_equal(p.normal_load_right[one], N)
    assert np.all(np.isnan(p.second_a_right[one]))


def test_conformal_second_point_refused():
    """The worn wheel on the EN 15302 rail at y = 7.5 mm: its competing point is within reach but
    its gap is concave there, so the row is refused with where and why, never a number."""
    g = contact_geometry(load_profile("worn-high-mileage"), load_profile("en15302-s-uic519-a"), [7.5])
    p = contact_patches(g, 160e3, E, NU)
    assert not p.patch_valid[0] and math.isnan(p.f11_right[0]) and math.isnan(p.second_a_right[0])
    why = p.patch_reason[0]
    assert "two-point contact" in why and "not convex" in why and "right wheel y =" in why
    assert math.isnan(p.values["second_normal_load_right"][0])


@pytest.mark.parametrize("W", [20e3, 120e3, 300e3])
def test_symmetry_and_vertical_balance(s1002, worn, W):
    """Left at +y is right at -y, every column; the two wheels' vertical loads (both points of a
    two-point contact) sum to the axle load at every y."""
    from dfhunt.geometry.contact._patch import PATCH_QUANTITIES

    for g in (s1002, worn):
        p = contact_patches(g, W, E, NU)
        for q in PATCH_QUANTITIES:
            right, left = p.values[f"{q}_right"], p.values[f"{q}_left"]
            np.testing.assert_allclose(left, right[::-1], rtol=1e-9, atol=0, equal_nan=True)
        np.testing.assert_array_equal(p.patch_valid, p.patch_valid[::-1])
        vertical = vertical_load(p, g, "right") + vertical_load(p, g, "left")
        np.testing.assert_allclose(vertical[p.patch_valid], W, rtol=1e-13)
        assert np.any(p.second_normal_load_right > 0)  # the balance holds on two-point rows too


def test_worn_wheel_has_a_patch_at_centre_and_scales(worn):
    p1, p8 = contact_patches(worn, 20e3), contact_patches(worn, 160e3)
    r1, r8 = p1.at(0.0), p8.at(0.0)
    assert r1["patch_valid"] and r8["patch_valid"]
    assert r8["a_right"] == pytest.approx(2 * r1["a_right"], rel=1e-12)  # a ~ N^(1/3)
    assert r8["f11_right"] == pytest.approx(4 * r1["f11_right"], rel=1e-12)  # f11 ~ N^(2/3)


def test_conformal_rows_flagged_with_where(s1002):
    p = contact_patches(s1002, 160e3)
    bad = [r for r in p.patch_reason if "gap not convex" in r]
    assert bad and all("wheel y =" in r and "rail y =" in r for r in bad)
    assert np.all(np.isnan(p.a_right[~p.patch_valid]))


def test_knife_edge_has_no_patch():
    cone = load_profile("s1002")
    g = contact_geometry(cone, None, [0.0], knife_edge=True)
    p = contact_patches(g, 1e5)
    assert not p.patch_valid[0] and "knife-edge" in p.patch_reason[0]


@pytest.mark.parametrize("kw, msg", [({"axle_load": 0.0}, "axle_load"), ({"axle_load": -5.0}, "axle_load"),
                                     ({"poisson": 0.7}, "poisson"), ({"youngs_modulus": 2.1}, "GPa")])
def test_bad_input(s1002, kw, msg):
    args = {"axle_load": 1e5, **kw}
    with pytest.raises(ValueError, match=msg):
        contact_patches(s1002, **args)


def test_table_protocol(worn):
    p = contact_patches(worn, 1e5)
    text = p.to_csv()
    assert text.startswith("# units: y=mm, normal_load_right=N") and "f23_right=N m" in text
    d = p.to_dict()
    assert d["axle_load"] == 1e5 and "assumptions" in d and d["units"]["p0_left"] == "MPa"
    assert "ContactPatches" in repr(p)


def test_docs_table_quotes_the_patches():
    """docs/geometry.md's table of patches (160 kN, steel) is the code's, row by row."""
    from pathlib import Path

    text = (Path(__file__).resolve().parents[2] / "docs" / "geometry.md").read_text()
    rail = load_profile("uic60")
    for wheel, y, label in (("s1002", -1.0, "S1002/UIC60, −1 mm"), ("s1002", 1.0, "S1002/UIC60, +1 mm"),
                            ("worn-high-mileage", 0.0, "worn wheel/UIC60, 0")):
        r = contact_patches(contact_geometry(load_profile(wheel), rail, [y]), 160e3).at(y)
        row = (f"| {label} | " + f"{round(r['normal_load_right']):,}".replace(",", " ") + " | "
               + f"{r['a_right']:.2f} × {r['b_right']:.2f} | {r['p0_right']:.0f} | "
               f"{r['f11_right'] / 1e6:.2f} | {r['f22_right'] / 1e6:.2f} |")
        assert row in text, row
    # y = 0: a two-point contact, the tread patch with the wheel's sums, then the flange root's
    r = contact_patches(contact_geometry(load_profile("s1002"), rail, [0.0]), 160e3).at(0.0)
    row = ("| S1002/UIC60, 0 (tread) | " + f"{round(r['normal_load_right']):,}".replace(",", " ") + " | "
           + f"{r['a_right']:.2f} × {r['b_right']:.2f} | {r['p0_right']:.0f} | "
           f"{r['f11_right'] / 1e6:.2f} | {r['f22_right'] / 1e6:.2f} |")
    assert row in text, row
    row = ("| S1002/UIC60, 0 (flange root) | " + f"{round(r['second_normal_load_right']):,}".replace(",", " ")
           + f" | {r['second_a_right']:.2f} × {r['second_b_right']:.2f} | {r['second_p0_right']:.0f} |")
    assert row in text, row


def test_pair_creep_coefficients_two_point_and_refused():
    """S1002/UIC60 at y = 0: the pair's coefficients are the mean of both wheels' two-patch sums,
    its normal load both patches'; a centre made conformal (the rail as hollow as the wheel) is
    refused with the reason, naming --creep-coefficients preset."""
    import dataclasses

    from dfhunt.geometry import pair_creep_coefficients
    from dfhunt.wheelset import get_preset

    g = contact_geometry(load_profile("s1002"), load_profile("uic60"), [0.0])
    p = contact_patches(g, 160e3).at(0.0)
    pc = pair_creep_coefficients(g, 160e3)
    assert pc.valid and pc.two_point
    assert pc.f11 == pytest.approx(0.5 * (p["f11_right"] + p["f11_left"]), rel=1e-15)
    assert pc.normal_load == pytest.approx(p["normal_load_right"] + p["second_normal_load_right"], rel=1e-14)
    assert "two patches per wheel" in pc.statement()
    hollow = dataclasses.replace(g, curvature_rail_right=g.curvature_wheel_right + 1e-3,
                                 curvature_rail_left=g.curvature_wheel_left + 1e-3)
    bad = pair_creep_coefficients(hollow, 160e3)
    assert not bad.valid and math.isnan(bad.f11) and "gap not convex" in bad.reason
    with pytest.raises(ValueError, match="--creep-coefficients preset"):
        bad.to_params(get_preset("garg-base"))
