"""The linear model names both K_g values: the profile's own and in series with the track (issue 23)."""

import re

from dfhunt.wheelset import PolynomialProfile, get_preset, linear_stability


def test_model_description_names_the_profiles_kg_and_the_series_value():
    p = get_preset("garg-base")
    r = linear_stability(p, profile=PolynomialProfile.cone(0.05))
    text = r.model_description
    own = 2 * p.W * 0.05 / p.l                               # K_g = 2 W alpha / l = 115.92 lbf/ft
    series = 1.0 / (1.0 / own + 1.0 / p.k_track)            # in series with k_track = 1e6 lbf/ft
    assert f"K_g = {own:.6g} lbf/ft (the profile's; {series:.6g} lbf/ft in series with k_track = 1e+06" in text
    rigid = linear_stability(p.replace(k_track=float("inf")), profile=PolynomialProfile.cone(0.05)).model_description
    assert re.search(rf"K_g = {own:.6g} lbf/ft \(rigid track\)", rigid)
