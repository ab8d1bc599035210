"""The bifurcation diagram of a hunting model by a speed route: amplitude against speed.

Every amplitude ``Y`` of a grid gives the speed ``V(Y)`` at which a cycle of that
amplitude exists (:mod:`.speed_at_amplitude`, any of its routes).  Read sideways,
``V(Y)`` is the branch of limit cycles born at the Hopf point ``V(0)`` (the linear
critical speed of the quasi-linear model); its stability, folds, branches and speeds come
from the one kernel of :mod:`.diagram` (:func:`~dfhunt.wheelset.diagram.diagram_features`),
shared with the closed-form diagrams of a whole family (:mod:`.family_diagrams`).
:func:`model_diagram` is the diagram of a model by its default route.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from .._validation import check_choice, check_kwargs
from ..engine.roots import bracketed_roots
from .creep._balance import creep_speed_route
from .diagram import (
    DIAGRAM_FOLD_XTOL_REL,
    FOLD_SLOPE_REL_STEP,
    OUTSIDE_VALIDITY_REASON,
    BifurcationDiagram,
    Fold,
    fold_units,
    diagram_features,
)
from .family_diagrams import bifurcation_family
from .model import DIAGRAM_METHOD_LINEAR, as_hunting_model
from .speed_at_amplitude import SPEED_BRACKET_FACTORS, SPEED_METHODS
from .verdict import centre_stability, regime_ranges, saturation_caveat, stability_verdict

__all__ = ["Fold", "BifurcationDiagram", "bifurcation_diagram", "FOLD_SLOPE_REL_STEP",
           "DIAGRAM_FOLD_XTOL_REL", "MAX_TABLE_SPEEDS", "model_diagram", "TABLE_CHUNK_ROOTS",
           "OUTSIDE_VALIDITY_REASON", "FAMILY_METHODS"]

#: Most requested speeds (``speeds=``) of one diagram; the cycles at each are tabulated.
MAX_TABLE_SPEEDS = 10_000
#: Brackets refined at once when locating the cycles at the requested speeds.
TABLE_CHUNK_ROOTS = 20_000

#: Routes computing a whole parameter family at once: name -> function(model, *, amplitudes);
#: the other routes loop over the members.
FAMILY_METHODS: dict = {DIAGRAM_METHOD_LINEAR: bifurcation_family}


def bifurcation_diagram(params, profile=None, *, conicity_df=None,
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
    params : HuntingModel or WheelsetParameters
        The model (:class:`~dfhunt.wheelset.model.HuntingModel`), or the parameters of one
        built from them with ``profile``, ``lateral_blocks`` and ``creep``
        (:func:`~dfhunt.wheelset.model.as_hunting_model`).
    profile, lateral_blocks
        As in :func:`~dfhunt.wheelset.hunting.hunting_limit_cycles` (not with a model).
    conicity_df : str or ConicityDF, optional
        Default: the model's ('report' when built here).
    method : {'closed-form', 'harmonic-balance', 'nyquist'}, optional
        Route of ``V(Y)`` (:data:`~dfhunt.wheelset.speed_at_amplitude.SPEED_METHODS`);
        default :meth:`~dfhunt.wheelset.model.HuntingModel.diagram_method` ('closed-form', or
        'harmonic-balance' with creep saturation).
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
        (:func:`dfhunt.wheelset.creep._balance.creep_speed_route`): the lowest speed at which a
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
    model = as_hunting_model(params, profile, lateral_blocks=lateral_blocks, creep=creep,
                             conicity_df=conicity_df, what="bifurcation_diagram")
    method, creep, params = model.diagram_method(method), model.creep, model.params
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
        return family_route(model, amplitudes=amplitudes)
    problem = model.quasilinear()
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
    reason = np.asarray(reason)
    if reason.dtype != object:  # (the closed form's shared strings are kept: bounded memory)
        reason = reason.astype(str)
    f = diagram_features(Y, V[None, :], W[None, :], valid[None, :],
                         lambda y, members: route(problem, y)[:2], reason=reason[None, :],
                         saturated=not creep.is_linear, units=fold_units(L, T))
    sp = f["speeds"][0]
    units = {"amplitude": L, "speed": f"{L}/{T}", "frequency": f"rad/{T}", "stable": "",
             "branch": "", "valid": "", "reason": "", "hopf_speed": f"{L}/{T}",
             "hopf_frequency": f"rad/{T}", "lowest_speed": f"{L}/{T}",
             "lowest_speed_amplitude": L}
    table = () if speeds is None else _speed_table(problem, route, Y, V, valid, S)
    d = BifurcationDiagram(
        amplitude=Y, speed=V, frequency=W, stable=f["stable"][0], branch=f["branch"][0], valid=valid,
        reason=reason, hopf_speed=sp.hopf_speed, hopf_frequency=sp.hopf_frequency,
        hopf_kind=sp.hopf_kind, folds=tuple(f["folds"][0]), lowest_speed=sp.lowest_speed,
        lowest_speed_amplitude=sp.lowest_speed_amplitude, lowest_speed_at=sp.lowest_speed_at,
        method=method, conicity_df=problem.conicity_df.name, model=model, speed_table=table,
        units=units, speeds=sp,
    )
    return dataclasses.replace(d, regimes=regime_ranges(d),
                               speed_table=_with_verdicts(d, Y[valid][-1] if valid.any() else 0.0))


def model_diagram(model, amplitudes=None):
    """The bifurcation diagram of a :class:`~dfhunt.wheelset.model.HuntingModel` by its default route.

    The one place where the route follows the creep law
    (:meth:`~dfhunt.wheelset.model.HuntingModel.diagram_method`): with linear creep the closed
    form, computed as the family of shape ``()`` of
    :func:`~dfhunt.wheelset.family_diagrams.bifurcation_family` (its member ``()``); with creep
    saturation the vector harmonic balance (:func:`bifurcation_diagram`).  A family model gives
    the :class:`~dfhunt.wheelset.family_diagrams.BifurcationFamily`.
    """
    if model.diagram_method() == DIAGRAM_METHOD_LINEAR:
        family = FAMILY_METHODS[DIAGRAM_METHOD_LINEAR](model, amplitudes=amplitudes)
        return family if model.is_family else family.member(())
    return bifurcation_diagram(model, amplitudes=amplitudes)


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
