"""The text of a result's ``repr``: values with units, wrapped, at most a few lines.

:mod:`dfhunt.results` builds its ``repr`` from these; :func:`input_repr` is the ``__repr__``
of the inputs (parameter sets, profiles, tables, settings).
"""

from __future__ import annotations

import dataclasses
import math
from typing import Mapping

import numpy as np

#: Most lines ``repr`` of a result prints (the arrays are attributes, never printed).
REPR_MAX_LINES = 8
#: Width (characters) ``repr`` of a result wraps its lines at.
REPR_WIDTH = 100

# -- the text of repr ------------------------------------------------------------------
#: Arrays with at most this many entries are printed by ``repr``; longer ones by their shape.
_REPR_ARRAY_ITEMS = 4
#: Strings longer than this are cut by ``repr``.
_REPR_STRING_CHARS = 60


def format_value(value, unit: str = "") -> str:
    """A field's value for ``repr``: numbers to 6 digits (with ``unit``), arrays and
    tuples by their size, mappings by their keys."""
    u = f" {unit}" if unit and unit != "1" else ""
    if value is None or isinstance(value, (bool, np.bool_)):
        return str(None if value is None else bool(value))
    if isinstance(value, (int, np.integer)):
        return f"{int(value)}{u}"
    if isinstance(value, (float, np.floating)):
        return f"{float(value):.6g}{u if math.isfinite(value) else ''}"
    if isinstance(value, (complex, np.complexfloating)):
        return f"{complex(value):.4g}{u}"
    if isinstance(value, str):
        cut = value if len(value) <= _REPR_STRING_CHARS else value[:_REPR_STRING_CHARS - 3] + "..."
        return repr(cut)
    if isinstance(value, np.ndarray):
        if value.ndim == 1 and value.size <= _REPR_ARRAY_ITEMS and value.dtype.kind in "biufc":
            return "[" + ", ".join(format_value(v) for v in value.tolist()) + "]" + u
        return f"<array {value.shape}>"
    if isinstance(value, (tuple, list)):
        if not value:
            return "()"
        if all(_is_result(v) for v in value):
            kinds = sorted({type(v).__name__ for v in value})
            return f"<{len(value)} {'/'.join(kinds)}>"
        if len(value) <= _REPR_ARRAY_ITEMS and all(
                v is None or isinstance(v, (bool, int, float, str, np.generic)) for v in value):
            return ("(" + ", ".join(format_value(v) for v in value)
                    + ("," if len(value) == 1 else "") + ")" + u)
        return f"<{len(value)} items>"
    if isinstance(value, Mapping):
        keys = list(value)
        more = ", ..." if len(keys) > _REPR_ARRAY_ITEMS else ""
        return "{" + ", ".join(map(str, keys[:_REPR_ARRAY_ITEMS])) + more + "}"
    name = getattr(value, "name", None)
    return repr(name) if isinstance(name, str) and name else f"<{type(value).__name__}>"


def input_repr(obj) -> str:
    """Short ``repr`` of an input dataclass (parameter set, profile, settings): its scalar
    fields with units (``obj._repr_units()`` or ``obj._field_units``), long numeric arrays
    by their size and range; at most :data:`REPR_MAX_LINES` lines.  Assign it as the
    class's ``__repr__``."""
    hook = getattr(obj, "_repr_units", None)
    units = hook() if callable(hook) else getattr(type(obj), "_field_units", {})
    items = []
    for f in dataclasses.fields(obj):
        if not f.repr or f.name.startswith("_"):
            continue
        v, u = getattr(obj, f.name), units.get(f.name, "")
        arr = v if isinstance(v, np.ndarray) else None
        if arr is not None and arr.ndim == 1 and arr.size > _REPR_ARRAY_ITEMS and arr.dtype.kind in "iuf":
            fin = arr[np.isfinite(arr)]
            span = f" {fin.min():.6g}..{fin.max():.6g}{' ' + u if u and u != '1' else ''}" if fin.size else ""
            items.append(f"{f.name}: {arr.size} points{span}")
        else:
            items.append(f"{f.name}={format_value(v, u)}")
    return summary_repr(type(obj).__name__, "", None, "", items, [])


def _wrap(items: list[str], width: int, indent: str) -> list[str]:
    """Join ``items`` with ', ' into lines of at most ``width`` characters, never splitting one."""
    lines, cur = [], ""
    for it in items:
        piece = it if not cur else ", " + it
        if cur and len(indent) + len(cur) + len(piece) > width:
            lines.append(indent + cur + ",")
            cur = it
        else:
            cur += piece
    if cur:
        lines.append(indent + cur)
    return lines


def summary_repr(name: str, setting: str, table, noun: str, items: list[str],
                  rows: list[str]) -> str:
    """The text of ``repr(result)``: at most :data:`REPR_MAX_LINES` lines of :data:`REPR_WIDTH`."""
    if table is None and not rows:  # a record: Name(field=value, ...)
        one = f"{name}({', '.join(items)})"
        if len(one) <= REPR_WIDTH:
            return one
    head = name + (f" ({setting})" if setting else "")
    if table is not None:
        n, cols = table
        head += f": {n} {noun}"
        if cols:  # the column names when they all fit, else their number (see columns())
            listed = f"{head} x {len(cols)} columns ({', '.join(cols)})"
            head = listed if len(listed) <= REPR_WIDTH else f"{head} x {len(cols)} columns"
    lines = [head] + _wrap(items, REPR_WIDTH, "  ")
    lines += ["  " + (r if len(r) <= REPR_WIDTH - 2 else r[:REPR_WIDTH - 5] + "...") for r in rows]
    if len(lines) > REPR_MAX_LINES:
        lines = lines[:REPR_MAX_LINES - 1] + [f"  ... ({len(lines) - REPR_MAX_LINES + 1} more lines)"]
    return "\n".join(lines)


def _is_result(value) -> bool:
    """A dfhunt result (duck-typed: :class:`dfhunt.results.Result` builds its repr here)."""
    return callable(getattr(value, "_repr_table", None))
