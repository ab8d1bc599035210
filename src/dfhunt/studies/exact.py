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
from ..results import RecordResult
from ..wheelset import fold_orbit, orbit_branch
from ..wheelset.bifurcation import model_diagram
from ..wheelset.model import as_hunting_model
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
class ExactSpeeds(RecordResult):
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
    creep : CreepModel or None
        Creep law and friction coefficient of the equations (None: linear creep);
        ``to_dict()["creep"]`` is :func:`~dfhunt.wheelset.creep.describe_creep` of it.
    """

    hopf_speed: float
    hopf_kind: str
    fold_speed: float
    fold_amplitude: float
    fold_at: str
    lowest_speed: float
    lowest_speed_amplitude: float
    lowest_speed_at: str
    orbits: int
    note: str = field(repr=False)
    branch: object = field(default=None, repr=False, compare=False)
    fold: object = field(default=None, repr=False, compare=False)
    creep: object = field(default=None, repr=False, compare=False)

    no_plot_reason: ClassVar[str] = (
        "a record of speeds; plot its branch (result.branch.plot()) or the assessment it belongs "
        "to (assess(..., exact=True).plot())")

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
    from ..engine.periodic import shoot_with_free_parameter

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
    maxima = [f for f in d.folds if f.kind == "maximum"]
    if creep.is_linear:
        top = max([f.speed for f in maxima] + [float(np.nanmax(d.speed))])
        low = min(d.lowest_speed, d.hopf_speed)
    else:  # without the end where the balance stops short of the validity (the diagram's speeds)
        sp = d.speeds
        # (a branch rising to the balance end has no fold speed, NaN: then the Hopf speed)
        top = max([f.speed for f in maxima] + [v for v in [sp.fold_speed] if math.isfinite(v)]
                  + [d.hopf_speed])
        low = min(sp.lowest_speed, d.hopf_speed)
    # start in the middle of the widest stable describing-function branch (between the Hopf
    # point and the fold on the report's wheel), else halfway to the validity limit
    runs = [Yb for Yb, _, stable in d.branches if stable]
    if runs:
        widest = max(runs, key=lambda Yb: Yb[-1] - Yb[0])
        ys = 0.5 * (widest[0] + widest[-1])
    else:
        ys = 0.5 * float(np.nanmax(d.amplitude[d.valid]))
    k = int(np.argmin(np.abs(d.amplitude - ys)))
    start = (float(d.amplitude[k]), float(d.frequency[k]))
    br = orbit_branch(model, speed_range=(BRANCH_SPEED_RANGE[0] * low, BRANCH_SPEED_RANGE[1] * top),
                      start=start, start_speed=float(d.speed[k]), progress=progress)
    n_orbits = len(br)
    # Hopf kind from the smallest orbit
    i0 = int(np.argmin(br.amplitude))
    if br.stable[i0] and br.speed[i0] > d.hopf_speed:
        kind = "supercritical"
    elif not br.stable[i0] and br.speed[i0] < d.hopf_speed:
        kind = "subcritical"
    else:
        kind = "undetermined"
    with_creep = "" if creep.is_linear else f" and {creep.note}"
    note = (f"exact periodic orbits of the nonlinear equations with k_track = inf{with_creep}: a branch of "
            f"{len(br)} orbits from V = {br.speed.min():.4g} to {br.speed.max():.4g} {L}/{T}")
    # the orbit on the validity limit, when the branch reached it
    end_orbit = None
    if any("validity limit" in r for r in br.stop_reasons):
        last = br.orbits[int(np.argmax(br.amplitude))]
        eq = model.equations()
        e0 = np.zeros(6)
        e0[0] = 1.0
        target = math.copysign((1.0 - VALIDITY_MARGIN) * ymax, last.initial_state[0])
        orb = shoot_with_free_parameter(eq.rhs, last.orbit, last.speed, e0, target, jac=eq.jacobian,
                                        parameter_derivative=eq.speed_derivative)
        n_orbits += 1
        if orb.converged:
            end_orbit = (float(orb.parameter), float(orb.max_abs(0)), "validity limit")
            note += f"; the orbit on the validity limit |y| = {ymax:g} {L} shot with the speed free"
        else:
            note += f"; the orbit on the validity limit did not converge ({orb.reason})"
    else:
        note += f"; the branch stopped before the validity limit ({br.stop_reasons[1]})"
    ends = [(d.hopf_speed, 0.0, "hopf")] + ([end_orbit] if end_orbit else [])
    # highest speed: the fold when the branch turns inside, else an end of the branch
    fold = None
    imax = int(np.argmax(br.speed))
    sp = br.speed
    interior_max = np.flatnonzero((sp[1:-1] > sp[:-2]) & (sp[1:-1] > sp[2:])) + 1
    if 0 < imax < len(br) - 1:
        fold = fold_orbit(model, branch=br)
        n_orbits += 1
        fold_v, fold_y, fold_at = fold.speed, fold.amplitude, "fold"
    elif not creep.is_linear and interior_max.size:
        # saturated creep: beyond its minimum the branch can climb again in speed without
        # reaching the validity limit (a large cycle bounded by the Coulomb limit); the fold is
        # the branch's fastest interior maximum, refined on the branch cut just after it
        top_i = int(interior_max[np.argmax(sp[interior_max])])
        fold = fold_orbit(model, branch=_head(br, top_i + 2))
        n_orbits += 1
        fold_v, fold_y, fold_at = fold.speed, fold.amplitude, "fold"
        note += (f"; beyond its minimum the branch climbs again in speed, to V = {sp[imax]:.4g} {L}/{T} "
                 f"at amplitude {br.amplitude[imax]:.4g} {L} (inside the validity |y| <= {ymax:g} {L}): "
                 "a large cycle bounded by the creep saturation, not counted as the fold")
    else:
        extreme = (float(br.speed[imax]), float(br.amplitude[imax]),
                   "validity limit" if br.amplitude[imax] >= 0.5 * ymax else "hopf")
        fold_v, fold_y, fold_at = max(ends + [extreme], key=lambda c: c[0])
    # lowest speed: the Hopf point, interior minima of the branch, the orbit on the validity limit
    s = br.speed
    interior = np.flatnonzero((s[1:-1] < s[:-2]) & (s[1:-1] < s[2:])) + 1
    cand = ends + [(float(s[i]), float(br.amplitude[i]), "fold") for i in interior]
    lv, ly, lat = min(cand, key=lambda c: c[0])
    return ExactSpeeds(
        hopf_speed=float(d.hopf_speed), hopf_kind=kind, fold_speed=float(fold_v),
        fold_amplitude=float(fold_y), fold_at=fold_at, lowest_speed=float(lv),
        lowest_speed_amplitude=float(ly), lowest_speed_at=lat, orbits=int(n_orbits), note=note,
        branch=br, fold=fold, creep=creep,
    )
