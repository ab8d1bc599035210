"""Shared machinery of result objects.

Every compute function in dfhunt returns a frozen dataclass deriving from
:class:`Result`, which gives it the same protocol:

* ``to_dict()`` — JSON-safe (complex numbers split into real/imag, NaN/inf as
  ``None``, a ``units`` mapping included);
* ``columns()``, ``to_csv(path)`` — the result as one table: a ``# units:``
  comment line, a header, one row per entry (a record is a one-row table);
* ``to_pandas()`` — the same table as a :class:`pandas.DataFrame` (pandas is
  optional and imported only here; ``DataFrame.attrs["units"]`` holds the units);
* a short ``repr`` (a few lines: what the result is, its setting, its table's
  shape and its scalar fields) — the arrays are attributes, ``columns()`` and
  ``to_pandas()``, never dumped by ``print(result)``;
* ``setting`` — the preset, profile and extra blocks (e.g. the flange) it was
  computed with, as one line, which plots use as their title;
* ``plot()`` — forwards to :mod:`dfhunt.plotting` and returns a
  :class:`dfhunt.plotting.PlotHandle`; a result without a picture says why in
  :attr:`Result.no_plot_reason`.

The kinds: :class:`TabularResult` (equal-length columns, one row per amplitude,
speed, ...), :class:`RecordResult` (one row: a cycle, a fold) and
:class:`ResultCollection` (a table whose rows are records: the cycles or orbits
found at one speed).
"""

from __future__ import annotations

import csv
import dataclasses
import io
import math
from dataclasses import dataclass
from typing import Any, ClassVar, Mapping

import numpy as np

from ._files import atomic_write, check_output_file, write_text_safely
from ._repr_text import (  # noqa: F401 (REPR_* are public here)
    REPR_MAX_LINES, REPR_WIDTH, format_value, summary_repr, input_repr,
)

__all__ = [
    "Result", "RecordResult", "Records", "TabularResult", "ResultCollection", "to_jsonable",
    "write_text_safely", "atomic_write", "check_output_file", "describe_blocks", "describe_block", "describe_setting", "require_pandas",
    "REPR_MAX_LINES", "REPR_WIDTH", "SpeedFields", "SPEED_KEYS", "speed_table", "speed_table_units",
]



def to_jsonable(value: Any) -> Any:
    """Convert ``value`` into something :func:`json.dumps` accepts.

    Complex numbers become ``{"real": x, "imag": y}``; arrays become lists;
    non-finite floats become ``None`` (JSON has no NaN) — callers flag invalid
    entries explicitly, so no information is lost.
    """
    if isinstance(value, Mapping):
        return {str(k): to_jsonable(v) for k, v in value.items()}
    if not isinstance(value, type) and callable(getattr(value, "to_dict", None)):
        return value.to_dict()
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        return {f.name: to_jsonable(getattr(value, f.name)) for f in dataclasses.fields(value)}
    if isinstance(value, np.ndarray):
        return [to_jsonable(v) for v in value.tolist()]
    if isinstance(value, (list, tuple)):
        return [to_jsonable(v) for v in value]
    if isinstance(value, (np.bool_, bool)):
        return bool(value)
    if isinstance(value, (np.integer,)):
        return int(value)
    if isinstance(value, (complex, np.complexfloating)):
        return {"real": to_jsonable(float(value.real)), "imag": to_jsonable(float(value.imag))}
    if isinstance(value, (float, np.floating)):
        v = float(value)
        return v if math.isfinite(v) else None
    return value


def describe_blocks(blocks) -> list:
    """JSON-safe descriptions of the extra blocks a result was computed with (e.g. the flange).

    dfhunt blocks describe themselves (:meth:`dfhunt.engine.block.Block.to_dict`);
    a plain callable is recorded by its name.
    """
    out = []
    for b in blocks:
        if callable(getattr(b, "to_dict", None)):
            out.append(b.to_dict())
        else:
            out.append({"block": getattr(b, "__name__", type(b).__name__), "class": type(b).__name__})
    return out


def describe_block(block) -> str:
    """One line naming an extra block, with its parameters and units.

    A deadband spring with a ``clearance`` and a ``stiffness`` (the flange contact of
    :func:`dfhunt.wheelset.flange_contact`) reads ``flange: clearance 0.03 ft,
    k_f 200000 lbf/ft``; another block is named by its ``name`` (a callable by its
    ``__name__``).

    Examples
    --------
    >>> from dfhunt.nonlinearities import deadband_spring
    >>> describe_block(deadband_spring(0.03, 2e5, units={"input": "ft", "output": "lbf"}))
    'flange: clearance 0.03 ft, k_f 200000 lbf/ft'
    """
    if hasattr(block, "clearance") and hasattr(block, "stiffness"):
        units = getattr(block, "units", {}) or {}
        length, force = units.get("input", ""), units.get("output", "")
        k_unit = f" {force}/{length}" if force and length else ""
        text = f"flange: clearance {block.clearance:g}{' ' + length if length else ''}, " \
               f"k_f {block.stiffness:g}{k_unit}"
        series = getattr(block, "series_stiffness", math.inf)
        if math.isfinite(series):
            text += f", in series with {series:g}{k_unit}"
        return text
    return str(getattr(block, "name", None) or getattr(block, "__name__", type(block).__name__))


def describe_setting(params=None, profile=None, blocks=()) -> str:
    """``'preset / profile / extra blocks'``: what a result was computed with, in one line.

    Any of the three may be absent; the parts present are joined by `` / ``.

    Examples
    --------
    >>> from dfhunt.wheelset import get_preset, get_profile
    >>> describe_setting(get_preset("garg-base"), get_profile("garg-conical-new"))
    'garg-base / garg-conical-new'
    """
    parts = []
    if params is not None:
        parts.append(getattr(params, "name", "") or "custom parameters")
    if profile is not None:
        parts.append(str(getattr(profile, "name", "") or type(profile).__name__))
    parts += [describe_block(b) for b in (blocks or ())]
    return " / ".join(parts)


def require_pandas(what: str = "to_pandas()"):
    """Import pandas (an optional dependency) or raise a one-line ``ImportError`` saying how to get it."""
    try:
        import pandas
    except ImportError:
        raise ImportError(
            f"{what} needs pandas, which is not installed: pip install pandas "
            "(to_dict() and to_csv() work without it)."
        ) from None
    return pandas


class Result:
    """Base of every dfhunt result: the table protocol, ``to_pandas``, a short ``repr``, ``setting``.

    A subclass provides ``to_dict()`` and ``columns()`` (name -> equal-length 1-D
    arrays); :meth:`to_csv`, :meth:`to_pandas` and ``repr`` follow.  Dataclass
    results are declared ``@dataclass(frozen=True, repr=False)`` so that the
    short ``repr`` below replaces the dataclass one (which prints every array).
    """

    #: Why the result has no ``plot()`` (None: it has one).
    no_plot_reason: ClassVar[str | None] = None

    def __post_init__(self):
        # a field holding records (folds, cycles) is a Records tuple, so that it prints short
        for f in dataclasses.fields(self) if dataclasses.is_dataclass(self) else ():
            v = getattr(self, f.name)
            if type(v) is tuple and v and all(isinstance(r, RecordResult) for r in v):
                object.__setattr__(self, f.name, Records(v))
    #: What ``repr`` calls a row of the table.
    _row_noun: ClassVar[str] = "rows"
    #: Columns whose range ``repr`` shows (empty: the first numeric column with a unit).
    _repr_span_columns: ClassVar[tuple[str, ...]] = ()
    #: Units of the fields ``repr`` shows when the result has no ``units`` field (fixed units).
    _field_units: ClassVar[Mapping[str, str]] = {}
    #: Columns whose NaN means "there is none" (written as an empty CSV field, :meth:`to_csv`).
    _empty_when_nan: ClassVar[tuple[str, ...]] = ()

    def columns(self) -> dict[str, np.ndarray]:
        """The result as a table: column name -> 1-D array, all of one length."""
        raise NotImplementedError(f"{type(self).__name__} does not define columns()")

    def column_units(self) -> dict[str, str]:
        """Unit of every column of :meth:`columns` ('' when it has none)."""
        units = getattr(self, "units", None) or {}
        return {k: str(units.get(k, "")) for k in self.columns()}

    @property
    def setting(self) -> str:
        """The preset, profile and extra blocks the result was computed with, in one line
        (``''`` for a result of the generic engine); plots use it as their title."""
        return describe_setting(getattr(self, "params", None), getattr(self, "profile", None),
                                getattr(self, "lateral_blocks", ()))

    def to_csv(self, path=None, *, overwrite: bool = True) -> str:
        """Write the table as CSV, preceded by a ``# units:`` comment line.

        Complex columns are written as two columns ``<name>_real``, ``<name>_imag``;
        booleans as ``true``/``false``; floats with every digit (``repr``).  In a column of
        :attr:`_empty_when_nan` (a value that may not exist, e.g. a second contact point) NaN
        means "none" and is written as an empty field; the units line says so
        (``name=mm (empty: none)``).

        Parameters
        ----------
        path : str or path-like, optional
            Destination.  If omitted the CSV text is returned and nothing is written.
        overwrite : bool, default True
            Replace an existing regular file, as :meth:`pandas.DataFrame.to_csv` and
            matplotlib's ``savefig`` do (a rerun of a script just works); ``False`` refuses it
            (``FileExistsError``).  A device, a FIFO, a directory, a symbolic link or an
            input of the run is never replaced, whatever ``overwrite`` says
            (:func:`check_output_file`).  The file is written atomically.

        Returns
        -------
        str
            The CSV text.
        """
        cols = self.columns()
        units = self.column_units()
        empty = set(self._empty_when_nan) & set(cols)
        buf = io.StringIO()
        buf.write("# units: " + ", ".join(f"{k}={units.get(k, '')}" + (" (empty: none)" if k in empty else "")
                                          for k in cols) + "\n")
        writer = csv.writer(buf, lineterminator="\n")
        names = list(cols)
        cplx = {k: np.iscomplexobj(cols[k]) for k in names}
        header = []
        for k in names:
            header += [f"{k}_real", f"{k}_imag"] if cplx[k] else [k]
        writer.writerow(header)
        n = len(next(iter(cols.values()))) if cols else 0
        for i in range(n):  # formatting rows of text: no numerics here
            row = []
            for k in names:
                v = cols[k][i]
                if k in empty and v != v:  # NaN: there is none
                    row.append("")
                else:
                    row += [_fmt(v.real), _fmt(v.imag)] if cplx[k] else [_fmt(v)]
            writer.writerow(row)
        text = buf.getvalue()
        if path is not None:
            write_text_safely(path, text, overwrite=overwrite)
        return text

    def to_pandas(self):
        """The table of :meth:`columns` as a :class:`pandas.DataFrame` (one column each).

        ``frame.attrs["units"]`` maps every column to its unit and ``frame.attrs["result"]``
        names the result class.  Complex columns stay complex.  pandas is optional:
        without it this raises ``ImportError`` saying ``pip install pandas``.
        """
        pd = require_pandas(f"{type(self).__name__}.to_pandas()")
        cols = self.columns()
        frame = pd.DataFrame({k: np.asarray(v) for k, v in cols.items()})
        frame.attrs["units"] = self.column_units()
        frame.attrs["result"] = type(self).__name__
        return frame

    # -- repr --------------------------------------------------------------------------
    def _repr_fields(self) -> list[tuple[str, Any]]:
        """``(name, value)`` of the fields ``repr`` shows: the dataclass fields declared with
        ``repr=True``, except the table's columns, ``units`` and private ones."""
        if not dataclasses.is_dataclass(self):
            return []
        skip = set(getattr(type(self), "_columns", ())) | set(self.columns()) | {"units"}
        out = []
        for f in dataclasses.fields(self):
            v = getattr(self, f.name)
            column_group = isinstance(v, Mapping) and any(isinstance(x, np.ndarray) for x in v.values())
            if f.repr and f.name not in skip and not f.name.startswith("_") and not column_group:
                out.append((f.name, v))
        return out

    def _repr_table(self) -> tuple[int, list[str]] | None:
        """``(rows, column names)`` shown by ``repr``, or None for a result shown as a record."""
        cols = self.columns()
        n = len(next(iter(cols.values()))) if cols else 0
        return n, list(cols)

    def _repr_rows(self) -> list[str]:
        """Extra lines of ``repr`` (a collection shows its first records)."""
        return []

    def _repr_units(self) -> Mapping[str, str]:
        """Unit of every field ``repr`` shows (``units`` field, else :attr:`_field_units`)."""
        return getattr(self, "units", None) or getattr(type(self), "_field_units", {})

    def _repr_items(self) -> list[str]:
        units = self._repr_units()
        items = [f"{k}={format_value(v, units.get(k, ''))}" for k, v in self._repr_fields()]
        return items + self._repr_spans(units)

    def _repr_spans(self, units) -> list[str]:
        """``'<column> min..max unit'`` of the table's key columns (:attr:`_repr_span_columns`;
        default: the first numeric column with a unit), over its valid rows when it has a
        ``valid`` column (then also ``valid=k/n``)."""
        table = self._repr_table()
        if table is None or not table[0]:
            return []
        cols = self.columns()
        names = self._repr_span_columns or tuple(
            k for k, v in cols.items()
            if np.asarray(v).dtype.kind in "iuf" and units.get(k, "") not in ("", "1"))[:1]
        out = []
        keep = np.ones(table[0], dtype=bool)
        if "valid" in cols and np.asarray(cols["valid"]).dtype.kind == "b":
            keep = np.asarray(cols["valid"], dtype=bool)
            out.append(f"valid={int(keep.sum())}/{keep.size}")
        for k in names:
            v = np.asarray(cols.get(k, ()))
            if v.dtype.kind not in "iuf" or v.shape != keep.shape:
                continue
            v = v[keep & np.isfinite(v)]
            if v.size:
                u = units.get(k, "")
                u = f" {u}" if u and u != "1" else ""
                out.append(f"{k} {v.min():.6g}..{v.max():.6g}{u}" if v.min() != v.max()
                           else f"{k} {v.min():.6g}{u}")
        return out

    def __repr__(self) -> str:
        items = self._repr_items()
        return summary_repr(type(self).__name__, self.setting, self._repr_table(), self._row_noun,
                            items, self._repr_rows())


#: The speeds of a hunting diagram as one row, in the order of every table that holds them (a
#: study's rows, an assessment's columns, a fleet's row): the fields of :class:`SpeedFields`.
SPEED_KEYS = ("hopf_speed", "hopf_kind", "fold_speed", "fold_amplitude", "fold_at", "lowest_speed",
              "lowest_speed_amplitude", "lowest_speed_at")


@dataclass(frozen=True, repr=False, eq=False)
class SpeedFields:
    """The speed summary of a hunting diagram: the one declaration of its eight fields.

    The results that report a diagram's speeds (a parameter study, a fleet, the exact speeds of
    a wheelset or a vehicle, ...) derive from it, so that the names, their meaning and their
    units are written once; the fields come first in the result's dataclass fields (its
    ``to_dict``, table and ``repr`` order them as before where the result orders them itself).
    Scalars for one diagram, arrays (one entry per member, profile, ...) for many.

    Attributes
    ----------
    hopf_speed : float or ndarray
        Linear critical speed ``V(0)`` (length/time); NaN without a Hopf point.
    hopf_kind : str or ndarray of str
        ``'supercritical'``, ``'subcritical'``, ``'undetermined'`` or ``'none'``.
    fold_speed, fold_amplitude : float or ndarray
        The highest speed with a limit cycle inside the validity (length/time) and its
        amplitude (length).
    fold_at : str or ndarray of str
        Where it lies: ``'fold'``, ``'hopf'``, ``'validity limit'``, ``'balance end'``, ``'end of
        branch'`` (an exact branch stopped before its end) or ``'none'``.
    lowest_speed, lowest_speed_amplitude : float or ndarray
        The lowest speed with a limit cycle inside the validity (length/time), its amplitude.
    lowest_speed_at : str or ndarray of str
        ``'hopf'``, ``'fold'``, ``'validity limit'``, ``'balance end'``, ``'end of branch'`` or
        ``'none'``.
    """

    hopf_speed: Any
    hopf_kind: Any
    fold_speed: Any
    fold_amplitude: Any
    fold_at: Any
    lowest_speed: Any
    lowest_speed_amplitude: Any
    lowest_speed_at: Any

    @staticmethod
    def speed_units(length: str, time: str) -> dict:
        """The unit of every field (:data:`SPEED_KEYS` order): speeds ``length/time``, amplitudes
        ``length``, the ``*_kind`` and ``*_at`` words ``''``."""
        return {k: f"{length}/{time}" if k.endswith("_speed") else length if k.endswith("_amplitude")
                else "" for k in SPEED_KEYS}

    def speed_row(self) -> dict:
        """The eight fields as a dict in :data:`SPEED_KEYS` order."""
        return {k: getattr(self, k) for k in SPEED_KEYS}


def speed_table(diagrams) -> dict:
    """One row per diagram of ``diagrams`` (each with ``conicity_df`` and ``speeds.row()``): the
    ``conicity_df`` column and the :data:`SPEED_KEYS` columns (floats, or words for the
    ``*_kind`` and ``*_at`` ones) — the speed table of an analysis by several describing functions.
    """
    if not diagrams:
        raise ValueError("`diagrams` is empty: a speed table needs at least one diagram.")
    rows = [d.speeds.row() for d in diagrams]
    out = {"conicity_df": np.array([d.conicity_df for d in diagrams])}
    for k in SPEED_KEYS:
        values = [r[k] for r in rows]
        out[k] = np.array(values, dtype=object if isinstance(values[0], str) else float)
    return out


def speed_table_units(length: str, time: str) -> dict:
    """The units of :func:`speed_table`'s columns."""
    return {"conicity_df": "", **SpeedFields.speed_units(length, time)}


class Records(tuple):
    """A tuple of records (a diagram's folds, the cycles at a speed) whose ``repr`` is short:
    one line per record with its numbers and units, at most :data:`REPR_MAX_LINES` lines.

    Everything else is the tuple's: ``Records(x) == tuple(x)``, indexing, iteration.
    """

    __slots__ = ()

    def __repr__(self) -> str:
        if not self:
            return "()"
        lines = [repr(r) if not isinstance(r, RecordResult) else r.repr_line() for r in self]
        if len(lines) > REPR_MAX_LINES:
            lines = lines[:REPR_MAX_LINES - 1] + [f"... ({len(lines) - REPR_MAX_LINES + 1} more)"]
        return "(" + ",\n ".join(lines) + ("," if len(self) == 1 else "") + ")"

    __str__ = __repr__


class RecordResult(Result):
    """Mixin for small frozen dataclass records (one cycle, one fold): ``to_dict()`` of all
    fields; the table is one row of the scalar fields."""

    no_plot_reason: ClassVar[str | None] = (
        "a single record (one row of a result's table): plot the result it belongs to")
    #: Fields put before the others (those of a base such as :class:`SpeedFields` come first).
    _first_fields: ClassVar[tuple[str, ...]] = ()

    def _ordered_fields(self) -> list:
        """The dataclass fields, :attr:`_first_fields` first, then in declaration order."""
        fs = dataclasses.fields(self)
        return ([f for n in self._first_fields for f in fs if f.name == n]
                + [f for f in fs if f.name not in self._first_fields])

    def to_dict(self) -> dict:
        """JSON-safe dictionary of every field (complex split into real/imag)."""
        return {f.name: to_jsonable(getattr(self, f.name)) for f in self._ordered_fields()}

    def columns(self) -> dict[str, np.ndarray]:
        """One row: every scalar field (number, bool, str, None), in field order."""
        out = {}
        for f in self._ordered_fields():
            v = getattr(self, f.name)
            if v is None or isinstance(v, (bool, int, float, complex, str, np.generic)):
                out[f.name] = np.array([np.nan if v is None else v])
        return out

    def _repr_table(self):
        return None

    def _repr_fields(self) -> list[tuple[str, Any]]:
        """Every field of the record except ``units``, private ones, nested results and optional
        fields left at an empty default (``None``, ``''``: e.g. a fold not checked for
        resolution); a record *is* its numbers: they are all shown."""
        return [(f.name, getattr(self, f.name)) for f in self._ordered_fields()
                if f.repr and f.name != "units" and not f.name.startswith("_")
                and not isinstance(getattr(self, f.name), Result)
                and not (f.default in (None, "") and getattr(self, f.name) == f.default)]

    def repr_line(self) -> str:
        """``Name(field=value unit, ...)`` on one line of at most :data:`REPR_WIDTH` characters
        (the fields that fit, then ``...``): a record inside :class:`Records`."""
        units = self._repr_units()
        items = [f"{k}={format_value(v, units.get(k, ''))}" for k, v in self._repr_fields()]
        line = f"{type(self).__name__}("
        for i, it in enumerate(items):
            piece = (", " if i else "") + it
            if len(line) + len(piece) + 1 > REPR_WIDTH - 5:
                return line + ", ...)"
            line += piece
        return line + ")"


class TabularResult(Result):
    """Mixin for frozen dataclass results that hold equal-length columns.

    Subclasses set ``_columns`` (attribute names exported as columns, in order)
    and have a ``units`` field mapping column name to unit string.
    """

    _columns: ClassVar[tuple[str, ...]] = ()

    def columns(self) -> dict[str, np.ndarray]:
        """The exported columns as a name -> 1-D array mapping."""
        return {name: np.atleast_1d(np.asarray(getattr(self, name))) for name in self._columns}

    def _metadata(self) -> dict[str, Any]:
        """Scalar fields exported by ``to_dict`` beside the columns (override to extend)."""
        out = {}
        for f in dataclasses.fields(self):
            if f.name in self._columns or f.name == "units" or f.name.startswith("_"):
                continue
            out[f.name] = to_jsonable(getattr(self, f.name))
        return out

    def to_dict(self) -> dict[str, Any]:
        """JSON-safe dictionary: metadata, ``columns`` (lists) and ``units``."""
        data = self._metadata()
        data["columns"] = {k: to_jsonable(v) for k, v in self.columns().items()}
        data["units"] = dict(getattr(self, "units", {}))
        return data


class ResultCollection(TabularResult):
    """A table whose rows are records: the cycles (or orbits) found at one speed.

    A subclass names the tuple field holding the records in ``_items`` and the
    record attributes exported as columns in ``_columns``.  The collection is a
    sequence of its records (``len``, iteration, indexing) and every column is an
    attribute: ``result.amplitude`` is the array of the records' amplitudes
    (dtype from ``_column_dtypes``, else inferred; float when empty).
    """

    #: Name of the tuple field holding the records.
    _items: ClassVar[str] = "cycles"
    #: dtype of columns that must keep theirs when the collection is empty.
    _column_dtypes: ClassVar[Mapping[str, type]] = {"stable": bool}

    @property
    def _row_noun(self) -> str:
        return self._items

    def _records(self) -> tuple:
        return object.__getattribute__(self, type(self)._items)

    def __getattr__(self, name):
        # only called when normal lookup fails: the columns as arrays over the records
        cls = type(self)
        if name in cls._columns:
            records = object.__getattribute__(self, cls._items)
            values = [getattr(r, name) for r in records]
            dtype = cls._column_dtypes.get(name, None if values else float)
            return np.array(values, dtype=dtype)
        raise AttributeError(f"{cls.__name__!r} object has no attribute {name!r}")

    def __len__(self):
        return len(self._records())

    def __iter__(self):
        return iter(self._records())

    def __getitem__(self, i):
        return self._records()[i]

    def _repr_fields(self):
        return [(k, v) for k, v in super()._repr_fields() if k != type(self)._items]

    def _repr_rows(self) -> list[str]:
        """One line per record: ``[i] column=value unit, ...`` (as many columns as fit)."""
        units = getattr(self, "units", None) or {}
        rows = []
        for i, r in enumerate(self._records()):
            items = [f"{k}={format_value(getattr(r, k), units.get(k, ''))}"
                     for k in type(self)._columns]
            line = f"[{i}]"
            for it in items:
                if len(line) + len(it) + 2 > REPR_WIDTH - 6:
                    line += ", ..."
                    break
                line += (" " if line.endswith("]") else ", ") + it
            rows.append(line)
        return rows


def _fmt(v) -> str:
    if isinstance(v, (bool, np.bool_)):
        return "true" if v else "false"
    if isinstance(v, (float, np.floating)):
        return repr(float(v))
    return str(v)
