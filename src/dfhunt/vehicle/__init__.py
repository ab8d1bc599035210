"""Vehicles: bodies, wheelsets and suspension assembled into one linear plant.

The single wheelset of :mod:`dfhunt.wheelset` is the one-wheelset vehicle
(:func:`wheelset_vehicle`); the Cooperrider bogie with the DYTSI parameters is the preset
``cooperrider-dytsi`` (7 coordinates) and ``cooperrider-dytsi-roll-locked`` (6).  Every
wheelset carries its own creep coefficients and geometry, and its own quasi-linear profile
gains; the plant is a :class:`control.StateSpace` with named inputs per wheelset
(``delta_r_half_1``, ``F_g_2``, ...).  Linear stability of any order:
:func:`vehicle_linear_stability` (eigenvalues or Routh-Hurwitz, cross-checked by
:func:`vehicle_linear_cross_check`).  The describing-function side: :class:`VehicleHuntingModel`
(every wheelset's profile, blocks and creep saturation at its own amplitude), the harmonic-balance
diagram :func:`vehicle_bifurcation_diagram` (followed through its turning points in the leading
wheelset's amplitude) and, on a contact table, :func:`vehicle_fold_check`.
"""

from ._assembly import WHEELSET_INPUTS, Vehicle
from ._equations import VehicleEquations
from ._linear import (VEHICLE_LINEAR_METHODS, VEHICLE_ROUTES_RTOL, VEHICLE_SPEED_GRID,
                      VehicleLinearStability, spectral_abscissa, vehicle_linear_cross_check,
                      vehicle_linear_stability, vehicle_profile_linearisation)
from ._diagram import VEHICLE_DIAGRAM_METHODS, VehicleBifurcationDiagram, vehicle_bifurcation_diagram
from ._fold_check import vehicle_fold_check
from ._model import VehicleHuntingModel, as_vehicle_model
from ._orbits import (VEHICLE_BRANCH_POINTS, VEHICLE_START_FRACTION, VehicleExactSpeeds, VehicleOrbit,
                      VehicleOrbitBranch, rigid_track_vehicle, vehicle_exact_speeds, vehicle_orbit_branch,
                      vehicle_periodic_orbit)
from ._parts import Body, LateralSpring, Preload, RollSpring, WheelsetPart, YawSpring
from ._presets import (COOPERRIDER_DYTSI, COOPERRIDER_UNITS, VEHICLE_PRESETS, available_vehicles,
                       cooperrider_bogie, get_vehicle, wheelset_vehicle)
from ._time_domain import VehicleSimulation, vehicle_simulate

__all__ = [
    "Vehicle", "Body", "WheelsetPart", "LateralSpring", "YawSpring", "RollSpring", "Preload",
    "WHEELSET_INPUTS", "COOPERRIDER_DYTSI", "COOPERRIDER_UNITS", "VEHICLE_PRESETS",
    "available_vehicles", "get_vehicle", "cooperrider_bogie", "wheelset_vehicle",
    "VehicleLinearStability", "vehicle_linear_stability", "vehicle_linear_cross_check", "vehicle_profile_linearisation",
    "VEHICLE_LINEAR_METHODS", "VEHICLE_SPEED_GRID", "VEHICLE_ROUTES_RTOL", "spectral_abscissa",
    "VehicleHuntingModel", "as_vehicle_model", "VehicleBifurcationDiagram",
    "vehicle_bifurcation_diagram", "VEHICLE_DIAGRAM_METHODS", "vehicle_fold_check",
    "VehicleEquations", "VehicleSimulation", "vehicle_simulate", "VehicleOrbit", "VehicleOrbitBranch",
    "VehicleExactSpeeds", "vehicle_periodic_orbit", "vehicle_orbit_branch", "vehicle_exact_speeds",
    "rigid_track_vehicle", "VEHICLE_START_FRACTION", "VEHICLE_BRANCH_POINTS",
]
