"""The wheelset application: the model of a suspended wheelset and its analyses.

Built on the generic engine (:mod:`dfhunt.engine`) and the block library
(:mod:`dfhunt.nonlinearities`); knows about railways.  One concept per module:

* :mod:`.parameters` — parameter sets and presets; :mod:`.plant` — the linear plant;
* :mod:`.profile` — polynomial wheel profiles; :mod:`.report_df` — the report's
  describing functions of the profile terms (and the conicity-DF registry);
* :mod:`.closed_form` — the report's hunting condition and ``V_cr(Y1)`` scheme;
  :mod:`.linear` (a package) — linear stability; :mod:`.flange` — the flange deadband spring;
  :mod:`.verdict` — the centred wheelset's stability and what the cycles found mean;
* :mod:`.vehicle` — the vehicle protocol every analysis reads; :mod:`.model` — the
  resolved hunting model (vehicle, profile, lateral blocks, creep law, conicity DF, checked once);
* :mod:`.quasilinear` — the quasi-linear wheelset ``A(Y, V)``;
  :mod:`.hunting` — limit cycles at a speed (three routes);
  :mod:`.speed_at_amplitude` — the speed of a cycle of given amplitude;
  :mod:`.diagram` — the diagram as a result and the one kernel of its folds and speeds;
  :mod:`.bifurcation` — the diagram of a model by a speed route;
  :mod:`.family_diagrams` — the closed-form diagrams of a parameter family at once;
* :mod:`.time_domain` — the nonlinear equations; :mod:`.orbits` — exact periodic
  orbits; :mod:`.speed_branch` — their continuation in speed and fold;
  :mod:`.df_accuracy` — describing functions against exact orbits;
* :mod:`.creep` (a package) — creep laws and the creep model (law, friction coefficient), their
  registry, and the wheelset with creep saturation as a vector harmonic balance.

Case studies built on these (the Law & Brand flange study, ...) live one layer up,
in :mod:`dfhunt.studies`.
"""

from .bifurcation import FAMILY_METHODS, BifurcationDiagram, Fold, bifurcation_diagram, model_diagram
from .diagram import DiagramSpeeds, diagram_features
from .model import HuntingModel, as_hunting_model
from .vehicle import VehicleModel
from .family_diagrams import BifurcationFamily, bifurcation_family, highest_speed
from .closed_form import CriticalSpeedCurve, critical_speed_curve, hunting_condition
from .creep import (
    CreepLaw,
    CreepModel,
    FunctionCreepLaw,
    available_creep_laws,
    check_creep_law,
    creep_model,
    get_creep_law,
    register_creep_law,
    unregister_creep_law,
)
from .df_accuracy import DFAccuracyTable, DFComparison, describing_function_accuracy
from .flange import flange_contact
from .hunting import HUNTING_METHODS, HuntingCycle, HuntingLimitCycles, hunting_limit_cycles
from .linear import (
    LINEAR_METHODS,
    LINEAR_MODELS,
    LinearStability,
    linear_stability,
    profile_linearisation,
)
from .speed_branch import SpeedBranch, fold_orbit, orbit_branch
from .orbits import WheelsetOrbit, WheelsetOrbits, guess_state, periodic_orbit, periodic_orbits
from .parameters import PRESETS, WheelsetParameters, available_presets, get_preset
from .plant import INPUT_NAMES, OUTPUT_NAMES, STATE_NAMES, Wheelset
from .profile import BUILTIN_PROFILES, PolynomialProfile, available_profiles, get_profile
from .quasilinear import DEFAULT_AMPLITUDE_POINTS, QuasiLinearWheelset, default_amplitude_grid
from .report_df import (
    CONICITY_DF_VARIANTS,
    CONICITY_DFS,
    DEFAULT_CONICITY_DF,
    ConicityDF,
    effective_conicity,
    get_conicity_df,
    gravitational_stiffness_df,
    polynomial_conicity_df,
    yaw_gravitational_stiffness_df,
)
from .report_df import conicity_df  # the former name of polynomial_conicity_df, not in __all__
from .speed_at_amplitude import SPEED_METHODS, CriticalSpeedAtAmplitude, critical_speed_at_amplitude
from .time_domain import Simulation, WheelsetEquations, simulate
from .verdict import (
    REGIMES,
    CentreStability,
    centre_stability,
    cycles_verdict,
    regime_ranges,
    stability_verdict,
)

__all__ = [
    "CriticalSpeedCurve", "critical_speed_curve", "hunting_condition",
    "LINEAR_METHODS", "LINEAR_MODELS", "LinearStability", "linear_stability",
    "profile_linearisation",
    "CentreStability", "centre_stability", "stability_verdict", "cycles_verdict", "regime_ranges",
    "REGIMES",
    "PRESETS", "WheelsetParameters", "available_presets", "get_preset",
    "INPUT_NAMES", "OUTPUT_NAMES", "STATE_NAMES", "Wheelset",
    "BUILTIN_PROFILES", "PolynomialProfile", "available_profiles", "get_profile",
    "CONICITY_DF_VARIANTS", "CONICITY_DFS", "DEFAULT_CONICITY_DF", "ConicityDF", "get_conicity_df",
    "effective_conicity", "polynomial_conicity_df", "gravitational_stiffness_df",
    "yaw_gravitational_stiffness_df",
    "flange_contact",
    "QuasiLinearWheelset", "DEFAULT_AMPLITUDE_POINTS", "default_amplitude_grid",
    "HUNTING_METHODS", "HuntingCycle", "HuntingLimitCycles", "hunting_limit_cycles",
    "SPEED_METHODS", "CriticalSpeedAtAmplitude", "critical_speed_at_amplitude",
    "BifurcationDiagram", "Fold", "bifurcation_diagram", "model_diagram", "DiagramSpeeds",
    "diagram_features", "HuntingModel", "as_hunting_model", "VehicleModel",
    "FAMILY_METHODS", "BifurcationFamily", "bifurcation_family", "highest_speed",
    "Simulation", "WheelsetEquations", "simulate",
    "WheelsetOrbit", "WheelsetOrbits", "guess_state", "periodic_orbit", "periodic_orbits",
    "SpeedBranch", "fold_orbit", "orbit_branch",
    "DFComparison", "DFAccuracyTable", "describing_function_accuracy",
    "CreepLaw", "FunctionCreepLaw", "CreepModel", "creep_model", "available_creep_laws", "get_creep_law",
    "check_creep_law",
    "register_creep_law", "unregister_creep_law",
]
