"""Rolling-radius-difference tables ``Delta_r(y)``: the table, its reader, and the check
that a file is one (and not a wheel or rail profile).

Consumed by :mod:`.conicity` (equivalent conicity), :mod:`.tabulated` (tabulated profiles)
and :mod:`.contact` (a contact result's ``delta_r_table()``).
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..results import input_repr
from .._validation import check_positive
from ..units import length_factor

__all__ = [
    "DeltaRTable",
    "read_delta_r_table",
    "as_delta_r_table",
    "NotADeltaRTable",
    "profile_lookalike",
    "DELTA_R_MAX_SPAN_MM",
    "PROFILE_LOOKALIKE_MM",
]


@dataclass(frozen=True)
class DeltaRTable:
    """A rolling-radius-difference function ``Delta_r(y)`` on a grid.

    Between grid points ``Delta_r`` is interpolated linearly; outside the grid
    it is undefined.

    Parameters
    ----------
    y : array_like
        Lateral displacement of the wheelset (length unit), strictly increasing.
    delta_r : array_like
        ``Delta_r = r_right - r_left`` (length unit) at ``y``.
    length_unit : str, default 'mm'
    name : str, default ''

    Examples
    --------
    >>> t = DeltaRTable.cone(0.2, 8.0)          # Delta_r = 2 * 0.2 * y on |y| <= 8 mm
    >>> float(t(2.5)), t.y_range
    (1.0, (-8.0, 8.0))
    """

    __repr__ = input_repr
    def _repr_units(self):
        return {"y": self.length_unit, "delta_r": self.length_unit}

    y: np.ndarray
    delta_r: np.ndarray
    length_unit: str = "mm"
    name: str = ""

    def __post_init__(self):
        y = np.array(self.y, dtype=float).ravel()
        d = np.array(self.delta_r, dtype=float).ravel()
        if y.shape != d.shape:
            raise ValueError(f"`y` and `delta_r` must have the same length; got {y.size} and {d.size}.")
        if y.size < 3:
            raise ValueError(f"a Delta_r table needs at least 3 points; got {y.size}.")
        if not (np.all(np.isfinite(y)) and np.all(np.isfinite(d))):
            raise ValueError("`y` and `delta_r` must be finite; remove NaN/inf rows from the table.")
        dy = np.diff(y)
        if np.any(dy <= 0):
            i = int(np.flatnonzero(dy <= 0)[0]) + 1
            what = "repeats" if dy[i - 1] == 0 else "is smaller than"
            raise ValueError(
                f"`y` must be strictly increasing; y[{i}] = {y[i]:g} {what} y[{i - 1}] = {y[i - 1]:g}. "
                "Sort the table and remove duplicate rows."
            )
        y.flags.writeable = False
        d.flags.writeable = False
        object.__setattr__(self, "y", y)
        object.__setattr__(self, "delta_r", d)

    @classmethod
    def cone(cls, conicity: float, half_range: float, step: float = 0.1, *,
             length_unit: str = "mm") -> "DeltaRTable":
        """The table of two cones of conicity ``conicity``: ``Delta_r = 2 conicity y``."""
        g = check_positive(conicity, "conicity")
        h = check_positive(half_range, "half_range", length_unit)
        s = check_positive(step, "step", length_unit)
        n = int(round(h / s))
        y = np.linspace(-n * s, n * s, 2 * n + 1)
        return cls(y, 2.0 * g * y, length_unit, f"cone:{g:g}")

    @property
    def y_range(self) -> tuple[float, float]:
        """``(min y, max y)`` of the table (length unit)."""
        return float(self.y[0]), float(self.y[-1])

    def __call__(self, y):
        """``Delta_r`` at ``y`` by linear interpolation; NaN outside the table."""
        yq = np.asarray(y, dtype=float)
        out = np.interp(yq, self.y, self.delta_r)
        return np.where((yq < self.y[0]) | (yq > self.y[-1]), np.nan, out)

    def to_length_unit(self, unit: str) -> "DeltaRTable":
        """The same table in another length unit (``'mm'``, ``'m'``, ``'ft'``, ``'in'``)."""
        from ..units import length_factor

        s = length_factor(self.length_unit, unit)
        return DeltaRTable(self.y * s, self.delta_r * s, unit, self.name)

    def to_dict(self) -> dict:
        """JSON-safe description."""
        return {"name": self.name, "y": self.y.tolist(), "delta_r": self.delta_r.tolist(),
                "units": {"y": self.length_unit, "delta_r": self.length_unit}}


def read_delta_r_table(path, *, unit: str = "mm", name: str | None = None) -> DeltaRTable:
    """Read a two-column ``y, delta_r`` file (mm by default).

    ``#`` lines are comments; one non-numeric header line (e.g. ``y_mm,delta_r_mm``)
    is skipped; separators may be commas, semicolons or whitespace — the format of
    the EN 15302 reference files.  A table with more columns whose header names ``y`` and
    ``delta_r`` (the CSV or text table ``dfhunt contact`` writes) gives those two columns, on
    the rows its ``valid`` column marks valid.

    Raises
    ------
    ValueError
        Missing file, a malformed line (line number given), unsorted or duplicate ``y``; a
        table read in mm whose ``y`` spans less than :data:`DELTA_R_MIN_SPAN_MM` (metres,
        most likely: the message says ``unit='m'``).
    """
    path = Path(path)
    if not path.is_file():
        raise ValueError(f"Delta_r file {str(path)!r} not found.")
    if unit not in ("mm", "m"):
        raise ValueError(f"`unit` must be 'mm' or 'm'; got {unit!r}.")
    text = path.read_text(errors="replace")
    if re.search(r"^\s*(header|spline|point)\.begin", text, re.M | re.I):
        t = re.search(r"^\s*type\s*=\s*([01])", text, re.M)
        kind = {"0": "rail", "1": "wheel"}.get(t.group(1) if t else "", "wheel or rail")
        raise NotADeltaRTable(path, f"it looks like a {kind} profile (SIMPACK header and point blocks)")
    rows = _named_columns(text, path)
    header_seen = False
    num = r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?"
    for lineno, raw in enumerate(() if rows else text.splitlines(), 1):
        line = raw.strip()
        if not line or line.startswith("#"):
            continue
        parts = [p for p in re.split(r"[\s,;]+", line) if p]
        if len(parts) < 2 or not all(re.fullmatch(num, p) for p in parts[:2]):
            if not header_seen and not rows:
                header_seen = True
                continue
            raise ValueError(f"{path}: line {lineno} is not two numbers 'y, delta_r': {line[:60]!r}.")
        if len(parts) > 2:
            raise ValueError(f"{path}: line {lineno} has {len(parts)} columns; a Delta_r table has exactly "
                             f"two, y and delta_r: {line[:60]!r}.")
        rows.append((float(parts[0]), float(parts[1])))
    if not rows:
        raise ValueError(f"{path}: no data rows found (expected two columns y, delta_r).")
    arr = np.asarray(rows)
    f = length_factor(unit, "mm")
    looks = profile_lookalike(arr[:, 0] * f, arr[:, 1] * f)
    if looks:
        raise NotADeltaRTable(path, looks)
    span = float(np.ptp(arr[:, 0]) * f)
    if unit == "mm" and len(rows) > 1 and span < DELTA_R_MIN_SPAN_MM:
        raise ValueError(f"{path}: y spans only {span:g} mm, where a wheelset's Delta_r table spans "
                         f"several mm (the amplitudes of interest are 1 .. 10 mm): the numbers look "
                         "like metres; pass unit='m'.")
    return DeltaRTable(arr[:, 0] * f, arr[:, 1] * f, "mm", name if name is not None else path.stem)


#: Words of a ``valid`` column that mark a row as valid (CSV ``true``, the text table's ``yes``).
_VALID_WORDS = {"true", "yes", "1"}


def _named_columns(text: str, path) -> list:
    """``[(y, delta_r), ...]`` from a table whose header names its columns, among them ``y`` and
    ``delta_r`` (what ``dfhunt contact`` writes, as CSV or as its text table): the rows whose
    ``valid`` column (if any) says so; ``[]`` when the file is no such table."""
    lines = [ln.strip() for ln in text.splitlines() if ln.strip() and not ln.strip().startswith("#")]
    if not lines:
        return []
    comma = "," in lines[0]
    split = (lambda ln: [p.strip() for p in ln.split(",")]) if comma else str.split
    head = split(lines[0])
    if len(head) <= 2 or "y" not in head or "delta_r" not in head:
        return []
    iy, idr = head.index("y"), head.index("delta_r")
    iv = head.index("valid") if "valid" in head else None
    rows = []
    for k, line in enumerate(lines[1:], 2):
        parts = split(line)
        if not comma and parts and parts[0].startswith("["):
            continue  # the text table's units row
        try:
            y, dr = float(parts[iy]), float(parts[idr])
        except (IndexError, ValueError):
            raise ValueError(f"{path}: data row {k} has no numbers in its y and delta_r columns: "
                             f"{line[:60]!r}.") from None
        if (iv is None or (len(parts) > iv and parts[iv].lower() in _VALID_WORDS)) and dr == dr:
            rows.append((y, dr))
    if not rows:
        raise ValueError(f"{path}: a table with columns y and delta_r, but no valid row.")
    return rows


class NotADeltaRTable(ValueError):
    """A file given as a ``Delta_r`` table looks like something else (a wheel or rail profile).

    Attributes
    ----------
    path : str
    looks_like : str
        What the file looks like, and why.
    """

    def __init__(self, path, looks_like: str):
        self.path, self.looks_like = str(path), looks_like
        super().__init__(f"{path}: not a Delta_r table: {looks_like}. {_USE_AS_PROFILE}")


_USE_AS_PROFILE = ("Use it as a profile: CLI --wheel FILE --rail FILE (dfhunt contact / conicity); "
                   "Python read_profile() and contact_geometry()")
#: Widest lateral range (mm) of a plausible Delta_r table: the wheelset's lateral displacement
#: stays within about +-30 mm (flange contact at about +-10 mm); profiles span 60-150 mm.
DELTA_R_MAX_SPAN_MM = 60.0
#: Narrowest lateral range (mm) of a plausible Delta_r table read in mm: a narrower one is
#: most likely in metres (EN 15302 amplitudes run from 1 to 10 mm; a metre table spans ~0.02).
DELTA_R_MIN_SPAN_MM = 1.0
#: How far (mm) a two-column function must climb back up from an interior minimum (or fall from
#: an interior maximum) towards the table's end to look like a wheel flange (a rail head).
PROFILE_LOOKALIKE_MM = 5.0


def profile_lookalike(y, v) -> str:
    """Why two columns ``y, v`` (mm) look like a wheel or rail profile rather than ``Delta_r(y)``.

    ``Delta_r`` of a wheel-rail pair grows with ``y`` (its extremes are at the table's ends,
    small wiggles of a hollow wheel aside) over a lateral range of a few tens of mm.  A wheel
    profile dips at its flange and climbs back towards the flange back; a rail profile has its
    head's top inside the data; both span 60-150 mm.  Returns ``''`` when nothing suggests a
    profile.

    >>> y = np.linspace(-70, 65, 136)
    >>> profile_lookalike(y, np.where(y < -40, -28 + (y + 55) ** 2 / 8, 0.025 * -y))[:27]
    'it looks like a wheel profi'
    >>> profile_lookalike(np.linspace(-8, 8, 17), 0.1 * np.linspace(-8, 8, 17))
    ''
    """
    y = np.asarray(y, dtype=float)
    v = np.asarray(v, dtype=float)
    if y.size < 3 or not (np.all(np.isfinite(y)) and np.all(np.isfinite(v))):
        return ""
    order = np.argsort(y, kind="stable")
    y, v = y[order], v[order]
    span = float(y[-1] - y[0])
    i, j = int(np.argmin(v)), int(np.argmax(v))
    back_up = float(v[0] - v[i])  # climb from an interior minimum back to the low-y end
    back_down = min(float(v[j] - v[0]), float(v[j] - v[-1]))  # fall from an interior maximum
    rng = float(v.max() - v.min())
    wide = f"y spans {span:.4g} mm (a wheelset's lateral displacement stays within about +-30 mm)"
    if back_up >= PROFILE_LOOKALIKE_MM and back_up >= 0.25 * rng:
        return (f"it looks like a wheel profile: the second column dips {back_up:.4g} mm below its "
                f"low-y end at y = {y[i]:.4g} mm (a flange) and rises to {v[-1]:.4g} mm at the other "
                f"end" + (f"; {wide}" if span > DELTA_R_MAX_SPAN_MM else ""))
    if back_down >= PROFILE_LOOKALIKE_MM and back_down >= 0.25 * rng:
        return (f"it looks like a rail profile: the second column peaks inside the data (y = "
                f"{y[j]:.4g} mm) and falls {back_down:.4g} mm or more to both ends (a rail head)"
                + (f"; {wide}" if span > DELTA_R_MAX_SPAN_MM else ""))
    if span > DELTA_R_MAX_SPAN_MM:
        return f"{wide}: it looks like a wheel or rail profile"
    return ""


def as_delta_r_table(delta_r) -> DeltaRTable:
    """``delta_r`` as a :class:`DeltaRTable`: a table, a ``(y, delta_r)`` pair (mm) or an object
    with ``delta_r_table()`` (``ContactGeometry``, ``TabulatedProfile``)."""
    if isinstance(delta_r, DeltaRTable):
        return delta_r
    if hasattr(delta_r, "delta_r_table"):
        return delta_r.delta_r_table()
    if isinstance(delta_r, (tuple, list)) and len(delta_r) == 2:
        return DeltaRTable(delta_r[0], delta_r[1])
    raise ValueError(
        "`delta_r` must be a DeltaRTable, a (y, delta_r) pair of arrays (mm), or an object with "
        f"delta_r_table() (ContactGeometry, TabulatedProfile); got {type(delta_r).__name__}."
    )
