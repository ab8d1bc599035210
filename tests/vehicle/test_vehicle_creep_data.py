"""The bogie preset's creep coefficients against dfhunt's own S1002/UIC60 pair (docs/vehicles.md).

The preset keeps DYTSI's published ``f11 = G a b C11``, ``f22 = G a b C22`` with DYTSI's
``G = E / (2 (1 - nu))``; the numbers of its one centred patch are in the data set's own text
(``a``, ``b``, ``C11``, ``C22``), so they check the preset independently of dfhunt's Hertz and
Kalker code.  dfhunt's pair differs by two documented factors: the elastic shear modulus
``E / (2 (1 + nu))`` and its two-point centred contact (two patches summed).
"""

from __future__ import annotations

import pytest

from dfhunt.geometry import pair_creep_coefficients
from dfhunt.geometry.sources import profile_source
from dfhunt.vehicle import COOPERRIDER_DYTSI as P

E, NU = 2.1e11, 0.27
G_DYTSI = E / (2 * (1 - NU))
A, B, C11, C22 = 5.95185e-3, 6.65256e-3, 4.12456527, 3.56310485   # m, m, -, - (DYTSI's table at y = 0)


def test_the_preset_is_dytsis_formula_on_its_own_patch():
    assert P["f11"] == pytest.approx(G_DYTSI * A * B * C11, rel=1e-6)
    assert P["f22"] == pytest.approx(G_DYTSI * A * B * C22, rel=1e-6)
    assert P["W"] == pytest.approx(2 * P["P0"] + 1022 * 9.81, rel=1e-12)


def test_the_pair_differs_by_the_shear_modulus_and_its_second_patch():
    pc = pair_creep_coefficients(profile_source("wheel=s1002,rail=uic60").contact, P["W"], E, NU)
    g_elastic = E / (2 * (1 + NU))
    assert G_DYTSI / g_elastic == pytest.approx((1 + NU) / (1 - NU), rel=1e-15)
    assert pc.second_normal_load > 0.2 * pc.normal_load      # the centred contact is two-point
    abc = pc.f11 / g_elastic                                  # a b C11 summed over both patches
    assert 1.1 < abc / (A * B * C11) < 1.3
    assert pc.f11 == pytest.approx(16.19e6, rel=2e-3)         # the figure of docs/vehicles.md
