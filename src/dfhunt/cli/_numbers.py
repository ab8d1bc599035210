"""Numbers and ranges on the command line, checked before any grid is built.

``parse_float`` reads one number; ``parse_range`` a ``START:STOP:STEP`` range (decimal
arithmetic, STOP included when on the grid) or a comma list.  Every number must be a
normal float (magnitudes :data:`MIN_MAGNITUDE` .. :data:`MAX_MAGNITUDE`, or 0) and the
number of points is computed from the three numbers, refused beyond
:data:`MAX_RANGE_POINTS` before any point is made.  Imports nothing heavy at module
level (numpy only inside :func:`parse_range`, once the text is accepted).
"""

from __future__ import annotations

import math
from decimal import Decimal, InvalidOperation
from typing import TYPE_CHECKING

if TYPE_CHECKING:  # annotations only; never imported at run time
    import numpy as np

__all__ = ["split_unit", "parse_float", "parse_assignment", "parse_range", "parse_amplitudes", "MAX_RANGE_POINTS", "MAX_MAGNITUDE",
           "MIN_MAGNITUDE"]


def split_unit(text: str) -> tuple[str, str]:
    """``('200', 'km/h')`` from ``'200km/h'`` (or ``'200 km/h'``); ``(text, '')`` without a unit.

    A unit follows the last digit of the value (so ``inf`` and ``1e5`` carry none); ranges
    ``'1:10:0.5mm'`` give one unit for all their numbers.
    """
    import re

    # the unit starts with a letter that is not an exponent (1e9 has none; 1e9km/h has km/h)
    m = re.fullmatch(r"(.*[0-9.])\s*(?![eE][-+]?\d)([A-Za-z][A-Za-z0-9/^* ]*)", str(text).strip())
    return (m.group(1), m.group(2).strip()) if m else (str(text), "")


def parse_float(text: str, name: str) -> float:
    """One number typed on the command line (``inf`` allowed, NaN refused), the error naming
    ``name``: :func:`dfhunt._validation.parse_number`, the one reader of a user's number (shared
    with the profile sources), imported here so that this module loads nothing at import."""
    from .._validation import parse_number

    return parse_number(text, name)


def parse_assignment(item: str, option: str = "--set") -> tuple:
    """``(name, value, unit, text)`` of ``NAME=VALUE[unit]`` (``'k_y=5e4N/m'`` ->
    ``('k_y', 50000.0, 'N/m', '5e4N/m')``): the one reader of ``--set`` items; the caller checks
    the name and converts the unit."""
    if "=" not in item:
        raise ValueError(f"{option} expects NAME=VALUE; got {item!r}")
    name, text = (s.strip() for s in item.split("=", 1))
    number, unit = split_unit(text)
    return name, parse_float(number, f"{option} {name}"), unit, text


#: Most points of a ``START:STOP:STEP`` range or comma list (counted from the numbers, before
#: any grid is built).
MAX_RANGE_POINTS = 1_000_000
#: Numbers on the command line must be representable as normal floats: this is the largest
#: magnitude (a little below the float maximum 1.8e308) ...
MAX_MAGNITUDE = Decimal("1e308")
#: ... and this the smallest non-zero one (floats below 2.2e-308 lose precision).
MIN_MAGNITUDE = Decimal("1e-300")


def _range_number(part: str, name: str, text: str) -> Decimal:
    """One of START, STOP, STEP as a Decimal inside the float range (checked before any arithmetic)."""
    try:
        d = Decimal(part.strip())
    except InvalidOperation:
        raise ValueError(f"{name}: {text!r} must be START:STOP:STEP with numbers") from None
    if not d.is_finite():
        raise ValueError(f"{name}: {text!r} must contain finite numbers")
    if d and not (MIN_MAGNITUDE <= abs(d) <= MAX_MAGNITUDE):
        raise ValueError(f"{name}: {part.strip()!r} in {text!r} is outside the range of numbers dfhunt "
                         f"computes with (magnitudes {float(MIN_MAGNITUDE):g} .. {float(MAX_MAGNITUDE):g}, or 0)")
    return d


def parse_range(text: str, name: str = "--amplitudes", *, max_points: int = MAX_RANGE_POINTS) -> np.ndarray:
    """Parse ``START:STOP:STEP`` (STOP included when on the grid) or a comma list.

    Grid points are computed in decimal arithmetic, so ``0.005:0.195:0.01`` is
    exactly 20 points.  The text is checked before numpy is imported, so a malformed
    value is refused at once; the number of points is computed from the three
    numbers (each within the float range) and refused beyond ``max_points`` before
    any point is made.  Points that collapse onto one float (a STEP below the float
    resolution at START) are refused too.
    """
    text = text.strip()
    if not text:
        raise ValueError(f"{name}: empty value; use START:STOP:STEP or a comma list")
    if ":" in text:
        parts = text.split(":")
        if len(parts) != 3:
            raise ValueError(f"{name}: {text!r} must be START:STOP:STEP (three numbers)")
        start, stop, step = (_range_number(p, name, text) for p in parts)
        if step <= 0:
            raise ValueError(f"{name}: STEP must be > 0; got {step}")
        if stop < start:
            raise ValueError(f"{name}: STOP ({stop}) must be >= START ({start})")
        # every operand is within 1e-300 .. 1e308, so the quotient is at most ~1e616: no
        # Decimal overflow, and it is compared before it becomes an int
        count = (stop - start) / step
        if count >= max_points:
            raise ValueError(f"{name}: {text!r} gives {_count_text(count)} points, more than the "
                             f"{max_points:,} allowed; use a larger STEP")
        n = int(count)
        values = [float(start + i * step) for i in range(n + 1)]
        if any(b <= a for a, b in zip(values, values[1:])):
            raise ValueError(f"{name}: STEP {step} is below the float resolution near {start}: grid "
                             "points would coincide; use a larger STEP")
    else:
        items = [p.strip() for p in text.split(",") if p.strip()]
        if len(items) > max_points:
            raise ValueError(f"{name}: {len(items):,} values, more than the {max_points:,} allowed")
        values = [parse_float(p, name) for p in items]
        if not values:
            raise ValueError(f"{name}: {text!r} holds no numbers")
        if not all(math.isfinite(v) for v in values):
            raise ValueError(f"{name}: values must be finite; got {text!r}")
    import numpy as np

    return np.array(values)


def _count_text(count: Decimal) -> str:
    """A point count for a message: exact below a billion, else as a power of ten."""
    return f"{int(count) + 1:,}" if count < 10**9 else f"about 1e{count.adjusted()}"


def parse_amplitudes(text: str, name: str = "--amplitudes") -> np.ndarray:
    """An amplitude grid (>= 0) from ``START:STOP:STEP`` or a comma list."""
    arr = parse_range(text, name)
    import numpy as np

    if np.any(arr < 0):
        raise ValueError(f"{name}: amplitudes must be >= 0; got {arr[arr < 0][0]}")
    return arr
