"""Creep laws and the creep model of the wheelset (law, friction coefficient), and their registry.

A package by concept (scipy's ``_ivp`` style): private modules, this small public face.

* :mod:`._laws` — the creep laws (linear, Shen-Hedrick-Elkins, Polach, a user's function),
  their registry (:data:`CREEP_LAWS`, entry-point group ``dfhunt.creep_laws``) and the creep
  model :func:`creep_model` resolves a ``creep=`` argument into;
* :mod:`._checks` — a creep law's contract: real, finite, non-negative, Coulomb-bounded;
* :mod:`._balance` — the wheelset with creep saturation as a loop of the vector harmonic
  balance (``creep_method``, the routes of a saturating law).
"""

from ._laws import (
    CREEP_LAW_GROUP,
    CREEP_LAWS,
    DEFAULT_FRICTION_COEFFICIENT,
    FRICTION_COEFFICIENT_RANGE,
    LINEAR_CREEP,
    CreepLaw,
    CreepModel,
    FunctionCreepLaw,
    LinearCreep,
    Polach,
    ShenHedrickElkins,
    available_creep_laws,
    check_creep_law,
    creep_model,
    describe_creep,
    get_creep_law,
    linear_creep,
    polach,
    refresh_creep_laws,
    register_creep_law,
    shen_hedrick_elkins,
    unregister_creep_law,
)

# the contract a plugin's factory must return, named in its messages by its public path
CreepLaw.__module__ = __name__

__all__ = [
    "CreepLaw", "FunctionCreepLaw", "CreepModel", "creep_model", "available_creep_laws",
    "get_creep_law", "check_creep_law", "register_creep_law", "unregister_creep_law",
]
