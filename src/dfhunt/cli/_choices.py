"""The names and defaults the ``dfhunt`` parser offers, spelled out as literals.

Building the parser (``dfhunt --help``, ``dfhunt <cmd> --help``, a usage error)
must not import the compute layers: python-control and scipy alone cost about a
second.  So the choices and defaults the parser lists are written here, and
``tests/cli/test_cli_startup.py`` checks each one against the registry or object
it mirrors — a method added to a registry but not here fails that test instead of
silently missing from the command line.  Command functions (which run after
parsing) use the compute layers directly.
"""

from __future__ import annotations

__all__ = [
    "PRESETS", "VEHICLE_PRESETS", "LINEAR_METHODS", "HUNTING_METHODS", "SPEED_METHODS", "CONICITY_DF_VARIANTS",
    "CONICITY_METHODS", "LATERAL_REFERENCES", "CONTACT_SETUP_DEFAULTS", "APPENDIX_C_AMPLITUDES",
    "CREEP_COEFFICIENT_SOURCES",
]

#: Parameter presets, as ``dfhunt.wheelset.available_presets()`` lists them.
PRESETS = ("garg-base", "law-brand")
#: Vehicle presets, as ``dfhunt.vehicle.VEHICLE_PRESETS`` names them (``dfhunt linear`` takes them).
VEHICLE_PRESETS = ("cooperrider-dytsi", "cooperrider-dytsi-roll-locked")
#: Routes of ``dfhunt.wheelset.linear_stability`` (``LINEAR_METHODS``), in its order.
LINEAR_METHODS = ("eigenvalues", "routh-hurwitz", "closed-form")
#: Routes of ``hunting_limit_cycles`` (``dfhunt.wheelset.hunting.HUNTING_METHODS``), in its order.
HUNTING_METHODS = ("closed-form", "harmonic-balance", "nyquist")
#: Speed routes of ``bifurcation_diagram`` (``dfhunt.wheelset.speed_at_amplitude.SPEED_METHODS``), in its order.
SPEED_METHODS = ("closed-form", "harmonic-balance", "nyquist")
#: Effective-conicity describing functions (``dfhunt.wheelset.report_df.CONICITY_DF_VARIANTS``).
CONICITY_DF_VARIANTS = ("report", "sidf")
#: Equivalent-conicity methods (``dfhunt.geometry.CONICITY_METHODS``), sorted.
CONICITY_METHODS = ("en15302", "harmonic")
#: Lateral references of the rolling contact (``dfhunt.geometry.contact._setup.LATERAL_REFERENCES``), sorted.
LATERAL_REFERENCES = ("axle", "rail")
#: Defaults of ``dfhunt.geometry.ContactSetup()`` (the EN 15302 reference set-up), in mm.
CONTACT_SETUP_DEFAULTS = {
    "gauge": 1435.16,
    "gauge_depth": 14.0,
    "flange_back_spacing": 1360.0,
    "radius_right": 460.0,
}
#: Default amplitude grid of ``curve`` and ``report`` (preset length unit, ft): the 20 amplitudes
#: Y = 0.005 ... 0.195 ft of the report's Appendix C table (``dfhunt.wheelset.appendix_c``).
APPENDIX_C_AMPLITUDES = "0.005:0.195:0.01"
#: Where an analysis of a wheel-rail pair takes its creep coefficients from
#: (``dfhunt.geometry.CREEP_COEFFICIENT_SOURCES``), sorted.
CREEP_COEFFICIENT_SOURCES = ("pair", "preset")
