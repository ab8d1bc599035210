"""Reading and validating profile point data (SIMPACK .prw/.prr, two-column text)."""

import math

import numpy as np
import pytest

from dfhunt.geometry.builtin import profile_data_path
from dfhunt.geometry.profiles import (
    MEASURING_DISTANCE_MM,
    profile_from_points,
    read_profile,
    read_xy_profile,
)


def test_simpack_s1002_flags_applied():
    p = read_profile(profile_data_path("s1002"))
    assert p.kind == "wheel"
    assert "mirror.y" in p.notes and "inversion" in p.notes
    y, z = p.graph()
    assert np.all(np.diff(y) > 0)
    # the file's first point (69.612628, 13.485642) becomes (-69.61, -13.49) after mirroring
    # y and turning SIMPACK's downward z upwards; the flange (lowest point) is on the inboard side
    assert (y[0], z[0]) == pytest.approx((-69.612628, -13.485642))
    assert y[np.argmin(z)] < -50 and z.min() == pytest.approx(-27.9, abs=0.2)
    # measuring circle at the origin: z(0) ~ 0
    assert abs(float(p.height(0.0))) < 1e-3


def test_simpack_rails_and_vertical_sides():
    r = read_profile(profile_data_path("uic60"))
    assert r.kind == "rail" and r.extent == pytest.approx((-43.704898, 30.595912))
    # the top of rail is the highest point, z ~ 0 (SIMPACK z down turned up)
    assert r.z.max() == pytest.approx(0.0, abs=1e-3)
    t = read_profile(profile_data_path("uic60-upright"))
    y, z = t.graph()  # vertical sides dropped from the graph
    assert np.all(np.diff(y) > 0)
    assert y[0] == pytest.approx(-40.435889) and z[0] < -10


def test_worn_wheel_normalised():
    w = read_profile(profile_data_path("worn-high-mileage"))
    assert w.kind == "wheel" and "mirror.y" not in w.notes
    n = w.normalized_wheel()
    assert n.extent[0] == pytest.approx(-MEASURING_DISTANCE_MM)
    assert float(n.height(0.0)) == pytest.approx(0.0, abs=1e-12)
    y, z = n.graph()
    assert y[np.argmin(z)] < -40  # flange inboard


def test_en15302_text_profiles():
    w = read_xy_profile(profile_data_path("en15302-r-uic519-a"), kind="wheel")
    assert w.extent == (-70.0, 65.0) and w.n_points == 1001  # wc -l counts 1000: no final newline


def test_units_and_validation(tmp_path):
    f = tmp_path / "p.csv"
    y = np.linspace(-0.03, 0.03, 61)
    f.write_text("y_m,z_m\n" + "\n".join(f"{a},{0.05 * a}" for a in y))
    with pytest.raises(ValueError, match="unit='m'"):
        read_xy_profile(f, kind="rail")
    p = read_xy_profile(f, kind="rail", unit="m")
    assert p.extent == pytest.approx((-30.0, 30.0)) and "converted from m to mm" in p.notes
    with pytest.raises(ValueError, match="duplicate"):
        profile_from_points([0, 10, 10, 20, 30], [0, 1, 1, 2, 3], kind="rail")
    q = profile_from_points([0, 10, 10, 20, 30], [0, 1, 1, 2, 3], kind="rail", duplicates="drop")
    assert q.n_points == 4
    with pytest.raises(ValueError, match="kind"):
        profile_from_points([0, 10, 20, 30], [0, 1, 2, 3], kind="axle")
    with pytest.raises(ValueError, match="not finite"):
        profile_from_points([0, 10, 20, 30], [0, math.nan, 2, 3], kind="rail")
    g = tmp_path / "g.txt"
    g.write_text("0 0\n10 1\nten 2\n")
    with pytest.raises(ValueError, match="line 3"):
        read_xy_profile(g, kind="rail")
    with pytest.raises(ValueError, match="kind="):
        read_profile(g)
    with pytest.raises(ValueError, match="extent"):
        profile_from_points([0, 10, 20, 30], [0, 1, 2, 3], kind="rail").height(40.0)


def test_transformations_roundtrip():
    p = profile_from_points(np.linspace(-30, 30, 61), 0.01 * np.linspace(-30, 30, 61) ** 2, kind="rail")
    a = math.atan(1 / 40)
    q = p.rotated(a).rotated(-a)
    np.testing.assert_allclose(q.y, p.y, atol=1e-12)
    np.testing.assert_allclose(q.z, p.z, atol=1e-12)
    # a 1:40 cant lowers the gauge side (negative y)
    assert p.rotated(a).z[0] < p.z[0]
    np.testing.assert_allclose(p.mirrored().mirrored().y, p.y)


def test_points_out_of_order_raise():
    rng = np.random.default_rng(0)
    y = np.linspace(-30, 30, 61)
    i = rng.permutation(61)
    p = profile_from_points(y[i], y[i] ** 2 / 100, kind="rail")
    with pytest.raises(ValueError, match="not in order"):
        p.graph()
    # reversed order is fine: the graph is returned in increasing y
    q = profile_from_points(y[::-1], y[::-1] ** 2 / 100, kind="rail")
    gy, gz = q.graph()
    assert np.all(np.diff(gy) > 0) and gz[0] == pytest.approx(9.0)


@pytest.mark.parametrize("text, what", [("", "no point lines"), ("garbage\n", "no point lines"),
                                        ("y z\n0 0\n1 1\n", "only 2 point lines")])
def test_text_file_without_enough_points_names_the_file(tmp_path, text, what):
    path = tmp_path / "wheel.txt"
    path.write_text(text)
    with pytest.raises(ValueError, match=f"wheel.txt: {what} 'y z' found"):
        read_profile(path, kind="wheel")
