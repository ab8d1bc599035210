"""Fleet scale: the stability assessment of many wheel profiles, serial or on Dask, resumable.

A package by concept (scipy's ``_ivp`` style): private modules, this small public face.

* :mod:`._run` — :func:`assess_fleet`, the run: serial, on a local Dask cluster or on a
  user's one, batches, progress, resumption;
* :mod:`._profile` — one row: the assessment of one wheel profile against the rail
  (:func:`assess_profile`, :class:`FleetSettings`);
* :mod:`._inputs` — the wheel files named by paths, directories and patterns, and the digests
  of their content that a resumption compares;
* :mod:`._results` — :class:`FleetResult`, the rows with their provenance (Parquet, CSV);
* :mod:`._journal` — the append-only journal behind ``resume=True`` and its run lock;
* :mod:`._synth` — a synthetic fleet of worn S1002 wheels (:func:`synthetic_fleet`).

Dask and pyarrow are imported only when a fleet runs on a cluster or writes Parquet.
"""

from ._journal import Journal, JournalMismatch
from ._profile import FleetSettings, assess_profile, fleet_settings
from ._results import FleetResult, read_fleet_results
from ._run import (
    JOURNAL_SUFFIX,
    LOCK_SUFFIX,
    MAX_FORCED_WORKERS,
    PROFILE_SUFFIXES,
    TASK_BATCH,
    FleetProgress,
    assess_fleet,
    expand_wheel_paths,
    input_digest,
    read_rail,
    wheel_inputs,
)
from ._synth import WearParameters, synthetic_fleet, worn_s1002

__all__ = [
    "assess_fleet", "FleetProgress", "expand_wheel_paths", "FleetSettings", "assess_profile",
    "fleet_settings", "FleetResult", "read_fleet_results", "WearParameters", "synthetic_fleet",
    "worn_s1002",
]
