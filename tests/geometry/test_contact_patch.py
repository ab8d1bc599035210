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


def test_two_point_contact_flagged(s1002):
    p = contact_patches(s1002, 160e3, E, NU).at(0.0)
    assert not p["patch_valid"] and math.isnan(p["f11_right"]) and math.isnan(p["a_left"])
    assert "two-point contact" in p["patch_reason"] and "right wheel y = 3.594 mm" in p["patch_reason"]


def test_symmetry_and_vertical_balance(s1002, worn):
    for g in (s1002, worn):
        p = contact_patches(g, 120e3, E, NU)
        for q in ("normal_load", "a", "b", "p0", "f11", "f22", "f23"):
            right, left = p.values[f"{q}_right"], p.values[f"{q}_left"]
            np.testing.assert_allclose(left, right[::-1], rtol=1e-9, atol=0, equal_nan=True)
        vertical = (p.normal_load_right * np.cos(g.contact_angle_right)
                    + p.normal_load_left * np.cos(g.contact_angle_left))
        np.testing.assert_allclose(vertical, 120e3, rtol=1e-13)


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
