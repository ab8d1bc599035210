"""The vehicle's describing-function bifurcation diagram: ``V(Y_1)`` with every body's amplitude.

:func:`vehicle_bifurcation_diagram` follows the harmonic balance of :mod:`._balance` along
an amplitude grid of the leading wheelset (``Y_1`` from 0: the Hopf point) and, where the branch
turns back in ``Y_1`` inside the validity, on in pseudo-arclength (:mod:`._arclength`): the rows
follow the branch (the grid's up to the turning point, then the arclength steps, ``Y_1`` no longer
increasing).  The diagram's features are read off ``V(s)`` along the branch's arclength ``s``
with the wheelset's one kernel (:func:`~dfhunt.wheelset.diagram.diagram_features`): stability by
the slope rule (``dV/ds > 0``: stable; ``dV/dY_1 > 0`` where ``Y_1`` rises), the folds as roots of
``dV/ds`` refined on the balance itself, the Hopf point and its kind, the fold and lowest speeds
(:class:`~dfhunt.wheelset.diagram.DiagramSpeeds`, :class:`~dfhunt.wheelset.diagram.Fold`, the
wheelset's records, their amplitudes turned back into ``Y_1``).  A branch that returns to
``Y_1 = 0`` ends at another Hopf point of the centred vehicle, a speed of the diagram
(``'hopf'``); any other end inside the validity is a balance end.  Saturated creep
(:mod:`._saturation`) is each wheelset's own block at its own amplitude.  The slope rule presumes every
other mode of the quasi-linear vehicle stable; a row where another mode is unstable holds an
unstable cycle whatever the slope (it is marked so, with the reason).

Every row carries the cycle's mode shape: amplitude and phase of every coordinate relative to
the leading wheelset's lateral displacement (``amplitude_y_2``, ``phase_y_f``, ...).  A row is
valid while every wheelset's amplitude lies inside its profile's validity interval.

The Nyquist / ``-1/N`` route needs a SISO loop: a vehicle's loop is MIMO (every wheelset has
its conicity, gravitational stiffness and lateral blocks), so it is refused with that reason;
the closed form is the single wheelset's quartic.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from typing import ClassVar, Mapping

import numpy as np

from .._validation import as_amplitudes
from ..results import TabularResult, describe_blocks, to_jsonable
from ._arclength import HOPF_END_REASON, chord_lengths, follow_branch, solve_on_branch
from ._balance import continuation, mode_dict, other_modes_stable
from ._model import VehicleHuntingModel, as_vehicle_model

__all__ = ["VehicleBifurcationDiagram", "vehicle_bifurcation_diagram", "VEHICLE_DIAGRAM_METHODS"]

#: Routes of the vehicle's diagram: the harmonic balance (each wheelset at its own amplitude).
VEHICLE_DIAGRAM_METHODS = ("harmonic-balance",)
#: Why the other routes are refused for a vehicle.
_REFUSED = {
    "nyquist": "the Nyquist / -1/N route needs a SISO loop; a vehicle's loop is MIMO (every "
               "wheelset has its own conicity, gravitational stiffness and lateral blocks, each at "
               "its own amplitude)",
    "closed-form": "the closed form is the single wheelset's characteristic quartic (report "
                   "Section 3), not a vehicle's",
}
LOST_REASON = ("the harmonic balance finds no cycle continuing the branch at this amplitude of the "
               "leading wheelset (the branch may turn back in Y_1, e.g. against a flange)")
OTHER_MODE_REASON = "another mode of the quasi-linear vehicle is unstable here: the cycle is unstable"


@dataclass(frozen=True, repr=False)
class VehicleBifurcationDiagram(TabularResult):
    """Result of :func:`vehicle_bifurcation_diagram`: the cycles' amplitudes against speed.

    Attributes
    ----------
    amplitude : ndarray
        The leading wheelset's lateral amplitude ``Y_1`` (length) of each row, the rows in order
        along the branch (the amplitude grid up to a turning point in ``Y_1``, then arclength).
    speed, frequency : ndarray
        ``V(Y_1)`` (length/time) and the cycle's frequency (rad/time); NaN where not valid.
    stable, branch, valid, reason : ndarray
        As in :class:`~dfhunt.wheelset.diagram.BifurcationDiagram` (slope rule; a row with
        another unstable mode is unstable, with the reason).
    mode : ndarray, complex, shape ``(rows, coordinates)``
        Every coordinate's complex amplitude relative to ``y_1`` (length/length or rad/length).
    hopf_speed, hopf_frequency, hopf_kind, folds, lowest_speed, lowest_speed_amplitude, lowest_speed_at
        As in :class:`~dfhunt.wheelset.diagram.BifurcationDiagram` (records :class:`~dfhunt.wheelset.diagram.Fold`).
    speeds : DiagramSpeeds
        The diagram's speeds (the wheelset's one rule of what a fold speed is).
    modes_at : Mapping[str, Mapping[str, tuple]]
        ``'hopf'``, ``'fold'``, ``'lowest'`` -> ``{coordinate: (amplitude, phase in degrees)}``
        of the cycle there (length or rad; the Hopf point's amplitudes are per unit ``Y_1``).
    hopf_resolved, hopf_resolution, hopf_speed_refined
        On a contact table checked against finer ones (:func:`~dfhunt.vehicle.vehicle_fold_check`):
        whether the table resolves the Hopf speed, why not, and the speed the finer tables converge
        to (length/time); None, '' and NaN unchecked.  The folds' ``resolved`` likewise.
    method, conicity_df : str
    model : VehicleHuntingModel
    units : Mapping[str, str]
    """

    amplitude: np.ndarray
    speed: np.ndarray
    frequency: np.ndarray
    stable: np.ndarray
    branch: np.ndarray
    valid: np.ndarray
    reason: np.ndarray
    mode: np.ndarray = field(repr=False)
    hopf_speed: float
    hopf_frequency: float
    hopf_kind: str
    folds: tuple
    lowest_speed: float
    lowest_speed_amplitude: float
    lowest_speed_at: str
    method: str
    conicity_df: str
    model: VehicleHuntingModel = field(repr=False)
    units: Mapping[str, str] = field(default_factory=dict)
    speeds: object = field(default=None, repr=False, compare=False)
    modes_at: Mapping = field(default_factory=dict, repr=False)
    hopf_resolved: object = field(default=None, repr=False)
    hopf_resolution: str = field(default="", repr=False)
    hopf_speed_refined: float = field(default=math.nan, repr=False)

    _columns: ClassVar[tuple[str, ...]] = (
        "amplitude", "speed", "frequency", "stable", "branch", "valid", "reason")

    @property
    def vehicle(self):
        """The vehicle (the model's)."""
        return self.model.vehicle

    @property
    def profile(self):
        """The leading wheelset's profile (every wheelset's: ``model.profiles``)."""
        return self.model.profiles[0]

    @property
    def lateral_blocks(self) -> tuple:
        """The leading wheelset's lateral blocks (every wheelset's: ``model.lateral_blocks``)."""
        return self.model.lateral_blocks[0]

    @property
    def setting(self) -> str:
        """``'vehicle / profile / blocks'`` of the leading wheelset (plots use it as their title)."""
        from ..results import describe_setting

        return " / ".join([self.vehicle.name, describe_setting(None, self.profile, self.lateral_blocks)])

    def coordinate_amplitude(self, coordinate: str) -> np.ndarray:
        """Amplitude of one coordinate along the branch (length or rad), e.g. ``'y_f'``."""
        names = self.vehicle.coordinates
        if coordinate not in names:
            raise ValueError(f"`coordinate` must be one of {', '.join(names)}; got {coordinate!r}.")
        return self.amplitude * np.abs(self.mode[:, names.index(coordinate)])

    def columns(self) -> dict:
        """The rows, then ``amplitude_<q>`` and ``phase_<q>`` (degrees) of every coordinate ``q``."""
        out = super().columns()
        for k, q in enumerate(self.vehicle.coordinates):
            out[f"amplitude_{q}"] = self.amplitude * np.abs(self.mode[:, k])
        for k, q in enumerate(self.vehicle.coordinates):
            out[f"phase_{q}"] = np.degrees(np.angle(self.mode[:, k]))
        return out

    @property
    def branches(self) -> tuple:
        """``(amplitude, speed, stable)`` arrays of every branch, in amplitude order."""
        out = []
        for b in range(int(self.branch.max()) + 1 if self.branch.size else 0):
            m = self.branch == b
            out.append((self.amplitude[m], self.speed[m], bool(self.stable[m][0])))
        return tuple(out)

    def cycles_at(self, speed: float) -> tuple:
        """The cycles of the diagram at ``speed`` (length/time): every crossing of ``V(Y_1) =
        speed`` on the valid rows, refined on the balance itself.

        Returns
        -------
        tuple of dict
            ``{"amplitude"`` (``Y_1``, length), ``"frequency"`` (rad/time), ``"stable"``,
            ``"mode"`` (``{coordinate: (amplitude, phase in degrees)}``)``}``, by amplitude.
        """
        return self.speed_table([speed])[0]["cycles"]

    def speed_table(self, speeds) -> tuple:
        """:meth:`cycles_at` of several speeds (length/time), every bracket of every speed refined
        at once: ``({"speed", "cycles"}, ...)`` in the order given."""
        from ..engine.roots import bracketed_roots

        S = np.atleast_1d(np.asarray(speeds, dtype=float)).ravel()
        V, ok = self.speed, self.valid
        d = V[None, :] - S[:, None]
        sk, pair = np.nonzero(ok[:-1] & ok[1:] & (np.sign(d[:, :-1]) * np.sign(d[:, 1:]) < 0))
        out = [{"speed": float(v), "cycles": []} for v in S]
        if not pair.size:
            return tuple({"speed": r["speed"], "cycles": ()} for r in out)
        model = self.model
        s, solve = self._branch()
        target = S[sk]

        def f(x):
            _, v, _, _, _, good = solve(x)
            return np.where(good, v, np.nan) - target

        x = bracketed_roots(f, s[pair], s[pair + 1], d[sk, pair], d[sk, pair + 1])
        y, _, w, q, _, good = solve(x)
        # the slope rule on the bracket (dV/ds > 0 along the branch), unless another mode is
        # unstable at either end
        other = self.reason == OTHER_MODE_REASON
        stable = (V[pair + 1] > V[pair]) & ~other[pair] & ~other[pair + 1]
        for k in np.flatnonzero(good):  # bookkeeping over the cycles found (row order)
            out[sk[k]]["cycles"].append({"amplitude": float(y[k]), "frequency": float(w[k]),
                                         "stable": bool(stable[k]),
                                         "mode": mode_dict(model.vehicle, y[k], q[k])})
        return tuple({"speed": r["speed"], "cycles": tuple(sorted(r["cycles"], key=lambda c: c["amplitude"]))}
                     for r in out)

    def _branch(self):
        """``(s, solve)``: the rows' arclength (:func:`~dfhunt.vehicle._arclength.chord_lengths`) and
        ``solve(s) -> (Y_1, V, omega, Q, dV/ds, converged)`` on the valid rows' branch."""
        return branch_solver(self.model, self.amplitude, self.speed, self.frequency, self.mode, self.valid)

    def _metadata(self):
        v = self.vehicle
        return {
            "vehicle": v.name, "coordinates": list(v.coordinates),
            "hopf_speed": to_jsonable(self.hopf_speed), "hopf_frequency": to_jsonable(self.hopf_frequency),
            "hopf_kind": self.hopf_kind, "folds": [f.to_dict() for f in self.folds],
            "lowest_speed": to_jsonable(self.lowest_speed),
            "lowest_speed_amplitude": to_jsonable(self.lowest_speed_amplitude),
            "lowest_speed_at": self.lowest_speed_at, "method": self.method,
            "conicity_df": self.conicity_df, "speeds": to_jsonable(self.speeds.row()),
            "hopf_resolved": self.hopf_resolved, "hopf_resolution": self.hopf_resolution,
            "hopf_speed_refined": to_jsonable(self.hopf_speed_refined),
            "modes_at": to_jsonable({k: {q: {"amplitude": a, "phase_deg": p} for q, (a, p) in m.items()}
                                     for k, m in self.modes_at.items()}),
            "parameters": dict(v.parameters),
            "profiles": [p.to_dict() if hasattr(p, "to_dict") else str(p) for p in self.model.profiles],
            "lateral_blocks": [describe_blocks(b) for b in self.model.lateral_blocks],
        }

    def _repr_items(self):
        u = self.units.get("speed", "")
        return [f"vehicle={self.vehicle.name}", f"hopf_speed={self.hopf_speed:.6g} {u}",
                f"hopf_kind={self.hopf_kind}", f"fold_speed={self.speeds.fold_speed:.6g} {u}",
                f"lowest_speed={self.lowest_speed:.6g} {u}", f"folds={len(self.folds)}",
                f"rows={self.amplitude.size}"]

    def plot(self, ax=None, **kwargs):
        """Every wheelset's and the frame's amplitude against speed
        (:func:`dfhunt.plotting.vehicle.vehicle_bifurcation_plot`)."""
        from ..plotting.vehicle import vehicle_bifurcation_plot

        return vehicle_bifurcation_plot(self, ax=ax, **kwargs)


def _amplitude_grid(model, amplitudes):
    from ..wheelset.quasilinear import DEFAULT_AMPLITUDE_POINTS, check_diagram_size

    L = model.units.length
    if amplitudes is None:
        ymax = model.require_validity("the vehicle's diagram needs the profiles' validity limit for "
                                      "its default amplitude grid (or pass `amplitudes`)")
        return np.linspace(0.0, ymax, DEFAULT_AMPLITUDE_POINTS)
    if np.size(amplitudes) > 400_000:
        check_diagram_size(1, np.size(amplitudes))
    Y = np.unique(as_amplitudes(amplitudes, "amplitudes", L).ravel())
    if Y.size < 2 or Y[0] != 0.0:
        raise ValueError(f"`amplitudes` must hold at least two distinct values ({L}) starting at 0, "
                         f"the Hopf point; got {Y.size} starting at {Y[0] if Y.size else 'nothing'}.")
    ymax = model.max_amplitude
    if Y[-1] > ymax:
        raise ValueError(f"`amplitudes` must lie in the profiles' validity interval |Y| <= {ymax:g} {L}; "
                         f"got {Y[-1]:g}. Beyond it the profile fit is not the wheel (errata item 10); "
                         "restrict the grid.")
    return Y


def _row_validity(model, Y, V, Q, conv, why):
    """``valid`` and ``reason`` of every row: converged and every wheelset inside its validity."""
    from ..wheelset.diagram import OUTSIDE_VALIDITY_REASON

    iy = [model.vehicle.coordinates.index(f"y_{w.name}") for w in model.vehicle.wheelsets]
    L = model.units.length
    reason = np.where(conv, "", np.where(why != "", why, LOST_REASON)).astype(object)
    valid = conv.copy()
    for w, prof, k in zip(model.vehicle.wheelsets, model.profiles, iy):  # a few wheelsets
        amp = Y * np.abs(Q[:, k])
        out = conv & ~(amp <= prof.max_amplitude)
        with np.errstate(invalid="ignore"):
            text = np.array([f"{OUTSIDE_VALIDITY_REASON} (wheelset {w.name} at {a:.4g} {L} > "
                             f"{prof.max_amplitude:g} {L})" for a in amp[out]], dtype=object)
        reason[out & valid] = text[valid[out]]
        valid &= ~out
    if valid.any():  # rows after the first invalid one are beyond the branch's valid part
        first_bad = np.flatnonzero(~valid)
        if first_bad.size:
            after = np.arange(Y.size) > first_bad[0]
            reason[after & valid] = reason[first_bad[0]]
            valid &= ~after
    return valid, reason.astype(str)


def _branch_rows(model, Y):
    """``Y_1, V, omega, Q, converged, why`` of the branch's rows: the continuation on the grid ``Y``
    and, where it stops inside the validity (a turning point in ``Y_1``), the pseudo-arclength
    continuation beyond (:func:`~dfhunt.vehicle._arclength.follow_branch`) instead of the grid's
    remaining rows."""
    V, W, Q, conv = continuation(model, Y)
    why = np.full(Y.size, "", dtype=object)
    k = int(np.argmin(conv)) if not conv.all() else Y.size
    if k == Y.size or k < 2:
        return Y, V, W, Q, conv, why.astype(str)
    limits = np.array([p.max_amplitude for p in model.profiles])
    iy = [model.vehicle.coordinates.index(f"y_{w.name}") for w in model.vehicle.wheelsets]
    if np.any(Y[k - 1] * np.abs(Q[k - 1, iy]) > limits):  # already beyond the validity: no turning point needed
        return Y, V, W, Q, conv, why.astype(str)
    ty, tv, tw, tq, tc, twhy = follow_branch(model, Y[:k], V[:k], W[:k], Q[:k], V[0], W[0])
    return (np.r_[Y[:k], ty], np.r_[V[:k], tv], np.r_[W[:k], tw], np.concatenate([Q[:k], tq]),
            np.r_[conv[:k], tc], np.concatenate([why[:k].astype(str), twhy]))


def branch_solver(model, Y1, V, W, Q, valid):
    """``(s, solve)`` of a diagram's rows: their arclength ``s`` and ``solve(s) -> (Y_1, V, omega, Q,
    dV/ds, converged)`` anywhere between two valid rows (:mod:`dfhunt.vehicle._arclength`)."""
    v0, w0 = V[0], W[0]
    s, X = chord_lengths(model, np.where(valid, Y1, np.nan), np.where(valid, V, np.nan),
                         np.where(valid, W, np.nan), np.where(valid[:, None], Q, np.nan), v0, w0)
    gs, gx = s[valid], X[valid]

    def solve(x):
        return solve_on_branch(model, x, gs, gx, v0, w0)

    return s, solve


def vehicle_bifurcation_diagram(vehicle, profile=None, *, amplitudes=None, lateral_blocks=(),
                                creep=None, conicity_df=None,
                                method: str = "harmonic-balance") -> VehicleBifurcationDiagram:
    """The describing-function bifurcation diagram of a vehicle (module docstring).

    Parameters
    ----------
    vehicle : VehicleHuntingModel or Vehicle
        The model, or a vehicle with ``profile`` (one for every wheelset or one each),
        ``lateral_blocks`` and ``creep`` (:func:`~dfhunt.vehicle.as_vehicle_model`).
    amplitudes : array_like, optional
        Grid of the leading wheelset's amplitude ``Y_1`` (length) from 0; default
        :data:`~dfhunt.wheelset.quasilinear.DEFAULT_AMPLITUDE_POINTS` points over the smallest
        validity interval of the profiles.
    conicity_df : str or ConicityDF, optional
        Default: the model's ('report').
    method : {'harmonic-balance'}
        ``'nyquist'`` and ``'closed-form'`` are refused with the reason (module docstring).

    Returns
    -------
    VehicleBifurcationDiagram

    Examples
    --------
    >>> from dfhunt.vehicle import get_vehicle
    >>> from dfhunt.wheelset.profile import PolynomialProfile
    >>> p = PolynomialProfile((0.0, 0.1, 0.0, 2000.0), (-0.012, 0.012), "m", "poly")
    >>> d = vehicle_bifurcation_diagram(get_vehicle("cooperrider-dytsi"), p, amplitudes=np.linspace(0, 0.004, 41))
    >>> round(d.hopf_speed, 3), d.hopf_kind, d.units["speed"]
    (57.804, 'subcritical', 'm/s')
    """
    from ..wheelset.diagram import diagram_features, fold_units

    if method in _REFUSED:
        raise ValueError(f"method {method!r} is not available for a vehicle: {_REFUSED[method]}; use "
                         "method='harmonic-balance'.")
    if method not in VEHICLE_DIAGRAM_METHODS:
        raise ValueError(f"`method` must be one of {', '.join(VEHICLE_DIAGRAM_METHODS)}; got {method!r}.")
    model = as_vehicle_model(vehicle, profile, lateral_blocks=lateral_blocks, creep=creep,
                             conicity_df=conicity_df)
    Y, V, W, Q, conv, why = _branch_rows(model, _amplitude_grid(model, amplitudes))
    valid, reason = _row_validity(model, Y, V, Q, conv, why)
    V, W = np.where(valid, V, np.nan), np.where(valid, W, np.nan)
    s, solve = branch_solver(model, Y, V, W, Q, valid)

    def speed_at(x, members):
        _, v, w, _, _, ok = solve(x)
        return np.where(ok, v, np.nan), np.where(ok, w, np.nan)

    def slope(x, members):
        *_, dv, ok = solve(x)
        return np.where(ok, dv, np.nan)

    speed_at.slope = slope
    L, T = model.units.length, model.units.time
    # the features along the branch's arclength s (a balance end inside the validity: not a speed)
    # a branch back at zero amplitude ends at a Hopf point (a speed), any other end inside the
    # validity is a balance end (not a speed)
    hopf_end = bool(np.any(reason == HOPF_END_REASON))
    f = diagram_features(s, V[None], W[None], valid[None], speed_at, reason=reason[None],
                         saturated=not hopf_end, units=fold_units(L, T))
    others = other_modes_stable(model, Y, V, W, Q)
    stable = f["stable"][0] & others
    reason = np.where(valid & ~others, OTHER_MODE_REASON, reason)
    sp = f["speeds"][0]
    if hopf_end:  # the last valid row is the other Hopf point, not the validity limit
        sp = dataclasses.replace(sp, **{k: "hopf" for k in ("fold_at", "lowest_speed_at")
                                        if getattr(sp, k) == "validity limit"})
    folds, sp, fold_modes = _on_amplitudes(model, s, Y, valid, solve, tuple(f["folds"][0]), sp)
    units = {"amplitude": L, "speed": f"{L}/{T}", "frequency": f"rad/{T}", "stable": "", "branch": "",
             "valid": "", "reason": "", "hopf_speed": f"{L}/{T}", "hopf_frequency": f"rad/{T}",
             "lowest_speed": f"{L}/{T}", "lowest_speed_amplitude": L}
    for q in model.vehicle.coordinates:
        units[f"amplitude_{q}"] = L if q.startswith("y_") else "rad"
        units[f"phase_{q}"] = "deg"
    if valid[0]:
        fold_modes["hopf"] = mode_dict(model.vehicle, 1.0, Q[0])
    return VehicleBifurcationDiagram(
        amplitude=Y, speed=V, frequency=W, stable=stable, branch=_branches(valid, stable),
        valid=valid, reason=reason, mode=np.where(valid[:, None], Q, np.nan), hopf_speed=sp.hopf_speed,
        hopf_frequency=sp.hopf_frequency, hopf_kind=sp.hopf_kind, folds=folds,
        lowest_speed=sp.lowest_speed, lowest_speed_amplitude=sp.lowest_speed_amplitude,
        lowest_speed_at=sp.lowest_speed_at, method=method, conicity_df=model.conicity_df.name,
        model=model, units=units, speeds=sp, modes_at=fold_modes)


def _on_amplitudes(model, s, Y, valid, solve, folds, sp):
    """The folds and speeds with their arclengths turned into ``Y_1`` (length), and the mode shapes
    at the fold and lowest speeds.  A row's own arclength gives its own ``Y_1``; a refined one is
    solved on the branch."""
    gs, gy = s[valid], Y[valid]
    keys = [("fold", sp.fold_amplitude), ("lowest", sp.lowest_speed_amplitude)]
    want = np.array([f.amplitude for f in folds] + [x for _, x in keys] + [sp.balance_end_amplitude], dtype=float)
    fin = np.isfinite(want)
    y = np.full(want.shape, np.nan)
    q = np.full((want.size, len(model.vehicle.coordinates)), np.nan, dtype=complex)
    if fin.any():
        y1, _, _, qq, _, ok = solve(want[fin])
        y[fin], q[fin] = np.where(ok, y1, np.nan), qq
        j = np.clip(np.searchsorted(gs, want[fin]), 0, max(gs.size - 1, 0))
        exact = gs.size > 0
        if exact:
            at_row = gs[j] == want[fin]
            y[np.flatnonzero(fin)[at_row]] = gy[j[at_row]]
    n = len(folds)
    folds = tuple(dataclasses.replace(f, amplitude=float(a)) for f, a in zip(folds, y[:n]))
    sp = dataclasses.replace(sp, fold_amplitude=float(y[n]), lowest_speed_amplitude=float(y[n + 1]),
                             balance_end_amplitude=float(y[n + 2]))
    modes = {}
    for k, (key, _) in enumerate(keys):  # the fold and the lowest speed
        a = y[n + k]
        if math.isfinite(a) and a > 0 and np.all(np.isfinite(q[n + k])):
            modes[key] = mode_dict(model.vehicle, a, q[n + k])
    return folds, sp, modes


def _branches(valid, stable):
    """Branch index of every row (maximal runs of valid rows of one stability), -1 if invalid."""
    starts = valid & np.concatenate([[True], ~valid[:-1] | (stable[1:] != stable[:-1])])
    return np.where(valid, np.cumsum(starts) - 1, -1)
