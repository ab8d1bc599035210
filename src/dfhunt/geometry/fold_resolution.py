"""Which folds of a diagram computed on a tabulated profile does the table resolve?

A tabulated pair (:class:`~dfhunt.geometry.tabulated.TabulatedProfile`) is
``Delta_r(y)`` interpolated linearly between grid points ``h`` apart: its shape
is known only to the scale ``h``, and a contact jump (a discontinuity of the
true ``Delta_r``) is a ramp one grid step wide.  A fold (``dV/dY = 0``) of a
diagram on such a table may be a property of the wheel-rail pair or of the
table's grid.  Interpolating the same table more finely changes nothing (it is
the same piecewise-linear function), so the test is to *recompute* the table on
finer grids (``h/2``, ``h/4``: :data:`REFINEMENTS`, e.g. the rigid contact of
the pair again) and follow each fold through them.

A fold of the base table is **resolved** when all of these hold, and otherwise
not resolved, with the first failing test as its reason:

1. it **persists**: every finer table has a fold of the same kind (maximum or
   minimum); each is matched to the nearest in amplitude of the previous table's
   match (a chain base -> h/2 -> h/4);
2. if its amplitude is within :data:`GRID_STEPS` grid steps of the centre (the
   describing function there averages ``Delta_r`` over a few table segments),
   it does **not move** on the first refinement: by at most
   :data:`MOVE_STEPS` grid steps in amplitude and :data:`SPEED_RTOL` in speed;
3. it **converges**: the second move is at most :data:`CONTRACTION` times the
   first, for speed and amplitude (first-order convergence halves it), unless
   the second move is already below the floor (:data:`SPEED_RTOL` of the speed,
   :data:`MOVE_STEPS` of the finest step);
4. it **stands out**: its speed differs from the neighbouring fold (or the Hopf
   point) along the branch by more than it moves under refinement.

The tolerances are relative to the table's own grid step, so the test is the
same in any length unit.

The **Hopf speed** of a table rests on its slope at ``y = 0`` (the centred conicity), which
a contact jump near the centre makes a property of the grid: :func:`classify_hopf` calls it
resolved when it moves by at most :data:`SPEED_RTOL` on both refinements; otherwise, when the
moves contract (by at most :data:`CONTRACTION`, like a fold's test 3), the value the tables
converge to is extrapolated geometrically from the three, and else it is not resolved at all.
"""

from __future__ import annotations

import numpy as np

__all__ = ["REFINEMENTS", "GRID_STEPS", "MOVE_STEPS", "SPEED_RTOL", "CONTRACTION",
           "table_grid_step", "classify_folds", "classify_hopf"]

#: Refinement factors of the table's grid step used to test a fold (h/2, h/4).
REFINEMENTS = (2, 4)
#: "Within a few grid steps": a fold at ``Y <= GRID_STEPS * h`` must not move on refinement.
GRID_STEPS = 3.0
#: A fold "moves" when its amplitude changes by more than this many grid steps ...
MOVE_STEPS = 0.25
#: ... or its speed by more than this fraction (also the floor of test 3).
SPEED_RTOL = 1e-3
#: Test 3: the second move must be at most this fraction of the first.
CONTRACTION = 0.6


def table_grid_step(profile) -> float:
    """Largest grid step (length unit) of a tabulated profile's ``y_grid``.

    Raises
    ------
    TypeError
        ``profile`` is not tabulated (no ``y_grid``): its folds need no table check.
    """
    y = getattr(profile, "y_grid", None)
    if y is None:
        raise TypeError(f"{type(profile).__name__} is not a tabulated profile (no `y_grid`); "
                        "only folds of a tabulated profile depend on a table's grid.")
    return float(np.max(np.diff(np.asarray(y, dtype=float))))


def _nearest(fold, candidates):
    same = [c for c in candidates if c[2] == fold[2]]
    return min(same, key=lambda c: abs(c[0] - fold[0])) if same else None


def _prominence(i, folds, hopf_speed):
    """Smallest speed difference of fold ``i`` to its neighbours along the branch (folds in
    amplitude order, the Hopf point before the first)."""
    order = sorted(range(len(folds)), key=lambda k: folds[k][0])
    pos = order.index(i)
    nb = [folds[order[pos + 1]][1]] if pos + 1 < len(order) else []
    if pos > 0:
        nb.append(folds[order[pos - 1]][1])
    elif np.isfinite(hopf_speed):
        nb.append(hopf_speed)
    return min((abs(folds[i][1] - v) for v in nb), default=np.inf)


def classify_folds(levels, steps, *, hopf_speed=np.nan, length_unit="", speed_unit=""):
    """Resolved or not, with the reason, for each fold of the base table (module docstring).

    Parameters
    ----------
    levels : sequence of sequences of (amplitude, speed, kind)
        The folds found on each table: ``levels[0]`` the base table, then the finer ones;
        amplitude (length), speed (length/time), kind ``'maximum'`` or ``'minimum'``.
    steps : sequence of float
        Grid step of each table (length), decreasing.
    hopf_speed : float, optional
        Hopf speed of the base diagram (length/time), the first fold's neighbour in test 4.
    length_unit, speed_unit : str
        Units named in the reasons.

    Returns
    -------
    list of (bool, str)
        ``(resolved, reason)`` per fold of ``levels[0]``, in its order.
    """
    levels = [[(float(a), float(v), str(k)) for a, v, k in lv] for lv in levels]
    steps = [float(s) for s in steps]
    if len(levels) != len(steps) or len(levels) < 3:
        raise ValueError("give the folds and grid steps of the base table and of at least two finer "
                         f"tables; got {len(levels)} fold lists and {len(steps)} steps.")
    if not all(s1 < s0 for s0, s1 in zip(steps, steps[1:])) or steps[-1] <= 0:
        raise ValueError(f"`steps` must be positive and decreasing; got {steps}.")
    L, S, h = length_unit, speed_unit, steps[0]
    out = []
    for i, f in enumerate(levels[0]):
        chain = [f]
        for lv in levels[1:]:
            m = _nearest(chain[-1], lv)
            if m is None:
                break
            chain.append(m)
        where = f"{f[1]:.2f} {S} at Y = {f[0]:.4g} {L} ({f[0] / h:.1f} grid steps of {h:.4g} {L})"
        if len(chain) < len(levels):
            out.append((False, f"not resolved: {where} has no {f[2]} on the table "
                               f"{steps[0] / steps[len(chain)]:g}x finer"))
            continue
        dA = [abs(b[0] - a[0]) for a, b in zip(chain, chain[1:])]
        dV = [abs(b[1] - a[1]) for a, b in zip(chain, chain[1:])]
        path = " -> ".join(f"{c[1]:.2f} {S} at {c[0]:.4g} {L}" for c in chain)
        fine = f"tables {', '.join(f'{steps[0] / s:g}x' for s in steps[1:])} finer: {path}"
        floor_v = SPEED_RTOL * abs(f[1])
        if f[0] <= GRID_STEPS * h and (dA[0] > MOVE_STEPS * h or dV[0] > floor_v):
            out.append((False, f"not resolved: {where} is within {GRID_STEPS:g} grid steps of the "
                               f"centre and moves under refinement ({fine})"))
            continue
        converges = all(
            (d2 <= CONTRACTION * d1 or d2 <= floor)
            for d, floor in ((dA, MOVE_STEPS * steps[-1]), (dV, floor_v))
            for d1, d2 in zip(d, d[1:]))
        if not converges:
            out.append((False, f"not resolved: {where} does not converge under refinement ({fine})"))
            continue
        prom = _prominence(i, levels[0], hopf_speed)
        if prom <= max(dV):
            out.append((False, f"not resolved: {where} differs from its neighbouring fold by "
                               f"{prom:.3g} {S}, less than it moves under refinement "
                               f"({max(dV):.3g} {S}; {fine})"))
            continue
        out.append((True, f"resolved: persists and converges ({fine})"))
    return out


def classify_hopf(speeds, steps, *, speed_unit: str = "", length_unit: str = "") -> tuple:
    """``(resolved, reason, refined)`` of a table's Hopf speed from its value on the base table
    and on the finer ones (module docstring).

    Parameters
    ----------
    speeds : sequence of float
        Hopf speed (length/time) on the base table, then on each finer table (NaN: none).
    steps : sequence of float
        Grid step of each table (length), decreasing.

    Returns
    -------
    resolved : bool or None
        None when the base table has no Hopf point.
    reason : str
        The speeds on every table and what they show ('' when resolved).
    refined : float
        The extrapolated limit when the speeds move but converge, else NaN.

    Examples
    --------
    >>> round(float(classify_hopf([140.622, 140.901, 140.969], [0.1, 0.05, 0.025])[2]), 2)
    140.99
    >>> classify_hopf([184.1, 184.1, 184.1], [0.1, 0.05, 0.025])
    (True, '', nan)
    """
    v = np.asarray(speeds, dtype=float)
    if v.size < 3 or not np.isfinite(v[0]):
        return None, "", np.nan
    on = ", ".join(f"{x:.2f}" for x in v)
    grid = ", ".join(f"{h:.3g}" for h in steps)
    said = f"{on} {speed_unit} on grid steps {grid} {length_unit}"
    if not np.all(np.isfinite(v)):
        return False, f"it does not persist on the finer tables ({said})", np.nan
    d = np.diff(v)
    if np.all(np.abs(d) <= SPEED_RTOL * abs(v[0])):
        return True, "", np.nan
    r = d[-1] / d[-2] if d[-2] else np.inf
    if 0 <= r <= CONTRACTION:
        refined = v[-1] + d[-1] * r / (1 - r)
        return False, (f"it moves with the table's grid ({said}), converging to about "
                       f"{refined:.2f} {speed_unit} (extrapolated)"), refined
    return False, (f"it does not converge as the table is refined ({said}): the centred "
                   "conicity is a property of the grid (a contact jump near y = 0?)"), np.nan
