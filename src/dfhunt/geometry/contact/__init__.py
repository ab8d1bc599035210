"""Rigid wheel-rail contact of a wheelset: the track set-up, the contact search, the contact
geometry, the profiles' curvatures and the contact patches.

A package by concept (scipy's ``_ivp`` style): private modules, this small public face.

* :mod:`._setup` — the track set-up (gauge, flange-back spacing, rail inclination, roll) and
  the gauge point of a rail; :data:`EN15302_SETUP`;
* :mod:`._search` — the contact search of one wheel on its rail;
* :mod:`._geometry` — :func:`contact_geometry`, the rigid contact of the wheelset
  (``Delta_r(y)``, contact angles, jumps);
* :mod:`._curvature` — the profiles' curvatures at the contact points;
* :mod:`._patch` — normal loads, Hertz's patches and Kalker's creep coefficients of both
  wheels (:func:`contact_patches`), a pair's at ``y = 0`` (:func:`pair_creep_coefficients`).
"""

from ._geometry import DEFAULT_Y_GRID, ContactGeometry, contact_geometry
from ._patch import (
    CREEP_COEFFICIENT_SOURCES,
    ContactPatches,
    PairCreepCoefficients,
    contact_patches,
    pair_creep_coefficients,
    with_pair_creep_coefficients,
)
from ._setup import (
    EN15302_SETUP,
    LATERAL_REFERENCES,
    ROLL_ITERATIONS,
    ROLL_STEP,
    ROLL_TOLERANCE,
    ContactSetup,
    gauge_point,
)

__all__ = [
    "ContactGeometry", "contact_geometry", "ContactSetup", "EN15302_SETUP", "gauge_point",
    "ContactPatches", "contact_patches", "PairCreepCoefficients", "pair_creep_coefficients",
    "CREEP_COEFFICIENT_SOURCES", "with_pair_creep_coefficients",
]
