"""Minimal period: an orbit that Newton's method converged to as a repeated traversal is reduced.

Shooting solves ``phi_T(x0) = x0`` for ``T``; an orbit of minimal period
``T_min`` solves it as well with ``T = k T_min`` for every integer ``k``.  A
guess at about ``1/k`` of the orbit's frequency converges to that k-fold
traversal: a correct solution of the shooting equations but a wrong answer
(the frequency is ``1/k`` of the motion's, and the monodromy matrix is
``M_min^k``, so every multiplier is the k-th power of the true one).

:func:`traversal_count` detects the repetition: the orbit returns to its start
state at ``T/k`` (``phi_{T/k}(x0) = x0`` within :func:`return_tolerance`,
sampled on the dense output, component by component in units of the orbit's
size).  :func:`reduce_to_minimal_period` then re-shoots with the period
``T/k`` from the same start state (one or two Newton iterations), recomputes
the monodromy matrix over one traversal, and records the multiple in
:attr:`PeriodicOrbit.period_reduced_from`.  The largest ``k`` that returns is
used (a 6-fold traversal also returns at ``T/2`` and ``T/3``), up to
:data:`MAX_TRAVERSALS`.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from .orbit import PeriodicOrbit

__all__ = [
    "traversal_count",
    "return_tolerance",
    "reduce_to_minimal_period",
    "MinimalPeriodError",
    "MAX_TRAVERSALS",
    "RETURN_TOL",
    "RETURN_TOL_FACTOR",
    "RETURN_SCALE_FLOOR",
]

#: Largest number of traversals looked for (``x(T/k)`` is sampled for ``k = 2 .. MAX_TRAVERSALS``).
MAX_TRAVERSALS = 64
#: Smallest tolerance of a return to the start state (scaled max-norm, 1).  A true k-fold
#: traversal returns to ~1e-12 at the default tolerances, a distinct point of the orbit is O(1) away.
RETURN_TOL = 1e-6
#: The return tolerance is at least this multiple of the integration ``rtol`` (loose integrations).
RETURN_TOL_FACTOR = 1e4
#: A state component's scale is at least this fraction of the largest component's (no division
#: by a component that stays at zero on the orbit).
RETURN_SCALE_FLOOR = 1e-9


class MinimalPeriodError(ValueError):
    """A repeated traversal was detected but no orbit of the reduced period could be confirmed."""


def return_tolerance(rtol: float) -> float:
    """Tolerance of a return to the start state, ``max(RETURN_TOL, RETURN_TOL_FACTOR * rtol)`` (1)."""
    return max(RETURN_TOL, RETURN_TOL_FACTOR * float(rtol))


def _scales(orbit: PeriodicOrbit) -> np.ndarray:
    sx = np.max(np.abs(orbit.states), axis=1)
    floor = max(RETURN_SCALE_FLOOR * float(np.max(sx)), float(np.max(np.atleast_1d(orbit.atol))))
    return np.maximum(sx, floor)


def _distance(orbit: PeriodicOrbit, states) -> np.ndarray:
    """Scaled max-norm distance of each column of ``states`` from the orbit's start state."""
    sc = _scales(orbit)
    return np.max(np.abs(states - orbit.initial_state[:, None]) / sc[:, None], axis=0)


def traversal_count(orbit: PeriodicOrbit, *, tol: float | None = None,
                    max_traversals: int = MAX_TRAVERSALS) -> int:
    """How many times the orbit is traversed in its period ``T`` (1: ``T`` is the minimal period).

    The largest ``k`` in ``2 .. max_traversals`` for which the orbit is back at
    its start state at ``T/k``: ``max_j |x_j(T/k) - x_j(0)| / s_j <= tol`` with
    ``s_j`` the largest ``|x_j|`` on the orbit.  All ``k`` are evaluated at once
    on the dense output.

    Parameters
    ----------
    orbit : PeriodicOrbit
    tol : float, optional
        Return tolerance (1); default :func:`return_tolerance` of the orbit's ``rtol``.
    max_traversals : int, default :data:`MAX_TRAVERSALS`

    Returns
    -------
    int

    Examples
    --------
    The Hopf normal form's circle of period ``pi``, shot with the period ``2 pi``
    from the start state, is traversed twice:

    >>> import numpy as np
    >>> from dfhunt.engine.periodic.flow import make_jacobian
    >>> from dfhunt.engine.periodic.phase import make_phase
    >>> from dfhunt.engine.periodic.shooting import orbit_from
    >>> def hopf(t, x, mu=0.25, w=2.0):
    ...     r2 = x[0]**2 + x[1]**2
    ...     return np.array([(mu - r2) * x[0] - w * x[1], w * x[0] + (mu - r2) * x[1]])
    >>> jacf = make_jacobian(hopf, None)
    >>> x0 = np.array([0.5, 0.0])
    >>> twice = orbit_from(hopf, jacf, x0, 2 * np.pi, (), rtol=1e-11, atol=1e-13, method="DOP853",
    ...                    parameter=None, converged=True, reason="", iterations=0, residual=0.0,
    ...                    phase=make_phase("extremum", hopf, jacf, 0, x0, ()))
    >>> traversal_count(twice)
    2
    """
    if not orbit.converged:
        return 1
    tol = return_tolerance(orbit.rtol) if tol is None else float(tol)
    ks = np.arange(2, int(max_traversals) + 1)
    if ks.size == 0:
        return 1
    d = _distance(orbit, orbit.state_at(orbit.period / ks))
    back = ks[d <= tol]
    return int(back.max()) if back.size else 1


def reduce_to_minimal_period(orbit: PeriodicOrbit, reshoot, *, tol: float | None = None,
                             max_traversals: int = MAX_TRAVERSALS) -> PeriodicOrbit:
    """The orbit itself if ``T`` is its minimal period, else the orbit re-shot with period ``T/k``.

    Parameters
    ----------
    orbit : PeriodicOrbit
        A converged orbit.
    reshoot : callable ``reshoot(x0, period) -> PeriodicOrbit``
        Shooting (Newton's method at the orbit's parameter, same phase condition)
        from ``x0`` with the period guess ``period``.
    tol, max_traversals
        As in :func:`traversal_count`.

    Returns
    -------
    PeriodicOrbit
        With ``period_reduced_from = T`` when reduced (multipliers, monodromy
        and samples of one traversal; ``iterations`` counts both shootings).

    Raises
    ------
    MinimalPeriodError
        The orbit returns to its start at ``T/k`` but shooting with period
        ``T/k`` does not confirm an orbit through the same start state.
    """
    tol = return_tolerance(orbit.rtol) if tol is None else float(tol)
    k = traversal_count(orbit, tol=tol, max_traversals=max_traversals)
    if k == 1:
        return orbit
    T = orbit.period
    try:
        short = reshoot(orbit.initial_state.copy(), T / k)
        why = "" if short.converged else short.reason
    except ValueError as exc:
        short, why = None, str(exc).rstrip(".")
    if not why:
        moved = float(_distance(orbit, short.initial_state[:, None])[0])
        if abs(k * short.period - T) > tol * T or moved > tol:
            why = (f"it converged to another orbit (period {short.period:.9g}, start state "
                   f"{moved:.2g} away in units of the orbit's size)")
    if why:
        raise MinimalPeriodError(
            f"the converged orbit of period {T:.9g} is traversed {k} times (it returns to its start "
            f"state at T/{k}), but shooting with the period {T / k:.9g} failed: {why}. Start from a "
            f"guess at about {k} times the frequency."
        )
    return dataclasses.replace(short, period_reduced_from=float(T),
                               iterations=orbit.iterations + short.iterations)
