"""Fleet scale: the stability assessment of thousands of measured wheel profiles, resumable.

:func:`assess_fleet` runs one assessment per wheel profile against one rail — in this
process, on an embedded Dask ``LocalCluster`` (one single-threaded worker process per
core) or on a user's Dask cluster (a scheduler address or a ``dask.distributed.Client``) —
and gives one row per profile (:data:`~dfhunt.studies.fleet._profile.COLUMNS`).  The same
input gives identical rows whichever way it ran: every row is computed by the same pure
function of the profile's path and the settings (:func:`assess_profile`), and the rows are
put in input order.

Nothing is lost: with an output file, every finished row is appended to a journal
(``RESULTS.journal``, :class:`~dfhunt.studies.fleet._journal.Journal`) the moment it arrives; an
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

The rows come from :func:`~dfhunt.studies.fleet._profile.assess_profile`; the result and its
files are :mod:`~dfhunt.studies.fleet._results`.
"""

from __future__ import annotations

import contextlib
import math
import os
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Callable

import numpy as np

from ..._validation import check_kwargs
from ._profile import COLUMNS, STRING_COLUMNS, assess_profile, failed_row, fleet_settings
from ...results import check_output_file
from ._inputs import (PROFILE_SUFFIXES, expand_wheel_paths, file_digest, input_digest,
                           profile_digest, wheel_inputs)
from ._results import FleetResult, import_optional, result_suffix

__all__ = ["assess_fleet", "FleetProgress", "expand_wheel_paths", "wheel_inputs", "read_rail",
           "input_digest", "JOURNAL_SUFFIX", "LOCK_SUFFIX", "PROFILE_SUFFIXES", "MAX_FORCED_WORKERS"]

#: Suffix appended to the results path to name its journal.
JOURNAL_SUFFIX = ".journal"
#: Suffix appended to the results path to name the lock a run holds on it.
LOCK_SUFFIX = ".lock"
#: With ``force_workers``, at most this many worker processes per usable core.
MAX_FORCED_WORKERS = 16
#: Most profiles in one Dask task: a task carries about 50 ms of work per profile, so a batch
#: of 16 keeps the scheduler's few milliseconds per task small against it (see
#: :func:`_batches`, which makes smaller batches when there are few profiles per worker).
TASK_BATCH = 16
#: Variables of Dask's ``distributed.nanny.pre-spawn-environ`` the embedded cluster's workers
#: do not get: glibc's ``MALLOC_TRIM_THRESHOLD_`` (Dask sets 65536 to hand freed memory back
#: early), which also freezes malloc's dynamic mmap threshold, so that every numpy temporary
#: above 128 kB is a fresh mmap: a fleet row took 12-16 % more CPU under it (measured in one
#: process with and without the variable, 35.5-37.3 against 41.2-41.5 ms; a worker's memory
#: stays bounded, ``benchmarks/bench_fleet.py`` records it).
WORKER_ENVIRON_DROPPED = ("MALLOC_TRIM_THRESHOLD_",)


def read_rail(rail):
    """The rail as :class:`~dfhunt.geometry.ProfileData`: given, a file or a built-in name.

    Raises ``ValueError`` for a wheel profile, or a source that is neither an existing file
    nor a built-in rail (:func:`dfhunt.geometry.load_profile`; an existing file wins).
    """
    from ...geometry import ProfileData, load_profile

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
                 retry_failed: bool = True, overwrite: bool = False, force_workers: bool = False,
                 progress: Callable | None = None, rail_name=None, creep_coefficients: str = "pair",
                 **kwargs) -> FleetResult:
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
        one per core).  More than the usable cores is capped at them, with a warning saying
        so (more processes than cores only compete for them), unless ``force_workers``.
    scheduler : str, optional
        Address of a running Dask scheduler (``'tcp://host:port'``); the workers must see the
        profile files at the same paths.
    resume : bool, default False
        Finish the job of an earlier run with the same settings: the interrupted run whose
        journal is next to ``out`` or, without a journal, the finished run whose results file
        is ``out``.  Its ``ok`` rows are kept (not recomputed), its ``failed`` rows computed
        again (see ``retry_failed``), the profiles it has no row for computed; the results
        hold each profile once, with its latest row.
    creep_coefficients : {'pair', 'preset'}, default 'pair'
        ``'pair'``: each wheel's own Kalker creep coefficients at ``y = 0`` (``f_T = f11``,
        ``f_L = f22``, both patches' on a two-point contact; :class:`FleetSettings`), as
        ``dfhunt fleet``; ``'preset'``: the parameters' ``f_L``, ``f_T``.  The columns ``f11``,
        ``f22``, ``a``, ``b``, ``normal_load`` hold the pair's either way.
    retry_failed : bool, default True
        With ``resume``: compute the earlier run's ``failed`` rows again (after fixing a file
        or the cause).  ``False`` keeps them as they are, reasons included.
    overwrite : bool, default False
        Replace an existing results file (a regular file only: a device, a FIFO, a symbolic
        link or an input of the run — the rail, a wheel — is refused whatever ``overwrite``
        says, before anything is computed).
    force_workers : bool, default False
        Start ``workers`` processes even beyond the usable cores (at most
        :data:`MAX_FORCED_WORKERS` per core).
    progress : callable, optional
        Called with a :class:`FleetProgress` at the start and after every row.  An exception
        it raises (e.g. ``KeyboardInterrupt``) stops the run; finished rows stay journaled.
    rail_name : str, optional
        How the rail is recorded in the settings (default: the path, or the profile's name).

    Returns
    -------
    FleetResult
        The rows in input order (every profile of ``wheels`` once); its ``retried`` names the
        profiles whose earlier ``failed`` row this run computed again, its ``skipped`` the
        files of the wheel directories it did not read (own outputs, dangling links).

    Notes
    -----
    The journal's header records the settings and a digest of the rail's content, every
    journaled row the digest of its wheel file's content (:func:`input_digest`); the results
    file carries them too.  A resumption refuses, naming what changed, when the settings, the
    rail or a wheel whose row it would keep changed since the earlier run.  A run holds
    ``out + '.lock'`` (its pid and host) from start to end: a second run on the same ``out``
    is refused while the first is alive.  A run that computed nothing (refused, failed to
    start its cluster, interrupted before the first row) leaves no journal it created, and
    the results file is written only if ``out`` is still what it was when the run started.

    Raises
    ------
    ValueError
        Bad settings, no wheels, an unreadable rail, a journal or a results file to resume
        written with other settings or inputs (:class:`~dfhunt.studies.fleet._journal.JournalMismatch`),
        a results file to resume that is no fleet's, a damaged journal or results file (the
        message names the line), an ``out`` that is not a regular file or is an input.
    FileExistsError
        ``out`` exists (without ``overwrite``/``resume``), a journal exists without ``resume``,
        or ``out`` was created or changed by someone else while the run computed (the rows
        stay in the journal: resume after moving it away).
    OSError
        Another run holds the lock of ``out``.
    FileNotFoundError
        ``resume`` with neither a journal nor a results file at ``out``.
    ImportError
        Dask or pyarrow needed but not installed (the message says what to install).
    """
    check_kwargs(kwargs, "assess_fleet")
    from ... import __version__

    if client is not None and scheduler is not None:
        raise ValueError("give `client` or `scheduler`, not both.")
    if (client is not None or scheduler is not None) and workers is not None:
        raise ValueError("`workers` applies to the embedded cluster only; with `client` or "
                         "`scheduler` the cluster's own workers run the profiles.")
    workers = _checked_workers(workers, force_workers)
    rail_profile = read_rail(rail)
    if rail_name is None:
        rail_name = (os.fspath(rail) if isinstance(rail, (str, os.PathLike))
                     else rail_profile.source or rail_profile.name)
    settings = fleet_settings(rail_name, params, overrides, conicity_df, amplitudes, setup, creep_coefficients)
    if not resume and not retry_failed:
        raise ValueError("`retry_failed` applies to `resume=True` only (a new run has no failed "
                         "rows to keep); drop it or resume.")
    if out is None:
        if resume:
            raise ValueError("`resume` needs `out`: the journal lives next to the results file.")
        paths, skipped = wheel_inputs(wheels)
        return _run_fleet(paths, skipped, rail_profile, settings, None, {}, progress=progress,
                          client=client, scheduler=scheduler, workers=workers,
                          retry_failed=retry_failed)
    out = Path(out)
    result_suffix(out)
    if out.suffix.lower() == ".parquet":
        import_optional("pyarrow", "Parquet output")
    _check_out_directory(out)
    jpath, lpath = (out.with_name(out.name + sfx) for sfx in (JOURNAL_SUFFIX, LOCK_SUFFIX))
    paths, skipped = wheel_inputs(wheels, exclude=(out, jpath, lpath))
    rail_inputs = [rail] if isinstance(rail, (str, os.PathLike)) and os.path.isfile(rail) else []
    for target in (out, jpath, lpath):  # regular files or none, no input (existence: below)
        check_output_file(target, overwrite=True, inputs=[*rail_inputs, *paths])
    from ..._files import naming_path
    from ._journal import RunLock

    with naming_path(out, "the results file"):  # not the lock's private name
        lock = RunLock.acquire(lpath)
    try:
        digests = {p: file_digest(p) for p in paths}
        header = {"dfhunt_version": __version__, "settings": settings.to_dict(),
                  "rail_sha256": profile_digest(rail_profile)}
        target = _target_state(out)
        with naming_path(out, "the results file"):
            journal = _open_journal(jpath, out, header, resume, overwrite)
        try:
            _check_unchanged_inputs(journal, paths, digests)
            result = _run_fleet(paths, skipped, rail_profile, settings, journal, digests,
                                progress=progress, client=client, scheduler=scheduler,
                                workers=workers, retry_failed=retry_failed)
        except BaseException:
            if journal.created and journal.appended == 0:
                journal.remove()  # a run that computed nothing leaves nothing
            raise
        if _target_state(out) != target:
            raise FileExistsError(
                f"{str(out)!r} was created or changed by someone else while this run computed; "
                f"it was not overwritten. The rows are in the journal {str(jpath)!r}: move "
                f"{str(out)!r} away and resume (resume=True, CLI: --resume) to write them.")
        result.write(out, overwrite=target is not None)
        journal.remove()
        return result
    finally:
        lock.release()


def _target_state(path):
    """What is at ``path`` now (identity, size, modification time), or None."""
    try:
        st = os.lstat(path)
    except FileNotFoundError:
        return None
    return (st.st_dev, st.st_ino, st.st_size, st.st_mtime_ns)


def _open_journal(jpath: Path, out: Path, header: dict, resume: bool, overwrite: bool):
    """The open journal of this run (:attr:`created` says whether this run created it)."""
    from ._journal import Journal

    if resume:
        journal, created = _resume_journal(jpath, out, header)
    else:
        if out.exists() and not overwrite:
            raise FileExistsError(f"{str(out)!r} exists; refusing to overwrite it. Pass "
                                  "overwrite=True (CLI: --force), choose another path, or "
                                  "resume=True (CLI: --resume) to keep its ok rows and "
                                  "compute its failed ones again.")
        journal, created = Journal.create(jpath, header), True
    journal.created = created
    return journal


def _check_unchanged_inputs(journal, paths, digests) -> None:
    """Refuse a resumption whose kept ``ok`` rows were computed on other content of their wheel
    file (a ``failed`` row holds no numbers to mix: it is retried, or kept as the record of
    a failure with ``retry_failed=False``)."""
    changed = [p for p in paths if p in journal.rows and journal.rows[p]["status"] == "ok"
               and journal.rows[p].get("input_sha256") != digests[p]]
    if changed:
        from ._journal import JournalMismatch

        shown = ", ".join(repr(p) for p in changed[:3]) + (
            f" and {len(changed) - 3} more" if len(changed) > 3 else "")
        raise JournalMismatch(
            f"wheel file(s) {shown} changed since the earlier run computed their rows; resuming "
            "would mix rows of the old and the new content. Restore the files, or start afresh "
            "without resume (overwrite=True, CLI: --force).")


def _checked_workers(workers, force: bool):
    """``workers`` validated, capped at the usable cores (with a warning) unless ``force``."""
    import warnings

    if workers is not None and (isinstance(workers, bool) or not isinstance(workers, (int, np.integer))
                                or workers < 1):
        raise ValueError(f"`workers` must be a positive integer; got {workers!r}.")
    if workers is None or workers == 1:
        return workers
    cores = _usable_cores()
    if force:
        if workers > MAX_FORCED_WORKERS * cores:
            raise ValueError(f"`workers` {workers} is more than {MAX_FORCED_WORKERS} processes per "
                             f"usable core ({cores} here); give at most {MAX_FORCED_WORKERS * cores}.")
        return int(workers)
    if workers > cores:
        warnings.warn(f"workers {workers} capped at {cores}, the cores this process may use (more "
                      "processes only compete for them; force_workers=True, CLI --force-workers, "
                      "starts them all)", UserWarning, stacklevel=3)
        return cores
    return int(workers)


def _run_fleet(paths, skipped, rail_profile, settings, journal, digests, *, progress, client,
               scheduler, workers, retry_failed) -> FleetResult:
    """Compute the rows ``journal`` lacks (or all, without one); the result in input order."""
    from ... import __version__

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
        if path in digests:
            row = {**row, "input_sha256": digests[path]}
        if journal is not None:
            journal.append(row, supersede=path in retry)
        rows[path] = row
        count["done"] += 1
        count["failed"] += row["status"] != "ok"
        count["recovered"] += path in retry and row["status"] == "ok"
        report()

    serial = client is None and scheduler is None and workers == 1
    if pending and not serial:  # a missing engine is said before any progress line
        import_optional("dask.distributed", "the distributed engine")
    try:
        report()
        if pending:
            if serial:
                for p in pending:
                    on_row(assess_profile(p, rail_profile, settings))
            else:
                _run_on_dask(pending, rail_profile, settings, on_row, client=client,
                             scheduler=scheduler, workers=workers)
    finally:
        if journal is not None:
            journal.close()
    return FleetResult.from_rows((rows[p] for p in paths), settings=settings.to_dict(),
                                 dfhunt_version=__version__, units=settings.units(),
                                 retried=tuple(p for p in paths if p in retry),
                                 kept_failed=tuple(r["profile"] for r in kept if r["status"] != "ok"),
                                 skipped=tuple(f"{p}: {why}" for p, why in skipped),
                                 inputs={p: rows[p].get("input_sha256") or "" for p in paths},
                                 rail_sha256=(journal.header.get("rail_sha256", "")
                                              if journal is not None else ""))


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
    """``(journal, created)``: the open journal a resumption continues — the interrupted run's,
    or a new one seeded with the rows of the finished run's results file ``out`` (checked to
    be of the same settings, rail and dfhunt version)."""
    from ._journal import Journal, JournalMismatch, describe_difference

    if jpath.is_file() or not out.is_file():
        if not jpath.is_file():
            raise FileNotFoundError(
                f"no journal {str(jpath)!r} and no results file {str(out)!r} to resume: the run "
                "never started here. Run without resume (CLI: without --resume).")
        # an interrupted run (or one killed after writing the results file but before
        # removing its journal): the journal is the state of that run, the file is not read
        return Journal.resume(jpath, header, check_row=_row_problem), False
    from ._results import read_fleet_results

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
    theirs = {"dfhunt_version": previous.dfhunt_version, "settings": previous.settings,
              "rail_sha256": previous.rail_sha256 or None}
    if _canonical(theirs) != _canonical(header):
        raise JournalMismatch(
            f"results file {str(out)!r} was written with other settings or inputs "
            f"({describe_difference(theirs, header)}); resuming would mix results. Rerun with the "
            "same settings and inputs, or replace it without resume (CLI: --force).")
    rows = [{**r, "input_sha256": previous.inputs.get(r["profile"]) or None} for r in previous.rows()]
    return Journal.create(jpath, header, rows=rows), True


def _canonical(doc) -> str:
    import json

    return json.dumps(doc, sort_keys=True)


def _row_problem(row) -> str | None:
    """What is wrong with a journaled row (:data:`COLUMNS`, types), or None."""
    missing = [c for c in COLUMNS if c not in row]
    if missing:
        return f"lacks the field(s) {', '.join(missing[:3])}"
    for c in COLUMNS:
        v = row[c]
        if c in STRING_COLUMNS:
            if not isinstance(v, str):
                return f"has {c} = {v!r}, not a string"
        elif isinstance(v, bool) or not isinstance(v, (int, float)):
            return f"has {c} = {v!r}, not a number"
    if row["status"] not in ("ok", "failed"):
        return f"has status {row['status']!r} (not 'ok' or 'failed')"
    return None


def _usable_cores() -> int:
    """Cores this process may run on (its CPU affinity where the OS tells, else the count)."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # pragma: no cover - macOS, Windows
        return os.cpu_count() or 1


@contextlib.contextmanager
def _sigint_blocked_for_the_cluster():
    """Block SIGINT in this thread while the embedded cluster starts (issue 24.7).

    The threads the cluster creates meanwhile (its event loop) inherit the blocked signal, and
    so do the worker processes its nannies spawn from that loop, now or when they restart one
    (a signal mask survives fork and exec): a Ctrl-C, which the terminal sends to the whole
    process group, then reaches this process alone — one line, exit 130 — which closes the
    cluster, instead of every worker printing a traceback and the nannies logging its death.
    The disposition of SIGINT is left alone, so a Ctrl-C during the start is held pending and
    delivered here when the block ends: it is never discarded.  (An earlier attempt ignored
    SIGINT during the start instead, and a Ctrl-C then was lost.)
    """
    import signal
    import threading
    from multiprocessing import resource_tracker

    if not hasattr(signal, "pthread_sigmask") or threading.current_thread() is not threading.main_thread():
        yield
        return
    # multiprocessing starts its resource tracker at the first spawn and unblocks SIGINT in the
    # thread that spawned (the cluster's loop); started now, before the block, it is left alone
    resource_tracker.ensure_running()
    mask = signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT})
    try:
        yield
    finally:
        signal.pthread_sigmask(signal.SIG_SETMASK, mask)


def _batches(pending, workers: int) -> list[list[str]]:
    """``pending`` cut into consecutive batches of at most :data:`TASK_BATCH` profiles, and
    small enough that every one of ``workers`` gets at least four of them (load balance)."""
    size = max(1, min(TASK_BATCH, len(pending) // (4 * max(workers, 1))))
    return [pending[i:i + size] for i in range(0, len(pending), size)]


def _assess_batch(paths, rail, settings) -> list[dict]:
    """The rows of a batch of profiles (one Dask task): :func:`assess_profile` on each."""
    return [assess_profile(p, rail, settings) for p in paths]


def embedded_cluster(workers: int, silence_logs: int):
    """The embedded ``LocalCluster``: ``workers`` single-threaded worker processes, no dashboard
    (the scheduler's HTTP server on any free port), without :data:`WORKER_ENVIRON_DROPPED`."""
    import dask
    from dask.distributed import LocalCluster

    key = "distributed.nanny.pre-spawn-environ"
    environ = {k: v for k, v in (dask.config.get(key, None) or {}).items()
               if k not in WORKER_ENVIRON_DROPPED}
    with dask.config.set({key: environ}):  # read when the workers' nannies start, below
        return LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                            dashboard_address=None, silence_logs=silence_logs,
                            scheduler_kwargs={"dashboard_address": ":0"})


def _run_on_dask(pending, rail, settings, on_row, *, client, scheduler, workers):
    """Submit the profiles in batches (:func:`_batches`); hand each row to ``on_row`` the
    moment its batch completes.  A batch that fails (its worker died: ``assess_profile``
    itself never raises) is submitted again profile by profile, so that each row carries
    its own outcome."""
    import_optional("dask.distributed", "the distributed engine")
    import logging

    from dask.distributed import Client

    own_cluster = own_client = None
    try:
        if client is None:
            if scheduler is not None:
                client = own_client = Client(scheduler)
            else:
                with _sigint_blocked_for_the_cluster():  # a Ctrl-C reaches this process only
                    own_cluster = embedded_cluster(workers or _usable_cores(), logging.CRITICAL)
                    client = own_client = Client(own_cluster)
        _submit_and_collect(pending, rail, settings, on_row, client)
    except KeyboardInterrupt:
        if own_cluster is not None:  # our own scheduler, in this process: its echo is ours
            _drop_scheduler_echoes()
        raise
    finally:
        if own_client is not None:
            own_client.close()
        if own_cluster is not None:
            own_cluster.close()


def _drop_scheduler_echoes() -> None:
    """A Ctrl-C that stops the run in the middle of a call to the embedded scheduler (e.g. the
    scatter) leaves the scheduler's handler of that call failing as the cluster closes under it;
    asyncio reports such a task's error when the task is collected, as a traceback on stderr
    ("Task exception was never retrieved").  It is the interrupt's echo, not news — the run ends
    with its one line (issue 24) — so the logs of asyncio and tornado (the loops ``distributed``
    runs on) drop, from now on, the errors raised inside ``distributed``; every other record of
    theirs still gets through.
    """
    import logging

    for name in ("asyncio", "tornado.application"):  # the loops distributed runs on
        log = logging.getLogger(name)
        if not any(isinstance(f, _SchedulerEcho) for f in log.filters):
            log.addFilter(_SchedulerEcho())


class _SchedulerEcho:
    """Logging filter: false (drop) for a record whose exception was raised inside
    ``distributed`` (see :func:`_drop_scheduler_echoes`)."""

    def filter(self, record) -> bool:
        import traceback

        exc = record.exc_info[1] if record.exc_info else None
        if exc is None:
            return True
        frames = traceback.extract_tb(exc.__traceback__)
        return not any(f"{os.sep}distributed{os.sep}" in frame.filename for frame in frames)


def _submit_and_collect(pending, rail, settings, on_row, client) -> None:
    """The body of :func:`_run_on_dask` once ``client`` is connected."""
    from dask.distributed import as_completed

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
