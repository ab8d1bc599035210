"""Fleet scale: the stability assessment of thousands of measured wheel profiles, resumable.

:func:`assess_fleet` runs one assessment per wheel profile against one rail — in this
process, on an embedded Dask ``LocalCluster`` (one single-threaded worker process per
core) or on a user's Dask cluster (a scheduler address or a ``dask.distributed.Client``) —
and gives one row per profile (:data:`COLUMNS`).  The same input gives identical rows
whichever way it ran: every row is computed by the same pure function of the profile's
path and the settings (:func:`assess_profile`), and the rows are put in input order.

Nothing is lost: with an output file, every finished row is appended to a journal
(``RESULTS.journal``, :class:`~dfhunt.studies.journal.Journal`) the moment it arrives; an
interrupted run resumes (``resume=True``) without recomputing or duplicating those rows.
A profile that cannot be read or computed becomes a ``failed`` row with its reason and the
batch goes on.  A worker process that dies has its tasks rescheduled by the Dask scheduler
(up to ``distributed.scheduler.allowed-failures`` times, default 3; beyond, the row fails
with the reason ``KilledWorker``).  When every profile has its row, the results file is
written (Parquet with the units, settings and dfhunt version in its schema metadata, or
CSV with a ``# units:`` line and ``# dfhunt:``/``# settings:`` lines) and the journal removed.

The per-profile assessment (the describing-function part of the stability assessment)
-------------------------------------------------------------------------------------------
1. read the wheel profile (:func:`~dfhunt.geometry.read_profile`, ``kind='wheel'``);
2. rigid contact on the rail (:func:`~dfhunt.geometry.contact_geometry`, the contact set-up
   of the settings, default the EN 15302 reference set-up);
3. ``conicity_3mm``: the EN 15302 equivalent conicity at 3 mm amplitude;
4. the contact table as a profile of the wheelset model
   (:class:`~dfhunt.geometry.TabulatedProfile`, gravitational terms from the contact
   angles) in the preset's length unit, the rolling radius ``r0`` and the half distance
   between the contact points ``l`` taken from the contact set-up (mean wheel radius, half
   the measuring-circle spacing) unless ``overrides`` name them;
5. the bifurcation diagram (:func:`~dfhunt.wheelset.hunting.bifurcation_diagram`, closed
   form, the chosen conicity describing function): ``hopf_speed`` (where the cycles are born,
   the linear critical speed of the profile with its zero-amplitude gravitational
   stiffnesses) and ``hopf_kind``; ``fold_speed`` and ``fold_amplitude``, the highest fold
   of the ``V(Y)`` curve (highest speed with a cycle); ``lowest_speed``,
   ``lowest_speed_amplitude`` and ``lowest_speed_at``, the lowest speed with a limit cycle
   inside the profile's validity (above it a large enough disturbance leads to hunting or
   flange contact).

A value that does not exist for a profile (no fold, conicity undefined at 3 mm) is NaN in an
``ok`` row and ``reason`` says why.
"""

from __future__ import annotations

import glob
import json
import math
import os
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable, ClassVar, Mapping

import numpy as np

from .._validation import check_kwargs
from ..results import TabularResult

__all__ = [
    "FleetSettings", "FleetResult", "FleetProgress", "assess_fleet", "assess_profile",
    "expand_wheel_paths", "read_fleet_results", "read_rail", "COLUMNS", "STRING_COLUMNS",
    "RESULT_SUFFIXES", "PROFILE_SUFFIXES", "CONICITY_AMPLITUDE_MM", "JOURNAL_SUFFIX",
]

#: Amplitude (mm) of the reported EN 15302 equivalent conicity.
CONICITY_AMPLITUDE_MM = 3.0
#: Columns of the results, in order.
COLUMNS = ("profile", "status", "reason", "conicity_3mm", "hopf_speed", "hopf_kind",
           "fold_speed", "fold_amplitude", "lowest_speed", "lowest_speed_amplitude",
           "lowest_speed_at", "max_amplitude")
#: The columns holding text (the others are float64).
STRING_COLUMNS = ("profile", "status", "reason", "hopf_kind", "lowest_speed_at")
#: Results file formats by suffix.
RESULT_SUFFIXES = (".parquet", ".csv")
#: Suffix appended to the results path to name its journal.
JOURNAL_SUFFIX = ".journal"
#: File suffixes a directory given in ``wheels`` contributes (SIMPACK wheel profiles, text).
PROFILE_SUFFIXES = (".prw", ".prf", ".txt", ".dat", ".csv")
#: Extra needed by the distributed engine and the Parquet output.
FLEET_EXTRA = "pip install 'dfhunt[fleet]'  (dask[distributed] and pyarrow)"


# ----------------------------------------------------------------------------
# settings and rows
# ----------------------------------------------------------------------------
@dataclass(frozen=True)
class FleetSettings:
    """Everything besides the wheel profile that a row depends on.

    Attributes
    ----------
    rail : str
        The rail as given (built-in name or file path), for the record.
    params : WheelsetParameters
        The vehicle (suspension, creep, axle load); ``r0`` and ``l`` are replaced by the
        contact set-up's unless ``overrides`` name them.
    overrides : tuple of (name, value)
        Parameter overrides in the preset's units, applied last (sorted by name).
    conicity_df : str
        Effective-conicity describing function (``'report'`` or ``'sidf'``).
    amplitudes : int, tuple of float or None
        Amplitude grid of the bifurcation diagram: ``None`` the diagram's default, an ``int``
        that many points over each profile's validity interval, a tuple a fixed grid in the
        preset's length unit starting at 0.
    setup : ContactSetup
        Contact set-up (mm).
    """

    rail: str
    params: object
    overrides: tuple = ()
    conicity_df: str = "sidf"
    amplitudes: object = None
    setup: object = None

    def model(self):
        """The :class:`WheelsetParameters` a profile is assessed with (``r0``, ``l`` resolved)."""
        p = self.params
        f = 1e-3 / p.units.to_si["length"]  # mm -> preset length unit
        geometry = {"r0": 0.5 * (self.setup.radius_right + self.setup.radius_left) * f,
                    "l": 0.5 * self.setup.measuring_circle_spacing * f}
        return p.replace(**{**geometry, **dict(self.overrides)})

    def amplitude_grid(self, profile):
        """The amplitude grid (preset length unit) for a tabulated ``profile``, or None."""
        a = self.amplitudes
        if a is None:
            return None
        if isinstance(a, int):
            return np.linspace(0.0, profile.max_amplitude, a)
        return np.asarray(a, dtype=float)

    def to_dict(self) -> dict:
        """JSON-safe record of the settings (what the journal and the results file carry)."""
        m = self.model()
        return {
            "rail": self.rail, "params": self.params.to_dict(),
            "overrides": {k: v for k, v in self.overrides}, "conicity_df": self.conicity_df,
            "amplitudes": (self.amplitudes if not isinstance(self.amplitudes, tuple)
                           else list(self.amplitudes)),
            "setup": self.setup.to_dict(), "r0_used": m.r0, "l_used": m.l,
            "conicity_amplitude_mm": CONICITY_AMPLITUDE_MM,
            "method": "bifurcation_diagram (closed form) on the contact table",
        }

    def units(self) -> dict:
        """Units of the result columns."""
        L, T = self.params.units.length, self.params.units.time
        speed = f"{L}/{T}"
        return {"profile": "", "status": "", "reason": "", "conicity_3mm": "",
                "hopf_speed": speed, "hopf_kind": "", "fold_speed": speed, "fold_amplitude": L,
                "lowest_speed": speed, "lowest_speed_amplitude": L, "lowest_speed_at": "",
                "max_amplitude": L}


def _make_settings(rail_spec, params, overrides, conicity_df, amplitudes, setup) -> FleetSettings:
    from ..geometry.contact import EN15302_SETUP, ContactSetup
    from ..wheelset.parameters import WheelsetParameters, get_preset
    from ..wheelset.report_df import CONICITY_DF_VARIANTS

    if isinstance(params, str):
        params = get_preset(params)
    if not isinstance(params, WheelsetParameters):
        raise ValueError(f"`params` must be a preset name or WheelsetParameters; got {type(params).__name__}.")
    ov = dict(overrides or {})
    unknown = [k for k in ov if k not in WheelsetParameters.DIMENSIONS]
    if unknown:
        raise ValueError(f"`overrides`: unknown parameter(s) {unknown}; available: "
                         f"{', '.join(WheelsetParameters.DIMENSIONS)}.")
    params.replace(**ov)  # validates the values
    if conicity_df not in CONICITY_DF_VARIANTS:
        raise ValueError(f"`conicity_df` must be one of {CONICITY_DF_VARIANTS}; got {conicity_df!r}.")
    setup = EN15302_SETUP if setup is None else setup
    if not isinstance(setup, ContactSetup):
        raise ValueError(f"`setup` must be a ContactSetup; got {type(setup).__name__}.")
    L = params.units.length
    if amplitudes is not None:
        if isinstance(amplitudes, (int, np.integer)) and not isinstance(amplitudes, bool):
            amplitudes = int(amplitudes)
            if amplitudes < 3:
                raise ValueError(f"`amplitudes` as a count must be >= 3 points; got {amplitudes}.")
        else:
            a = np.unique(np.asarray(amplitudes, dtype=float).ravel())
            if a.size < 3 or a[0] != 0.0 or not np.all(np.isfinite(a)):
                raise ValueError(
                    f"`amplitudes` must be a point count or a finite grid ({L}) of at least 3 "
                    f"amplitudes starting at 0 (the Hopf point); got {amplitudes!r}.")
            amplitudes = tuple(float(v) for v in a)
    return FleetSettings(str(rail_spec), params, tuple(sorted((k, float(v)) for k, v in ov.items())),
                         conicity_df, amplitudes, setup)


def _empty_row(path) -> dict:
    row = {c: math.nan for c in COLUMNS}
    row.update(profile=str(path), status="ok", reason="", hopf_kind="", lowest_speed_at="")
    return row


def _failure_reason(exc: BaseException) -> str:
    msg = " ".join(str(exc).split())
    return f"{type(exc).__name__}: {msg}" if msg else type(exc).__name__


def assess_profile(path, rail, settings: FleetSettings) -> dict:
    """One row of the fleet: the assessment of the wheel profile at ``path`` (module docstring).

    Parameters
    ----------
    path : str
        The wheel profile file (recorded as given in ``profile``).
    rail : ProfileData
        The rail profile.
    settings : FleetSettings

    Returns
    -------
    dict
        The row (:data:`COLUMNS`).  Any error (unreadable file, a contact or analysis that
        fails) gives ``status='failed'`` with the error in ``reason``; it never raises.
    """
    from ..geometry import contact_geometry, read_profile
    from ..wheelset.hunting import bifurcation_diagram

    row = _empty_row(path)
    notes = []
    try:
        wheel = read_profile(path, kind="wheel")
        contact = contact_geometry(wheel, rail, setup=settings.setup)
        con = contact.equivalent_conicity([CONICITY_AMPLITUDE_MM], "en15302")
        if con.valid[0]:
            row["conicity_3mm"] = float(con.conicity[0])
        else:
            notes.append(f"conicity_3mm: {con.reason[0]}")
        params = settings.model()
        profile = contact.to_profile().to_length_unit(params.units.length)
        row["max_amplitude"] = profile.max_amplitude
        d = bifurcation_diagram(params, profile, conicity_df=settings.conicity_df,
                                amplitudes=settings.amplitude_grid(profile))
        row["hopf_speed"] = d.hopf_speed
        row["hopf_kind"] = d.hopf_kind
        if not math.isfinite(d.hopf_speed):
            notes.append(f"no Hopf point: {d.reason[0] or 'the zero-amplitude row is invalid'}")
        maxima = [f for f in d.folds if f.kind == "maximum"]
        if maxima:
            top = max(maxima, key=lambda f: f.speed)
            row["fold_speed"], row["fold_amplitude"] = top.speed, top.amplitude
        else:
            notes.append("no fold: V(Y) has no maximum inside the validity interval")
        row["lowest_speed"] = d.lowest_speed
        row["lowest_speed_amplitude"] = d.lowest_speed_amplitude
        row["lowest_speed_at"] = d.lowest_speed_at
        if not math.isfinite(d.lowest_speed):
            notes.append("no limit cycle inside the validity interval")
        row["reason"] = "; ".join(notes)
    except Exception as exc:  # noqa: BLE001 - a batch goes on: the row records the failure
        row = _empty_row(path)
        row.update(status="failed", reason=_failure_reason(exc))
    return row


# ----------------------------------------------------------------------------
# inputs
# ----------------------------------------------------------------------------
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
    """The rail as :class:`~dfhunt.geometry.ProfileData`: given, a built-in name or a file."""
    from ..geometry.profiles import ProfileData, read_profile

    if isinstance(rail, ProfileData):
        if rail.kind != "rail":
            raise ValueError(f"`rail` {rail.name!r} is a {rail.kind} profile; give a rail.")
        return rail
    spec = os.fspath(rail)
    if not os.path.isfile(spec):
        raise ValueError(f"rail {spec!r}: no such file.")
    return read_profile(spec, kind="rail")


# ----------------------------------------------------------------------------
# results
# ----------------------------------------------------------------------------
@dataclass(frozen=True)
class FleetResult(TabularResult):
    """Rows of a fleet assessment, one per wheel profile (module docstring).

    Attributes
    ----------
    profile, status, reason : ndarray of str
        Path as given; ``'ok'`` or ``'failed'``; why a value is missing or the row failed.
    conicity_3mm : ndarray
        EN 15302 equivalent conicity at 3 mm (dimensionless).
    hopf_speed, fold_speed, lowest_speed : ndarray
        Speeds (preset length/time, e.g. ft/s), see the module docstring.
    hopf_kind : ndarray of str
        ``'supercritical'``, ``'subcritical'`` or ``'none'``.
    fold_amplitude, lowest_speed_amplitude, max_amplitude : ndarray
        Amplitudes (preset length unit); ``max_amplitude`` is the validity of the contact table.
    lowest_speed_at : ndarray of str
        ``'hopf'``, ``'fold'`` or ``'validity limit'``.
    settings : dict
        :meth:`FleetSettings.to_dict` of the run.
    dfhunt_version : str
    units : Mapping[str, str]
    """

    profile: np.ndarray
    status: np.ndarray
    reason: np.ndarray
    conicity_3mm: np.ndarray
    hopf_speed: np.ndarray
    hopf_kind: np.ndarray
    fold_speed: np.ndarray
    fold_amplitude: np.ndarray
    lowest_speed: np.ndarray
    lowest_speed_amplitude: np.ndarray
    lowest_speed_at: np.ndarray
    max_amplitude: np.ndarray
    settings: dict = field(default_factory=dict)
    dfhunt_version: str = ""
    units: Mapping[str, str] = field(default_factory=dict)

    _columns: ClassVar[tuple[str, ...]] = COLUMNS

    @classmethod
    def from_rows(cls, rows, *, settings: dict, dfhunt_version: str, units: Mapping) -> "FleetResult":
        """From row dicts (:data:`COLUMNS`), in the given order."""
        rows = list(rows)
        cols = {}
        for c in COLUMNS:
            if c in STRING_COLUMNS:
                cols[c] = np.array([str(r[c]) for r in rows], dtype=object)
            else:
                cols[c] = np.array([float(r[c]) for r in rows], dtype=float)
        return cls(**cols, settings=dict(settings), dfhunt_version=dfhunt_version, units=dict(units))

    def rows(self) -> list[dict]:
        """The rows as dicts (Python floats and strings)."""
        cols = self.columns()
        return [{c: (str(cols[c][i]) if c in STRING_COLUMNS else float(cols[c][i])) for c in COLUMNS}
                for i in range(len(self))]

    def __len__(self) -> int:
        return int(self.profile.size)

    @property
    def ok(self) -> np.ndarray:
        """Boolean mask of the rows with ``status == 'ok'``."""
        return self.status == "ok"

    # -- summary ---------------------------------------------------------------
    def summary(self, worst: int = 10) -> dict:
        """Counts, the distributions of ``conicity_3mm`` and ``lowest_speed``, the worst rows.

        Returns
        -------
        dict
            ``{"profiles", "ok", "failed", "conicity_3mm": {...}, "lowest_speed": {...},
            "worst": [row, ...]}``; each distribution has ``count``, ``min``, ``p05``,
            ``median``, ``p95``, ``max`` over the finite values; ``worst`` are the ``worst``
            rows of lowest ``lowest_speed`` (ties by profile).
        """
        def dist(x):
            x = x[np.isfinite(x)]
            if x.size == 0:
                return {"count": 0}
            q = np.percentile(x, [0, 5, 50, 95, 100])
            return {"count": int(x.size), "min": float(q[0]), "p05": float(q[1]),
                    "median": float(q[2]), "p95": float(q[3]), "max": float(q[4])}

        speed = np.where(np.isfinite(self.lowest_speed), self.lowest_speed, np.inf)
        order = np.lexsort((self.profile.astype(str), speed))
        order = [i for i in order if np.isfinite(self.lowest_speed[i])][:worst]
        all_rows = self.rows()
        return {
            "profiles": len(self), "ok": int(self.ok.sum()), "failed": int((~self.ok).sum()),
            "conicity_3mm": dist(self.conicity_3mm), "lowest_speed": dist(self.lowest_speed),
            "worst": [all_rows[i] for i in order], "units": dict(self.units),
        }

    def summary_text(self, worst: int = 10) -> str:
        """:meth:`summary` as a few lines of text."""
        s = self.summary(worst)
        u = self.units.get("lowest_speed", "")
        lines = [f"{s['profiles']} profiles: {s['ok']} ok, {s['failed']} failed"]
        for name, unit, fmt in (("conicity_3mm", "", "{:.3f}"), ("lowest_speed", u, "{:.1f}")):
            d = s[name]
            label = f"{name}" + (f" [{unit}]" if unit else "")
            if d["count"] == 0:
                lines.append(f"{label}: no values")
                continue
            lines.append(f"{label}: " + "  ".join(f"{k} {fmt.format(d[k])}" for k in
                                                  ("min", "p05", "median", "p95", "max"))
                         + f"  (n = {d['count']})")
        if s["worst"]:
            lines.append(f"lowest lowest_speed ({len(s['worst'])}):")
            for r in s["worst"]:
                lines.append(f"  {r['lowest_speed']:10.2f} {u}  conicity {r['conicity_3mm']:.3f}  "
                             f"{r['profile']}")
        failed = [r for r in self.rows() if r["status"] != "ok"]
        if failed:
            lines.append(f"failed ({len(failed)}), first: {failed[0]['profile']}: {failed[0]['reason']}")
        return "\n".join(lines)

    def plot(self, axes=None, **kwargs):
        """Histograms of ``conicity_3mm`` and ``lowest_speed``; see
        :func:`dfhunt.plotting.fleet.fleet_histograms`."""
        from ..plotting.fleet import fleet_histograms

        return fleet_histograms(self, axes=axes, **kwargs)

    # -- files -------------------------------------------------------------------
    def _provenance(self) -> dict:
        return {"dfhunt_version": self.dfhunt_version, "settings": self.settings}

    def to_csv(self, path=None, *, overwrite: bool = False) -> str:
        """CSV text (written to ``path`` if given): ``# units:`` line, then ``# dfhunt:`` (the
        version) and ``# settings:`` (JSON) lines, then the header and the rows."""
        from ..results import write_text_safely

        text = super().to_csv()
        first, rest = text.split("\n", 1)
        text = (f"{first}\n# dfhunt: {self.dfhunt_version}\n"
                f"# settings: {json.dumps(self.settings, sort_keys=True)}\n{rest}")
        if path is not None:
            write_text_safely(path, text, overwrite=overwrite)
        return text

    def to_arrow(self):
        """The rows as a ``pyarrow.Table``; units per field and the provenance in the schema
        metadata (``dfhunt.units``, ``dfhunt.settings``, ``dfhunt.version``)."""
        pa = _require("pyarrow", "Parquet output")
        cols = self.columns()
        fields, arrays = [], []
        for c in COLUMNS:
            typ = pa.string() if c in STRING_COLUMNS else pa.float64()
            fields.append(pa.field(c, typ, metadata={"unit": self.units.get(c, "")}))
            arrays.append(pa.array([str(v) for v in cols[c]] if c in STRING_COLUMNS
                                   else np.asarray(cols[c], dtype=float), type=typ))
        meta = {"dfhunt.units": json.dumps(dict(self.units)),
                "dfhunt.settings": json.dumps(self.settings, sort_keys=True),
                "dfhunt.version": self.dfhunt_version}
        return pa.Table.from_arrays(arrays, schema=pa.schema(fields, metadata=meta))

    def to_parquet(self, path, *, overwrite: bool = False) -> str:
        """Write a Parquet file (see :meth:`to_arrow`); refuses to replace a file unless ``overwrite``."""
        import pyarrow.parquet as pq

        path = os.fspath(path)
        if os.path.exists(path) and not overwrite:
            raise FileExistsError(f"{path!r} exists; refusing to overwrite it. Pass overwrite=True "
                                  "(CLI: --force) or choose another path.")
        pq.write_table(self.to_arrow(), path)
        return path

    def write(self, path, *, overwrite: bool = False) -> str:
        """Write to ``path`` in the format of its suffix (:data:`RESULT_SUFFIXES`), atomically."""
        path = Path(path)
        suffix = _result_suffix(path)
        tmp = path.with_name(f".{path.name}.tmp-{os.getpid()}")
        if path.exists() and not overwrite:
            raise FileExistsError(f"{str(path)!r} exists; refusing to overwrite it. Pass "
                                  "overwrite=True (CLI: --force) or choose another path.")
        try:
            if suffix == ".parquet":
                self.to_parquet(tmp, overwrite=True)
            else:
                self.to_csv(tmp, overwrite=True)
            os.replace(tmp, path)
        finally:
            if tmp.exists():
                tmp.unlink()
        return str(path)

    def to_pandas(self):
        """The rows as a ``pandas.DataFrame`` (pandas imported lazily)."""
        import pandas as pd

        return pd.DataFrame(self.columns())


def _result_suffix(path) -> str:
    suffix = Path(path).suffix.lower()
    if suffix not in RESULT_SUFFIXES:
        raise ValueError(f"results file {str(path)!r}: the suffix must be one of "
                         f"{', '.join(RESULT_SUFFIXES)}.")
    return suffix


def read_fleet_results(path) -> FleetResult:
    """Read a results file written by :func:`assess_fleet` (Parquet or CSV)."""
    import csv

    path = Path(path)
    suffix = _result_suffix(path)
    if not path.is_file():
        raise ValueError(f"results file {str(path)!r} not found.")
    if suffix == ".parquet":
        pq = _require("pyarrow.parquet", "Parquet input")
        table = pq.read_table(path)
        meta = {k.decode(): v.decode() for k, v in (table.schema.metadata or {}).items()}
        data = table.to_pydict()
        rows = [dict(zip(data, vals)) for vals in zip(*data.values())]
        units = json.loads(meta.get("dfhunt.units", "{}"))
        settings = json.loads(meta.get("dfhunt.settings", "{}"))
        version = meta.get("dfhunt.version", "")
    else:
        units, settings, version = {}, {}, ""
        body = []
        with open(path, newline="", encoding="utf-8") as fh:
            for line in fh:
                if line.startswith("# units:"):
                    units = dict(kv.split("=", 1) for kv in line[len("# units:"):].strip().split(", "))
                elif line.startswith("# dfhunt:"):
                    version = line[len("# dfhunt:"):].strip()
                elif line.startswith("# settings:"):
                    settings = json.loads(line[len("# settings:"):])
                else:
                    body.append(line)
        rows = list(csv.DictReader(body))
    missing = [c for c in COLUMNS if rows and c not in rows[0]]
    if missing:
        raise ValueError(f"{str(path)!r} lacks the column(s) {missing}; not a dfhunt fleet file.")
    return FleetResult.from_rows(rows, settings=settings, dfhunt_version=version, units=units)


# ----------------------------------------------------------------------------
# running
# ----------------------------------------------------------------------------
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
        Rows taken from the journal of an earlier run (not recomputed).
    elapsed : float
        Seconds since this run started.
    """

    total: int
    done: int
    failed: int
    resumed: int
    elapsed: float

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


def _require(module: str, what: str):
    import importlib

    try:
        return importlib.import_module(module)
    except ImportError:
        raise ImportError(f"{what} needs {module.split('.')[0]}: {FLEET_EXTRA}") from None


def assess_fleet(wheels, rail, *, out=None, params="garg-base", overrides=None,
                 conicity_df: str = "sidf", amplitudes=None, setup=None, client=None,
                 workers: int | None = None, scheduler: str | None = None, resume: bool = False,
                 overwrite: bool = False, progress: Callable | None = None, rail_name=None,
                 **kwargs) -> FleetResult:
    """Assess every wheel profile against ``rail``: one row per profile, in parallel, resumable.

    Parameters
    ----------
    wheels : str, path-like or sequence of them
        Profile files, directories of them or glob patterns (:func:`expand_wheel_paths`).
    rail : str, path-like or ProfileData
        The rail (a profile file, or a ``ProfileData`` of kind ``'rail'``).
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
        Continue the interrupted run whose journal is next to ``out``: its rows are kept, the
        remaining profiles computed.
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
        The rows in input order (every profile of ``wheels`` once).

    Raises
    ------
    ValueError
        Bad settings, no wheels, an unreadable rail, a journal written with other settings.
    FileExistsError
        ``out`` exists (without ``overwrite``/``resume``), or a journal exists without ``resume``.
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
    settings = _make_settings(rail_name, params, overrides, conicity_df, amplitudes, setup)
    paths = expand_wheel_paths(wheels)
    header = {"dfhunt_version": __version__, "settings": settings.to_dict()}
    journal = None
    if out is not None:
        out = Path(out)
        _result_suffix(out)
        if out.suffix.lower() == ".parquet":
            _require("pyarrow", "Parquet output")
        jpath = out.with_name(out.name + JOURNAL_SUFFIX)
        if resume:
            journal = Journal.resume(jpath, header)
        else:
            if out.exists() and not overwrite:
                raise FileExistsError(f"{str(out)!r} exists; refusing to overwrite it. Pass "
                                      "overwrite=True (CLI: --force) or choose another path.")
            journal = Journal.create(jpath, header)
    elif resume:
        raise ValueError("`resume` needs `out`: the journal lives next to the results file.")
    rows = dict(journal.rows) if journal is not None else {}
    wanted = set(paths)
    resumed = sum(1 for p in rows if p in wanted)
    pending = [p for p in paths if p not in rows]
    count = {"done": resumed, "failed": sum(1 for p, r in rows.items()
                                            if p in wanted and r["status"] != "ok")}
    t0 = time.perf_counter()

    def report():
        if progress is not None:
            progress(FleetProgress(len(paths), count["done"], count["failed"], resumed,
                                   time.perf_counter() - t0))

    def on_row(row):
        if journal is not None:
            journal.append(row)
        rows[row["profile"]] = row
        count["done"] += 1
        count["failed"] += row["status"] != "ok"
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
                                   dfhunt_version=__version__, units=settings.units())
    if out is not None:
        result.write(out, overwrite=True)  # existence was checked before computing
        journal.remove()
    return result


def _usable_cores() -> int:
    """Cores this process may run on (its CPU affinity where the OS tells, else the count)."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # pragma: no cover - macOS, Windows
        return os.cpu_count() or 1


def _run_on_dask(pending, rail, settings, on_row, *, client, scheduler, workers):
    """Submit one task per profile; hand each row to ``on_row`` the moment it completes."""
    _require("dask.distributed", "the distributed engine")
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
        for p in pending:
            fut = client.submit(assess_profile, p, rail_f, settings_f, pure=False)
            futures[fut.key] = (fut, p)
        try:
            for fut in as_completed([f for f, _ in futures.values()]):
                path = futures[fut.key][1]
                try:
                    row = fut.result()
                except Exception as exc:  # noqa: BLE001 - e.g. KilledWorker: the row records it
                    row = _empty_row(path)
                    row.update(status="failed", reason=_failure_reason(exc))
                fut.release()
                on_row(row)
        except BaseException:
            client.cancel([f for f, _ in futures.values()])
            raise
    finally:
        if own_client is not None:
            own_client.close()
        if own_cluster is not None:
            own_cluster.close()
