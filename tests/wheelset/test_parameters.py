"""Parameter sets and presets against the report's text (Section 6, Appendix B, errata 7 and 12)."""

import math

import pytest

from dfhunt.wheelset.parameters import WheelsetParameters, available_presets, get_preset

FT, LBF = 0.3048, 0.45359237 * 9.80665
SLUG = LBF / FT


def test_garg_base_is_section_6():
    p = get_preset("garg-base")
    assert (p.m, p.C, p.k_y, p.k_psi, p.f_L, p.f_T, p.r0, p.l) == (90, 360, 5e4, 1e5, 4e5, 4e5, 1.5, 2.5)
    assert p.W == pytest.approx(32.2 * 90)  # errata item 7: W = 32.2 m
    assert p.k_track == 1e6  # Appendix C program: series track stiffness
    assert p.units.name == "us-customary"


def test_law_brand_is_appendix_b():
    p = get_preset("law-brand")
    assert (p.m, p.C, p.k_y, p.k_psi, p.f_L, p.f_T, p.r0, p.l) == (90, 360, 1e4, 105992, 3e6, 3e6, 1.75, 2.5)
    assert p.W == pytest.approx(32.2 * 90)
    assert math.isinf(p.k_track)


def test_to_si_uses_exact_unit_definitions():
    p = get_preset("garg-base").to_si()
    assert p.m == pytest.approx(90 * SLUG, rel=1e-12)
    assert p.C == pytest.approx(360 * SLUG * FT**2, rel=1e-12)  # lbf ft s^2 = slug ft^2
    assert p.k_y == pytest.approx(5e4 * LBF / FT, rel=1e-12)
    assert p.k_psi == pytest.approx(1e5 * LBF * FT, rel=1e-12)
    assert p.r0 == pytest.approx(1.5 * FT, rel=1e-15)
    assert p.units.name == "si"
    back = p.to_units("us-customary")
    assert back.k_psi == pytest.approx(1e5, rel=1e-12)


@pytest.mark.parametrize("name", ["m", "C", "k_y", "k_psi", "f_L", "f_T", "r0", "l", "W", "k_track"])
@pytest.mark.parametrize("bad", [-1.0, 0.0, float("nan")])
def test_invalid_values_name_the_parameter(name, bad):
    with pytest.raises(ValueError, match=f"`{name}`"):
        get_preset("garg-base").replace(**{name: bad})


@pytest.mark.parametrize("name", ["m", "C", "k_y", "r0"])
def test_infinite_values_refused_except_k_track(name):
    with pytest.raises(ValueError, match=f"`{name}`"):
        get_preset("garg-base").replace(**{name: float("inf")})
    assert math.isinf(get_preset("garg-base").replace(k_track=float("inf")).k_track)


def test_unknown_preset_and_parameter():
    with pytest.raises(ValueError, match="garg-base"):
        get_preset("nope")
    with pytest.raises(ValueError, match="unknown wheelset parameter"):
        get_preset("garg-base").replace(mass=1)
    assert available_presets() == ["garg-base", "law-brand"]


def test_units_mapping_and_dict():
    p = get_preset("garg-base")
    u = p.units_mapping()
    assert u["k_y"] == "lbf/ft" and u["k_psi"] == "lbf ft/rad" and u["C"] == "slug ft^2"
    d = get_preset("law-brand").to_dict()
    assert d["k_track"] == "inf" and d["units"]["m"] == "slug"


def test_frozen():
    p = get_preset("garg-base")
    with pytest.raises(Exception):
        p.m = 1.0
    assert isinstance(p, WheelsetParameters)
