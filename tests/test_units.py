"""Unit systems: conversion factors checked against the exact definitions of the units."""

import math

import pytest

from dfhunt.units import SI, US_CUSTOMARY, get_unit_system


def test_exact_definitions():
    # International foot = 0.3048 m exactly; lbf = 0.45359237 kg * 9.80665 m/s^2 exactly.
    assert US_CUSTOMARY.factor_to_si({"length": 1}) == 0.3048
    assert math.isclose(US_CUSTOMARY.factor_to_si({"force": 1}), 0.45359237 * 9.80665, rel_tol=1e-15)
    # slug = lbf s^2 / ft
    slug = 0.45359237 * 9.80665 / 0.3048
    assert math.isclose(US_CUSTOMARY.factor_to_si({"mass": 1}), slug, rel_tol=1e-13)


def test_unit_strings():
    assert US_CUSTOMARY.unit({"force": 1, "length": -1}) == "lbf/ft"
    assert US_CUSTOMARY.unit({"mass": 1, "length": 2}) == "slug ft^2"
    assert SI.unit({}) == "1"


def test_unknown_system_and_dimension():
    with pytest.raises(ValueError, match="available"):
        get_unit_system("cgs")
    with pytest.raises(ValueError, match="base dimension"):
        SI.factor_to_si({"charge": 1})


def test_length_factor_against_the_definitions():
    # 1 ft = 12 in = 0.3048 m exactly; 1 in = 25.4 mm exactly
    from dfhunt.units import LENGTH_UNITS, length_factor

    assert length_factor("ft", "m") == 0.3048
    assert length_factor("m", "mm") == 1000.0
    assert math.isclose(length_factor("ft", "in"), 12.0, rel_tol=1e-15)
    assert math.isclose(length_factor("in", "mm"), 25.4, rel_tol=1e-15)
    for a in LENGTH_UNITS:
        assert length_factor(a, a) == 1.0
        for b in LENGTH_UNITS:
            assert math.isclose(length_factor(a, b) * length_factor(b, a), 1.0, rel_tol=1e-15)
    # the unit systems use the same table
    assert US_CUSTOMARY.factor_to_si({"length": 1}) == length_factor("ft", "m")
    assert get_unit_system("mm").factor_to_si({"length": 1}) == length_factor("mm", "m")


@pytest.mark.parametrize("args", [("furlong", "m"), ("ft", "yd"), (None, "m")])
def test_length_factor_unknown_unit_names_it_and_lists_the_known_ones(args):
    from dfhunt.units import length_factor

    bad = args[0] if args[0] != "ft" else args[1]
    with pytest.raises(ValueError, match=rf"unknown length unit {bad!r}.*ft, in, m, mm"):
        length_factor(*args)
