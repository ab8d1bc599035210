"""Built-in real profiles: every name resolves to package data, reads, and is in dfhunt's frame."""

import numpy as np
import pytest

from dfhunt.geometry.builtin import (
    PROFILE_DATA,
    available_profile_data,
    get_profile_data,
    load_profile,
    profile_data_path,
)
from dfhunt.geometry.frame import check_frame
from dfhunt.geometry.profiles import read_profile

EXPECTED = {  # name -> kind, from the data's README (independent of the registry)
    "s1002": "wheel", "uic60": "rail", "uic60-upright": "rail", "worn-high-mileage": "wheel",
    "en15302-r-uic519-a": "wheel", "en15302-r-uic519-b": "wheel", "en15302-s-uic519-a": "rail",
}


def test_the_documented_names_are_the_registry():
    assert available_profile_data() == sorted(EXPECTED)
    assert available_profile_data("wheel") == sorted(n for n, k in EXPECTED.items() if k == "wheel")
    with pytest.raises(ValueError, match="kind"):
        available_profile_data("axle")


@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_every_builtin_resolves_reads_and_is_in_the_frame(name):
    path = profile_data_path(name)
    assert path.is_file() and path.stat().st_size > 1000
    # the licence travels with the data (package data of the same directory)
    assert any(f.name.startswith("LICENSE") for f in path.parent.iterdir())
    p = get_profile_data(name)
    assert p.kind == EXPECTED[name] and p.name == name and p.n_points > 200
    assert PROFILE_DATA[name].licence.split()[0] in p.source
    chk = check_frame(p)
    assert chk.ok and chk.remarks == ()
    lo, hi = p.extent
    if p.kind == "wheel":  # the flange back near -70 mm, a flange tip near -55 mm, z(0) = 0
        assert -70.5 < lo < -69 and 55 < hi < 75
        assert -60 < chk.flange_y < -50 and abs(chk.origin_z) < 0.01
    else:  # a rail head around y = 0 with its top at the highest point
        assert lo < -30 and hi > 30 and abs(chk.top_y) < 20
    assert PROFILE_DATA[name].to_dict()["units"] == {"y": "mm", "z": "mm"}


def test_builtins_are_the_files_read_directly():
    # same points as reading the shipped file with the generic reader (the SIMPACK flags applied)
    raw = read_profile(profile_data_path("s1002"))
    np.testing.assert_array_equal(get_profile_data("s1002").y, raw.y)
    # the worn wheel's file starts at its flange back: the name gives the normalised wheel
    worn_raw = read_profile(profile_data_path("worn-high-mileage"))
    assert not check_frame(worn_raw).ok
    worn = get_profile_data("worn-high-mileage")
    ref = worn_raw.normalized_wheel()
    np.testing.assert_allclose(worn.y, ref.y, atol=1e-12)
    np.testing.assert_allclose(worn.z, ref.z, atol=1e-12)
    assert worn.extent[0] == pytest.approx(-70.0)
    assert any(n.startswith("normalized_wheel: flange back at y = 3.93414 mm") for n in worn.notes)
    rail = read_profile(profile_data_path("en15302-s-uic519-a"), kind="rail")
    np.testing.assert_array_equal(get_profile_data("en15302-s-uic519-a").z, rail.z)


def test_load_profile_names_paths_and_errors(tmp_path, monkeypatch):
    assert load_profile("uic60", kind="rail").name == "uic60"
    p = load_profile(profile_data_path("uic60"), kind="rail")  # a path works as well
    assert p.name == "MBench_UIC60_v3"
    with pytest.raises(ValueError, match="built-in rail profile; a wheel is needed.*s1002"):
        load_profile("uic60", kind="wheel")
    with pytest.raises(ValueError, match="not found.*not a built-in name.*uic60"):
        load_profile("s1003")
    with pytest.raises(ValueError, match="profile file 'x/y.prw' not found"):
        load_profile("x/y.prw")
    # an existing file wins over the built-in name, and says so
    monkeypatch.chdir(tmp_path)
    y = np.linspace(-70, 60, 131)
    (tmp_path / "s1002").write_text("\n".join(f"{a} {0.05 * a}" for a in y))
    q = load_profile("s1002", kind="wheel")
    assert q.n_points == 131 and "existing file" in q.notes[-1]
    with pytest.raises(ValueError, match="unknown built-in profile"):
        get_profile_data("s1003")


def test_docs_geometry_example_runs():
    # the Python example opening docs/geometry.md is real (built-in names, no file needed)
    import re
    from pathlib import Path

    text = (Path(__file__).resolve().parents[2] / "docs" / "geometry.md").read_text()
    block = re.search(r"```python\n(.*?)```", text, re.S).group(1)
    ns = {}
    exec(compile(block, "docs/geometry.md", "exec"), ns)
    assert ns["g"].valid.all() and ns["prof"].length_unit == "ft"
    # the pair as every command reads it: the set-up's r0 = 460 mm and l = 750 mm, in ft
    assert (ns["params"].r0, ns["params"].l) == (460.0 / 304.8, 750.0 / 304.8)
