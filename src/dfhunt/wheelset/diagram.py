"""The bifurcation diagram as a result, and the one kernel that reads its features off ``V(Y)``.

Every amplitude ``Y`` of a grid gives the speed ``V(Y)`` at which a cycle of that amplitude
exists (any route of :mod:`.speed_at_amplitude`, or the closed form of a whole parameter
family at once).  :func:`diagram_features` reads the diagram's features off those arrays —
for one model (a family of shape ``()``) and for a family alike, vectorized over the
members:

* the stability of every row from the slope of ``V(Y)`` (``dV/dY > 0``: stable; forward
  difference at ``Y = 0``, where ``V`` is even in ``Y``, centred elsewhere);
* the folds ``dV/dY = 0`` at the sign changes of consecutive differences, refined as roots
  of the centred derivative (:func:`~dfhunt.engine.roots.grouped_bracketed_roots`: every
  member iterates exactly as it would alone);
* the branches (maximal runs of valid rows of one stability), the Hopf point ``V(0)`` and its
  kind;
* the speeds of the diagram, :class:`DiagramSpeeds` — **the one place that decides what the
  fold speed and the lowest speed are**: the fold speed is the highest speed with a cycle
  inside the validity (the highest of the Hopf point, the maximum folds and the last valid
  row, ties to the first), the lowest speed the lowest of the Hopf point, the minimum folds
  and the last valid row.  Where a saturated-creep harmonic balance ends inside the validity
  (:attr:`BifurcationDiagram.balance_end`) its last valid row is neither: it is left out, and
  a stable branch rising to that end with no maximum has no fold speed (NaN, ``fold_at`` is
  :data:`BALANCE_END_AT`).

:class:`BifurcationDiagram` is the result of one diagram, :class:`Fold` one fold.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import ClassVar, Mapping

import numpy as np

from ..engine.roots import BRACKET_MAXITER, grouped_bracketed_roots
from ..results import SPEED_KEYS, RecordResult, SpeedFields, TabularResult, describe_blocks, to_jsonable
from .creep import describe_creep
from .model import HuntingModel, ModelParts
from .parameters import WheelsetParameters

__all__ = ["Fold", "BifurcationDiagram", "DiagramSpeeds", "diagram_features", "ROW_KEYS",
           "BALANCE_END_AT", "FOLD_SLOPE_REL_STEP", "DIAGRAM_FOLD_XTOL_REL", "OUTSIDE_VALIDITY_REASON"]

#: The reason of a diagram row beyond the profile's validity interval (every route's wording
#: starts with it); a saturated-creep diagram whose valid rows end for any other reason has a
#: balance end (:attr:`BifurcationDiagram.balance_end`).
OUTSIDE_VALIDITY_REASON = "outside the profile's validity interval"

#: Step of the central difference of ``V(Y)`` whose root locates a fold, as a fraction of
#: the amplitude grid's span.
FOLD_SLOPE_REL_STEP = 1e-6
#: Relative amplitude tolerance of the folds of the describing-function diagram (the exact
#: orbits' fold, :func:`~dfhunt.wheelset.speed_branch.fold_orbit`, has its own).
DIAGRAM_FOLD_XTOL_REL = 1e-10


@dataclass(frozen=True, repr=False)
class Fold(RecordResult):
    """A fold (saddle-node of cycles) of the bifurcation diagram: ``dV/dY = 0``.

    Attributes
    ----------
    amplitude : float
        Lateral amplitude (length).
    speed : float
        Speed (length/time): a local maximum or minimum of ``V(Y)``.
    frequency : float
        Cycle frequency there (rad/time).
    kind : str
        ``'maximum'`` (cycles exist only below this speed nearby) or ``'minimum'``.
    units : Mapping[str, str]
        Units of ``amplitude``, ``speed`` and ``frequency`` (the preset's).
    resolved : bool or None
        On a tabulated profile, whether the table's grid resolves the fold
        (:mod:`dfhunt.geometry.fold_resolution`, set by
        :func:`dfhunt.wheelset.fold_check.check_fold_resolution`); None: not checked.
    resolution : str
        Why (empty when not checked).
    """

    amplitude: float
    speed: float
    frequency: float
    kind: str
    units: Mapping[str, str] = field(default_factory=dict, repr=False, compare=False)
    resolved: bool | None = None
    resolution: str = ""


def fold_units(length: str, time: str) -> dict[str, str]:
    """Units of a :class:`Fold`'s fields for a preset in ``length`` and ``time``."""
    return {"amplitude": length, "speed": f"{length}/{time}", "frequency": f"rad/{time}"}


@dataclass(frozen=True, repr=False)
class BifurcationDiagram(ModelParts, TabularResult):
    """Result of :func:`~dfhunt.wheelset.bifurcation.bifurcation_diagram`: limit-cycle amplitude against speed.

    One row per amplitude of the grid; the branch through the rows is the curve
    ``V(Y)`` (the speed at which a cycle of amplitude ``Y`` exists).

    Attributes
    ----------
    amplitude : ndarray
        Lateral amplitude ``Y`` (length).
    speed : ndarray
        Speed ``V(Y)`` (length/time); NaN where ``valid`` is False.
    frequency : ndarray
        Cycle frequency (rad/time).
    stable : ndarray of bool
        ``dV/dY > 0`` (module docstring).
    branch : ndarray of int
        Index of the branch (maximal run of valid rows of one stability), -1 if invalid.
    valid : ndarray of bool
    reason : ndarray of str
    hopf_speed : float
        ``V(0)``: the linear critical speed of the quasi-linear model at zero amplitude
        (length/time), where the cycles are born (Hopf bifurcation).
    hopf_frequency : float
        Frequency there (rad/time).
    hopf_kind : str
        ``'supercritical'`` (stable small cycles above ``hopf_speed``), ``'subcritical'``,
        ``'undetermined'`` (no cycle found at the grid's first amplitude above 0, so no slope of
        ``V(Y)`` there) or ``'none'`` (no Hopf point).
    folds : tuple of Fold
    lowest_speed : float
        Lowest speed at which a limit cycle exists with amplitude inside the grid's
        valid range (length/time) — below it the wheelset has no hunting cycle.
    lowest_speed_amplitude : float
        Its amplitude (length).
    lowest_speed_at : str
        ``'hopf'``, ``'fold'`` or ``'validity limit'``.
    speed_table : tuple of dict
        For each requested speed (``speeds=``): ``{"speed", "amplitude", "frequency",
        "stable"}`` with one entry per cycle at that speed (amplitudes ascending),
        refined on the route's own equation, with the centred wheelset's linear
        stability and what the cycles mean (``"centre_stable"``, ``"regime"``,
        ``"verdict"``: :mod:`dfhunt.wheelset.verdict`); empty without ``speeds``.
    regimes : tuple of dict
        The speed ranges of each regime (``{"from", "to", "regime",
        "centre_stable", "description"}``, length/time; the last ``to`` is inf):
        :func:`dfhunt.wheelset.verdict.regime_ranges`.
    method : str
        Route of ``V(Y)``.
    conicity_df : str
        Name of the conicity describing function.
    model : HuntingModel
        The model of the diagram (:class:`~dfhunt.wheelset.model.HuntingModel`); ``params``,
        ``profile``, ``lateral_blocks`` and ``creep`` (its creep law and friction coefficient)
        are its parts, as properties.
    units : Mapping[str, str]
    speeds : DiagramSpeeds
        The diagram's speeds (Hopf, fold, lowest), each with its amplitude and where it lies:
        :func:`diagram_features`, the one rule of what a fold speed is.
    hopf_resolved : bool or None
        On a tabulated profile, whether the table's grid resolves the Hopf speed (it rests on
        the table's slope at ``y = 0``; set by
        :func:`dfhunt.wheelset.fold_check.check_fold_resolution`,
        :func:`dfhunt.geometry.fold_resolution.classify_hopf`); None: not checked.
    hopf_resolution : str
        Why, with the Hopf speed on every table (empty when not checked).
    hopf_speed_refined : float
        The Hopf speed the finer tables converge to (length/time, extrapolated from the three
        tables) when the check found it moving but converging; NaN otherwise.
    balance_end : dict or None
        Where a saturated-creep harmonic balance stops finding cycles inside the profile's
        validity (property; ``to_dict()["balance_end"]``): ``{"amplitude"`` (length),
        ``"speed"`` (length/time, grid-dependent: the last rows climb steeply),
        ``"stable"``, ``"reason"}``; None with linear creep and when the valid rows end at the
        validity limit or the grid's end.
    """

    amplitude: np.ndarray
    speed: np.ndarray
    frequency: np.ndarray
    stable: np.ndarray
    branch: np.ndarray
    valid: np.ndarray
    reason: np.ndarray
    hopf_speed: float
    hopf_frequency: float
    hopf_kind: str
    folds: tuple
    lowest_speed: float
    lowest_speed_amplitude: float
    lowest_speed_at: str
    method: str
    conicity_df: str
    model: HuntingModel = field(repr=False)
    speed_table: tuple = ()
    units: Mapping[str, str] = field(default_factory=dict)
    regimes: tuple = ()
    speeds: DiagramSpeeds = field(default=None, repr=False, compare=False)
    hopf_resolved: bool | None = field(default=None, repr=False)
    hopf_resolution: str = field(default="", repr=False)
    hopf_speed_refined: float = field(default=math.nan, repr=False)

    _columns: ClassVar[tuple[str, ...]] = (
        "amplitude", "speed", "frequency", "stable", "branch", "valid", "reason",
    )

    @property
    def speed_window(self):
        """``(min, max)`` of the requested speeds (length/time), or None."""
        if not self.speed_table:
            return None
        v = [row["speed"] for row in self.speed_table]
        return (min(v), max(v))

    @property
    def branches(self) -> tuple:
        """``(amplitude, speed, stable)`` arrays of every branch, in amplitude order."""
        out = []
        for b in range(int(self.branch.max()) + 1 if self.branch.size else 0):
            m = self.branch == b
            out.append((self.amplitude[m], self.speed[m], bool(self.stable[m][0])))
        return tuple(out)

    @property
    def balance_end(self) -> dict | None:
        """The last valid row when a saturated-creep balance ends inside the validity, else None.

        The end is the last valid row ``k`` when a row ``k + 1`` exists whose reason is not
        :data:`OUTSIDE_VALIDITY_REASON` (the balance finds a cycle of that amplitude at no
        speed: docs/creep.md).  Linear creep has no balance end (its routes are left as they
        are).  ``speed`` is the speed of that row, which depends on the amplitude grid: it
        is where the computation stopped, not a speed of the wheelset.
        """
        creep = self.creep
        if creep is None or creep.is_linear:
            return None
        valid = np.asarray(self.valid, dtype=bool)
        last = np.flatnonzero(valid)
        if last.size == 0 or last[-1] == valid.size - 1:
            return None
        k = int(last[-1])
        why = str(self.reason[k + 1])
        if why.startswith(OUTSIDE_VALIDITY_REASON):
            return None
        return {"amplitude": float(self.amplitude[k]), "speed": float(self.speed[k]),
                "stable": bool(self.stable[k]), "reason": why or "no cycle found"}

    @property
    def unresolved_folds(self) -> tuple:
        """The folds flagged ``resolved=False`` (:func:`~dfhunt.wheelset.fold_check.check_fold_resolution`)."""
        return tuple(f for f in self.folds if getattr(f, "resolved", None) is False)

    @property
    def regimes_note(self) -> str:
        """What the regimes leave out: the folds the contact table does not resolve, with their
        count and reasons (``''`` when the folds are unchecked or all resolved)."""
        left = self.unresolved_folds
        if not left:
            return ""
        u = self.units.get("speed", "")
        why = "; ".join(f"{f.kind} {f.speed:.2f} {u}: {f.resolution}" for f in left)
        return (f"{len(left)} fold(s) not resolved by the contact table left out of the regimes "
                f"(no range ends at them; a range whose regime changes at them is "
                f"'unresolved'): {why}")

    def _metadata(self):
        note = {"regimes_note": self.regimes_note} if self.unresolved_folds else {}
        if self.hopf_resolved is not None:  # checked against finer tables (fold_check)
            note.update(hopf_resolved=self.hopf_resolved, hopf_resolution=self.hopf_resolution,
                        hopf_speed_refined=to_jsonable(self.hopf_speed_refined))
        return {
            "hopf_speed": to_jsonable(self.hopf_speed), "hopf_frequency": to_jsonable(self.hopf_frequency),
            "hopf_kind": self.hopf_kind, "folds": [f.to_dict() for f in self.folds],
            "lowest_speed": to_jsonable(self.lowest_speed),
            "lowest_speed_amplitude": to_jsonable(self.lowest_speed_amplitude),
            "lowest_speed_at": self.lowest_speed_at, "method": self.method,
            "conicity_df": self.conicity_df, "speed_table": to_jsonable(list(self.speed_table)),
            "regimes": to_jsonable(list(self.regimes)), **note,
            "balance_end": to_jsonable(self.balance_end),
            "params": self.params.to_dict(),
            "profile": self.profile.to_dict() if hasattr(self.profile, "to_dict") else str(self.profile),
            "lateral_blocks": describe_blocks(self.lateral_blocks),
            "creep": describe_creep(self.creep),
        }

    def plot(self, ax=None, **kwargs):
        """Amplitude against speed; see :func:`dfhunt.plotting.bifurcation.bifurcation_plot`."""
        from ..plotting.bifurcation import bifurcation_plot

        return bifurcation_plot(self, ax=ax, **kwargs)



#: The speeds of a diagram as one row (a study's rows, an assessment's columns, a fleet's row),
#: in the order of its tables: :meth:`DiagramSpeeds.row`.
ROW_KEYS = SPEED_KEYS  # the fields of SpeedFields
#: ``fold_at`` of a saturated-creep diagram whose stable branch rises to where its harmonic
#: balance ends (no maximum): its fold speed is NaN (module docstring).
BALANCE_END_AT = "balance end"
#: Where a speed of the diagram lies: codes of the ``*_at`` arrays.
_AT = np.array(["hopf", "fold", "validity limit", "none"])


@dataclass(frozen=True, eq=False)
class DiagramSpeeds(SpeedFields):
    """The speeds of one bifurcation diagram (scalars) or of a family of them (arrays of its shape).

    Attributes
    ----------
    hopf_speed, hopf_frequency : float or ndarray
        ``V(0)`` (length/time) and its frequency (rad/time); NaN without a Hopf point.
    hopf_kind : str or ndarray of str
        ``'supercritical'``, ``'subcritical'``, ``'undetermined'`` or ``'none'``.
    fold_speed, fold_amplitude, fold_frequency : float or ndarray
        The highest speed with a limit cycle inside the validity (length/time), its amplitude
        (length) and frequency (rad/time) — the module docstring's rule.
    fold_at : str or ndarray of str
        ``'fold'``, ``'hopf'``, ``'validity limit'``, :data:`BALANCE_END_AT` or ``'none'``.
    lowest_speed, lowest_speed_amplitude : float or ndarray
        The lowest speed with a limit cycle inside the validity (length/time), its amplitude.
    lowest_speed_at : str or ndarray of str
        ``'hopf'``, ``'fold'``, ``'validity limit'`` or ``'none'``.
    balance_end_amplitude, balance_end_speed : float or ndarray
        Where a saturated harmonic balance ends inside the validity (length, length/time, the
        latter grid-dependent); NaN where it does not.
    """

    hopf_frequency: object
    fold_frequency: object
    balance_end_amplitude: object
    balance_end_speed: object

    def __eq__(self, other):
        """Equal field by field, NaN equal to NaN (a missing speed is the same missing speed)."""
        if not isinstance(other, DiagramSpeeds):
            return NotImplemented
        def same(a, b):
            a, b = np.asarray(a), np.asarray(b)
            return a.shape == b.shape and np.array_equal(a, b, equal_nan=a.dtype.kind == "f" == b.dtype.kind)
        return all(same(getattr(self, f), getattr(other, f)) for f in self.__dataclass_fields__)

    __hash__ = None

    def __getitem__(self, index) -> "DiagramSpeeds":
        """The speeds of one member (python floats and str) of a family's record."""
        def one(v):
            x = np.asarray(v)[index]
            return str(x) if x.dtype.kind in "US" else float(x)
        return DiagramSpeeds(**{f: one(getattr(self, f)) for f in self.__dataclass_fields__})

    @classmethod
    def stack(cls, records, shape=None) -> "DiagramSpeeds":
        """The speeds of several single diagrams as one record of arrays (of ``shape``)."""
        out = {}
        for f in cls.__dataclass_fields__:
            a = np.array([getattr(r, f) for r in records])
            out[f] = a if shape is None else a.reshape(shape)
        return cls(**out)

    def row(self) -> dict:
        """:data:`ROW_KEYS` of a single diagram's speeds (floats and str): :meth:`speed_row`."""
        return self.speed_row()


def _pick(member, speed, amplitude, frequency, at, order, n, largest):
    """Per member: the candidate of least (or largest) speed, ties to the lowest ``order``.

    Returns ``speed, amplitude, frequency, at`` arrays of length ``n`` (NaN / 'none'
    for a member without a candidate).  NaN speeds never win.
    """
    key = np.where(np.isfinite(speed), -speed if largest else speed, np.inf)
    o = np.lexsort((order, key, member))
    first = np.ones(o.size, dtype=bool)
    first[1:] = member[o][1:] != member[o][:-1]
    sel = o[first & np.isfinite(key[o])]
    out_v, out_y, out_w = (np.full(n, np.nan) for _ in range(3))
    out_at = np.full(n, 3)
    m = member[sel]
    out_v[m], out_y[m], out_w[m], out_at[m] = speed[sel], amplitude[sel], frequency[sel], at[sel]
    return out_v, out_y, out_w, _AT[out_at]


def _slope_stability(V, valid):
    """``stable`` rows and the differences ``dV`` of every member (forward at 0, centred inside)."""
    n = V.shape[1]
    dV = np.diff(V, axis=-1)
    slope = np.empty_like(V)
    slope[:, 0] = dV[:, 0] if n > 1 else np.nan
    slope[:, -1] = dV[:, -1] if n > 1 else np.nan
    slope[:, 1:-1] = np.where(np.isfinite(dV[:, :-1] + dV[:, 1:]), dV[:, :-1] + dV[:, 1:],
                              np.where(np.isfinite(dV[:, 1:]), dV[:, 1:], dV[:, :-1]))
    return valid & (slope > 0), dV


def _refined_folds(Y, dV, speed_at):
    """Members, amplitudes, speeds, frequencies and maximum flags of every fold, refined at once."""
    fin = np.isfinite(dV[:, :-1]) & np.isfinite(dV[:, 1:])
    fm, fk = np.nonzero(fin & (np.sign(dV[:, :-1]) * np.sign(dV[:, 1:]) < 0))
    fk = fk + 1
    yf = vf = wf = np.zeros(0)
    if fm.size:
        h = FOLD_SLOPE_REL_STEP * float(Y[-1] - Y[0])

        def deriv(y, idx):
            m = fm[idx]
            if hasattr(speed_at, "slope"):  # dV/dY from the route itself (e.g. its converged Jacobian)
                return speed_at.slope(y, m)
            if getattr(speed_at, "elementwise", False):  # both sides in one evaluation
                v = speed_at(np.concatenate([y + h, y - h]), np.concatenate([m, m]))[0]
                return (v[:m.size] - v[m.size:]) / (2 * h)
            return (speed_at(y + h, m)[0] - speed_at(y - h, m)[0]) / (2 * h)

        lo, hi = Y[fk - 1], Y[fk + 1]
        lo = np.maximum(lo, h)
        every = np.arange(fm.size)
        if getattr(speed_at, "elementwise", False) and not hasattr(speed_at, "slope"):  # one call
            ends = deriv(np.concatenate([lo, hi]), np.concatenate([every, every]))
            flo, fhi = ends[:fm.size], ends[fm.size:]
        else:
            flo, fhi = deriv(lo, every), deriv(hi, every)
        yf = grouped_bracketed_roots(deriv, lo, hi, flo, fhi, xtol_rel=DIAGRAM_FOLD_XTOL_REL,
                                     maxiter=BRACKET_MAXITER, groups=fm)
        vf, wf = speed_at(yf, fm)
    return fm, yf, vf, wf, dV[fm, fk - 1] > 0


def _balance_ends(valid, reason, saturated):
    """Per member: whether its valid rows end inside the validity for another reason (a balance end)."""
    F, n = valid.shape
    has_row = valid.any(axis=1)
    k_last = n - 1 - np.argmax(valid[:, ::-1], axis=1)
    if not saturated or reason is None:
        return np.zeros(F, dtype=bool), k_last, has_row
    nxt = np.minimum(k_last + 1, n - 1)
    why = np.asarray(reason).astype(str)[np.arange(F), nxt]
    outside = np.char.startswith(why, OUTSIDE_VALIDITY_REASON)
    return has_row & (k_last < n - 1) & ~outside, k_last, has_row


def diagram_features(Y, V, W, valid, speed_at, *, reason=None, saturated: bool = False,
                     units=None) -> dict:
    """Stability, branches, folds and speeds of ``F`` diagrams ``V(Y)`` at once (module docstring).

    Parameters
    ----------
    Y : ndarray, shape (n,)
        Amplitude grid from 0 (length).
    V, W : ndarray, shape (F, n)
        ``V(Y)`` (length/time) and the frequency (rad/time) of every member, NaN where invalid.
    valid : ndarray of bool, shape (F, n)
    speed_at : callable ``speed_at(y, members) -> (V, W)``
        The route at amplitudes ``y`` of members ``members`` (1-D arrays of equal length).
        With an attribute ``elementwise = True`` (each entry depends on its own amplitude only,
        as in the closed form) the fold refinement evaluates both sides of its central
        difference in one call; with an attribute ``slope(y, members) -> dV/dY`` the folds are
        refined as roots of that derivative instead of the central difference.
    reason : ndarray of str, shape (F, n), optional
        The rows' reasons, to tell a balance end from the validity limit.
    saturated : bool, default False
        Whether the route is a saturated-creep harmonic balance (which may end inside the validity).
    units : Mapping[str, str], optional
        Units of the folds' ``amplitude``, ``speed`` and ``frequency``.

    Returns
    -------
    dict
        ``stable``, ``branch`` (F, n); ``folds`` (F lists of :class:`Fold`); ``speeds`` (a
        :class:`DiagramSpeeds` of arrays of shape (F,)); ``balance_end`` (bool, F).
    """
    F, n = V.shape
    stable, dV = _slope_stability(V, valid)
    fm, yf, vf, wf, maxima = _refined_folds(Y, dV, speed_at)
    folds = [[] for _ in range(F)]
    for m, y, v, w, mx in zip(fm, yf, vf, wf, maxima):  # bookkeeping over the (few) folds found
        folds[m].append(Fold(float(y), float(v), float(w), "maximum" if mx else "minimum",
                             units=dict(units or {})))
    starts = valid & np.concatenate([np.ones((F, 1), dtype=bool),
                                     ~valid[:, :-1] | (stable[:, 1:] != stable[:, :-1])], axis=1)
    branch = np.where(valid, np.cumsum(starts, axis=1) - 1, -1)
    v0 = valid[:, 0]
    hopf_v = np.where(v0, V[:, 0], np.nan)
    hopf_w = np.where(v0, W[:, 0], np.nan)
    # the kind is the sign of dV/dY at the Hopf point: undetermined without the next row
    known = v0 & valid[:, 1] if n > 1 else np.zeros(F, dtype=bool)
    hopf_kind = np.where(known, np.where(stable[:, 0], "supercritical", "subcritical"),
                         np.where(v0, "undetermined", "none"))
    end, k_last, has_row = _balance_ends(valid, reason, saturated)
    last = has_row & ~end  # a balance end is neither the validity limit nor a speed
    members = np.arange(F)
    cand = {
        "member": [members[v0], fm, members[last]],
        "speed": [hopf_v[v0], vf, V[last, k_last[last]]],
        "amplitude": [np.zeros(np.count_nonzero(v0)), yf, Y[k_last[last]]],
        "frequency": [hopf_w[v0], wf, W[last, k_last[last]]],
        "at": [np.zeros(np.count_nonzero(v0), dtype=int), np.ones(fm.size, dtype=int),
               np.full(np.count_nonzero(last), 2)],
        "order": [np.zeros(np.count_nonzero(v0)), 1.0 + np.arange(fm.size),
                  np.full(np.count_nonzero(last), np.inf)],
    }

    def select(keep_folds, largest):
        c = {k: np.concatenate([v[0], v[1][keep_folds], v[2]]) for k, v in cand.items()}
        return _pick(c["member"], c["speed"], c["amplitude"], c["frequency"], c["at"], c["order"],
                     F, largest)

    low_v, low_y, _, low_at = select(~maxima, largest=False)
    top_v, top_y, top_w, top_at = select(maxima, largest=True)
    # a stable branch rising to a balance end with no maximum: the fold speed is beyond it
    rising = end & ~np.isin(members, fm[maxima]) & stable[members, k_last]
    top_v, top_y, top_w = (np.where(rising, np.nan, a) for a in (top_v, top_y, top_w))
    top_at = np.where(rising, BALANCE_END_AT, top_at)
    speeds = DiagramSpeeds(
        hopf_speed=hopf_v, hopf_frequency=hopf_w, hopf_kind=hopf_kind, fold_speed=top_v,
        fold_amplitude=top_y, fold_frequency=top_w, fold_at=top_at, lowest_speed=low_v,
        lowest_speed_amplitude=low_y, lowest_speed_at=low_at,
        balance_end_amplitude=np.where(end, Y[k_last], np.nan),
        balance_end_speed=np.where(end, V[members, k_last], np.nan))
    return {"stable": stable, "branch": branch, "folds": folds, "speeds": speeds, "balance_end": end}
