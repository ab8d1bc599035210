"""Flange contact spring with clearance, with a series track stiffness."""

import math

import numpy as np
import pytest

from dfhunt.nonlinearities import dead_zone, deadband_spring


def test_force_map_with_series_track_stiffness():
    k, ks, c = 3e6, 1e6, 0.02
    fl = deadband_spring(c, k, series_stiffness=ks, units={"input": "ft", "output": "lbf"})
    k_eff = 1.0 / (1.0 / k + 1.0 / ks)   # springs in series add compliances
    assert math.isclose(fl.effective_stiffness, k_eff, rel_tol=1e-15)
    y = np.array([-0.05, -0.02, 0.0, 0.01, 0.03])
    np.testing.assert_allclose(fl(y), [-k_eff * 0.03, 0.0, 0.0, 0.0, k_eff * 0.01], rtol=1e-14)
    assert fl.units == {"input": "ft", "output": "lbf"}


def test_rigid_track_and_df_is_the_dead_zone_df():
    fl = deadband_spring(0.02, 5e5)
    assert fl.effective_stiffness == 5e5
    A = np.linspace(0.0, 0.2, 41)
    np.testing.assert_allclose(fl.describing_function(A), dead_zone(0.02, 5e5).describing_function(A), rtol=0)
    # at A = 2 c: k (1 - (2/pi)(pi/6 + sqrt(3)/4))
    N = complex(fl.describing_function(0.04))
    assert abs(N - 5e5 * (1 - (2 / np.pi) * (np.pi / 6 + np.sqrt(3) / 4))) < 1e-9


def test_bad_parameters():
    with pytest.raises(ValueError, match="clearance"):
        deadband_spring(0.0, 1e6)
    with pytest.raises(ValueError, match="series_stiffness"):
        deadband_spring(0.02, 1e6, series_stiffness=-1.0)
