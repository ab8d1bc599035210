"""dfhunt — describing-function analysis of nonlinear feedback systems and wheelset hunting.

Layout (each layer uses only the ones above it):

* :mod:`dfhunt.engine` — generic describing-function engine: blocks, sinusoidal
  and dual-input describing functions, limit cycles, periodic orbits;
* :mod:`dfhunt.nonlinearities` — the block library, built on the engine's block contract;
* :mod:`dfhunt.wheelset` — the railway application (parameters, plant, profiles,
  the report's closed form, linear stability, hunting analysis, time domain);
* :mod:`dfhunt.geometry` — real wheel-rail geometry (profiles, contact, EN 15302);
* :mod:`dfhunt.studies` — case studies above the model: parameter studies, the
  stability assessment, the Law & Brand flange study;
* :mod:`dfhunt.plotting` — all drawing (matplotlib imported lazily);
* :mod:`dfhunt.cli` — the ``dfhunt`` command.

The top level is small and lazy: :data:`__all__` holds the entry points a user
calls first and the results they return; everything else lives in the
sub-packages' ``__all__`` (``docs/api.md`` lists every public name).  Nothing
heavy is imported by ``import dfhunt``: each name is imported from its
sub-package on first use (PEP 562), so ``dfhunt --help`` does not pay for
python-control and scipy.  The names the top level exported before it became
small (``dfhunt.get_block``, ``dfhunt.orbit_branch``, ...) stay importable from
here, but are not in :data:`__all__`; new code should import them from their
sub-package.

>>> import dfhunt
>>> "critical_speed_curve" in dfhunt.__all__ and "orbit_branch" not in dfhunt.__all__
True
>>> callable(dfhunt.orbit_branch)  # importable as before, imported on first use
True
"""

from __future__ import annotations

import importlib

__version__ = "0.1.0"

# Where each top-level name lives: the sub-package that exports it.
_WHEELSET = ("dfhunt.wheelset",)
_ENGINE = ("dfhunt.engine",)
_GEOMETRY = ("dfhunt.geometry",)
_STUDIES = ("dfhunt.studies",)
_UNITS = ("dfhunt.units",)

#: The main entry points and the results they return, by module (``__all__``).
_MAIN = {
    # parameters and profiles
    "get_preset": _WHEELSET, "WheelsetParameters": _WHEELSET,
    "get_profile": _GEOMETRY, "PolynomialProfile": _WHEELSET,
    # linear stability and the report's V_cr(Y1) scheme
    "linear_stability": _WHEELSET, "LinearStability": _WHEELSET,
    "critical_speed_curve": _WHEELSET, "CriticalSpeedCurve": _WHEELSET,
    # hunting limit cycles and the bifurcation diagram
    "hunting_limit_cycles": _WHEELSET, "HuntingLimitCycles": _WHEELSET,
    "bifurcation_diagram": _WHEELSET, "BifurcationDiagram": _WHEELSET,
    # the generic engine
    "describing_function": _ENGINE,
    "find_limit_cycles": _ENGINE, "LimitCycles": _ENGINE,
    # ground truth: exact orbits and the time domain
    "periodic_orbit": _WHEELSET, "WheelsetOrbit": _WHEELSET,
    "simulate": _WHEELSET, "Simulation": _WHEELSET,
    # real wheel-rail geometry
    "read_profile": _GEOMETRY, "ProfileData": _GEOMETRY,
    "contact_geometry": _GEOMETRY, "ContactGeometry": _GEOMETRY,
    "equivalent_conicity": _GEOMETRY, "EquivalentConicity": _GEOMETRY,
}

#: Entry points of the studies layer reachable from the top level (``dfhunt.assess(...)``,
#: issue 13), documented in :mod:`dfhunt.studies`; like the former names, not in ``__all__``.
_STUDY_ENTRY_POINTS = {
    "assess": _STUDIES, "StabilityAssessment": _STUDIES,
    "parameter_study": _STUDIES, "ParameterStudy": _STUDIES,
}

#: Names the top level exported before it became small: still importable, not in ``__all__``.
_COMPAT = {
    "SI": _UNITS, "US_CUSTOMARY": _UNITS, "UnitSystem": _UNITS,
    "Wheelset": _WHEELSET,
    "Block": _ENGINE, "available_blocks": _ENGINE, "get_block": _ENGINE,
    "dual_input_describing_function": _ENGINE,
    "LimitCycle": _ENGINE, "ParametricPlant": _ENGINE,
    "PeriodicOrbit": _ENGINE, "continue_periodic_orbits": _ENGINE,
    "shoot_periodic_orbit": _ENGINE, "shoot_with_free_parameter": _ENGINE,
    "DFAccuracyTable": _WHEELSET, "SpeedBranch": _WHEELSET, "describing_function_accuracy": _WHEELSET,
    "fold_orbit": _WHEELSET, "orbit_branch": _WHEELSET, "periodic_orbits": _WHEELSET,
    "WheelsetEquations": _WHEELSET,
    "ContactSetup": _GEOMETRY, "DeltaRTable": _GEOMETRY, "ProfileFit": _GEOMETRY,
    "TabulatedProfile": _GEOMETRY, "fit_profile": _GEOMETRY, "fit_profile_spline": _GEOMETRY,
    "read_delta_r_table": _GEOMETRY,
    "flange_contact": _WHEELSET,
    "FlangeStudy": _STUDIES, "flange_study": _STUDIES, "law_brand_profile": _STUDIES,
}

#: Sub-packages and modules reachable as attributes (``import dfhunt; dfhunt.geometry``).
_SUBMODULES = ("cli", "engine", "geometry", "nonlinearities", "plotting", "results", "studies", "units", "wheelset")

__all__ = ["__version__", *_MAIN]


def _resolve(name: str, modules: tuple) -> object:
    for module_name in modules:
        module = importlib.import_module(module_name)
        try:
            return getattr(module, name)
        except AttributeError:
            continue
    raise AttributeError(
        f"dfhunt.{name} should be defined in {' or '.join(modules)} but is not; this is a bug in "
        "dfhunt's top-level name table (dfhunt/__init__.py), please report it"
    )


def __getattr__(name: str):
    """Import a top-level name from its sub-package on first use (PEP 562)."""
    if name in _MAIN:
        value = globals()[name] = _resolve(name, _MAIN[name])  # cached: next time a plain lookup
        return value
    if name in _COMPAT or name in _STUDY_ENTRY_POINTS:
        return _resolve(name, {**_COMPAT, **_STUDY_ENTRY_POINTS}[name])  # not cached, so dir(dfhunt) stays the small top level
    if name in _SUBMODULES:
        return importlib.import_module(f"{__name__}.{name}")
    raise AttributeError(f"module 'dfhunt' has no attribute {name!r}; see dfhunt.__all__, "
                         "the sub-packages' __all__ and docs/api.md for the public names")


def __dir__() -> list:
    return sorted(set(globals()) | set(__all__) | set(_SUBMODULES))
