"""Contact mechanics of two elastic bodies: Hertz's ellipse and Kalker's linear creep coefficients.

* :mod:`.hertz` — Hertz's contact ellipse (semi-axes, maximum pressure, approach) from the
  relative curvatures, the normal load and the material, solved exactly with complete elliptic
  integrals; the classic ``m``, ``n`` coefficients;
* :mod:`.kalker` — Kalker's coefficients ``C11``, ``C22``, ``C23`` (his Table E.3, the rule of
  the CONTACT program between its nodes, his asymptotes for slender ellipses) and the creep
  coefficients ``f11``, ``f22``, ``f23`` of an ellipse;
* :mod:`.multi_hertz` — a rigid body on two contact points at once (a two-point contact): the
  load shared under one rigid approach, each point with its own Hertz patch.

Everything here is in SI units (m, N, Pa) and knows nothing about railways beyond the names;
:mod:`dfhunt.geometry.contact._patch` feeds it the curvatures and loads of a wheel-rail pair.
"""

from .hertz import (
    POISSON_RANGE,
    STEEL_POISSON,
    STEEL_YOUNGS_MODULUS,
    YOUNGS_MODULUS_RANGE,
    HertzContact,
    check_material,
    eccentricity_ratio,
    hertz_coefficients,
    hertz_contact,
)
from .kalker import (
    KALKER_ASYMPTOTE_BELOW,
    KALKER_G_NODES,
    KALKER_NU_NODES,
    creep_coefficients,
    kalker_coefficients,
    kalker_table,
)
from .multi_hertz import SHARE_ITERATIONS, hertz_compliance, share_normal_load

__all__ = [
    "HertzContact", "hertz_contact", "hertz_coefficients", "eccentricity_ratio", "check_material",
    "STEEL_YOUNGS_MODULUS", "STEEL_POISSON", "YOUNGS_MODULUS_RANGE", "POISSON_RANGE",
    "kalker_coefficients", "kalker_table", "creep_coefficients", "KALKER_NU_NODES",
    "KALKER_G_NODES", "KALKER_ASYMPTOTE_BELOW", "share_normal_load", "hertz_compliance",
    "SHARE_ITERATIONS",
]
