"""The speeds of the stability assessment from exact periodic orbits (ground truth).

The describing-function speeds (Hopf, fold, lowest speed with a cycle) have
exact counterparts on the periodic orbits of the nonlinear equations
(:mod:`dfhunt.wheelset.orbits`):

* the **Hopf speed** is the linear critical speed of the rigid-track model at
  ``y = 0`` (the describing functions are exact there); whether the bifurcation
  is sub- or supercritical is read off the smallest orbit of the branch: stable
  above the Hopf speed means supercritical, unstable below it subcritical;
* the **fold speed** is :func:`~dfhunt.wheelset.speed_branch.fold_orbit` on the
  branch (the highest speed with a cycle, a Floquet multiplier 1 there);
* the **lowest speed** with a cycle inside the validity comes from the branch
  continued down to the profile's validity limit: the smaller of the Hopf
  speed, an interior minimum of the branch and the orbit whose amplitude is the
  validity limit itself (shot with the speed free).

Exact orbits cost seconds each; :func:`exact_fold` follows only a short branch
around the fold (a few orbits), :func:`exact_speeds` the whole branch.  The
time-domain model has no series track spring: everything here uses
``params.replace(k_track=inf)``.

With creep saturation (``creep="she:0.3"``, :mod:`dfhunt.wheelset.creep`) the
orbits are those of the saturated equations
(:class:`~dfhunt.wheelset.time_domain.WheelsetEquations` with the creep model) and
the guiding describing-function diagram is the harmonic balance of the same model
(:func:`~dfhunt.wheelset.bifurcation.bifurcation_diagram` with ``creep=``); the Hopf
speed does not move (``S'(0) = 1``: no creepage at zero amplitude).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from typing import Callable, ClassVar

import numpy as np

from .._validation import check_kwargs
from ..results import RecordResult, SpeedFields
from ..wheelset import fold_orbit, orbit_branch
from ..wheelset.bifurcation import model_diagram
from ..wheelset.model import ModelParts, as_hunting_model
from ..wheelset.creep import describe_creep

__all__ = ["ExactSpeeds", "exact_speeds", "exact_fold", "rigid_df_diagram", "FOLD_WINDOW", "VALIDITY_MARGIN",
           "BRANCH_SPEED_RANGE"]

#: Relative speed window around the describing-function fold searched by :func:`exact_fold`.
FOLD_WINDOW = (0.985, 1.015)
#: Where :func:`exact_fold` starts the branch: this fraction of the DF fold speed, unstable side.
FOLD_START = 0.995
#: The end orbit of the branch is shot at ``|y(0)| = (1 - VALIDITY_MARGIN) * max_amplitude``
#: (on the limit the time-domain model's validity event would fire at t = 0).
VALIDITY_MARGIN = 1e-7
#: Speed range of the whole branch, as multiples of (the lowest, the highest) DF speed.
BRANCH_SPEED_RANGE = (0.5, 1.05)


@dataclass(frozen=True, repr=False)
class ExactSpeeds(SpeedFields, ModelParts, RecordResult):
    """The assessment's speeds from exact periodic orbits (``k_track = inf``).

    Attributes
    ----------
    hopf_speed : float
        Linear critical speed of the rigid-track model (length/time).
    hopf_kind : str
        ``'supercritical'``, ``'subcritical'`` or ``'undetermined'`` (module docstring).
    fold_speed, fold_amplitude : float
        Highest speed with a cycle (length/time) and its amplitude ``max |y|`` (length).
    fold_at : str
        ``'fold'`` (from :func:`~dfhunt.wheelset.speed_branch.fold_orbit`), ``'hopf'`` or
        ``'validity limit'`` (an end of the branch).
    lowest_speed, lowest_speed_amplitude : float
        Lowest speed with a cycle inside the validity (length/time), its amplitude (length).
    lowest_speed_at : str
        ``'hopf'``, ``'fold'`` (an interior minimum of the branch, unrefined) or
        ``'validity limit'``; ``'none'`` when the branch could not be followed there.
    orbits : int
        Exact orbits computed: those of the branch, plus the fold and the end orbit.
    note : str
        What was computed and assumed.
    model : HuntingModel
        The rigid-track model of the orbits (:class:`~dfhunt.wheelset.model.HuntingModel`); its
        ``params``, ``profile``, ``lateral_blocks`` and ``creep`` are properties of the result
        (``to_dict()["creep"]`` is :func:`~dfhunt.wheelset.creep.describe_creep` of the creep).
    """

    orbits: int
    note: str = field(repr=False)
    branch: object = field(default=None, repr=False, compare=False)
    fold: object = field(default=None, repr=False, compare=False)
    model: object = field(default=None, repr=False, compare=False)

    no_plot_reason: ClassVar[str] = (
        "a record of speeds; plot its branch (result.branch.plot()) or the assessment it belongs "
        "to (assess(..., exact=True).plot())")

    def _repr_units(self):
        u = getattr(self.branch, "units", None) or {}
        speed, amplitude = u.get("speed", ""), u.get("amplitude", "")
        return {"hopf_speed": speed, "fold_speed": speed, "lowest_speed": speed,
                "fold_amplitude": amplitude, "lowest_speed_amplitude": amplitude}

    def columns(self) -> dict:
        """One row: the scalar fields (the speeds, their amplitudes and where they are)."""
        out = super().columns()
        out.pop("note", None)
        out.pop("creep", None)
        return out

    def to_dict(self) -> dict:
        """JSON-safe, without the branch and the fold orbit."""
        d = super().to_dict()
        d.pop("branch", None)
        d.pop("fold", None)
        d.pop("model", None)
        d["creep"] = describe_creep(self.creep)
        return d


def rigid_df_diagram(params, profile=None, lateral_blocks=(), conicity_df="sidf", creep=None, amplitudes=None):
    """The describing-function diagram that guides the exact orbits (``k_track = inf``).

    ``params`` is a :class:`~dfhunt.wheelset.model.HuntingModel` (or parameters that build one
    with ``profile``, ``lateral_blocks`` and ``creep``); the diagram is
    :func:`~dfhunt.wheelset.bifurcation.model_diagram` of its rigid track (the closed form with
    linear creep, the harmonic balance of the same creep model with saturation).
    """
    model = as_hunting_model(params, profile, lateral_blocks=lateral_blocks, creep=creep,
                             conicity_df=conicity_df, what="rigid_df_diagram")
    return model_diagram(model.rigid_track(), amplitudes)


def exact_fold(params, profile=None, *, lateral_blocks=(), diagram=None,
               progress: Callable | None = None, creep=None, **kwargs):
    """The exact fold orbit (highest speed with a cycle) from a short branch around the DF fold.

    The branch starts on the unstable first-harmonic (``'sidf'``) cycle at
    :data:`FOLD_START` times the describing function's fold speed and is followed
    through the fold within :data:`FOLD_WINDOW`; :func:`~dfhunt.wheelset.speed_branch.fold_orbit`
    maximizes the speed on it.

    Parameters
    ----------
    params : HuntingModel or WheelsetParameters
        The model (or parameters that build one with ``profile``, ``lateral_blocks`` and
        ``creep``); its rigid track (``k_track = inf``) is used.
    profile, lateral_blocks
        As in :func:`~dfhunt.wheelset.speed_branch.orbit_branch` (not with a model).
    diagram : BifurcationDiagram, optional
        The rigid-track ``'sidf'`` diagram (:func:`rigid_df_diagram`, computed if omitted).
    progress : callable, optional
        Passed to :func:`~dfhunt.wheelset.speed_branch.orbit_branch`.
    creep : CreepModel or spec, optional
        Creep-force saturation (e.g. ``"she:0.3"``): the orbits of the saturated
        equations, guided by the harmonic balance of the same model; default linear creep.

    Returns
    -------
    WheelsetOrbit
        Its ``speed`` is the exact fold speed (length/time).

    Raises
    ------
    ValueError
        If the describing function has no fold (no interior maximum of ``V(Y)``).
    """
    check_kwargs(kwargs, "exact_fold")
    model = as_hunting_model(params, profile, lateral_blocks=lateral_blocks, creep=creep,
                             what="exact_fold").rigid_track()
    d = rigid_df_diagram(model) if diagram is None else diagram
    maxima = [f for f in d.folds if f.kind == "maximum"]
    if not maxima:
        raise ValueError(
            "the describing function has no fold (no interior maximum of V(Y)) to start the exact "
            "fold search from; the highest speed with a cycle is an end of the branch."
        )
    f = max(maxima, key=lambda m: m.speed)
    V1 = FOLD_START * f.speed
    start = _cycle_on_side(d, V1, f.amplitude, above=True)
    br = orbit_branch(model, speed_range=(FOLD_WINDOW[0] * f.speed, FOLD_WINDOW[1] * f.speed),
                      start=start, start_speed=V1, progress=progress)
    return fold_orbit(model, branch=br)


def _head(branch, n: int):
    """The first ``n`` orbits of a :class:`~dfhunt.wheelset.speed_branch.SpeedBranch` as a branch."""
    cut = {k: getattr(branch, k)[:n] for k in ("speed", "amplitude", "yaw_amplitude", "frequency", "stable",
                                                "max_nontrivial_modulus", "trivial_multiplier_error",
                                                "orbits")}
    return dataclasses.replace(branch, **cut)


def _cycle_on_side(diagram, V, amplitude, *, above: bool):
    """``(Y, omega)`` of the diagram's cycle at speed ``V`` just above (or below) ``amplitude``.

    Located on the diagram's own grid (linear interpolation between the rows
    bracketing ``V``): a guess for the exact orbit, not a result.
    """
    Y, S, W = diagram.amplitude, diagram.speed, diagram.frequency
    ok = np.isfinite(S[:-1]) & np.isfinite(S[1:])
    cross = np.flatnonzero(ok & (np.sign(S[:-1] - V) * np.sign(S[1:] - V) <= 0) & (S[:-1] != S[1:]))
    side = cross[Y[cross] >= amplitude] if above else cross[Y[cross + 1] <= amplitude]
    if side.size == 0:
        raise ValueError(f"no describing-function cycle at V = {V:.6g} on that side of the fold.")
    i = side[0] if above else side[-1]
    t = (V - S[i]) / (S[i + 1] - S[i])
    return float(Y[i] + t * (Y[i + 1] - Y[i])), float(W[i] + t * (W[i + 1] - W[i]))


def exact_speeds(params, profile=None, *, lateral_blocks=(),
                 progress: Callable | None = None, creep=None, diagram=None, **kwargs) -> ExactSpeeds:
    """Hopf, fold and lowest speed with a cycle from exact periodic orbits (module docstring).

    Parameters
    ----------
    params : HuntingModel or WheelsetParameters
        The model (or parameters that build one with ``profile``, ``lateral_blocks`` and
        ``creep``); its rigid track is used (the time-domain model has no ``k_track``).
    profile : PolynomialProfile or any object of the profile protocol
        With a finite validity interval (not with a model).
    lateral_blocks : sequence, default ()
    progress : callable ``progress(count, orbit)``, optional
        Called for every orbit of the branch (e.g. to print progress).
    creep : CreepModel or spec, optional
        Creep-force saturation (e.g. ``"she:0.3"``): orbits of the saturated equations,
        guided by the harmonic balance of the same model; default linear creep.
    diagram : BifurcationDiagram, optional
        The guiding rigid-track ``'sidf'`` diagram of the same creep model
        (:func:`rigid_df_diagram`, computed if omitted).

    Returns
    -------
    ExactSpeeds
        ``.branch`` is the :class:`~dfhunt.wheelset.speed_branch.SpeedBranch`, ``.fold`` the
        fold orbit (or None).
    """
    check_kwargs(kwargs, "exact_speeds")
    model = as_hunting_model(params, profile, lateral_blocks=lateral_blocks, creep=creep,
                             what="exact_speeds").rigid_track()
    p, creep = model.params, model.creep
    ymax = model.require_validity("exact speeds need a profile with a finite validity interval (the "
                                  "branch is followed down to it)")
    L, T = p.units.length, p.units.time
    d = rigid_df_diagram(model) if diagram is None else diagram
    if not np.isfinite(d.hopf_speed):
        raise ValueError("the quasi-linear model has no Hopf point at zero amplitude: nothing to follow.")
    low, top = _speed_range(d, creep)
    start, k = _branch_start(d, creep, L)
    br = orbit_branch(model, speed_range=(BRANCH_SPEED_RANGE[0] * low, BRANCH_SPEED_RANGE[1] * top),
                      start=start, start_speed=float(d.speed[k]), progress=progress)
    with_creep = "" if creep.is_linear else f" and {creep.note}"
    note = (f"exact periodic orbits of the nonlinear equations with k_track = inf{with_creep}: a branch of "
            f"{len(br)} orbits from V = {br.speed.min():.4g} to {br.speed.max():.4g} {L}/{T}")
    end_orbit, end_note, end_count = _validity_end(model, br, ymax)
    ends = [(d.hopf_speed, 0.0, "hopf")] + ([end_orbit] if end_orbit else [])
    fold, (fold_v, fold_y, fold_at), fold_note = _highest_speed(model, br, ends, ymax)
    # lowest speed: the Hopf point, interior minima of the branch, the orbit on the validity limit
    s = br.speed
    interior = np.flatnonzero((s[1:-1] < s[:-2]) & (s[1:-1] < s[2:])) + 1
    cand = ends + [(float(s[i]), float(br.amplitude[i]), "fold") for i in interior]
    lv, ly, lat = min(cand, key=lambda c: c[0])
    return ExactSpeeds(
        hopf_speed=float(d.hopf_speed), hopf_kind=_hopf_kind(br, d), fold_speed=float(fold_v),
        fold_amplitude=float(fold_y), fold_at=fold_at, lowest_speed=float(lv),
        lowest_speed_amplitude=float(ly), lowest_speed_at=lat,
        orbits=len(br) + end_count + (fold is not None), note=note + end_note + fold_note,
        branch=br, fold=fold, model=model,
    )


def _speed_range(d, creep) -> tuple:
    """``(low, top)``: the speeds of diagram ``d`` the exact branch is followed between (before
    the margins of :data:`BRANCH_SPEED_RANGE`)."""
    maxima = [f for f in d.folds if f.kind == "maximum"]
    if creep.is_linear:
        return min(d.lowest_speed, d.hopf_speed), max([f.speed for f in maxima] + [float(np.nanmax(d.speed))])
    # without the end where the balance stops short of the validity (the diagram's speeds)
    sp = d.speeds
    # (a branch rising to the balance end has no fold speed, NaN: then the Hopf speed)
    top = max([f.speed for f in maxima] + [v for v in [sp.fold_speed] if math.isfinite(v)]
              + [d.hopf_speed])
    return min(sp.lowest_speed, d.hopf_speed), top


def _branch_start(d, creep, L) -> tuple:
    """``((Y, omega), k)``: where the exact branch starts on diagram ``d``, and its index.

    In the middle of the widest stable describing-function branch (between the Hopf point and
    the fold on the report's wheel), else halfway to the validity limit.
    """
    cycles = d.valid & (d.amplitude > 0) & np.isfinite(d.speed) & np.isfinite(d.frequency)
    if not cycles.any():
        # e.g. a friction coefficient so small that the balance ends before the grid's first
        # amplitude: there is no cycle to start from (an orbit of amplitude 0 is no orbit)
        first = float(d.amplitude[d.amplitude > 0].min()) if (d.amplitude > 0).any() else math.nan
        why = f" ({creep.note})" if not creep.is_linear else ""
        raise ValueError(
            f"the describing function has no cycle of amplitude > 0 inside the validity{why}: the "
            f"balance ends before the grid's first amplitude {first:.3g} {L}, so there is no orbit "
            "to start the exact branch from. Use a larger friction coefficient or a finer "
            "amplitude grid; the describing-function assessment itself stands.")
    runs = [Yb for Yb, _, stable in d.branches if stable and Yb[-1] > Yb[0]]
    if runs:
        widest = max(runs, key=lambda Yb: Yb[-1] - Yb[0])
        ys = 0.5 * (widest[0] + widest[-1])
    else:
        ys = 0.5 * float(np.nanmax(d.amplitude[cycles]))
    k = int(np.argmin(np.where(cycles, np.abs(d.amplitude - ys), np.inf)))
    return (float(d.amplitude[k]), float(d.frequency[k])), k


def _hopf_kind(br, d) -> str:
    """The Hopf kind from the smallest orbit of the branch against the diagram's Hopf speed."""
    i0 = int(np.argmin(br.amplitude))
    if br.stable[i0] and br.speed[i0] > d.hopf_speed:
        return "supercritical"
    if not br.stable[i0] and br.speed[i0] < d.hopf_speed:
        return "subcritical"
    return "undetermined"


def _validity_end(model, br, ymax) -> tuple:
    """``(end, note, orbits)``: the orbit on the validity limit, shot with the speed free when
    the branch reached it (``(speed, amplitude, 'validity limit')`` or None), what the note
    says of it, and the orbits computed (0 or 1)."""
    from ..engine.periodic import shoot_with_free_parameter

    L = model.units.length
    if not any("validity limit" in r for r in br.stop_reasons):
        return None, f"; the branch stopped before the validity limit ({br.stop_reasons[1]})", 0
    last = br.orbits[int(np.argmax(br.amplitude))]
    eq = model.equations()
    e0 = np.zeros(6)
    e0[0] = 1.0
    target = math.copysign((1.0 - VALIDITY_MARGIN) * ymax, last.initial_state[0])
    orb = shoot_with_free_parameter(eq.rhs, last.orbit, last.speed, e0, target, jac=eq.jacobian,
                                    parameter_derivative=eq.speed_derivative)
    if orb.converged:
        return ((float(orb.parameter), float(orb.max_abs(0)), "validity limit"),
                f"; the orbit on the validity limit |y| = {ymax:g} {L} shot with the speed free", 1)
    return None, f"; the orbit on the validity limit did not converge ({orb.reason})", 1


def _highest_speed(model, br, ends, ymax) -> tuple:
    """``(fold orbit or None, (speed, amplitude, where), note)``: the highest speed with a cycle,
    the fold when the branch turns inside, else an end of the branch."""
    L, T = model.units.length, model.units.time
    imax = int(np.argmax(br.speed))
    sp = br.speed
    interior_max = np.flatnonzero((sp[1:-1] > sp[:-2]) & (sp[1:-1] > sp[2:])) + 1
    if 0 < imax < len(br) - 1:
        fold = fold_orbit(model, branch=br)
        return fold, (fold.speed, fold.amplitude, "fold"), ""
    if not model.creep.is_linear and interior_max.size:
        # saturated creep: beyond its minimum the branch can climb again in speed without
        # reaching the validity limit (a large cycle bounded by the Coulomb limit); the fold is
        # the branch's fastest interior maximum, refined on the branch cut just after it
        top_i = int(interior_max[np.argmax(sp[interior_max])])
        fold = fold_orbit(model, branch=_head(br, top_i + 2))
        note = (f"; beyond its minimum the branch climbs again in speed, to V = {sp[imax]:.4g} {L}/{T} "
                f"at amplitude {br.amplitude[imax]:.4g} {L} (inside the validity |y| <= {ymax:g} {L}): "
                "a large cycle bounded by the creep saturation, not counted as the fold")
        return fold, (fold.speed, fold.amplitude, "fold"), note
    extreme = (float(br.speed[imax]), float(br.amplitude[imax]),
               "validity limit" if br.amplitude[imax] >= 0.5 * ymax else "hopf")
    return None, max(ends + [extreme], key=lambda c: c[0]), ""
