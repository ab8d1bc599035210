"""Exact periodic orbits of one model at the speeds asked for, or along their branch, with verdicts.

:func:`orbit_analysis` is what ``dfhunt orbit`` computes and prints: at every speed the exact
orbits reached from the describing-function cycles
(:func:`~dfhunt.wheelset.periodic_orbits`, each with the centred wheelset's linear stability
and the verdict of what the orbits mean), or — with ``branch=(vmin, vmax)`` — the orbit family
continued in speed from the smallest orbit at the one speed (:func:`~dfhunt.wheelset.orbit_branch`)
with the centre's stability along it.  The time-domain model has no series track spring
(``k_track = inf``), which the result's :attr:`OrbitAnalysis.note` says.  The result is a frozen
:class:`OrbitAnalysis` with ``.plot()``, ``.to_dict()`` (the JSON of ``dfhunt orbit --json``),
``.to_csv()`` (one row per orbit) and a short repr; its text is
:func:`dfhunt.studies.formatting.orbit_text`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import ClassVar, Mapping

import numpy as np

from ..results import TabularResult, to_jsonable
from ..wheelset.model import HuntingModel, ModelParts

__all__ = ["OrbitAnalysis", "orbit_analysis", "ORBIT_COLUMNS"]

#: Columns of the table (one row per orbit), in order.
ORBIT_COLUMNS = ("speed", "amplitude", "yaw_amplitude", "frequency", "stable",
                 "max_nontrivial_modulus", "trivial_multiplier_error", "guess")


@dataclass(frozen=True, repr=False)
class OrbitAnalysis(ModelParts, TabularResult):
    """Result of :func:`orbit_analysis`: exact orbits at some speeds or along a branch.

    Attributes
    ----------
    orbits : tuple of WheelsetOrbit
        Every orbit found, speed by speed (or in branch order).
    speeds : ndarray
        The speeds asked for, or those of the branch's orbits (length/time).
    conicity_df : str
        The describing function whose cycles started the shooting (``'both'``: both).
    failures : tuple of str
        The guesses that did not converge, ``'V=<speed>: <reason>'``.
    verdicts : tuple of dict
        Per speed asked for (not on a branch): ``speed``, ``centre_stable``,
        ``centre_critical_speed`` (length/time), ``regime`` and the one-sentence ``verdict``.
    branch : SpeedBranch or None
        The continued family (``branch=``).
    branch_verdict : dict or None
        On a branch: the centre's ``centre_stable`` at each of its speeds, its
        ``centre_critical_speed`` and the ``verdict`` sentence.
    model : HuntingModel
        What was computed (its ``k_track`` is not in the time-domain equations).
    assumptions : tuple of str
    converted : Mapping[str, dict]
        Units the caller converted, for the record.
    """

    orbits: tuple
    speeds: np.ndarray = field(repr=False)
    conicity_df: str
    failures: tuple = field(repr=False)
    verdicts: tuple = field(repr=False)
    model: HuntingModel = field(repr=False)
    branch: object = field(default=None, repr=False, compare=False)
    branch_verdict: dict | None = field(default=None, repr=False)
    assumptions: tuple = field(default=(), repr=False)
    converted: Mapping = field(default_factory=dict, repr=False)

    _columns: ClassVar[tuple] = ORBIT_COLUMNS
    _row_noun: ClassVar[str] = "orbits"

    def columns(self) -> dict:
        """One row per orbit: :data:`ORBIT_COLUMNS`."""
        out = {k: np.array([getattr(o, k) for o in self.orbits]) for k in ORBIT_COLUMNS}
        if not self.orbits:
            out = {k: np.zeros(0, dtype=bool if k == "stable" else str if k == "guess" else float)
                   for k in ORBIT_COLUMNS}
        return out

    @property
    def units(self) -> dict:
        """Units of the JSON (and of the table's columns)."""
        L, T = self.params.units.length, self.params.units.time
        return {"speed": f"{L}/{T}", "amplitude": L, "yaw_amplitude": "rad",
                "frequency": f"rad/{T}", "period": T, "floquet_multipliers": "1",
                "max_nontrivial_modulus": "1", "trivial_multiplier_error": "1",
                "initial_state": {"y": L, "y_dot": f"{L}/{T}", "psi": "rad", "psi_dot": f"rad/{T}"},
                "centre_critical_speed": f"{L}/{T}"}

    def column_units(self) -> dict:
        u = self.units
        return {k: (u.get(k, "") if isinstance(u.get(k, ""), str) else "") for k in self.columns()}

    @property
    def note(self) -> str:
        """What the orbits assume, in one line: the rigid track, the creep law, the caller's
        assumptions and conversions."""
        from .formatting import units_note

        note = f"time-domain model: no series track spring (k_track = inf); {self.creep.note}"
        if not math.isinf(self.params.k_track):
            note += f"; the preset's k_track = {self.params.k_track:g} {self.params.unit_of('k_track')} is ignored"
        note += "".join(f"; {s}" for s in self.assumptions)
        if self.converted:
            note += f"; {units_note(self.converted)}"
        return note

    def to_dict(self) -> dict:
        """JSON-safe (``dfhunt orbit --json``): the orbits' summaries, the speeds, the failures,
        the note, the branch's stop reasons and verdict or the verdict at each speed (one speed:
        its fields at the top level too), the creep law, the model and the units."""
        extra = {}
        if self.branch is not None:
            extra = {"stop_reasons": list(self.branch.stop_reasons), **self.branch_verdict}
        single = self.verdicts[0] if len(self.verdicts) == 1 else {}
        return to_jsonable({
            "orbits": [o.summary() for o in self.orbits], "speeds": self.speeds,
            "conicity_df": self.conicity_df, "failures": list(self.failures), "note": self.note,
            **extra, "creep": self.creep.to_dict(),
            **({"converted": dict(self.converted)} if self.converted else {}),
            **{k: v for k, v in single.items() if k != "speed"},
            **({"verdicts": list(self.verdicts)} if self.verdicts else {}),
            "params": self.params.to_dict(), "profile": self.profile.to_dict(), "units": self.units})

    def plot(self, ax=None, **kwargs):
        """The branch, or the orbits in the ``(y, psi)`` plane
        (:func:`dfhunt.plotting.orbits.orbit_analysis_plot`)."""
        from ..plotting.orbits import orbit_analysis_plot

        return orbit_analysis_plot(self, ax=ax, **kwargs)


def orbit_analysis(model: HuntingModel, speeds, *, conicity_df: str = "both", branch=None,
                   progress=None, assumptions=(), converted=None) -> OrbitAnalysis:
    """The exact periodic orbits of ``model`` at ``speeds``, or along their branch in speed.

    Parameters
    ----------
    model : HuntingModel
        One wheelset on its profile with its lateral blocks and creep law (rigid track in the
        time domain: its ``k_track`` is not used).
    speeds : float or array_like
        Speeds (length/time, > 0); with ``branch``, the one starting speed.
    conicity_df : str, default 'both'
        The describing function whose cycles start the shooting (``'both'``: every one's;
        on a branch ``'both'`` means sidf).
    branch : (float, float), optional
        ``(vmin, vmax)`` (length/time): continue the family from the smallest orbit at the
        starting speed, through the fold, within this speed range.
    progress : callable, optional
        Per speed ``progress("speed", (i, n, speed, orbits))`` when there are several; on a
        branch ``progress("branch", (count, orbit))`` per continuation point.
    assumptions : sequence of str, optional
    converted : Mapping, optional
        Kept on the result (its :attr:`~OrbitAnalysis.note`).

    Returns
    -------
    OrbitAnalysis

    Raises
    ------
    ValueError
        A branch from several speeds, or the refusals of
        :func:`~dfhunt.wheelset.periodic_orbits` and :func:`~dfhunt.wheelset.orbit_branch`.
    """
    if not isinstance(model, HuntingModel):
        raise TypeError(f"`model` must be a HuntingModel; got {type(model).__name__}.")
    speeds = np.atleast_1d(np.asarray(speeds, dtype=float))
    keep = dict(model=model, conicity_df=conicity_df, assumptions=tuple(assumptions),
                converted=dict(converted or {}))
    if branch is not None:
        if speeds.size != 1:
            raise ValueError("a branch starts from one speed; give a single speed")
        br = _branch(model, tuple(branch), float(speeds[0]), conicity_df, progress)
        return OrbitAnalysis(orbits=tuple(br.orbits), speeds=br.speed, failures=(), verdicts=(),
                             branch=br, branch_verdict=_branch_verdict(model, br), **keep)
    from ..wheelset import periodic_orbits

    orbits, failures, verdicts = [], [], []
    for i, V in enumerate(speeds):
        res = periodic_orbits(model, speed=float(V), conicity_df=conicity_df)
        orbits += list(res.orbits)
        failures += [f"V={V:g}: {f}" for f in res.failures]
        verdicts.append({"speed": float(V), "centre_stable": res.centre_stable,
                         "centre_critical_speed": res.centre_critical_speed,
                         "regime": res.regime, "verdict": res.verdict})
        if progress is not None and speeds.size > 1:
            progress("speed", (i, speeds.size, float(V), len(res.orbits)))
    return OrbitAnalysis(orbits=tuple(orbits), speeds=speeds, failures=tuple(failures),
                         verdicts=tuple(verdicts), **keep)


def _branch(model, speed_range, V0, conicity_df, progress):
    from ..wheelset import orbit_branch

    def each(count, orbit):
        progress("branch", (count, orbit))

    variant = "sidf" if conicity_df == "both" else conicity_df
    return orbit_branch(model, speed_range=speed_range, start_speed=V0, conicity_df=variant,
                        progress=each if progress is not None else None)


def _branch_verdict(model, br) -> dict:
    """The centre's linear stability at every speed of a branch, and a sentence saying what it means."""
    from ..wheelset.verdict import centre_stability

    L, T = model.units.length, model.units.time
    c = centre_stability(model.rigid_track().params, model.profile, br.speed,
                         lateral_blocks=model.lateral_blocks)
    vc = c.critical_speed
    if vc == vc:
        where = f"is linearly stable below {vc:.3f} {L}/{T} and unstable above"
    else:
        where = (f"is linearly {'stable' if bool(c.stable.ravel()[0]) else 'unstable'} at every "
                 "speed (centred conicity <= 0)")
    return {
        "centre_stable": [bool(x) for x in c.stable], "centre_critical_speed": vc,
        "verdict": (f"the centred wheelset (rigid track) {where}: a stable orbit where the centre "
                    "is unstable is hunting, an "
                    "unstable orbit where the centre is stable bounds its basin (larger disturbances "
                    "grow); `dfhunt orbit --speed V` gives the verdict at one speed"),
    }
