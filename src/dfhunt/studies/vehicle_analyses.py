"""What the describing-function commands compute on a vehicle preset, as frozen results.

* :func:`vehicle_analysis` — the harmonic-balance diagram of a
  :class:`~dfhunt.vehicle.VehicleHuntingModel` by each conicity describing function asked for
  (:func:`~dfhunt.vehicle.vehicle_bifurcation_diagram`), on a wheel-rail pair's contact table its
  folds tested on finer tables (:func:`~dfhunt.vehicle.vehicle_fold_check`), and on request the
  exact speeds (:func:`~dfhunt.vehicle.vehicle_exact_speeds`, minutes): a
  :class:`VehicleAnalysis` (``dfhunt assess`` and ``dfhunt bifurcation`` on a vehicle);
* :func:`vehicle_limit_cycles` — every cycle of the diagram at one speed, with the centred
  vehicle's own linear stability there: a :class:`VehicleLimitCycles` (``dfhunt limit-cycles``);
* :func:`vehicle_orbit_analysis` — the exact periodic orbits at one speed, shot from every cycle
  of the diagram, with the guesses that found none: a :class:`VehicleOrbitAnalysis`
  (``dfhunt orbit``).

Their text is in :mod:`dfhunt.studies.formatting` (``vehicle_analysis_text``, ...).  Speeds are
in the vehicle's length/time, amplitudes of the wheelsets and the frame in its length unit, yaw
and roll in rad.
"""

from __future__ import annotations

import math

from dataclasses import dataclass, field

import numpy as np

from ..results import Result, TabularResult, speed_table, speed_table_units
from ..wheelset.report_df import CONICITY_DF_VARIANTS

__all__ = ["VehicleAnalysis", "vehicle_analysis", "VehicleLimitCycles", "vehicle_limit_cycles",
           "VehicleOrbitAnalysis", "vehicle_orbit_analysis"]


def _fold_of(diagram, speed, amplitude):
    """The diagram's fold at ``speed`` and ``amplitude`` (the nearest), or None without folds."""
    if not diagram.folds:
        return None
    return min(diagram.folds, key=lambda f: (abs(f.speed - speed), abs(f.amplitude - amplitude)))


class _OnVehicle:
    """The ``setting`` of a result that carries its ``model`` (a :class:`~dfhunt.vehicle.VehicleHuntingModel`)."""

    @property
    def setting(self) -> str:
        """``'vehicle / profile / blocks'`` of the leading wheelset (plots use it as their title)."""
        from ..results import describe_setting

        m = self.model
        return " / ".join([m.vehicle.name, describe_setting(None, m.profiles[0], m.lateral_blocks[0])])


def _check_hopf_against_linear(model, diagrams) -> None:
    """Refuse diagrams whose Hopf speed contradicts the eigenvalues of the same vehicle linearised
    at ``y = 0`` (:func:`~dfhunt.vehicle.vehicle_linear_stability` with every wheelset's profile and
    lateral blocks) by more than :data:`~dfhunt.studies.checks.HOPF_LINEAR_RTOL`, or where one
    route has a Hopf point and the other none: the diagram's speeds would rest on a start the
    linear route denies (the wheelset's :func:`~dfhunt.studies.checks.hopf_check`)."""
    from ..vehicle import vehicle_linear_stability
    from .checks import HOPF_LINEAR_RTOL

    try:
        lin = float(vehicle_linear_stability(model.vehicle, profile=model.profiles,
                                             lateral_blocks=model.lateral_blocks).critical_speed)
    except ValueError:  # no crossing to find (e.g. a negative centred conicity)
        lin = math.nan
    u = f"{model.units.length}/{model.units.time}"
    for d in diagrams:
        H = float(d.hopf_speed)
        both, neither = math.isfinite(H) and math.isfinite(lin), not (math.isfinite(H) or math.isfinite(lin))
        if neither or (both and abs(H / lin - 1.0) <= HOPF_LINEAR_RTOL):
            continue
        raise ValueError(f"the {d.conicity_df} diagram's Hopf speed {H:.6g} {u} disagrees with the "
                         f"linear critical speed {lin:.6g} {u} of the same vehicle linearised at y = 0 "
                         f"(eigenvalues; more than {HOPF_LINEAR_RTOL:g} apart): no speed is reported; "
                         "check the profile near y = 0 and the lateral blocks at zero amplitude")


def _speed_units(model) -> dict:
    return speed_table_units(model.units.length, model.units.time)


@dataclass(frozen=True, repr=False)
class VehicleAnalysis(_OnVehicle, Result):
    """Result of :func:`vehicle_analysis`: one vehicle diagram per conicity describing function.

    Attributes
    ----------
    diagrams : tuple of VehicleBifurcationDiagram
        In the order asked for (``'both'``: report, then sidf); on a contact table checked on
        finer tables, their folds and Hopf speed flagged resolved or not.
    model : VehicleHuntingModel
        What was analysed.
    exact : VehicleExactSpeeds or None
        The exact speeds (rigid track), when asked for.
    assumptions : tuple of str
        What the numbers assume, in words (the caller's, then the fold check's).
    """

    diagrams: tuple
    model: object = field(repr=False)
    exact: object = field(default=None, repr=False)
    assumptions: tuple = field(default=(), repr=False)

    _repr_span_columns = ("hopf_speed", "lowest_speed")

    @property
    def units(self) -> dict:
        """Units of the speed table (:meth:`columns`)."""
        return _speed_units(self.model)

    def columns(self) -> dict:
        """One row per conicity DF: its name and its speeds (:func:`~dfhunt.results.speed_table`)."""
        return speed_table(self.diagrams)

    def point(self, conicity_df: str, key: str) -> dict:
        """The fold (``key='fold'``) or lowest speed (``'lowest'``) of one diagram: speed, the
        leading wheelset's amplitude, where it sits, every coordinate's amplitude and phase there
        and, at a fold, whether the contact table resolves it (``resolved`` None: not checked)."""
        (d,) = [d for d in self.diagrams if d.conicity_df == conicity_df]
        sp = d.speeds
        at = {"fold": (sp.fold_speed, sp.fold_amplitude, sp.fold_at),
              "lowest": (sp.lowest_speed, sp.lowest_speed_amplitude, sp.lowest_speed_at)}[key]
        mode = d.modes_at.get(key, {})
        fold = _fold_of(d, at[0], at[1]) if at[2] == "fold" else None
        return {"speed": at[0], "amplitude_y_1": at[1], "at": at[2],
                "amplitudes": {q: a for q, (a, _) in mode.items()},
                "phases_deg": {q: p for q, (_, p) in mode.items()},
                "resolved": None if fold is None else fold.resolved,
                "resolution": "" if fold is None else fold.resolution}

    def _speeds_record(self, d) -> dict:
        T = self.model.units
        return {"conicity_df": d.conicity_df, "hopf_speed": d.hopf_speed,
                "hopf_frequency": d.hopf_frequency, "hopf_kind": d.hopf_kind,
                "hopf_mode": {q: {"ratio": a, "phase_deg": p} for q, (a, p) in d.modes_at.get("hopf", {}).items()},
                "hopf_resolved": d.hopf_resolved, "hopf_resolution": d.hopf_resolution,
                "fold": self.point(d.conicity_df, "fold"), "lowest": self.point(d.conicity_df, "lowest"),
                "folds": [f.to_dict() for f in d.folds],
                "units": {"speed": f"{T.length}/{T.time}", "frequency": f"rad/{T.time}",
                          "amplitude": T.length, "yaw and roll amplitudes": "rad", "phase": "deg"}}

    def to_dict(self) -> dict:
        """The assessment record (``dfhunt assess --json``, ``assessment.json``): the vehicle, its
        profile and blocks, per conicity DF the speeds with every coordinate's amplitude there,
        the exact speeds (or None) and the assumptions."""
        m = self.model
        return {"vehicle": m.vehicle.name, "order": m.order, "wheelsets": m.wheelsets,
                "profile": m.profiles[0].to_dict(),
                "lateral_blocks": self.diagrams[0].to_dict()["lateral_blocks"][0],
                "describing_function": [self._speeds_record(d) for d in self.diagrams],
                "exact": None if self.exact is None else self.exact.to_dict(),
                "assumptions": list(self.assumptions)}

    def diagram_summary(self, speeds=None) -> dict:
        """``summary.json`` of ``dfhunt bifurcation``: per conicity DF the diagram without its
        columns and, at ``speeds`` (length/time), every cycle with each body's amplitude."""
        data = {"vehicle": self.model.vehicle.name, "assumptions": list(self.assumptions),
                **{d.conicity_df: {k: v for k, v in d.to_dict().items() if k != "columns"}
                   for d in self.diagrams}}
        if speeds is not None:
            for d in self.diagrams:
                data[d.conicity_df]["speed_table"] = [
                    {"speed": r["speed"], "cycles": [dict(c, mode={q: {"amplitude": a, "phase_deg": p}
                                                                    for q, (a, p) in c["mode"].items()})
                                                      for c in r["cycles"]]} for r in d.speed_table(speeds)]
        return data

    def branches_csv(self, conicity_df: str) -> str:
        """The branches of one diagram as CSV (:meth:`~dfhunt.vehicle.VehicleBifurcationDiagram.to_csv`)."""
        (d,) = [d for d in self.diagrams if d.conicity_df == conicity_df]
        return d.to_csv()

    def plot(self, fig=None):
        """One panel per diagram, each titled with its conicity DF
        (:func:`dfhunt.plotting.vehicle.vehicle_analysis_plot`)."""
        from ..plotting.vehicle import vehicle_analysis_plot

        return vehicle_analysis_plot(self, fig=fig)


def _variants(conicity_df) -> tuple:
    v = conicity_df or "report"
    return CONICITY_DF_VARIANTS if v == "both" else (v,)


def _fold_checked(model, diagrams, finer_profiles, amplitudes) -> tuple:
    """``(diagrams, sentences)``: the folds followed through the finer tables, and what that says."""
    from ..geometry.fold_resolution import table_grid_step
    from ..vehicle import vehicle_fold_check

    checked = [vehicle_fold_check(d, finer_profiles, amplitudes=amplitudes) for d in diagrams]
    steps = ", ".join(f"{table_grid_step(p):.3g}" for p in (model.profiles[0], *finer_profiles))
    return checked, [f"folds checked: each followed through the contact tables of grid steps {steps} "
                     f"{model.units.length} on every wheelset (a fold the grid does not resolve is "
                     "flagged resolved = false, with the reason)"]


def _exact_speeds(model, progress):
    """The exact speeds of the vehicle, ``progress('exact', None)`` first, then
    ``progress('orbit', (count, orbit))`` for every orbit of the branch."""
    from ..vehicle import vehicle_exact_speeds

    if progress is not None:
        progress("exact", None)
    each = None if progress is None else (lambda count, orbit: progress("orbit", (count, orbit)))
    return vehicle_exact_speeds(model.vehicle, list(model.profiles), lateral_blocks=model.lateral_blocks,
                                creep=model.creep, progress=each)


def vehicle_analysis(model, conicity_df: str = "report", *, amplitudes=None, finer_profiles=None,
                     exact: bool = False, assumptions=(), progress=None) -> VehicleAnalysis:
    """The harmonic-balance diagram of a vehicle by each conicity DF, checked, with its exact speeds.

    Parameters
    ----------
    model : VehicleHuntingModel
        The vehicle with its profiles, blocks and creep law.
    conicity_df : str, default 'report'
        A conicity describing function, or ``'both'`` (report, then sidf).
    amplitudes : array_like, optional
        Grid of the leading wheelset's amplitude from 0 (the vehicle's length unit); default the
        diagram's.
    finer_profiles : sequence of profiles, optional
        The pair's contact table computed finer (2x, 4x) for every wheelset: a fold they do not
        keep is flagged unresolved (None: not checked).  Only on a contact table.
    exact : bool, default False
        Also follow the exact orbit branch from the Hopf point (rigid track; minutes).
    assumptions : sequence of str, optional
        What the caller assumed, kept on the result (the fold check's sentence follows).
    progress : callable ``progress(stage, info)``, optional
        With ``exact``: ``('exact', None)`` before the branch, ``('orbit', (count, orbit))`` after
        each of its orbits.

    Returns
    -------
    VehicleAnalysis

    Raises
    ------
    ValueError
        ``finer_profiles`` on a profile that is no contact table; a diagram whose Hopf speed
        contradicts the eigenvalues of the vehicle linearised at ``y = 0``; the diagram's own
        refusals.
    """
    from ..vehicle import VehicleHuntingModel, vehicle_bifurcation_diagram

    if not isinstance(model, VehicleHuntingModel):
        raise TypeError(f"`model` must be a VehicleHuntingModel; got {type(model).__name__}.")
    diagrams = [vehicle_bifurcation_diagram(model.replace(conicity_df=v), amplitudes=amplitudes)
                for v in _variants(conicity_df)]
    _check_hopf_against_linear(model, diagrams)
    if finer_profiles is not None and not hasattr(model.profiles[0], "y_grid"):
        raise ValueError(f"`finer_profiles` recheck the folds of a contact table (a wheel-rail pair); "
                         f"the model's profile {model.profiles[0].name!r} is none: leave them out.")
    said = list(assumptions)
    if finer_profiles is not None:
        diagrams, checked = _fold_checked(model, diagrams, finer_profiles, amplitudes)
        said += checked
    return VehicleAnalysis(diagrams=tuple(diagrams), model=model,
                           exact=_exact_speeds(model, progress) if exact else None,
                           assumptions=tuple(said))


@dataclass(frozen=True, repr=False)
class VehicleLimitCycles(_OnVehicle, TabularResult):
    """Result of :func:`vehicle_limit_cycles`: every cycle of a vehicle's diagram at one speed.

    Attributes
    ----------
    speed : float
        The speed (length/time).
    cycles : tuple of dict
        Per cycle: ``amplitude`` (leading wheelset, length), ``frequency`` (rad/time), ``stable``
        and ``mode`` (coordinate -> (amplitude, phase in deg)).
    centre_stable : bool
        The centred vehicle's own eigenvalues at ``speed`` (profile linearised on every wheelset).
    diagram : VehicleBifurcationDiagram
    model : VehicleHuntingModel
    assumptions : tuple of str
    """

    speed: float
    centre_stable: bool
    cycles: tuple = field(repr=False)
    diagram: object = field(repr=False)
    model: object = field(repr=False)
    assumptions: tuple = field(default=(), repr=False)

    _row_noun = "cycles"

    @property
    def units(self) -> dict:
        L, T = self.model.units.length, self.model.units.time
        return {"speed": f"{L}/{T}", "amplitude": L, "frequency": f"rad/{T}", "stable": ""}

    def columns(self) -> dict:
        """One row per cycle: amplitude of the leading wheelset, frequency, stability."""
        return {"amplitude": np.array([c["amplitude"] for c in self.cycles], dtype=float),
                "frequency": np.array([c["frequency"] for c in self.cycles], dtype=float),
                "stable": np.array([bool(c["stable"]) for c in self.cycles], dtype=bool)}

    def to_dict(self) -> dict:
        """The ``--json`` of ``dfhunt limit-cycles`` on a vehicle."""
        L, T = self.model.units.length, self.model.units.time
        return {"vehicle": self.model.vehicle.name, "speed": self.speed,
                "conicity_df": self.diagram.conicity_df, "centre_stable": self.centre_stable,
                "hopf_speed": self.diagram.hopf_speed, "cycles": list(self.cycles),
                "assumptions": list(self.assumptions),
                "units": {"speed": f"{L}/{T}", "amplitude": L, "frequency": f"rad/{T}",
                          "mode": f"{L} (y_*) or rad (psi_*, phi_*); phase in deg"}}

    def plot(self, ax=None, **kwargs):
        """The diagram (:meth:`~dfhunt.vehicle.VehicleBifurcationDiagram.plot`) with the speed marked."""
        from ..plotting import PlotHandle

        handle = self.diagram.plot(ax=ax, **kwargs)
        ax = handle.axes[0, 0]
        mark = ax.axvline(self.speed, color="0.4", ls=":", lw=1.0, label=f"V = {self.speed:g}")
        return PlotHandle([handle.artists(), mark], handle.axes, handle.figure, handle.legend)


def vehicle_limit_cycles(model, speed: float, *, conicity_df: str = "report", amplitudes=None,
                         assumptions=()) -> VehicleLimitCycles:
    """Every limit cycle of a vehicle's harmonic-balance diagram at ``speed``.

    Parameters
    ----------
    model : VehicleHuntingModel
    speed : float
        Forward speed (the vehicle's length/time), > 0.
    conicity_df : str, default 'report'
        The conicity describing function of the diagram.
    amplitudes : array_like, optional
        Grid of the leading wheelset's amplitude from 0 (length); default the diagram's.
    assumptions : sequence of str, optional
        What the caller assumed, kept on the result.

    Returns
    -------
    VehicleLimitCycles
    """
    from ..vehicle import vehicle_bifurcation_diagram

    if not speed > 0:
        raise ValueError(f"`speed` must be > 0; got {speed!r}.")
    d = vehicle_bifurcation_diagram(model.replace(conicity_df=conicity_df), amplitudes=amplitudes)
    _check_hopf_against_linear(model, [d])
    centre_stable = bool(np.max(np.linalg.eigvals(model.state_matrix(speed)).real) < 0)
    return VehicleLimitCycles(speed=float(speed), centre_stable=centre_stable,
                              cycles=tuple(d.cycles_at(speed)), diagram=d, model=model,
                              assumptions=tuple(assumptions))


@dataclass(frozen=True, repr=False)
class VehicleOrbitAnalysis(_OnVehicle, TabularResult):
    """Result of :func:`vehicle_orbit_analysis`: the exact orbits of a vehicle at one speed.

    Attributes
    ----------
    speed : float
        The speed (length/time).
    guesses_from : str
        The conicity DF whose cycles started the shooting.
    orbits : tuple of VehicleOrbit
        The orbits found, one per cycle that converged.
    failures : tuple of str
        Why each other cycle found no orbit.
    model : VehicleHuntingModel
    assumptions : tuple of str
    """

    speed: float
    guesses_from: str
    orbits: tuple = field(repr=False)
    model: object = field(repr=False)
    failures: tuple = field(default=(), repr=False)
    assumptions: tuple = field(default=(), repr=False)

    _row_noun = "orbits"

    @property
    def units(self) -> dict:
        L, T = self.model.units.length, self.model.units.time
        return {"speed": f"{L}/{T}", "frequency": f"rad/{T}", "stable": "", "max_multiplier": "1",
                **{f"amplitude_{q}": (L if q.startswith("y_") else "rad") for q in self._coordinates()}}

    def _coordinates(self) -> tuple:
        return tuple(self.orbits[0].amplitudes) if self.orbits else ()

    def columns(self) -> dict:
        """One row per orbit: frequency, stability, largest multiplier, every amplitude."""
        out = {"frequency": np.array([o.frequency for o in self.orbits], dtype=float),
               "stable": np.array([bool(o.stable) for o in self.orbits], dtype=bool),
               "max_multiplier": np.array([o.max_multiplier for o in self.orbits], dtype=float)}
        out.update({f"amplitude_{q}": np.array([o.amplitudes[q] for o in self.orbits], dtype=float)
                    for q in self._coordinates()})
        return out

    def to_dict(self) -> dict:
        """The ``--json`` of ``dfhunt orbit`` on a vehicle."""
        return {"vehicle": self.model.vehicle.name, "speed": self.speed, "guesses_from": self.guesses_from,
                "orbits": [o.to_dict() for o in self.orbits], "failures": list(self.failures),
                "assumptions": list(self.assumptions)}

    def plot(self, ax=None, **kwargs):
        """The first orbit's lateral displacements over a period
        (:func:`dfhunt.plotting.vehicle.vehicle_orbit_plot`)."""
        if not self.orbits:
            raise ValueError(f"no orbit at V = {self.speed:g} to plot (failures: {len(self.failures)}).")
        return self.orbits[0].plot(ax=ax, **kwargs)


def vehicle_orbit_analysis(model, speed: float, *, conicity_df: str = "sidf",
                           assumptions=()) -> VehicleOrbitAnalysis:
    """The exact periodic orbits of a vehicle at ``speed``, shot from every cycle of its diagram.

    Parameters
    ----------
    model : VehicleHuntingModel
    speed : float
        Forward speed (the vehicle's length/time), > 0.
    conicity_df : str, default 'sidf'
        The conicity describing function whose cycles give the guesses (the leading wheelset's
        amplitude).
    assumptions : sequence of str, optional
        What the caller assumed, kept on the result.

    Returns
    -------
    VehicleOrbitAnalysis
        A guess that converges to no orbit is a failure with its reason, not an error.
    """
    from ..vehicle import vehicle_bifurcation_diagram, vehicle_periodic_orbit

    if not speed > 0:
        raise ValueError(f"`speed` must be > 0; got {speed!r}.")
    d = vehicle_bifurcation_diagram(model, conicity_df=conicity_df)
    orbits, failures = [], []
    for c in d.cycles_at(speed):  # a few cycles, each one shooting (not vectorizable)
        try:
            orbits.append(vehicle_periodic_orbit(model.vehicle, list(model.profiles), speed,
                                                 guess=c["amplitude"], lateral_blocks=model.lateral_blocks,
                                                 creep=model.creep))
        except ValueError as exc:
            failures.append(str(exc))
    return VehicleOrbitAnalysis(speed=float(speed), guesses_from=conicity_df, orbits=tuple(orbits),
                                failures=tuple(failures), model=model, assumptions=tuple(assumptions))
