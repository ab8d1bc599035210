"""Results of the periodic-orbit machinery: one orbit (:class:`PeriodicOrbit`) and a family (:class:`OrbitBranch`).

The engine knows nothing of the system's units: ``time`` below is the time
unit of the vector field ``fun``, ``state`` the unit of each state component and
``parameter`` that of the continuation parameter.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ...results import REPR_WIDTH, Result, to_jsonable

__all__ = ["PeriodicOrbit", "OrbitBranch", "ORBIT_SAMPLES", "ORBIT_UNITS"]

#: Number of samples per period kept in a :class:`PeriodicOrbit`.
ORBIT_SAMPLES = 513
#: Unit (or meaning, for the engine's unit-free quantities) of each entry of
#: :meth:`PeriodicOrbit.to_dict`.
ORBIT_UNITS = {
    "period": "time (unit of the vector field)",
    "frequency": "rad/time",
    "parameter": "parameter unit (None: fixed-parameter orbit)",
    "initial_state": "state (unit of each component)",
    "floquet_multipliers": "1 (eigenvalues of the monodromy matrix; trivial one first)",
    "max_nontrivial_modulus": "1 (< 1: orbitally stable)",
    "trivial_multiplier_error": "1 (|mu_trivial - 1|, accuracy of the monodromy matrix)",
    "stable": "",
    "converged": "",
    "reason": "",
    "iterations": "Newton iterations",
    "residual": "1 (periodicity and phase residual, scaled by the state's size)",
    "phase_index": "state component of the extremum phase condition (-1: hyperplane)",
    "phase_condition": "",
    "rtol": "1",
    "atol": "state",
    "period_reduced_from": "time (the k-fold period Newton converged to, reduced to this minimal "
                           "one; None: converged at the minimal period)",
    "monodromy": "state/state (d phi_T / d x0)",
    "time": "time",
    "states": "state (one row per component)",
}


@dataclass(frozen=True, repr=False)
class PeriodicOrbit(Result):
    """A periodic orbit found by shooting.

    Attributes
    ----------
    initial_state : ndarray, shape (n,)
        State at ``t = 0`` (satisfies the phase condition), units of the state.
    period : float
        Period ``T`` (time unit of the system).
    monodromy : ndarray, shape (n, n)
        ``d phi_T / d x0`` at the orbit (1).
    floquet_multipliers : ndarray of complex, shape (n,)
        Eigenvalues of :attr:`monodromy`; the trivial one (closest to 1) first,
        the others by decreasing modulus.
    time : ndarray, shape (ORBIT_SAMPLES,)
        Uniform samples of one period, ``0 .. T``.
    states : ndarray, shape (n, ORBIT_SAMPLES)
        The orbit at :attr:`time`.
    parameter : float or None
        Continuation parameter value (None for a fixed-parameter orbit).
    converged : bool
        Newton's method converged (``residual`` and the last correction below tolerance).
    reason : str
        Why the orbit is not converged ('' if it is).
    iterations : int
        Newton iterations used.
    residual : float
        Max-norm of ``phi_T(x0) - x0`` scaled by the state scale, and of the
        phase condition (1).
    phase_index : int
        Component ``j`` of the phase condition ``f_j(x0) = 0`` (-1 for the
        hyperplane condition).
    phase_condition : str
        ``'extremum'`` or ``'hyperplane'`` (see :func:`dfhunt.engine.periodic.shoot_periodic_orbit`).
    rtol, atol : float
        Integration tolerances.
    period_reduced_from : float or None
        ``None`` when Newton's method converged at the minimal period; else the
        period ``k T`` of the k-fold traversal it converged to, which was reduced
        to this orbit of period ``T`` (:mod:`dfhunt.engine.periodic.minimal`) —
        ``monodromy`` and the multipliers are those of one traversal.
    """

    initial_state: np.ndarray
    period: float
    monodromy: np.ndarray
    floquet_multipliers: np.ndarray
    time: np.ndarray
    states: np.ndarray
    parameter: float | None
    converged: bool
    reason: str
    iterations: int
    residual: float
    phase_index: int
    phase_condition: str
    rtol: float
    atol: float
    period_reduced_from: float | None = None
    _solution: object = field(default=None, repr=False, compare=False)
    #: ``(x(T), monodromy, parameter sensitivity)`` of the orbit's own integration when it was
    #: integrated with the sensitivity (:func:`~dfhunt.engine.periodic.shooting.orbit_from` with
    #: ``dfdp``): the continuation's next tangent without integrating again.
    _flow: object = field(default=None, repr=False, compare=False)

    @property
    def frequency(self) -> float:
        """Angular frequency ``2 pi / T`` (rad per time unit)."""
        return 2.0 * math.pi / self.period

    @property
    def reduced_traversals(self) -> int:
        """``k``: Newton's method converged to a k-fold traversal, reduced here (1: not reduced)."""
        if self.period_reduced_from is None:
            return 1
        return int(round(self.period_reduced_from / self.period))

    @property
    def trivial_multiplier(self) -> complex:
        """The multiplier closest to 1 (exactly 1 in exact arithmetic)."""
        return complex(self.floquet_multipliers[0])

    @property
    def trivial_multiplier_error(self) -> float:
        """``|mu_trivial - 1|``: a check on the accuracy of the monodromy matrix (1)."""
        return abs(self.trivial_multiplier - 1.0)

    @property
    def nontrivial_multipliers(self) -> np.ndarray:
        """All multipliers but the trivial one, by decreasing modulus."""
        return self.floquet_multipliers[1:]

    @property
    def max_nontrivial_modulus(self) -> float:
        """Largest modulus among the non-trivial multipliers (1)."""
        nt = self.nontrivial_multipliers
        return float(np.max(np.abs(nt))) if nt.size else 0.0

    @property
    def floquet_exponents(self) -> np.ndarray:
        """``log(mu) / T`` (1 per time unit; imaginary parts modulo ``2 pi / T``)."""
        with np.errstate(divide="ignore"):
            return np.log(self.floquet_multipliers.astype(complex)) / self.period

    @property
    def stable(self) -> bool:
        """Converged and every non-trivial multiplier strictly inside the unit circle."""
        return bool(self.converged and self.max_nontrivial_modulus < 1.0)

    def max_abs(self, component: int = 0) -> float:
        """``max_t |x_component(t)|`` over the orbit, refined on the dense output."""
        x = self.states[component]
        i = int(np.argmax(np.abs(x)))
        best = float(abs(x[i]))
        sol = self._solution
        if sol is None:
            return best
        lo = self.time[max(i - 1, 0)]
        hi = self.time[min(i + 1, len(self.time) - 1)]
        if hi <= lo:
            return best
        from scipy.optimize import minimize_scalar  # here, not at import (start-up time)

        res = minimize_scalar(lambda t: -abs(float(sol(t)[component])), bounds=(lo, hi),
                              method="bounded", options={"xatol": 1e-14 * self.period})
        return max(best, float(-res.fun))

    def state_at(self, t) -> np.ndarray:
        """The orbit at times ``t`` (any shape; periodic extension), shape ``(n,) + t.shape``."""
        t = np.asarray(t, dtype=float)
        tt = np.mod(t, self.period)
        if self._solution is None:
            return np.stack([np.interp(tt, self.time, s) for s in self.states])
        return np.asarray(self._solution(tt.ravel())).reshape((-1,) + t.shape)

    def to_dict(self, *, trajectory: bool = True) -> dict:
        """JSON-safe dictionary: the orbit, its stability numbers and ``units`` (:data:`ORBIT_UNITS`).

        Complex multipliers become ``{"real", "imag"}``, arrays lists, NaN/inf
        ``None``.  ``trajectory=False`` leaves out ``time`` and ``states`` (one
        period sampled at :data:`ORBIT_SAMPLES` instants) for a compact summary.
        """
        out = {
            "period": self.period,
            "frequency": self.frequency,
            "parameter": self.parameter,
            "initial_state": self.initial_state,
            "floquet_multipliers": self.floquet_multipliers,
            "max_nontrivial_modulus": self.max_nontrivial_modulus,
            "trivial_multiplier_error": self.trivial_multiplier_error,
            "stable": self.stable,
            "converged": self.converged,
            "reason": self.reason,
            "iterations": self.iterations,
            "residual": self.residual,
            "phase_index": self.phase_index,
            "phase_condition": self.phase_condition,
            "rtol": self.rtol,
            "atol": self.atol,
            "period_reduced_from": self.period_reduced_from,
            "monodromy": self.monodromy,
        }
        if trajectory:
            out["time"] = self.time
            out["states"] = self.states
        data = {k: to_jsonable(v) for k, v in out.items()}
        data["units"] = {k: ORBIT_UNITS[k] for k in out}
        return data

    def columns(self) -> dict:
        """One period as a table: ``time`` and every state component ``x0, x1, ...``."""
        return {"time": self.time, **{f"x{k}": s for k, s in enumerate(self.states)}}

    def column_units(self) -> dict:
        return {k: ORBIT_UNITS["time"] if k == "time" else "state" for k in self.columns()}

    def plot(self, ax=None, **kwargs):
        """One period against time (or ``phase=(i, j)``: ``x_j`` against ``x_i``); see
        :func:`dfhunt.plotting.orbits.periodic_orbit_plot`."""
        from ...plotting.orbits import periodic_orbit_plot

        return periodic_orbit_plot(self, ax=ax, **kwargs)

    def __repr__(self):
        p = "" if self.parameter is None else f", parameter={self.parameter:.6g}"
        status = ("stable" if self.stable else "unstable") if self.converged else "not converged"
        return (f"PeriodicOrbit(period={self.period:.6g}{p}, n={self.initial_state.size}, {status}, "
                f"max_nontrivial_modulus={self.max_nontrivial_modulus:.4g})")


@dataclass(frozen=True, repr=False)
class OrbitBranch(Result):
    """A family of periodic orbits followed in a parameter.

    Attributes
    ----------
    orbits : tuple of PeriodicOrbit
        The converged orbits in branch order (``orbit.parameter`` set).
    method : str
        Continuation method (a key of :data:`dfhunt.engine.periodic.CONTINUATION_METHODS`).
    stop_reason : str
        Why the continuation stopped.
    """

    orbits: tuple
    method: str
    stop_reason: str

    @property
    def parameters(self) -> np.ndarray:
        """Parameter value of every orbit."""
        return np.array([o.parameter for o in self.orbits], dtype=float)

    @property
    def periods(self) -> np.ndarray:
        """Period of every orbit."""
        return np.array([o.period for o in self.orbits], dtype=float)

    @property
    def stable(self) -> np.ndarray:
        """Floquet stability of every orbit (bool)."""
        return np.array([o.stable for o in self.orbits], dtype=bool)

    def max_abs(self, component: int = 0) -> np.ndarray:
        """``max_t |x_component(t)|`` of every orbit (:meth:`PeriodicOrbit.max_abs`)."""
        return np.array([o.max_abs(component) for o in self.orbits], dtype=float)

    def __len__(self):
        return len(self.orbits)

    def columns(self) -> dict:
        """One row per orbit: ``parameter``, ``period``, ``frequency``, ``stable``,
        ``max_nontrivial_modulus``, ``trivial_multiplier_error``, ``iterations``."""
        o = self.orbits
        return {
            "parameter": self.parameters, "period": self.periods,
            "frequency": np.array([x.frequency for x in o], dtype=float), "stable": self.stable,
            "max_nontrivial_modulus": np.array([x.max_nontrivial_modulus for x in o], dtype=float),
            "trivial_multiplier_error": np.array([x.trivial_multiplier_error for x in o], dtype=float),
            "iterations": np.array([x.iterations for x in o], dtype=int),
        }

    def column_units(self) -> dict:
        return {k: ORBIT_UNITS.get(k, "") for k in self.columns()}

    def plot(self, ax=None, **kwargs):
        """Period (or ``component=k``: ``max |x_k|``) against the parameter; see
        :func:`dfhunt.plotting.orbits.orbit_branch_plot`."""
        from ...plotting.orbits import orbit_branch_plot

        return orbit_branch_plot(self, ax=ax, **kwargs)

    def to_dict(self, *, trajectory: bool = False) -> dict:
        """JSON-safe dictionary: ``method``, ``stop_reason``, the ``parameters`` and ``periods``
        columns, every orbit's :meth:`PeriodicOrbit.to_dict` (without trajectories unless
        ``trajectory``) and ``units``."""
        return {
            "method": self.method,
            "stop_reason": self.stop_reason,
            "parameters": to_jsonable(self.parameters),
            "periods": to_jsonable(self.periods),
            "orbits": [o.to_dict(trajectory=trajectory) for o in self.orbits],
            "units": {"parameters": ORBIT_UNITS["parameter"], "periods": ORBIT_UNITS["period"]},
        }

    def __repr__(self):
        p = self.parameters
        span = f", parameter {p[0]:.6g} .. {p[-1]:.6g}" if p.size else ""
        head = f"OrbitBranch(method={self.method!r}, {len(self.orbits)} orbits{span},"
        tail = f"stop_reason={self.stop_reason!r})"
        return f"{head} {tail}" if len(head) + len(tail) < REPR_WIDTH else f"{head}\n  {tail}"
