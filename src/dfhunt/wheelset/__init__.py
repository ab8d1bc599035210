"""The wheelset application: parameters, plant, profiles, closed form, linear stability.

Built on the generic engine (:mod:`dfhunt.engine`); knows about railways.
"""

from .closed_form import CriticalSpeedCurve, critical_speed_curve, hunting_condition
from .linear import LINEAR_METHODS, LinearStability, linear_stability
from .parameters import PRESETS, WheelsetParameters, available_presets, get_preset
from .plant import INPUT_NAMES, OUTPUT_NAMES, STATE_NAMES, Wheelset
from .profile import BUILTIN_PROFILES, PolynomialProfile, available_profiles, get_profile
from .report_df import (
    CONICITY_DF_VARIANTS,
    conicity_df,
    gravitational_stiffness_df,
    yaw_gravitational_stiffness_df,
)

__all__ = [
    "CriticalSpeedCurve", "critical_speed_curve", "hunting_condition",
    "LINEAR_METHODS", "LinearStability", "linear_stability",
    "PRESETS", "WheelsetParameters", "available_presets", "get_preset",
    "INPUT_NAMES", "OUTPUT_NAMES", "STATE_NAMES", "Wheelset",
    "BUILTIN_PROFILES", "PolynomialProfile", "available_profiles", "get_profile",
    "CONICITY_DF_VARIANTS", "conicity_df", "gravitational_stiffness_df",
    "yaw_gravitational_stiffness_df",
]
