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
