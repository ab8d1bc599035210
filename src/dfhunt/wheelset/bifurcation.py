"""The bifurcation diagram of the hunting limit cycles: amplitude against speed, Hopf point, folds.

Every amplitude ``Y`` of a grid gives the speed ``V(Y)`` at which a cycle of that
amplitude exists (:mod:`.speed_at_amplitude`, any of its routes).  Read sideways,
``V(Y)`` is the branch of limit cycles born at the Hopf point ``V(0)`` (the linear
critical speed of the quasi-linear model); it is cut into stable (``dV/dY > 0``,
see :mod:`.hunting`) and unstable branches at the folds ``dV/dY = 0``, located by a
bracketed root of the centred derivative.  The lowest speed with a cycle — below
which the wheelset does not hunt — is the Hopf point, a fold (a minimum of
``V(Y)``) or the profile's validity limit.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from typing import ClassVar, Mapping

import numpy as np

from .._validation import check_choice, check_kwargs
from ..engine.roots import bracketed_roots
from ..results import RecordResult, TabularResult, describe_blocks, to_jsonable
from .creep import describe_creep
from .creep_balance import creep_method, creep_speed_route
from .parameters import WheelsetParameters
from .quasilinear import QuasiLinearWheelset
from .report_df import DEFAULT_CONICITY_DF
from .speed_at_amplitude import SPEED_BRACKET_FACTORS, SPEED_METHODS
from .verdict import centre_stability, regime_ranges, saturation_caveat, stability_verdict

__all__ = ["Fold", "BifurcationDiagram", "bifurcation_diagram", "FOLD_SLOPE_REL_STEP",
           "DIAGRAM_FOLD_XTOL_REL", "MAX_TABLE_SPEEDS", "TABLE_CHUNK_ROOTS", "OUTSIDE_VALIDITY_REASON"]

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
#: Most requested speeds (``speeds=``) of one diagram; the cycles at each are tabulated.
MAX_TABLE_SPEEDS = 10_000
#: Brackets refined at once when locating the cycles at the requested speeds.
TABLE_CHUNK_ROOTS = 20_000


#: Routes computing a whole parameter family at once: name -> function(params, profile, *,
#: conicity_df, amplitudes, lateral_blocks).  :mod:`.family_diagrams` registers the closed
#: form when the package loads; the other routes loop over ``params[i]``.
FAMILY_METHODS: dict = {}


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
    resolved: bool | None = None
    resolution: str = ""


@dataclass(frozen=True, repr=False)
class BifurcationDiagram(TabularResult):
    """Result of :func:`bifurcation_diagram`: limit-cycle amplitude against speed.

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
    params, profile
    units : Mapping[str, str]
    creep : CreepModel or None
        Creep law and friction coefficient (None: linear creep).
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
    params: WheelsetParameters = field(repr=False)
    profile: object = field(repr=False)
    lateral_blocks: tuple = field(default=(), repr=False)
    speed_table: tuple = ()
    units: Mapping[str, str] = field(default_factory=dict)
    creep: object = field(default=None, repr=False)
    regimes: tuple = ()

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

    def _metadata(self):
        return {
            "hopf_speed": to_jsonable(self.hopf_speed), "hopf_frequency": to_jsonable(self.hopf_frequency),
            "hopf_kind": self.hopf_kind, "folds": [f.to_dict() for f in self.folds],
            "lowest_speed": to_jsonable(self.lowest_speed),
            "lowest_speed_amplitude": to_jsonable(self.lowest_speed_amplitude),
            "lowest_speed_at": self.lowest_speed_at, "method": self.method,
            "conicity_df": self.conicity_df, "speed_table": to_jsonable(list(self.speed_table)),
            "regimes": to_jsonable(list(self.regimes)),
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


def bifurcation_diagram(params: WheelsetParameters, profile, *, conicity_df=DEFAULT_CONICITY_DF,
                        method: str | None = None, amplitudes=None, speeds=None,
                        lateral_blocks=(), creep=None, **kwargs) -> BifurcationDiagram:
    """Continuation in speed: the hunting limit cycles' amplitude against speed.

    Every amplitude ``Y`` of the grid gives the speed ``V(Y)`` at which a cycle of
    that amplitude exists (:func:`~dfhunt.wheelset.speed_at_amplitude.critical_speed_at_amplitude`);
    the curve is cut
    into stable (``dV/dY > 0``) and unstable branches at the folds
    (``dV/dY = 0``, located by a bracketed root of the centred derivative).

    Parameters
    ----------
    params, profile, conicity_df, lateral_blocks
        As in :func:`~dfhunt.wheelset.hunting.hunting_limit_cycles`.
    method : {'closed-form', 'harmonic-balance', 'nyquist'}, optional
        Route of ``V(Y)`` (:data:`~dfhunt.wheelset.speed_at_amplitude.SPEED_METHODS`);
        default 'closed-form', or 'harmonic-balance' with creep saturation.
    amplitudes : array_like, optional
        Amplitude grid (length), default :data:`~dfhunt.wheelset.quasilinear.DEFAULT_AMPLITUDE_POINTS` points over
        ``[0, profile.max_amplitude]``; it must start at 0 for the Hopf point.
    speeds : array_like, optional
        Speeds (length/time) at which the cycles are tabulated in
        :attr:`BifurcationDiagram.speed_table` (all brackets of all speeds refined
        at once); their range is also the plot's speed window.
    creep : CreepModel or spec, optional
        Creep-force saturation, e.g. ``"she:0.3"``; default linear creep.  ``V(Y)`` then
        comes from the vector harmonic balance
        (:func:`dfhunt.wheelset.creep_balance.creep_speed_route`): the lowest speed at which a
        cycle of amplitude ``Y`` exists; with strong saturation a cycle of some amplitudes
        exists at no speed (those rows are not valid, with the reason).

    Returns
    -------
    BifurcationDiagram
        For a parameter family (``params`` with array fields) and the closed-form
        route, a :class:`~dfhunt.wheelset.family_diagrams.BifurcationFamily`
        computed at once (:data:`FAMILY_METHODS`; its ``member(i)`` is this function's
        result for ``params[i]``).

    Examples
    --------
    >>> from dfhunt.wheelset import get_preset, get_profile
    >>> d = bifurcation_diagram(get_preset("garg-base"), get_profile("garg-conical-new"))
    >>> round(d.hopf_speed, 2), d.hopf_kind, [f.kind for f in d.folds]
    (181.12, 'supercritical', ['maximum'])
    """
    check_kwargs(kwargs, "bifurcation_diagram")
    method, creep = creep_method(method, creep, "closed-form")
    if params.is_family:
        if not creep.is_linear:
            raise ValueError(
                f"a parameter family ({params.size} wheelsets varying {', '.join(params.varied)}) is "
                f"computed at once with linear creep only; with {creep.label} loop over params[i]."
            )
        family_route = check_choice(method, FAMILY_METHODS, "method for a parameter family")
        if speeds is not None:
            raise ValueError(
                f"`speeds` is not available for a parameter family ({params.size} wheelsets varying "
                f"{', '.join(params.varied)}); tabulate the cycles of one member: "
                "bifurcation_diagram(params[i], ..., speeds=...)."
            )
        return family_route(params, profile, conicity_df=conicity_df, amplitudes=amplitudes,
                            lateral_blocks=lateral_blocks)
    problem = QuasiLinearWheelset(params, profile, conicity_df, lateral_blocks)
    route = check_choice(method, SPEED_METHODS, "method")
    if not creep.is_linear:
        route = creep_speed_route(creep, SPEED_BRACKET_FACTORS)
    L, T = params.units.length, params.units.time
    Y = problem.amplitude_grid(amplitudes)
    if Y[0] != 0.0:
        raise ValueError(
            f"`amplitudes` must start at 0 ({L}) so that the diagram contains the Hopf point; "
            f"got {Y[0]:g}."
        )
    if speeds is not None:
        S = np.asarray(speeds, dtype=float).ravel()
        if S.size == 0 or not np.all(np.isfinite(S)) or np.any(S <= 0):
            raise ValueError(f"`speeds` must hold finite speeds > 0 ({L}/{T}); got {speeds!r}.")
        if S.size > MAX_TABLE_SPEEDS:
            raise ValueError(f"`speeds` holds {S.size:,} speeds, more than the {MAX_TABLE_SPEEDS:,} whose "
                             "cycles are tabulated (MAX_TABLE_SPEEDS); use a coarser grid.")
    V, W, valid, reason = route(problem, Y)
    valid = np.asarray(valid, dtype=bool) & np.isfinite(V)
    V = np.where(valid, V, np.nan)
    W = np.where(valid, W, np.nan)

    dV = np.diff(V)
    # stability of each row: sign of the slope of V(Y) (forward difference at Y = 0, where
    # V is even in Y; centred elsewhere through the neighbouring differences)
    slope = np.empty_like(V)
    slope[0] = dV[0] if dV.size else np.nan
    slope[-1] = dV[-1] if dV.size else np.nan
    slope[1:-1] = np.where(np.isfinite(dV[:-1] + dV[1:]), dV[:-1] + dV[1:],
                           np.where(np.isfinite(dV[1:]), dV[1:], dV[:-1]))
    stable = valid & (slope > 0)

    # folds: sign changes of consecutive differences (interior rows)
    fin = np.isfinite(dV[:-1]) & np.isfinite(dV[1:])
    fidx = np.nonzero(fin & (np.sign(dV[:-1]) * np.sign(dV[1:]) < 0))[0] + 1
    folds = []
    if fidx.size:
        span = float(Y[-1] - Y[0])
        h = FOLD_SLOPE_REL_STEP * span

        def deriv(y):
            return (route(problem, y + h)[0] - route(problem, y - h)[0]) / (2 * h)

        lo, hi = Y[fidx - 1], Y[fidx + 1]
        lo = np.maximum(lo, h)
        yf = bracketed_roots(deriv, lo, hi, deriv(lo), deriv(hi), xtol_rel=DIAGRAM_FOLD_XTOL_REL)
        vf, wf = route(problem, yf)[:2]
        for y, v, w, k in zip(yf, vf, wf, fidx):
            folds.append(Fold(float(y), float(v), float(w), "maximum" if dV[k - 1] > 0 else "minimum"))

    # branches: maximal runs of valid rows with one stability
    starts = valid & np.concatenate([[True], ~valid[:-1] | (stable[1:] != stable[:-1])])
    branch = np.where(valid, np.cumsum(starts) - 1, -1)

    hopf_v = float(V[0]) if valid[0] else math.nan
    hopf_w = float(W[0]) if valid[0] else math.nan
    # the kind is the sign of dV/dY at the Hopf point: undetermined without the next row
    if valid[0] and Y.size > 1 and valid[1]:
        hopf_kind = "supercritical" if stable[0] else "subcritical"
    else:
        hopf_kind = "undetermined" if valid[0] else "none"

    cand = []
    if valid[0]:
        cand.append((hopf_v, 0.0, "hopf"))
    cand += [(f.speed, f.amplitude, "fold") for f in folds if f.kind == "minimum"]
    last = np.nonzero(valid)[0]
    if last.size:
        k = last[-1]
        cand.append((float(V[k]), float(Y[k]), "validity limit"))
    if cand:
        low = min(cand, key=lambda c: c[0])
    else:
        low = (math.nan, math.nan, "none")
    units = {"amplitude": L, "speed": f"{L}/{T}", "frequency": f"rad/{T}", "stable": "",
             "branch": "", "valid": "", "reason": "", "hopf_speed": f"{L}/{T}",
             "hopf_frequency": f"rad/{T}", "lowest_speed": f"{L}/{T}",
             "lowest_speed_amplitude": L}
    table = () if speeds is None else _speed_table(problem, route, Y, V, valid, S)
    d = BifurcationDiagram(
        amplitude=Y, speed=V, frequency=W, stable=stable, branch=branch, valid=valid,
        reason=np.asarray(reason).astype(str), hopf_speed=hopf_v, hopf_frequency=hopf_w,
        hopf_kind=hopf_kind, folds=tuple(folds), lowest_speed=float(low[0]),
        lowest_speed_amplitude=float(low[1]), lowest_speed_at=low[2], method=method,
        conicity_df=problem.conicity_df.name, params=params, profile=profile,
        lateral_blocks=problem.lateral_blocks, speed_table=table, units=units, creep=creep,
    )
    end = d.balance_end
    if end is not None and d.lowest_speed_at == "validity limit":
        # the last valid row is where a saturated balance stopped, not the validity limit:
        # the lowest speed comes from the Hopf point and the minimum folds only
        cand = [c for c in cand if c[2] != "validity limit"]
        low = min(cand, key=lambda c: c[0]) if cand else (math.nan, math.nan, "none")
        d = dataclasses.replace(d, lowest_speed=float(low[0]), lowest_speed_amplitude=float(low[1]),
                                lowest_speed_at=low[2])
    return dataclasses.replace(d, regimes=regime_ranges(d),
                               speed_table=_with_verdicts(d, Y[valid][-1] if valid.any() else 0.0))


def _with_verdicts(d: BifurcationDiagram, limit: float) -> tuple:
    """The speed table's rows with the centre's stability and the verdict at each speed."""
    if not d.speed_table:
        return d.speed_table
    S = np.array([row["speed"] for row in d.speed_table])
    centre = centre_stability(d.params, d.profile, S, lateral_blocks=d.lateral_blocks).stable
    rows = []
    for row, c in zip(d.speed_table, centre):  # bookkeeping over the requested speeds
        regime, text = stability_verdict(bool(c), row["amplitude"], row["stable"], limit=limit,
                                         length_unit=d.params.units.length,
                                         limit_is_validity=limit >= d.profile.max_amplitude)
        caveat = saturation_caveat(d.creep, row["amplitude"], row["stable"], speed=row["speed"],
                                   length_unit=d.params.units.length)
        text = f"{text} {caveat}" if caveat else text
        rows.append({**row, "centre_stable": bool(c), "regime": regime, "verdict": text})
    return tuple(rows)


def _speed_table(problem, route, Y, V, valid, S):
    """Cycles at each speed of ``S``: every crossing of ``V(Y) = S_k``, refined.

    A cycle at speed ``S_k`` lies in the amplitude interval ``[Y_i, Y_i+1]`` when ``S_k``
    is strictly between ``V(Y_i)`` and ``V(Y_i+1)``: with the speeds sorted, each interval's
    speeds are found by binary search, so the work and memory grow with the number of
    crossings, not with speeds x amplitudes.  The brackets are refined in chunks of
    :data:`TABLE_CHUNK_ROOTS`.
    """
    ok = np.nonzero(valid[:-1] & valid[1:])[0]
    lo_v = np.minimum(V[ok], V[ok + 1])
    hi_v = np.maximum(V[ok], V[ok + 1])
    order = np.argsort(S, kind="stable")
    Ss = S[order]
    first = np.searchsorted(Ss, lo_v, side="right")   # S > min(V_i, V_i+1)
    last = np.searchsorted(Ss, hi_v, side="left")     # S < max(V_i, V_i+1)
    count = np.maximum(last - first, 0)
    i = np.repeat(ok, count)
    offsets = np.arange(count.sum()) - np.repeat(np.cumsum(count) - count, count)
    sk = order[np.repeat(first, count) + offsets]
    amp = [[] for _ in S]
    freq = [[] for _ in S]
    stab = [[] for _ in S]
    for k in range(0, sk.size, TABLE_CHUNK_ROOTS):  # chunks of brackets, each refined at once
        s_c, i_c = sk[k:k + TABLE_CHUNK_ROOTS], i[k:k + TABLE_CHUNK_ROOTS]
        target = S[s_c]
        f_lo, f_hi = V[i_c] - target, V[i_c + 1] - target
        y = bracketed_roots(lambda yy, t=target: route(problem, yy)[0] - t, Y[i_c], Y[i_c + 1], f_lo, f_hi)
        w = route(problem, y)[1]
        up = f_hi > f_lo
        # brackets come in amplitude order, so each speed's cycles stay ascending across chunks
        for n in np.lexsort((y, s_c)).tolist():  # bookkeeping over the cycles found
            j = s_c[n]
            amp[j].append(float(y[n]))
            freq[j].append(float(w[n]))
            stab[j].append(bool(up[n]))
    return tuple({"speed": float(v), "amplitude": a, "frequency": f, "stable": st}
                 for v, a, f, st in zip(S.tolist(), amp, freq, stab))
