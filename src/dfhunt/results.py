"""Shared machinery of result objects.

Every compute function in dfhunt returns a frozen dataclass.  Tabular results
(one row per amplitude, speed, ...) derive from :class:`TabularResult`, which
supplies ``to_dict()`` (JSON-safe: complex numbers split into real/imag,
``units`` mapping included) and ``to_csv(path)`` (a ``# units:`` comment line,
a header, one row per entry).  Plotting lives in :mod:`dfhunt.plotting`; the
``plot()`` methods of results only forward there.
"""

from __future__ import annotations

import csv
import dataclasses
import io
import math
import os
from typing import Any, ClassVar, Mapping

import numpy as np

__all__ = ["TabularResult", "RecordResult", "to_jsonable", "write_text_safely", "describe_blocks"]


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


def write_text_safely(path, text: str, *, overwrite: bool = False) -> str:
    """Write ``text`` to ``path``; refuse to replace an existing file unless ``overwrite``.

    Returns the path written.  Raises ``FileExistsError`` naming the file and
    the way out (``overwrite=True`` / ``--force``).
    """
    path = os.fspath(path)
    if os.path.exists(path) and not overwrite:
        raise FileExistsError(
            f"{path!r} exists; refusing to overwrite it. Pass overwrite=True (CLI: --force) "
            "or choose another path."
        )
    with open(path, "w", encoding="utf-8", newline="") as fh:
        fh.write(text)
    return path


class RecordResult:
    """Mixin for small frozen dataclass records (one cycle, one fold): ``to_dict()`` of all fields."""

    def to_dict(self) -> dict:
        """JSON-safe dictionary of every field (complex split into real/imag)."""
        return {f.name: to_jsonable(getattr(self, f.name)) for f in dataclasses.fields(self)}


class TabularResult:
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

    def to_csv(self, path=None, *, overwrite: bool = False) -> str:
        """Write the table as CSV, preceded by a ``# units:`` comment line.

        Parameters
        ----------
        path : str or path-like, optional
            Destination.  If omitted the CSV text is returned and nothing is written.
        overwrite : bool, default False
            Replace an existing file.  Without it an existing file raises
            ``FileExistsError``: nothing a user wrote is silently lost.

        Returns
        -------
        str
            The CSV text.
        """
        cols = self.columns()
        units = getattr(self, "units", {})
        buf = io.StringIO()
        buf.write("# units: " + ", ".join(f"{k}={units.get(k, '')}" for k in cols) + "\n")
        writer = csv.writer(buf, lineterminator="\n")
        names = list(cols)
        expanded_names = []
        for k in names:
            if np.iscomplexobj(cols[k]):
                expanded_names += [f"{k}_real", f"{k}_imag"]
            else:
                expanded_names.append(k)
        writer.writerow(expanded_names)
        n = len(next(iter(cols.values()))) if cols else 0
        for i in range(n):
            row = []
            for k in names:
                v = cols[k][i]
                if np.iscomplexobj(cols[k]):
                    row += [_fmt(v.real), _fmt(v.imag)]
                else:
                    row.append(_fmt(v))
            writer.writerow(row)
        text = buf.getvalue()
        if path is not None:
            write_text_safely(path, text, overwrite=overwrite)
        return text


def _fmt(v) -> str:
    if isinstance(v, (bool, np.bool_)):
        return "true" if v else "false"
    if isinstance(v, (float, np.floating)):
        return repr(float(v))
    return str(v)
