"""dfhunt — describing-function analysis of nonlinear feedback systems and wheelset hunting.

Layout (each layer uses only the ones above it):

* :mod:`dfhunt.engine` — generic describing-function engine: blocks, sinusoidal
  and dual-input describing functions, limit cycles, periodic orbits;
* :mod:`dfhunt.nonlinearities` — the block library, built on the engine's block contract;
* :mod:`dfhunt.wheelset` — the railway application (parameters, plant, profiles,
  the report's closed form, linear stability, hunting analysis, time domain);
* :mod:`dfhunt.geometry` — real wheel-rail geometry (profiles, contact, EN 15302);
* :mod:`dfhunt.plotting` — all drawing (matplotlib imported lazily);
* :mod:`dfhunt.cli` — the ``dfhunt`` command.
"""

__version__ = "0.1.0"

from .units import SI, US_CUSTOMARY, UnitSystem
from .wheelset import (
    CriticalSpeedCurve,
    LinearStability,
    PolynomialProfile,
    Wheelset,
    WheelsetParameters,
    critical_speed_curve,
    get_preset,
    get_profile,
    linear_stability,
)

# -- engine (describing functions, blocks, registry) --------------------------
from .engine import Block, available_blocks, describing_function, dual_input_describing_function, get_block
# -- limit cycles ---------------------------------------------------------------
from .engine.limit_cycles import LimitCycle, LimitCycles, ParametricPlant, find_limit_cycles
from .wheelset import bifurcation_diagram, hunting_limit_cycles
# -- ground truth (time domain, periodic orbits) ----------------------------------
from .engine.periodic import (
    PeriodicOrbit,
    continue_periodic_orbits,
    shoot_periodic_orbit,
    shoot_with_free_parameter,
)
from .wheelset import (
    DFAccuracyTable,
    SpeedBranch,
    WheelsetOrbit,
    describing_function_accuracy,
    fold_orbit,
    orbit_branch,
    periodic_orbit,
    periodic_orbits,
)
from .wheelset.time_domain import Simulation, WheelsetEquations, simulate
# -- geometry (profiles, contact, conicity) ----------------------------------------
from .geometry import (  # noqa: E402
    ContactGeometry,
    ContactSetup,
    DeltaRTable,
    EquivalentConicity,
    ProfileData,
    ProfileFit,
    TabulatedProfile,
    contact_geometry,
    equivalent_conicity,
    fit_profile,
    fit_profile_spline,
    read_delta_r_table,
    read_profile,
)
# -- flange contact (issue 7) -------------------------------------------------------
from .wheelset.flange import flange_contact  # noqa: E402
from .studies.law_brand import FlangeStudy, flange_study, law_brand_profile  # noqa: E402

__all__ = [
    "__version__",
    # units and the wheelset core
    "SI", "US_CUSTOMARY", "UnitSystem",
    "CriticalSpeedCurve", "LinearStability", "PolynomialProfile", "Wheelset", "WheelsetParameters",
    "critical_speed_curve", "get_preset", "get_profile", "linear_stability",
    # engine
    "Block", "available_blocks", "describing_function", "dual_input_describing_function", "get_block",
    # limit cycles
    "LimitCycle", "LimitCycles", "ParametricPlant", "find_limit_cycles",
    "bifurcation_diagram", "hunting_limit_cycles",
    # ground truth
    "PeriodicOrbit", "continue_periodic_orbits", "shoot_periodic_orbit", "shoot_with_free_parameter",
    "DFAccuracyTable", "SpeedBranch", "WheelsetOrbit", "describing_function_accuracy", "fold_orbit",
    "orbit_branch", "periodic_orbit", "periodic_orbits", "Simulation", "WheelsetEquations", "simulate",
    # geometry
    "ContactGeometry", "ContactSetup", "DeltaRTable", "EquivalentConicity", "ProfileData", "ProfileFit",
    "TabulatedProfile", "contact_geometry", "equivalent_conicity", "fit_profile", "fit_profile_spline",
    "read_delta_r_table", "read_profile",
    # flange contact
    "flange_contact", "FlangeStudy", "flange_study", "law_brand_profile",
]
