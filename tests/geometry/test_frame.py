"""Profiles in the wrong frame are detected, refused with the way out, or normalised with a note."""

import math

import numpy as np
import pytest

from dfhunt.geometry.builtin import get_profile_data, profile_data_path
from dfhunt.geometry.contact import contact_geometry
from dfhunt.geometry.frame import check_frame, require_frame
from dfhunt.geometry.profiles import ProfileData, read_profile


@pytest.fixture(scope="module")
def s1002():
    return get_profile_data("s1002")


def test_measured_file_with_origin_at_the_flange_back(s1002):
    # the worn wheel's SIMPACK file spans y = 3.93 .. 143.4 mm, flange near y = 20.6 mm
    raw = read_profile(profile_data_path("worn-high-mileage"))
    chk = check_frame(raw)
    assert not chk.ok and "y = 0 lies outside the data [3.934, 143.4] mm" in chk.problems[0]
    assert "measuring circle is near y = 73.93 mm" in chk.problems[0]
    assert chk.flange_y == pytest.approx(20.622199) and math.isnan(chk.origin_z)
    # taken as it is, the wheel would roll on its flange tip: radii about 35 mm too large
    assert raw.z.min() == pytest.approx(-35.36, abs=0.005)
    with pytest.raises(ValueError, match=r"normalized_wheel\(\) \(CLI: --normalize-wheel\)"):
        require_frame(raw)
    assert check_frame(raw.normalized_wheel()).ok


@pytest.mark.parametrize("change, problem", [
    (lambda p: p.mirrored(), "mirrored"),                            # flange at positive y
    (lambda p: p.shifted(40.0, 0.0), "flange tip is at y = -14.89"),  # origin 40 mm off
    (lambda p: p.shifted(-80.0, 0.0), "y = 0 lies outside"),          # origin beyond the tread
])
def test_frame_mistakes_on_a_good_wheel(s1002, change, problem):
    chk = check_frame(change(s1002))
    assert not chk.ok and problem in chk.problems[0]


def test_remarks_do_not_refuse(s1002):
    chk = check_frame(s1002.shifted(0.0, 1.5))
    assert chk.ok and "z(0) = 1.5 mm" in chk.remarks[0]
    short = ProfileData(s1002.y[s1002.y > -65], s1002.z[s1002.y > -65], "wheel", "short")
    assert check_frame(short).ok and "inboard end" in check_frame(short).remarks[0]
    # profiles without a flange (a cone) only need the origin inside the data
    y = np.linspace(-70, 60, 131)
    assert check_frame(ProfileData(y, 0.05 * y, "wheel")).ok
    assert not check_frame(ProfileData(y + 80, 0.05 * y, "wheel")).ok


def test_rails():
    rail = get_profile_data("uic60")
    assert check_frame(rail).ok
    down = ProfileData(rail.y, -rail.z, "rail", "upside down")
    chk = check_frame(down)
    assert not chk.ok and "z seems to point downwards" in chk.problems[0]


def test_contact_refuses_wrong_frames_and_records_normalisation(s1002):
    rail = get_profile_data("uic60")
    with pytest.raises(ValueError, match="mirrored.*normalized_wheel"):
        contact_geometry(s1002.mirrored(), rail, [0.0])
    with pytest.raises(ValueError, match="y = 0 lies outside"):
        contact_geometry(read_profile(profile_data_path("worn-high-mileage")), rail, [0.0])
    worn = read_profile(profile_data_path("worn-high-mileage")).normalized_wheel()
    g = contact_geometry(worn, rail, [-1.0, 0.0, 1.0])
    assert len(g.notes) == 1 and "normalized_wheel: flange back at y = 3.93414 mm" in g.notes[0]
    assert g.to_dict()["notes"] == list(g.notes)
    assert g.equivalent_conicity([0.5]).notes == g.notes  # carried into the conicity
    # normalised, the centred wheel rolls within 2 mm of the radius setting (460 mm); on the raw
    # file's frame it would have rolled on its flange, 35 mm larger
    assert abs(g.r_right[1] - 460.0) < 2.0
    assert contact_geometry(s1002, rail, [0.0]).notes == ()
    h = contact_geometry(s1002.shifted(0.0, 1.5), rail, [0.0])
    assert "z(0) = 1.5 mm" in h.notes[0]
