"""Fleet scale: the stability assessment of thousands of measured wheel profiles, resumable.

:func:`assess_fleet` runs one assessment per wheel profile against one rail — in this
process, on an embedded Dask ``LocalCluster`` (one single-threaded worker process per
core) or on a user's Dask cluster (a scheduler address or a ``dask.distributed.Client``) —
and gives one row per profile (:data:`~dfhunt.studies.fleet_profile.COLUMNS`).  The same
input gives identical rows whichever way it ran: every row is computed by the same pure
function of the profile's path and the settings (:func:`assess_profile`), and the rows are
put in input order.

Nothing is lost: with an output file, every finished row is appended to a journal
(``RESULTS.journal``, :class:`~dfhunt.studies.journal.Journal`) the moment it arrives; an
interrupted run resumes (``resume=True``) without recomputing or duplicating those rows.
A profile that cannot be read or computed becomes a ``failed`` row with its reason and the
batch goes on.  A resumption finishes the job: it also computes the ``failed`` rows again
(unless ``retry_failed=False``), whether they are in the journal of an interrupted run or in
the results file of a finished one (which then seeds a new journal); the new row supersedes
the old one in the journal, which stays append-only.  A worker process that dies has its
tasks rescheduled by the Dask scheduler (up to ``distributed.scheduler.allowed-failures``
times, default 3; beyond, the row fails with the reason ``KilledWorker``).  When every
profile has its row, the results file is written (Parquet with the units, settings and
dfhunt version in its schema metadata, or CSV with a ``# units:`` line and
``# dfhunt:``/``# settings:`` lines) and the journal removed.

The rows come from :func:`~dfhunt.studies.fleet_profile.assess_profile`; the result and its
files are :mod:`~dfhunt.studies.fleet_results`.
"""

from __future__ import annotations

import glob
import math
import os
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Callable

import numpy as np

from .._validation import check_kwargs
from .fleet_profile import assess_profile, failed_row, fleet_settings
from .fleet_results import FleetResult, import_optional, result_suffix

__all__ = ["assess_fleet", "FleetProgress", "expand_wheel_paths", "read_rail", "JOURNAL_SUFFIX",
           "PROFILE_SUFFIXES"]

#: Suffix appended to the results path to name its journal.
JOURNAL_SUFFIX = ".journal"
#: Most profiles in one Dask task: a task carries about 50 ms of work per profile, so a batch
#: of 16 keeps the scheduler's few milliseconds per task small against it (see
#: :func:`_batches`, which makes smaller batches when there are few profiles per worker).
TASK_BATCH = 16
#: File suffixes a directory given in ``wheels`` contributes (SIMPACK wheel profiles, text).
PROFILE_SUFFIXES = (".prw", ".prf", ".txt", ".dat", ".csv")


def expand_wheel_paths(wheels) -> list[str]:
    """The profile files named by ``wheels``: files, directories and glob patterns.

    A file is taken as given; a directory contributes its files with a suffix in
    :data:`PROFILE_SUFFIXES` (not recursively), sorted by name; anything else is a glob
    pattern (sorted matches).  Repeated paths are kept once, first occurrence first.

    Raises
    ------
    ValueError
        An entry that is no file, no directory and matches nothing; an empty directory;
        nothing at all.
    """
    if isinstance(wheels, (str, os.PathLike)):
        wheels = [wheels]
    out, seen = [], set()
    for w in wheels:
        w = os.fspath(w)
        if os.path.isfile(w):
            found = [w]
        elif os.path.isdir(w):
            found = sorted(os.path.join(w, n) for n in os.listdir(w)
                           if n.lower().endswith(PROFILE_SUFFIXES) and os.path.isfile(os.path.join(w, n)))
            if not found:
                raise ValueError(f"wheel directory {w!r} holds no profile files "
                                 f"({', '.join(PROFILE_SUFFIXES)}).")
        else:
            found = sorted(p for p in glob.glob(w) if os.path.isfile(p))
            if not found:
                raise ValueError(f"wheels: {w!r} is no file or directory and matches no file as a "
                                 "glob pattern; check the path.")
        for p in found:
            if p not in seen:
                seen.add(p)
                out.append(p)
    if not out:
        raise ValueError("`wheels` is empty; give profile files, directories or glob patterns.")
    return out


def read_rail(rail):
    """The rail as :class:`~dfhunt.geometry.ProfileData`: given, a file or a built-in name.

    Raises ``ValueError`` for a wheel profile, or a source that is neither an existing file
    nor a built-in rail (:func:`dfhunt.geometry.load_profile`; an existing file wins).
    """
    from ..geometry import ProfileData, load_profile

    if isinstance(rail, ProfileData):
        if rail.kind != "rail":
            raise ValueError(f"`rail` {rail.name!r} is a {rail.kind} profile; give a rail.")
        return rail
    return load_profile(os.fspath(rail), kind="rail")


@dataclass(frozen=True)
class FleetProgress:
    """State of a running fleet, passed to the ``progress`` callback after every row.

    Attributes
    ----------
    total : int
        Profiles of the batch.
    done : int
        Rows finished, those taken from the journal included.
    failed : int
        Of them, ``failed`` rows.
    resumed : int
        Rows taken from the journal or the results file of an earlier run (not recomputed).
    elapsed : float
        Seconds since this run started.
    retried : int, default 0
        Profiles whose ``failed`` row of an earlier run this run computes again (they count
        in ``done`` and ``failed`` only once their new row is in).
    recovered : int, default 0
        Of the retried profiles finished so far, those whose new row is ``ok``.
    """

    total: int
    done: int
    failed: int
    resumed: int
    elapsed: float
    retried: int = 0
    recovered: int = 0

    @property
    def rate(self) -> float:
        """Rows computed by this run per second (NaN before the first)."""
        n = self.done - self.resumed
        return n / self.elapsed if n > 0 and self.elapsed > 0 else math.nan

    @property
    def eta(self) -> float:
        """Seconds still needed at the current rate (NaN when unknown)."""
        r = self.rate
        return (self.total - self.done) / r if r > 0 else math.nan


def assess_fleet(wheels, rail, *, out=None, params="garg-base", overrides=None,
                 conicity_df: str = "sidf", amplitudes=None, setup=None, client=None,
                 workers: int | None = None, scheduler: str | None = None, resume: bool = False,
                 retry_failed: bool = True, overwrite: bool = False, progress: Callable | None = None,
                 rail_name=None, creep_coefficients: str = "preset", **kwargs) -> FleetResult:
    """Assess every wheel profile against ``rail``: one row per profile, in parallel, resumable.

    Parameters
    ----------
    wheels : str, path-like or sequence of them
        Profile files, directories of them or glob patterns (:func:`expand_wheel_paths`).
    rail : str, path-like or ProfileData
        The rail: a profile file, a built-in name (``'uic60'``) or a ``ProfileData`` of kind
        ``'rail'``.
    out : str or path-like, optional
        Results file (``.parquet`` or ``.csv``).  With it every finished row is journaled in
        ``out + '.journal'`` and the file is written at the end; without it nothing is
        persisted and the run cannot be resumed.
    params : str or WheelsetParameters, default 'garg-base'
        Preset name or parameter set: the vehicle.
    overrides : mapping, optional
        Parameter overrides in the preset's units (``{'k_y': 2e4}``); ``r0`` and ``l`` default
        to the contact set-up's (module docstring).
    conicity_df : {'sidf', 'report'}, default 'sidf'
        Effective-conicity describing function: the true first harmonic by default (it
        predicts the exact orbits about 15 times better in amplitude, ``docs/ground_truth.md``);
        ``'report'`` reproduces the report's cycle mean.
    amplitudes : int or array_like, optional
        Amplitude grid of the bifurcation diagram (:class:`FleetSettings`).
    setup : ContactSetup, optional
        Contact set-up (default EN 15302 reference).
    client : dask.distributed.Client, optional
        Run on this client's cluster.
    workers : int, optional
        Without ``client``/``scheduler``: ``1`` runs in this process (no Dask); otherwise an
        embedded ``LocalCluster`` with that many single-threaded worker processes (default:
        one per core).
    scheduler : str, optional
        Address of a running Dask scheduler (``'tcp://host:port'``); the workers must see the
        profile files at the same paths.
    resume : bool, default False
        Finish the job of an earlier run with the same settings: the interrupted run whose
        journal is next to ``out`` or, without a journal, the finished run whose results file
        is ``out``.  Its ``ok`` rows are kept (not recomputed), its ``failed`` rows computed
        again (see ``retry_failed``), the profiles it has no row for computed; the results
        hold each profile once, with its latest row.
    creep_coefficients : {'preset', 'pair'}, default 'preset'
        ``'pair'``: each wheel's own Kalker creep coefficients at ``y = 0`` (``f_T = f11``,
        ``f_L = f22``; :class:`FleetSettings`); the columns ``f11``, ``f22``, ``a``, ``b``,
        ``normal_load`` hold them either way (``dfhunt fleet`` defaults to ``'pair'``).
    retry_failed : bool, default True
        With ``resume``: compute the earlier run's ``failed`` rows again (after fixing a file
        or the cause).  ``False`` keeps them as they are, reasons included.
    overwrite : bool, default False
        Replace an existing results file.
    progress : callable, optional
        Called with a :class:`FleetProgress` at the start and after every row.  An exception
        it raises (e.g. ``KeyboardInterrupt``) stops the run; finished rows stay journaled.
    rail_name : str, optional
        How the rail is recorded in the settings (default: the path, or the profile's name).

    Returns
    -------
    FleetResult
        The rows in input order (every profile of ``wheels`` once); its ``retried`` names the
        profiles whose earlier ``failed`` row this run computed again.

    Raises
    ------
    ValueError
        Bad settings, no wheels, an unreadable rail, a journal or a results file to resume
        written with other settings (:class:`~dfhunt.studies.journal.JournalMismatch`), a
        results file to resume that is no fleet's.
    FileExistsError
        ``out`` exists (without ``overwrite``/``resume``), or a journal exists without ``resume``.
    FileNotFoundError
        ``resume`` with neither a journal nor a results file at ``out``.
    ImportError
        Dask or pyarrow needed but not installed (the message says what to install).
    """
    check_kwargs(kwargs, "assess_fleet")
    from .. import __version__
    from .journal import Journal

    if client is not None and scheduler is not None:
        raise ValueError("give `client` or `scheduler`, not both.")
    if (client is not None or scheduler is not None) and workers is not None:
        raise ValueError("`workers` applies to the embedded cluster only; with `client` or "
                         "`scheduler` the cluster's own workers run the profiles.")
    if workers is not None and (isinstance(workers, bool) or not isinstance(workers, (int, np.integer))
                                or workers < 1):
        raise ValueError(f"`workers` must be a positive integer; got {workers!r}.")
    rail_profile = read_rail(rail)
    if rail_name is None:
        rail_name = (os.fspath(rail) if isinstance(rail, (str, os.PathLike))
                     else rail_profile.source or rail_profile.name)
    settings = fleet_settings(rail_name, params, overrides, conicity_df, amplitudes, setup, creep_coefficients)
    paths = expand_wheel_paths(wheels)
    header = {"dfhunt_version": __version__, "settings": settings.to_dict()}
    if not resume and not retry_failed:
        raise ValueError("`retry_failed` applies to `resume=True` only (a new run has no failed "
                         "rows to keep); drop it or resume.")
    journal = None
    if out is not None:
        out = Path(out)
        result_suffix(out)
        if out.suffix.lower() == ".parquet":
            import_optional("pyarrow", "Parquet output")
        _check_out_directory(out)
        jpath = out.with_name(out.name + JOURNAL_SUFFIX)
        if resume:
            journal = _resume_journal(jpath, out, header)
        else:
            if out.exists() and not overwrite:
                raise FileExistsError(f"{str(out)!r} exists; refusing to overwrite it. Pass "
                                      "overwrite=True (CLI: --force), choose another path, or "
                                      "resume=True (CLI: --resume) to keep its ok rows and "
                                      "compute its failed ones again.")
            journal = Journal.create(jpath, header)
    elif resume:
        raise ValueError("`resume` needs `out`: the journal lives next to the results file.")
    rows = dict(journal.rows) if journal is not None else {}
    retry = {p for p in paths if p in rows and rows[p]["status"] != "ok"} if retry_failed else set()
    pending = [p for p in paths if p not in rows or p in retry]
    kept = [rows[p] for p in paths if p in rows and p not in retry]
    resumed = len(kept)
    count = {"done": resumed, "failed": sum(r["status"] != "ok" for r in kept), "recovered": 0}
    t0 = time.perf_counter()

    def report():
        if progress is not None:
            progress(FleetProgress(len(paths), count["done"], count["failed"], resumed,
                                   time.perf_counter() - t0, len(retry), count["recovered"]))

    def on_row(row):
        path = row["profile"]
        if journal is not None:
            journal.append(row, supersede=path in retry)
        rows[path] = row
        count["done"] += 1
        count["failed"] += row["status"] != "ok"
        count["recovered"] += path in retry and row["status"] == "ok"
        report()

    try:
        report()
        if pending:
            if client is None and scheduler is None and workers == 1:
                for p in pending:
                    on_row(assess_profile(p, rail_profile, settings))
            else:
                _run_on_dask(pending, rail_profile, settings, on_row, client=client,
                             scheduler=scheduler, workers=workers)
    finally:
        if journal is not None:
            journal.close()
    result = FleetResult.from_rows((rows[p] for p in paths), settings=settings.to_dict(),
                                   dfhunt_version=__version__, units=settings.units(),
                                   retried=tuple(p for p in paths if p in retry),
                                   kept_failed=tuple(r["profile"] for r in kept if r["status"] != "ok"))
    if out is not None:
        result.write(out, overwrite=True)  # existence was checked before computing
        journal.remove()
    return result


def _check_out_directory(out: Path) -> None:
    """Refuse, before anything is computed, a results path whose directory cannot take it
    (the journal and the temporary files are written next to it)."""
    where = out.parent
    shown = f"{str(where)!r}" if str(where) not in ("", ".") else "the current directory"
    if not where.exists():
        raise FileNotFoundError(f"results file {str(out)!r}: its directory {shown} does not exist; "
                                "create it first (mkdir -p) or choose another output path.")
    if not where.is_dir():
        raise NotADirectoryError(f"results file {str(out)!r}: {shown} is not a directory; choose "
                                 "another output path.")
    if not os.access(where, os.W_OK | os.X_OK):
        raise PermissionError(f"results file {str(out)!r}: {shown} is not writable (the results, "
                              "their journal and temporary files go there); choose another output "
                              "path.")
    if out.is_dir():
        raise IsADirectoryError(f"results file {str(out)!r} is a directory; give a file name "
                                "ending in .parquet or .csv.")


def _resume_journal(jpath: Path, out: Path, header: dict):
    """The open journal a resumption continues: the interrupted run's, or a new one seeded
    with the rows of the finished run's results file ``out`` (checked to be of the same
    settings and dfhunt version)."""
    import json

    from .journal import Journal, JournalMismatch

    def canonical(doc):
        return json.dumps(doc, sort_keys=True)

    if jpath.is_file() or not out.is_file():
        if not jpath.is_file():
            raise FileNotFoundError(
                f"no journal {str(jpath)!r} and no results file {str(out)!r} to resume: the run "
                "never started here. Run without resume (CLI: without --resume).")
        # an interrupted run (or one killed after writing the results file but before
        # removing its journal): the journal is the state of that run, the file is not read
        return Journal.resume(jpath, header)
    from .fleet_results import read_fleet_results

    try:
        previous = read_fleet_results(out)
    except (ValueError, KeyError, OSError) as exc:
        raise ValueError(f"cannot resume from {str(out)!r}: {exc} Resume only a file written by a "
                         "fleet run; choose another output path (CLI: --out) for this one.") from None
    if not previous.dfhunt_version or not previous.settings:
        # a table with the right columns but no provenance (no '# dfhunt:' / '# settings:'
        # lines, no schema metadata) was not written by assess_fleet: never offer to replace it
        raise ValueError(f"cannot resume from {str(out)!r}: it is not a dfhunt fleet results file "
                         "(it has no provenance: the dfhunt version and settings a fleet run "
                         "records). Choose another output path (CLI: --out) for this run.")
    theirs, ours = previous.settings, header["settings"]
    diff = ["dfhunt_version"] if previous.dfhunt_version != header["dfhunt_version"] else []
    diff += sorted(f"settings.{k}" for k in set(theirs) | set(ours)
                   if canonical(theirs.get(k)) != canonical(ours.get(k)))
    if diff:
        raise JournalMismatch(
            f"results file {str(out)!r} was written with other settings ({', '.join(diff)} "
            "differ); resuming would mix results. Rerun with the same settings, or replace it "
            "without resume (CLI: --force).")
    return Journal.create(jpath, header, rows=previous.rows())


def _usable_cores() -> int:
    """Cores this process may run on (its CPU affinity where the OS tells, else the count)."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # pragma: no cover - macOS, Windows
        return os.cpu_count() or 1


def _batches(pending, workers: int) -> list[list[str]]:
    """``pending`` cut into consecutive batches of at most :data:`TASK_BATCH` profiles, and
    small enough that every one of ``workers`` gets at least four of them (load balance)."""
    size = max(1, min(TASK_BATCH, len(pending) // (4 * max(workers, 1))))
    return [pending[i:i + size] for i in range(0, len(pending), size)]


def _assess_batch(paths, rail, settings) -> list[dict]:
    """The rows of a batch of profiles (one Dask task): :func:`assess_profile` on each."""
    return [assess_profile(p, rail, settings) for p in paths]


def _run_on_dask(pending, rail, settings, on_row, *, client, scheduler, workers):
    """Submit the profiles in batches (:func:`_batches`); hand each row to ``on_row`` the
    moment its batch completes.  A batch that fails (its worker died: ``assess_profile``
    itself never raises) is submitted again profile by profile, so that each row carries
    its own outcome."""
    import_optional("dask.distributed", "the distributed engine")
    import logging

    from dask.distributed import Client, LocalCluster, as_completed

    own_cluster = own_client = None
    try:
        if client is None:
            if scheduler is not None:
                client = own_client = Client(scheduler)
            else:
                own_cluster = LocalCluster(n_workers=workers or _usable_cores(),
                                           threads_per_worker=1, processes=True,
                                           dashboard_address=None, silence_logs=logging.ERROR,
                                           # no dashboard; the scheduler's HTTP server on any free port
                                           scheduler_kwargs={"dashboard_address": ":0"})
                client = own_client = Client(own_cluster)
        rail_f, settings_f = client.scatter([rail, settings], broadcast=True, hash=False)
        futures = {}
        for batch in _batches(pending, sum(client.nthreads().values())):
            fut = client.submit(_assess_batch, batch, rail_f, settings_f, pure=False)
            futures[fut.key] = (fut, batch)
        try:
            done = as_completed([f for f, _ in futures.values()])
            for fut in done:
                batch = futures[fut.key][1]
                try:
                    rows = fut.result()
                except Exception as exc:  # noqa: BLE001 - e.g. KilledWorker: the rows record it
                    rows = [failed_row(path, exc) for path in batch] if len(batch) == 1 else []
                    for path in batch if len(batch) > 1 else ():  # one by one, so that one
                        one = client.submit(_assess_batch, [path], rail_f, settings_f, pure=False)
                        futures[one.key] = (one, [path])  # profile's failure is its own row
                        done.add(one)
                fut.release()
                for row in rows:
                    on_row(row)
        except BaseException:
            client.cancel([f for f, _ in futures.values()])
            raise
    finally:
        if own_client is not None:
            own_client.close()
        if own_cluster is not None:
            own_cluster.close()
