"""Linear stability of the wheelset: eigenvalues, Routh-Hurwitz and the closed form, cross-checked.

A package by concept (scipy's ``_ivp`` style): private modules, this small public face.

* :mod:`._stability` — :func:`linear_stability` (the critical speed by each route),
  :func:`profile_linearisation` and :func:`linear_cross_check` (the routes must agree to
  :data:`LINEAR_ROUTES_RTOL` before a number is printed);
* :mod:`._hurwitz` — the spectral abscissa and the Routh-Hurwitz sign test of the quasi-linear
  wheelset, vectorized;
* :mod:`._text` — the sentence naming a linear model and its stiffnesses.

The report's closed-form hunting condition and its ``V_cr(Y1)`` scheme with describing
functions are :mod:`dfhunt.wheelset.closed_form`.
"""

from ._stability import (
    CROSS_CHECK_NAMED_MEMBERS,
    LINEAR_METHODS,
    LINEAR_MODELS,
    LINEAR_ROUTES_RTOL,
    LinearStability,
    hurwitz_frequency,
    hurwitz_margin,
    hurwitz_stable,
    linear_cross_check,
    linear_routes_spread,
    linear_stability,
    member_label,
    named_members,
    profile_linearisation,
    spectral_abscissa,
)

__all__ = ["LINEAR_METHODS", "LINEAR_MODELS", "LinearStability", "linear_stability", "profile_linearisation"]
