"""How good is the describing function?  Its limit cycles against the exact periodic orbits.

:class:`DFComparison` is the one table behind every such comparison: one row per
exact orbit (speed, amplitude ``max |y|``, frequency, Floquet stability), and per
conicity describing function the predicted cycle paired with it — the cycle of
the same stability at the same speed nearest in amplitude, within
:data:`PAIRING_RTOL` — with the relative errors.  :func:`pair_prediction` makes
the pairing.

:func:`describing_function_accuracy` builds one (:class:`DFAccuracyTable`) over a
grid of speeds: it finds the exact orbits by shooting from the cycles of every
conicity describing function and from the orbits of the previous speed.  The Law &
Brand study compares a whole exact branch the same way
(:class:`dfhunt.studies.law_brand_orbits.FlangeBranchComparison`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Callable, ClassVar, Mapping, Sequence

import numpy as np

from .._validation import check_kwargs
from ..engine.periodic import continue_periodic_orbits
from ..results import TabularResult, describe_blocks, to_jsonable
from .orbits import (
    ORBIT_ATOL,
    ORBIT_RTOL,
    WheelsetOrbit,
    describing_function_guesses,
    distinct_orbits,
    orbit_rejection_reason,
    periodic_orbit,
    rigid_track,
)
from .creep import describe_creep
from .parameters import WheelsetParameters
from .report_df import CONICITY_DF_VARIANTS, CONICITY_DFS, get_conicity_df
from .time_domain import WheelsetEquations

__all__ = ["DFComparison", "DFAccuracyTable", "describing_function_accuracy", "pair_prediction",
           "conicity_dfs",
           "PAIRING_RTOL", "SWEEP_CONTINUATION_STEPS"]

#: A describing-function cycle is paired with an exact orbit of the same stability when their
#: amplitudes differ by less than this fraction of the exact amplitude.
PAIRING_RTOL = 0.5
#: Number of natural-continuation steps :func:`describing_function_accuracy` starts with when
#: it follows an orbit from one speed of its grid to the next.
SWEEP_CONTINUATION_STEPS = 4
#: Largest number of orbits of that continuation.
SWEEP_MAX_POINTS = 50
#: The continuation has reached the next speed when it ends within this relative distance.
SWEEP_END_RTOL = 1e-9


def conicity_dfs(variants) -> tuple:
    """The conicity describing functions named (or given) in ``variants``, resolved.

    A ``ValueError`` or ``TypeError`` of :func:`~dfhunt.wheelset.report_df.get_conicity_df`
    is re-raised naming the argument ``variants``.
    """
    try:
        return tuple(get_conicity_df(v) for v in variants)
    except (ValueError, TypeError) as exc:
        raise type(exc)(f"`variants`: {exc}") from None


def pair_prediction(amplitude: float, stable: bool, predicted_amplitudes, predicted_stable):
    """Index of the predicted cycle paired with an exact orbit, or None.

    The predicted cycle of the same stability nearest in amplitude, if its amplitude
    differs from the exact ``amplitude`` by less than ``PAIRING_RTOL * amplitude``.
    """
    amp = np.asarray(predicted_amplitudes, dtype=float)
    same = np.asarray(predicted_stable, dtype=bool) == bool(stable)
    err = np.where(same, np.abs(amp - amplitude), np.inf)
    if err.size == 0 or not np.min(err) < PAIRING_RTOL * amplitude:
        return None
    return int(np.argmin(err))


@dataclass(frozen=True, repr=False)
class DFComparison(TabularResult):
    """Exact orbits against describing-function cycles, one row per exact orbit (base class).

    Attributes
    ----------
    speed, amplitude, frequency : ndarray
        Exact orbit: speed (length/time), ``max |y|`` (length), ``2 pi / T`` (rad/time).
    stable : ndarray of bool
        Floquet stability of the exact orbit.
    predicted_amplitude, predicted_frequency : Mapping[str, ndarray]
        Per conicity describing function (by name): the paired cycle (:func:`pair_prediction`;
        length, rad/time), NaN where it predicts none (see ``reason``).
    amplitude_error, frequency_error : Mapping[str, ndarray]
        Per describing function: ``(predicted - exact) / exact`` (1).
    reason : ndarray of str
        Why a prediction is missing ('' if every describing function has one).
    variants : tuple of str
        Names of the conicity describing functions compared.
    """

    speed: np.ndarray
    stable: np.ndarray
    amplitude: np.ndarray
    frequency: np.ndarray
    predicted_amplitude: Mapping[str, np.ndarray]
    predicted_frequency: Mapping[str, np.ndarray]
    amplitude_error: Mapping[str, np.ndarray]
    frequency_error: Mapping[str, np.ndarray]
    reason: np.ndarray
    variants: tuple

    #: The exact orbit's columns, in table order (subclasses add theirs).
    _exact_columns: ClassVar[tuple[str, ...]] = ("speed", "stable", "amplitude", "frequency")

    def columns(self) -> dict:
        """The exact columns, then per describing function ``amplitude_<v>``, ``frequency_<v>``,
        ``amplitude_error_<v>``, ``frequency_error_<v>``, then ``reason``."""
        cols = {k: getattr(self, k) for k in self._exact_columns}
        for v in self.variants:
            cols[f"amplitude_{v}"] = self.predicted_amplitude[v]
            cols[f"frequency_{v}"] = self.predicted_frequency[v]
            cols[f"amplitude_error_{v}"] = self.amplitude_error[v]
            cols[f"frequency_error_{v}"] = self.frequency_error[v]
        cols["reason"] = self.reason
        return cols

    def error_statistics(self, variant: str, rows=None) -> dict:
        """RMS and max ``|relative error|`` of amplitude and frequency of one describing function.

        Over the rows selected by the boolean mask ``rows`` (default all) where the
        describing function has a prediction: ``rms_amplitude_error``,
        ``max_amplitude_error``, ``rms_frequency_error``, ``max_frequency_error`` (1,
        NaN without any), ``compared`` and ``missed`` (counts of rows with and without one).
        """
        m = np.ones(self.speed.shape, bool) if rows is None else np.asarray(rows, dtype=bool)
        ea, ef = self.amplitude_error[variant][m], self.frequency_error[variant][m]
        ok = np.isfinite(ea)

        def rms(e):
            return float(np.sqrt(np.mean(e[ok] ** 2))) if ok.any() else math.nan

        def peak(e):
            return float(np.max(np.abs(e[ok]))) if ok.any() else math.nan

        return {"rms_amplitude_error": rms(ea), "max_amplitude_error": peak(ea),
                "rms_frequency_error": rms(ef), "max_frequency_error": peak(ef),
                "compared": int(ok.sum()), "missed": int((~ok).sum())}

    def plot(self, ax=None, **kwargs):
        """Amplitude against speed, exact and predicted, and the errors; see
        :func:`dfhunt.plotting.orbits.accuracy_plot`."""
        from ..plotting.orbits import accuracy_plot

        return accuracy_plot(self, ax=ax, **kwargs)

    @staticmethod
    def prediction_units(variants, length: str, frequency: str) -> dict:
        """Units of the per-describing-function columns."""
        out = {}
        for v in variants:
            out.update({f"amplitude_{v}": length, f"frequency_{v}": frequency,
                        f"amplitude_error_{v}": "1", f"frequency_error_{v}": "1"})
        return out

    @staticmethod
    def relative_errors(predicted: Mapping[str, np.ndarray], exact: np.ndarray) -> dict:
        """``(predicted - exact) / exact`` per describing function (1)."""
        return {v: (a - exact) / exact for v, a in predicted.items()}


@dataclass(frozen=True, repr=False)
class DFAccuracyTable(DFComparison):
    """Result of :func:`describing_function_accuracy`: a :class:`DFComparison` over a speed grid.

    Attributes
    ----------
    speed, stable, amplitude, frequency, predicted_amplitude, predicted_frequency,
    amplitude_error, frequency_error, reason, variants
        See :class:`DFComparison`.
    spurious : tuple of (str, float, float, bool)
        Describing-function cycles ``(variant, speed, amplitude, stable)`` with
        no exact counterpart.
    params, profile
    orbits : tuple of WheelsetOrbit
        Every exact orbit found.
    units : Mapping[str, str]
    creep : CreepModel
        Creep law and friction coefficient of both the exact orbits and the predictions.
    """

    spurious: tuple
    params: WheelsetParameters = field(repr=False)
    profile: object = field(repr=False)
    orbits: tuple = field(default=(), repr=False)
    units: Mapping[str, str] = field(default_factory=dict)
    creep: object = field(default=None, repr=False)

    def _metadata(self):
        return {"variants": list(self.variants), "summary": to_jsonable(self.summary()),
                "spurious": [list(s) for s in self.spurious], "verdict": self.verdict(),
                "params": self.params.to_dict(), "profile": self.profile.to_dict(),
                "creep": describe_creep(self.creep),
                "lateral_blocks": describe_blocks(self.orbits[0].lateral_blocks) if self.orbits else []}

    def summary(self) -> dict:
        """Per variant: RMS and max |relative error| of amplitude and frequency over the
        matched rows, and the counts of matched, missed and spurious cycles."""
        out = {}
        for v in self.variants:
            st = self.error_statistics(v)
            out[v] = {k: st[k] for k in ("rms_amplitude_error", "max_amplitude_error",
                                         "rms_frequency_error", "max_frequency_error")}
            out[v].update(matched=st["compared"], missed=st["missed"],
                          spurious=sum(1 for s in self.spurious if s[0] == v))
        return out

    def verdict(self) -> str:
        """One sentence: which variant predicts the exact amplitudes better, by how much."""
        s = self.summary()
        ranked = sorted(self.variants, key=lambda v: (s[v]["missed"], s[v]["rms_amplitude_error"]))
        if len(ranked) < 2:
            v = ranked[0]
            return f"{v}: RMS amplitude error {100 * s[v]['rms_amplitude_error']:.3g} %"
        b, w = ranked[0], ranked[1]
        return (
            f"'{b}' predicts the exact orbits better: RMS relative amplitude error "
            f"{100 * s[b]['rms_amplitude_error']:.3g} % vs {100 * s[w]['rms_amplitude_error']:.3g} % "
            f"(max {100 * s[b]['max_amplitude_error']:.3g} % vs {100 * s[w]['max_amplitude_error']:.3g} %), "
            f"frequency RMS {100 * s[b]['rms_frequency_error']:.3g} % vs "
            f"{100 * s[w]['rms_frequency_error']:.3g} %, over {s[b]['matched']} orbits; "
            f"missed cycles {s[b]['missed']} vs {s[w]['missed']}, spurious {s[b]['spurious']} vs "
            f"{s[w]['spurious']}."
        )


def _continue_to(eq, orbit: WheelsetOrbit, V, params, profile, blocks):
    """``orbit`` followed in speed to ``V`` by natural continuation, or None if it cannot be."""
    step = abs(V - orbit.speed) / SWEEP_CONTINUATION_STEPS
    if step == 0:
        return None
    start = orbit.orbit
    br = continue_periodic_orbits(eq.rhs, start, orbit.speed, stop_parameter=V, step=step,
                                  method="natural", jac=eq.jacobian,
                                  parameter_derivative=eq.speed_derivative,
                                  max_points=SWEEP_MAX_POINTS)
    last = br.orbits[-1]
    if len(br) < 2 or abs(last.parameter - V) > SWEEP_END_RTOL * V:
        return None
    out = WheelsetOrbit.from_periodic_orbit(last, V, orbit.model,
                                            f"continued from the orbit at V={orbit.speed:g}")
    if orbit_rejection_reason(last, profile, params.units.length):
        return None
    return out


def describing_function_accuracy(params: WheelsetParameters, profile, speeds, *,
                                 variants: Sequence = CONICITY_DF_VARIANTS, lateral_blocks=(),
                                 progress: Callable | None = None, rtol: float = ORBIT_RTOL,
                                 atol: float = ORBIT_ATOL, creep=None, **kwargs) -> DFAccuracyTable:
    """How well each conicity describing function predicts the exact hunting orbits.

    At every speed the exact orbits are found by shooting from the cycles of
    every registered conicity describing function (not only those compared) and
    from the exact orbits of the previous speed; each exact orbit is paired, per
    describing function, with the predicted cycle of the same stability nearest in
    amplitude (:func:`pair_prediction`).

    Parameters
    ----------
    params : WheelsetParameters
        ``k_track`` is replaced by ``inf`` (no track spring in the time domain).
    profile : PolynomialProfile or any object of the profile protocol
    speeds : array_like
        Speeds (length/time), any order (processed from the fastest down, each
        speed's exact orbits seeding the next).
    variants : sequence of str or ConicityDF, default all registered
        The conicity describing functions compared (names or objects,
        :func:`~dfhunt.wheelset.report_df.get_conicity_df`).
    lateral_blocks : sequence of callables
    progress : callable ``progress(i, n, speed, orbits)``, optional
        Called after every speed (``i`` counts the speeds done).
    rtol, atol : float
        Shooting tolerances.
    creep : CreepModel or spec, optional
        Creep-force saturation of the equations and of the predictions (harmonic balance);
        default linear creep.

    Returns
    -------
    DFAccuracyTable
        Rows sorted by speed, then amplitude; :meth:`DFAccuracyTable.summary`
        and :meth:`DFAccuracyTable.verdict` compare the describing functions.
    """
    check_kwargs(kwargs, "describing_function_accuracy")
    compared = {df.name: df for df in conicity_dfs(variants)}
    names = tuple(compared)
    p = rigid_track(params)
    L, T = p.units.length, p.units.time
    V_all = np.unique(np.asarray(speeds, dtype=float).ravel())
    if V_all.size == 0 or not np.all(np.isfinite(V_all)) or np.any(V_all <= 0):
        raise ValueError(f"`speeds` must be finite and > 0 ({L}/{T}); got {speeds!r}.")
    blocks = tuple(lateral_blocks)
    eq = WheelsetEquations(p, profile, blocks, creep)
    creep = eq.creep
    seeding = {**CONICITY_DFS, **compared}
    rows = []
    spurious = []
    all_orbits = []
    previous = ()
    # From the fastest speed down: the exact orbits of one speed are good guesses for the next
    # (the unstable large cycles are hard to reach from a describing-function guess alone).
    for i, V in enumerate(V_all[::-1]):
        # every describing function's cycles seed the search, whichever are compared: the exact
        # orbits must not depend on the choice
        predicted = {v: describing_function_guesses(p, profile, V, conicity_df=df, lateral_blocks=blocks,
                                                    creep=creep)
                     for v, df in seeding.items()}
        guesses = list(previous) + [c for v in seeding for c in predicted[v]]
        found = []
        for g in guesses:
            try:
                found.append(periodic_orbit(p, profile, V, guess=g, lateral_blocks=blocks,
                                            rtol=rtol, atol=atol, creep=creep))
            except ValueError:
                pass
        exact = distinct_orbits(found)
        if len(exact) < len(previous):
            # an orbit of the previous speed was not reached by shooting at this one (a large
            # unstable cycle, say): follow it there by natural continuation in speed instead
            for o in previous:
                got = _continue_to(eq, o, V, p, profile, blocks)
                if got is not None:
                    found.append(got)
            exact = distinct_orbits(found)
        all_orbits.extend(exact)
        previous = tuple(exact)
        used = {v: set() for v in names}
        for o in exact:
            row = {"speed": V, "stable": o.stable, "amplitude": o.amplitude, "frequency": o.frequency,
                   "reason": []}
            for v in names:
                cyc = predicted[v]
                k = pair_prediction(o.amplitude, o.stable, [c.amplitude for c in cyc],
                                    [bool(c.stable) for c in cyc])
                if k is not None:
                    used[v].add(k)
                    row[v] = (cyc[k].amplitude, cyc[k].frequency)
                else:
                    row[v] = (math.nan, math.nan)
                    row["reason"].append(f"no {v} cycle of this stability")
            rows.append(row)
        for v in names:
            for k, c in enumerate(predicted[v]):
                if k not in used[v]:
                    spurious.append((v, float(V), float(c.amplitude), bool(c.stable)))
        if progress is not None:
            progress(i + 1, V_all.size, float(V), exact)
    rows.sort(key=lambda r: (r["speed"], r["amplitude"]))
    spurious.sort(key=lambda s: (s[1], s[2]))
    col = lambda k, dtype=float: np.array([r[k] for r in rows], dtype=dtype)  # noqa: E731
    amp, freq = col("amplitude"), col("frequency")
    pa = {v: np.array([r[v][0] for r in rows], dtype=float) for v in names}
    pf = {v: np.array([r[v][1] for r in rows], dtype=float) for v in names}
    units = {"speed": f"{L}/{T}", "stable": "", "amplitude": L, "frequency": f"rad/{T}", "reason": "",
             **DFComparison.prediction_units(names, L, f"rad/{T}")}
    return DFAccuracyTable(
        speed=col("speed"), stable=col("stable", bool), amplitude=amp, frequency=freq,
        predicted_amplitude=pa, predicted_frequency=pf,
        amplitude_error=DFComparison.relative_errors(pa, amp),
        frequency_error=DFComparison.relative_errors(pf, freq),
        reason=np.array(["; ".join(r["reason"]) for r in rows], dtype=str),
        spurious=tuple(spurious), variants=names, params=p, profile=profile,
        orbits=tuple(all_orbits), units=units, creep=creep,
    )
