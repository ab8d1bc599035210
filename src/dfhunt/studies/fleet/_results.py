"""The rows of a fleet as a result: summary, histograms, Parquet and CSV with their provenance."""

from __future__ import annotations

import math
import json
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import ClassVar, Mapping

import numpy as np

from ...results import SpeedFields, TabularResult
from ._profile import COLUMNS, PATCH_FIELDS, STRING_COLUMNS

__all__ = ["FleetResult", "read_fleet_results", "import_optional", "result_suffix",
           "RESULT_SUFFIXES", "FLEET_EXTRA"]

#: Results file formats by suffix.
RESULT_SUFFIXES = (".parquet", ".csv")
#: Extra needed by the distributed engine and the Parquet output.
FLEET_EXTRA = "pip install 'dfhunt[fleet]'  (dask[distributed] and pyarrow)"


def import_optional(module: str, what: str):
    """Import ``module`` of the ``fleet`` extra; ``ImportError`` saying what to install."""
    import importlib

    try:
        return importlib.import_module(module)
    except ImportError:
        raise ImportError(f"{what} needs {module.split('.')[0]}: {FLEET_EXTRA}") from None


@dataclass(frozen=True, repr=False)
class FleetResult(SpeedFields, TabularResult):
    """Rows of a fleet assessment, one per wheel profile (:mod:`~dfhunt.studies.fleet._profile`).

    Attributes
    ----------
    profile, status, reason : ndarray of str
        Path as given; ``'ok'`` or ``'failed'``; why a value is missing or the row failed.
    conicity_3mm : ndarray
        EN 15302 equivalent conicity at 3 mm (dimensionless).
    hopf_speed, fold_speed, lowest_speed : ndarray
        Speeds (preset length/time, e.g. ft/s), see :mod:`~dfhunt.studies.fleet._profile`.
    hopf_kind : ndarray of str
        ``'supercritical'``, ``'subcritical'`` or ``'none'``.
    fold_amplitude, lowest_speed_amplitude, max_amplitude : ndarray
        Amplitudes (preset length unit); ``max_amplitude`` is the validity of the contact table.
    fold_at, lowest_speed_at : ndarray of str
        Where the highest and the lowest speed with a cycle are: ``'hopf'``, ``'fold'`` or
        ``'validity limit'`` (``'none'`` without any cycle).
    f11, f22 : ndarray
        Kalker's longitudinal and lateral creep coefficients of the wheel at ``y = 0`` (N, per
        wheel; :func:`dfhunt.geometry.pair_creep_coefficients`); NaN without a Hertz patch there.
    a, b : ndarray
        Its contact ellipse's semi-axes (mm), ``a`` along the rolling direction.
    normal_load : ndarray
        Its normal load per wheel (N).  (Files written before these columns read back NaN.)
    settings : dict
        :meth:`FleetSettings.to_dict` of the run.
    dfhunt_version : str
    units : Mapping[str, str]
    retried : tuple of str
        Profiles whose ``failed`` row of an earlier run this run computed again
        (``assess_fleet(..., resume=True)``); their rows above are the new ones.  A fact about
        the run, not the rows: results files do not carry it (read back, it is empty).
    kept_failed : tuple of str
        Profiles whose ``failed`` row of an earlier run this run kept as it was, without
        computing it again (``resume=True, retry_failed=False``; CLI ``--resume --keep-failed``).
        Like :attr:`retried`, a fact about the run that results files do not carry.
    skipped : tuple of str
        Files of the wheel directories or patterns the run did not read, each ``'path:
        reason'`` (its own results file and journal, dangling links); a fact about the run.
    inputs : Mapping[str, str]
        Digest of each wheel file's content (:func:`~dfhunt.studies.fleet.input_digest`) the
        row of that profile was computed on; results files carry it (``# inputs:`` line,
        ``dfhunt.inputs`` metadata) so that a resumption can tell a changed file.
    rail_sha256 : str
        Digest of the rail profile the rows were computed on.
    """

    profile: np.ndarray
    status: np.ndarray
    reason: np.ndarray
    conicity_3mm: np.ndarray
    max_amplitude: np.ndarray
    f11: np.ndarray
    f22: np.ndarray
    a: np.ndarray
    b: np.ndarray
    normal_load: np.ndarray
    settings: dict = field(default_factory=dict, repr=False)
    dfhunt_version: str = ""
    units: Mapping[str, str] = field(default_factory=dict)
    retried: tuple = field(default=(), repr=False)
    kept_failed: tuple = field(default=(), repr=False)
    skipped: tuple = field(default=(), repr=False)
    inputs: Mapping[str, str] = field(default_factory=dict, repr=False)
    rail_sha256: str = field(default="", repr=False)

    _columns: ClassVar[tuple[str, ...]] = COLUMNS

    @property
    def speeds(self):
        """The rows' speeds as one :class:`~dfhunt.wheelset.diagram.DiagramSpeeds` (one entry per
        profile; the frequencies and balance ends are not recorded in a fleet row: NaN)."""
        from ...wheelset.diagram import DiagramSpeeds

        none = np.full(self.hopf_speed.shape, np.nan)
        text = lambda a: np.asarray(a).astype(str)  # noqa: E731
        return DiagramSpeeds(
            hopf_speed=self.hopf_speed, hopf_frequency=none, hopf_kind=text(self.hopf_kind),
            fold_speed=self.fold_speed, fold_amplitude=self.fold_amplitude, fold_frequency=none,
            fold_at=text(self.fold_at), lowest_speed=self.lowest_speed,
            lowest_speed_amplitude=self.lowest_speed_amplitude, lowest_speed_at=text(self.lowest_speed_at),
            balance_end_amplitude=none, balance_end_speed=none)

    @classmethod
    def from_rows(cls, rows, *, settings: dict, dfhunt_version: str, units: Mapping,
                  retried=(), kept_failed=(), skipped=(), inputs=None,
                  rail_sha256: str = "") -> "FleetResult":
        """From row dicts (:data:`COLUMNS`), in the given order."""
        rows = list(rows)
        cols = {}
        for c in COLUMNS:
            if c in STRING_COLUMNS:
                cols[c] = np.array([str(r[c]) for r in rows], dtype=object)
            else:  # rows of an earlier version lack the contact-patch columns: NaN
                cols[c] = np.array([float(r.get(c, math.nan) if c in PATCH_FIELDS else r[c])
                                    for r in rows], dtype=float)
        return cls(**cols, settings=dict(settings), dfhunt_version=dfhunt_version, units=dict(units),
                   retried=tuple(str(p) for p in retried),
                   kept_failed=tuple(str(p) for p in kept_failed),
                   skipped=tuple(str(p) for p in skipped),
                   inputs={str(k): str(v) for k, v in (inputs or {}).items() if v},
                   rail_sha256=str(rail_sha256 or ""))

    def rows(self) -> list[dict]:
        """The rows as dicts (Python floats and strings)."""
        cols = self.columns()
        return [{c: (str(cols[c][i]) if c in STRING_COLUMNS else float(cols[c][i])) for c in COLUMNS}
                for i in range(len(self))]

    def __len__(self) -> int:
        return int(self.profile.size)

    @property
    def setting(self) -> str:
        """The vehicle, the rail and the conicity describing function, in one line."""
        s = self.settings
        if not s:
            return ""
        return (f"{s.get('params', {}).get('name', '') or 'custom wheelset'} on {s.get('rail', '')}, "
                f"{s.get('conicity_df', '')} DF")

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
            ``{"profiles", "ok", "failed", "retried", "recovered", "kept_failed",
            "conicity_3mm": {...}, "lowest_speed": {...}, "worst": [row, ...]}``; ``retried``
            counts the earlier failed rows this run computed again (:attr:`retried`),
            ``recovered`` those of them now ``ok``, ``kept_failed`` the earlier failed rows it
            kept without computing them (:attr:`kept_failed`); each distribution has ``count``, ``min``, ``p05``, ``median``, ``p95``,
            ``max`` over the finite values; ``worst`` are the ``worst`` rows of lowest
            ``lowest_speed`` (ties by profile).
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
        retried = set(self.retried)
        return {
            "profiles": len(self), "ok": int(self.ok.sum()), "failed": int((~self.ok).sum()),
            "retried": len(retried),
            "recovered": int(sum(r["status"] == "ok" for r in all_rows if r["profile"] in retried)),
            "kept_failed": len(set(self.kept_failed)),
            "conicity_3mm": dist(self.conicity_3mm), "lowest_speed": dist(self.lowest_speed),
            "worst": [all_rows[i] for i in order], "units": dict(self.units),
        }

    def summary_text(self, worst: int = 10) -> str:
        """:meth:`summary` as a few lines of text (:func:`dfhunt.studies.formatting.fleet_text`)."""
        from ..formatting import fleet_text

        return fleet_text(self, worst)

    def plot(self, axes=None, **kwargs):
        """Histograms of ``conicity_3mm`` and ``lowest_speed``; see
        :func:`dfhunt.plotting.fleet.fleet_histograms`."""
        from ...plotting.fleet import fleet_histograms

        return fleet_histograms(self, axes=axes, **kwargs)

    # -- files -------------------------------------------------------------------
    def results_csv(self) -> str:
        """The CSV results file: :meth:`to_csv`'s ``# units:`` line, then a ``# dfhunt:`` line
        (the version), a ``# settings:`` line (JSON) and a ``# inputs:`` line (JSON: the
        rail's and every wheel file's content digest), then the header and the rows."""
        first, rest = self.to_csv().split("\n", 1)
        return (f"{first}\n# dfhunt: {self.dfhunt_version}\n"
                f"# settings: {json.dumps(self.settings, sort_keys=True)}\n"
                f"# inputs: {json.dumps(self._inputs_doc(), sort_keys=True)}\n{rest}")

    def _inputs_doc(self) -> dict:
        return {"rail_sha256": self.rail_sha256, "wheels": dict(self.inputs)}

    def to_arrow(self):
        """The rows as a ``pyarrow.Table``; units per field and the provenance in the schema
        metadata (``dfhunt.units``, ``dfhunt.settings``, ``dfhunt.version``)."""
        pa = import_optional("pyarrow", "Parquet output")
        cols = self.columns()
        fields, arrays = [], []
        for c in COLUMNS:
            typ = pa.string() if c in STRING_COLUMNS else pa.float64()
            fields.append(pa.field(c, typ, metadata={"unit": self.units.get(c, "")}))
            arrays.append(pa.array([str(v) for v in cols[c]] if c in STRING_COLUMNS
                                   else np.asarray(cols[c], dtype=float), type=typ))
        meta = {"dfhunt.units": json.dumps(dict(self.units)),
                "dfhunt.settings": json.dumps(self.settings, sort_keys=True),
                "dfhunt.version": self.dfhunt_version,
                "dfhunt.inputs": json.dumps(self._inputs_doc(), sort_keys=True)}
        return pa.Table.from_arrays(arrays, schema=pa.schema(fields, metadata=meta))

    def to_parquet(self, path, *, overwrite: bool = False) -> str:
        """Write a Parquet file (see :meth:`to_arrow`); refuses to replace a file unless ``overwrite``."""
        pq = import_optional("pyarrow.parquet", "Parquet output")
        path = os.fspath(path)
        if os.path.exists(path) and not overwrite:
            raise FileExistsError(f"{path!r} exists; refusing to overwrite it. Pass overwrite=True "
                                  "(CLI: --force) or choose another path.")
        pq.write_table(self.to_arrow(), path)
        return path

    def write(self, path, *, overwrite: bool = False) -> str:
        """Write the results file ``path`` in the format of its suffix (:data:`RESULT_SUFFIXES`:
        :meth:`to_parquet` or :meth:`results_csv`), atomically (through a temporary file)."""
        from ...results import write_text_safely

        suffix = result_suffix(path)
        from ..._files import check_output_file, rename_no_clobber

        path = Path(path)
        check_output_file(path, overwrite=overwrite)
        tmp = path.with_name(f".{path.name}.tmp-{os.getpid()}")
        try:
            if suffix == ".parquet":
                self.to_parquet(tmp, overwrite=True)
            else:
                write_text_safely(tmp, self.results_csv(), overwrite=True)
            if overwrite:
                os.replace(tmp, path)
            else:  # a file that appeared meanwhile is not replaced
                rename_no_clobber(str(tmp), str(path))
        finally:
            if tmp.exists():
                tmp.unlink()
        return str(path)

def result_suffix(path) -> str:
    """The format suffix of a results path (:data:`RESULT_SUFFIXES`); ``ValueError`` otherwise."""
    suffix = Path(path).suffix.lower()
    if suffix not in RESULT_SUFFIXES:
        raise ValueError(f"results file {str(path)!r}: the suffix must be one of "
                         f"{', '.join(RESULT_SUFFIXES)}.")
    return suffix


def read_fleet_results(path) -> FleetResult:
    """Read a results file written by :func:`assess_fleet` (Parquet or CSV)."""
    import csv

    path = Path(path)
    suffix = result_suffix(path)
    if not path.is_file():
        raise ValueError(f"results file {str(path)!r} not found.")
    if suffix == ".parquet":
        pq = import_optional("pyarrow.parquet", "Parquet input")
        table = pq.read_table(path)
        meta = {k.decode(): v.decode() for k, v in (table.schema.metadata or {}).items()}
        data = table.to_pydict()
        names = list(table.column_names)
        rows = [dict(zip(data, vals)) for vals in zip(*data.values())]
        units = json.loads(meta.get("dfhunt.units", "{}"))
        settings = json.loads(meta.get("dfhunt.settings", "{}"))
        inputs = json.loads(meta.get("dfhunt.inputs", "{}"))
        version = meta.get("dfhunt.version", "")
        first_row_line = None
    else:
        units, settings, version, inputs = {}, {}, "", {}
        body = []
        try:
            n_lines = 0
            with open(path, newline="", encoding="utf-8") as fh:
                for line in fh:
                    n_lines += 1
                    if line.startswith("# units:"):
                        units = dict(kv.split("=", 1) for kv in line[len("# units:"):].strip().split(", "))
                    elif line.startswith("# dfhunt:"):
                        version = line[len("# dfhunt:"):].strip()
                    elif line.startswith("# settings:"):
                        settings = json.loads(line[len("# settings:"):])
                    elif line.startswith("# inputs:"):
                        inputs = json.loads(line[len("# inputs:"):])
                    else:
                        body.append(line)
        except UnicodeDecodeError:
            raise ValueError(f"{str(path)!r} is not text (UTF-8); not a dfhunt fleet results file.") from None
        except ValueError as exc:  # a damaged provenance line
            raise ValueError(f"{str(path)!r}: a '#' provenance line is damaged ({exc}).") from None
        first_row_line = n_lines - len(body) + 2  # the comment lines, the header, then the rows
        reader = csv.DictReader(body)
        names = list(reader.fieldnames or ())
        rows = list(reader)
    missing = [c for c in COLUMNS if c not in names and c not in PATCH_FIELDS]  # header, rows or none
    if missing:
        shown = ", ".join(missing[:3]) + (f" and {len(missing) - 3} more" if len(missing) > 3 else "")
        raise ValueError(f"{str(path)!r} is not a dfhunt fleet results file: it lacks the "
                         f"column(s) {shown}.")
    if first_row_line is not None:
        _check_csv_rows(path, rows, first_row_line)
    if not isinstance(inputs, dict):
        inputs = {}
    return FleetResult.from_rows(rows, settings=settings, dfhunt_version=version, units=units,
                                 inputs=inputs.get("wheels") or {},
                                 rail_sha256=inputs.get("rail_sha256") or "")


def _check_csv_rows(path, rows, first_line: int) -> None:
    """``ValueError`` naming the line of a row that is incomplete or holds a non-number."""
    for i, row in enumerate(rows):
        problem = None
        if None in row:
            problem = "has more fields than the header"
        else:
            for c in COLUMNS:
                v = row.get(c)
                if v is None:
                    problem = f"ends before the column {c} (a truncated row?)"
                    break
                if c not in STRING_COLUMNS:
                    try:
                        float(v)
                    except ValueError:
                        problem = f"has {c} = {v!r}, not a number"
                        break
        if problem:
            raise ValueError(f"{str(path)!r}: line {first_line + i} {problem}; the file is damaged. "
                             "Restore it, or delete that line (its profile is computed again on "
                             "resumption).")

