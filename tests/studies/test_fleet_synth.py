"""The synthetic fleet: worn S1002 wheels, deterministic, written as SIMPACK files that read back.

Expected values come from the parametrisation's own formulas written out here (the bump
``(1 - u^2)^3``, a lateral shift by exactly ``t``) and from an independent measurement of the
flange thickness by interpolation on the points.
"""

from __future__ import annotations

import json

import numpy as np
import pytest

from dfhunt.geometry import contact_geometry, get_profile_data, read_profile
from dfhunt.studies.fleet import _synth as synth
from dfhunt.studies.fleet._synth import (
    FLANGE_BACK_TAPER, FLANGE_ROOT_LENGTH, FLANGE_ROOT_START, MAX_FLANGE_THINNING, WEAR_RANGES,
    WearParameters, apply_wear, draw_wear, synthetic_fleet, worn_s1002, write_simpack_profile,
)

RAIL = "uic60"                                   # built-in: UIC60 as installed (1:40)


@pytest.fixture(scope="module")
def s1002():
    return worn_s1002()


def sd_by_interpolation(p, height=10.0):
    """Flange thickness: the flank (between tip and measuring circle) at z = -height, from the
    flange back at y = -70 mm; straight-line interpolation on the raw points."""
    y, z = np.asarray(p.y), np.asarray(p.z)
    order = np.argsort(y)
    y, z = y[order], z[order]
    tip = int(np.argmin(z))
    fy, fz = y[tip:], z[tip:]
    keep = fy <= 0
    return float(np.interp(-height, fz[keep], fy[keep])) + 70.0  # fz rises monotonically there


def test_unworn_is_s1002_and_the_flange_is_nominal(s1002):
    same = apply_wear(s1002, WearParameters())
    np.testing.assert_array_equal(same.y, s1002.y)
    np.testing.assert_allclose(same.z, s1002.z - float(s1002.height(0.0)), rtol=0, atol=1e-15)
    assert sd_by_interpolation(s1002) == pytest.approx(32.5, abs=0.01)  # S1002 nominal Sd


def test_hollowing_is_the_documented_bump(s1002):
    h, c, w = 1.3, 2.0, 28.0
    worn = apply_wear(s1002, WearParameters(hollow_depth=h, hollow_centre=c, hollow_width=w))
    u = (np.asarray(s1002.y) - c) / w
    bump = np.where(np.abs(u) < 1, (1 - u ** 2) ** 3, 0.0)
    shift = np.asarray(worn.z) - (np.asarray(s1002.z) + h * bump)
    np.testing.assert_array_equal(worn.y, s1002.y)                         # vertical only
    assert np.ptp(shift) < 1e-12                                           # the bump, plus
    assert float(worn.height(0.0)) == pytest.approx(0.0, abs=1e-12)        # z(0) = 0 again
    # ... which takes away the bump at y = 0 (to the spline's interpolation error there)
    assert shift[0] == pytest.approx(-h * (1 - (c / w) ** 2) ** 3, abs=1e-7)


@pytest.mark.parametrize("t", [0.5, 2.0, 0.99 * MAX_FLANGE_THINNING])
def test_flange_thinning_moves_the_flank_by_exactly_t(s1002, t):
    worn = apply_wear(s1002, WearParameters(flange_thinning=t))
    assert sd_by_interpolation(worn) == pytest.approx(sd_by_interpolation(s1002) - t, abs=1e-9)
    y0, y1 = np.asarray(s1002.y), np.asarray(worn.y)
    tip = float(y0[np.argmin(s1002.z)])
    tread = y0 >= FLANGE_ROOT_START
    back = y0 <= tip - FLANGE_BACK_TAPER
    flank = (y0 <= FLANGE_ROOT_START - FLANGE_ROOT_LENGTH) & (y0 >= tip)
    np.testing.assert_array_equal(y1[tread], y0[tread])                    # tread untouched
    np.testing.assert_array_equal(y1[back], y0[back])                      # flange back stays
    np.testing.assert_allclose(y1[flank], y0[flank] - t, rtol=0, atol=1e-12)
    np.testing.assert_allclose(worn.z, s1002.z - float(s1002.height(0.0)), atol=1e-12)


def test_heaviest_wear_is_still_a_graph(s1002):
    lo = {k: r[1] for k, r in WEAR_RANGES.items()}
    lo["flange_thinning"] = 0.999 * MAX_FLANGE_THINNING
    worn = apply_wear(s1002, WearParameters(**lo))
    ys, _ = worn.graph()
    assert ys.size == worn.n_points                     # no point dropped: monotone throughout
    assert np.all(np.diff(ys) > 0)


def test_hollowing_raises_the_equivalent_conicity(s1002):
    rail = get_profile_data(RAIL)
    c = [contact_geometry(apply_wear(s1002, WearParameters(hollow_depth=h)), rail)
         .equivalent_conicity([3.0]).conicity[0] for h in (0.0, 1.0, 2.0)]
    assert c[0] < c[1] < c[2]


def test_draws_are_seeded_and_a_prefix_of_a_bigger_fleet():
    a, b = draw_wear(7, 11), draw_wear(3, 11)
    assert a[:3] == b
    assert draw_wear(7, 11) == a
    assert draw_wear(7, 12) != a
    v = np.array([[getattr(w, k) for k in WEAR_RANGES] for w in draw_wear(200, 0)])
    lo = np.array([r[0] for r in WEAR_RANGES.values()])
    hi = np.array([r[1] for r in WEAR_RANGES.values()])
    assert np.all(v >= lo) and np.all(v <= hi)
    # uniform draws fill their ranges: the sample means are near the midpoints (n = 200)
    assert np.all(np.abs(v.mean(axis=0) - 0.5 * (lo + hi)) <= 0.12 * (hi - lo))


def test_simpack_round_trip_is_exact(s1002, tmp_path):
    worn = apply_wear(s1002, draw_wear(1, 3)[0])
    path = write_simpack_profile(worn, tmp_path / "w.prw", comment="it's a test")
    back = read_profile(path)
    assert back.kind == "wheel"
    np.testing.assert_array_equal(back.y, worn.y)
    np.testing.assert_array_equal(back.z, worn.z)
    with pytest.raises(FileExistsError, match="overwrite"):
        write_simpack_profile(worn, path)


def test_synthetic_fleet_files_and_manifest(tmp_path):
    paths = synthetic_fleet(4, 9, tmp_path / "fleet")
    assert [p.rsplit("/", 1)[1] for p in paths] == [f"wheel_{i:04d}.prw" for i in range(4)]
    man = json.loads((tmp_path / "fleet" / synth.MANIFEST_NAME).read_text())
    assert man["seed"] == 9 and man["count"] == 4
    wear = draw_wear(4, 9)
    for rec, w, p in zip(man["profiles"], wear, paths):
        assert {k: rec[k] for k in WEAR_RANGES} == w.to_dict()
        assert rec["flange_thickness"] == pytest.approx(sd_by_interpolation(read_profile(p)), abs=1e-9)
    again = synthetic_fleet(4, 9, tmp_path / "again")
    for p, q in zip(paths, again):
        assert open(p).read() == open(q).read()      # deterministic to the byte
    with pytest.raises(FileExistsError, match="already holds a synthetic fleet"):
        synthetic_fleet(2, 9, tmp_path / "fleet")


@pytest.mark.parametrize("kw, match", [
    ({"hollow_depth": -0.1}, "hollow_depth"),
    ({"hollow_width": 0.0}, "hollow_width"),
    ({"flange_thinning": MAX_FLANGE_THINNING}, "fold over"),
    ({"hollow_centre": float("nan")}, "hollow_centre"),
])
def test_bad_wear_is_refused(kw, match):
    with pytest.raises(ValueError, match=match):
        WearParameters(**kw)


@pytest.mark.parametrize("count, seed, match", [(0, 1, "count"), (2.5, 1, "count"),
                                                (3, -1, "seed"), (True, 1, "count")])
def test_bad_count_or_seed(count, seed, match):
    with pytest.raises(ValueError, match=match):
        draw_wear(count, seed)
