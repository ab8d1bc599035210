"""Real wheel-rail geometry: profile data, fitting, rigid contact, EN 15302 conicity.

* :mod:`.profiles` — point data I/O (SIMPACK ``.prw``/``.prr``, two-column text) in one frame;
* :mod:`.builtin` — the real profiles shipped with dfhunt, by name (``s1002``, ``uic60``, ...);
* :mod:`.frame` — detection of profiles in the wrong frame (mirrored, origin off the measuring circle);
* :mod:`.fitting` — the report's FITIT step (stable-basis least squares, degree selection) and
  a smoothing-spline alternative;
* :mod:`.delta_r` — rolling-radius-difference tables and their reader;
* :mod:`.contact` (a package) — the track set-up, the search of one wheel on its rail, the
  rigid contact geometry of the wheelset, the profiles' curvatures at the contact points;
  normal loads, Hertz's patches and Kalker's creep coefficients of both wheels;
* :mod:`.conicity` — equivalent conicity (EN 15302 integration method, harmonic linearisation);
* :mod:`.tabulated` — tabulated wheel-rail pairs as profile-protocol objects for the wheelset
  analyses;
* :mod:`.sources` — every profile source (names, ``cone:``, ``poly:``, files, tables, wheel-rail
  pairs) read into a profile and the ``r0``, ``l`` it implies: the one pair path.
"""

from .conicity import CONICITY_METHODS, EquivalentConicity, en15302_tolerance, equivalent_conicity
from .delta_r import DeltaRTable, NotADeltaRTable, read_delta_r_table
from .builtin import (
    PROFILE_DATA,
    available_profile_data,
    get_profile_data,
    load_profile,
    profile_data_path,
)
from .contact import (
    CREEP_COEFFICIENT_SOURCES,
    EN15302_SETUP,
    ContactGeometry,
    ContactPatches,
    ContactSetup,
    PairCreepCoefficients,
    contact_geometry,
    contact_patches,
    gauge_point,
    pair_creep_coefficients,
    with_pair_creep_coefficients,
)
from .frame import FrameCheck, check_frame
from .fitting import FIT_BASES, ProfileFit, SplineFit, fit_profile, fit_profile_spline
from .profiles import (
    MEASURING_DISTANCE_MM,
    ProfileData,
    profile_from_points,
    read_profile,
    read_simpack_profile,
    read_xy_profile,
)
from .tabulated import GRAVITY_MODELS, TabulatedProfile, read_tabulated_profile
from .sources import ProfileSource, SourceNames, get_profile, pair_source, profile_source

__all__ = [
    "CONICITY_METHODS", "EquivalentConicity", "en15302_tolerance",
    "equivalent_conicity", "DeltaRTable", "NotADeltaRTable", "read_delta_r_table",
    "PROFILE_DATA", "available_profile_data", "get_profile_data", "load_profile",
    "profile_data_path", "FrameCheck", "check_frame",
    "ContactPatches", "contact_patches", "PairCreepCoefficients", "pair_creep_coefficients",
    "CREEP_COEFFICIENT_SOURCES", "with_pair_creep_coefficients",
    "EN15302_SETUP", "ContactGeometry", "ContactSetup", "contact_geometry", "gauge_point",
    "FIT_BASES", "ProfileFit", "SplineFit", "fit_profile", "fit_profile_spline",
    "MEASURING_DISTANCE_MM", "ProfileData", "profile_from_points", "read_profile",
    "read_simpack_profile", "read_xy_profile",
    "GRAVITY_MODELS", "TabulatedProfile", "read_tabulated_profile",
    "ProfileSource", "SourceNames", "get_profile", "pair_source", "profile_source",
]
