"""Hunting limit cycles of the wheelset: three routes, stability, bifurcation.

Expected values come from routes independent of the code under test: the
eigenvalues of the quasi-linear state matrix (numpy), the describing functions
evaluated directly from the profile, python-control's frequency response.
"""

import math

import numpy as np
import pytest

from dfhunt.wheelset import PolynomialProfile, Wheelset, get_preset, get_profile
from dfhunt.wheelset.hunting import HUNTING_METHODS, hunting_limit_cycles
from dfhunt.wheelset.report_df import series_stiffness

BASE = get_preset("garg-base")
CONICAL = get_profile("garg-conical-new")
LAW_BRAND = get_preset("law-brand")
A3_VALUES = (0.6336, 1.2672, 2.5344)


def quasi_linear_matrix(params, profile, Y, V, variant):
    """A(Y, V) built directly from the profile's describing functions (numpy only)."""
    alpha = profile.conicity_df(Y, variant)
    kg = series_stiffness(profile.gravitational_stiffness_df(Y, params.W, params.l), params.k_track)
    ka = profile.yaw_gravitational_stiffness_df(Y, params.W, params.l)
    return Wheelset(params).state_matrix(V, alpha, kg, ka)


def spectral_abscissa(params, profile, Y, V, variant):
    return np.max(np.linalg.eigvals(quasi_linear_matrix(params, profile, Y, V, variant)).real, axis=-1)


@pytest.mark.parametrize("variant", ["report", "sidf"])
@pytest.mark.parametrize("speed", [120.0, 150.0, 182.0, 183.5])
def test_closed_form_cycles_are_imaginary_eigenvalues(speed, variant):
    r = hunting_limit_cycles(BASE, CONICAL, speed, method="closed-form", conicity_df=variant)
    assert len(r.cycles) >= 1
    for c in r.cycles:
        ev = np.linalg.eigvals(quasi_linear_matrix(BASE, CONICAL, c.amplitude, speed, variant))
        crit = ev[np.argmin(np.abs(ev.real))]
        assert abs(crit.real) < 1e-9 * abs(crit)
        assert abs(abs(crit.imag) - c.frequency) < 1e-9 * c.frequency
        # stability: amplitude slightly above the cycle sees a stable quasi-linear system
        h = 1e-4
        above = spectral_abscissa(BASE, CONICAL, c.amplitude + h, speed, variant)
        below = spectral_abscissa(BASE, CONICAL, c.amplitude - h, speed, variant)
        assert c.stable == bool(above < 0 < below)
        assert c.stable != bool(below < 0 < above)
