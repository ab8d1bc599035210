"""The wheelset with creep-force saturation as a loop of the vector harmonic balance.

The quasi-linear wheelset of :mod:`dfhunt.wheelset.quasilinear` (profile terms replaced
by their describing functions at the lateral amplitude ``Y``) with the creep forces
taken out of the state matrix and put back through the creep saturation, a radial
vector map of the two normalised creep forces (:mod:`dfhunt.wheelset.creep`):

.. math::

    \\dot x = A_0(Y)\\,x + B\\,\\varphi(C(V, Y)\\,x),\\qquad
    v = C x = \\frac{1}{\\mu N}\\begin{pmatrix} f_T\\,\\xi_x \\\\ f_L\\,\\xi_y \\end{pmatrix},\\qquad
    \\varphi(v) = \\frac{S(|v|)}{|v|}\\,v,

with ``x = (y, y', psi, psi')``, ``xi_x = l psi'/V + alpha_e*(Y) y / r0``,
``xi_y = y'/V - psi``, ``B`` putting ``-2 mu N phi_2 / m`` into ``y''`` and
``-2 l mu N phi_1 / C`` into ``psi''``.  With ``S(u) = u`` this is exactly the
quasi-linear ``A(Y, V) = A_0 + B C``.  The balance itself is the engine's
(:mod:`dfhunt.engine.vector_balance`): this module only builds the loop and
translates its solutions into hunting cycles.
"""

from __future__ import annotations

import math

import numpy as np

from ...engine.vector_balance import VectorLoop, balance_at_amplitudes, balance_at_parameter
from ...engine.vector_maps import RadialMap
from ..plant import Wheelset

__all__ = ["creep_loop", "creep_hunting_route", "creep_speed_route", "creep_saturation_map", "peak_modulus",
           "REFUSED_ROUTES", "CONTINUATION_STRIDE"]

#: On an increasing amplitude grid, one amplitude in this many is solved from the linearized loop
#: (homotopy); the others are continued from the two solved around them.
CONTINUATION_STRIDE = 8

#: The route of ``V(Y)`` and of the cycles with creep saturation: the vector harmonic balance.
SATURATED_METHOD = "harmonic-balance"
#: Routes that cannot include creep saturation, with the one-line reason they refuse it.
REFUSED_ROUTES = {
    "closed-form": "the report's closed form V_cr(Y) assumes linear creep (constant creep coefficients)",
    "nyquist": "the SISO Nyquist route has one nonlinearity in the loop; creep saturation is a vector "
               "nonlinearity of two creepages",
}


def creep_saturation_map(creep) -> RadialMap:
    """The radial vector map ``phi(v) = S(|v|) v/|v|`` of a creep model's law (2 channels)."""
    law = creep.law
    return RadialMap(law.force, 2, ratio=law.ratio, slope=law.slope, breakpoints=law.breakpoints,
                     name=f"creep saturation ({law.name})")


def creep_loop(problem, creep) -> VectorLoop:
    """The :class:`~dfhunt.engine.vector_balance.VectorLoop` of the wheelset with saturated creep.

    ``problem`` is the quasi-linear wheelset (profile describing functions) of
    :mod:`dfhunt.wheelset.quasilinear`; the loop's parameter is the speed ``V`` and its
    amplitude the lateral amplitude ``Y`` (state 0).
    """
    from ._laws import LINEAR_CREEP

    p = problem.params
    ws = Wheelset(p)
    if creep.is_linear:  # no Coulomb limit: normalise by N (the result does not depend on it)
        creep, mu_n = LINEAR_CREEP, LINEAR_CREEP.normal_load(p)
    else:
        mu_n = creep.coulomb_limit(p)

    profile_terms = _ProfileTerms(problem)

    def matrices(V, Y):
        alpha, k_y, k_psi = profile_terms(Y)
        A = ws.state_matrix(V, alpha, k_y, k_psi).copy()
        # creep terms out of A (they come back through B phi(C x))
        A[..., 1, 1] = A[..., 1, 2] = A[..., 3, 0] = A[..., 3, 3] = 0.0
        N = A.shape[0]
        B = np.zeros((4, 2))
        B[1, 1] = -2.0 * mu_n / p.m
        B[3, 0] = -2.0 * p.l * mu_n / p.C
        C = np.zeros((N, 2, 4))
        C[:, 0, 0] = p.f_T * alpha / (p.r0 * mu_n)
        C[:, 0, 3] = p.f_T * p.l / (V * mu_n)
        C[:, 1, 1] = p.f_L / (V * mu_n)
        C[:, 1, 2] = -p.f_L / mu_n
        return A, B, C

    ymax = float(problem.profile.max_amplitude)
    return VectorLoop(matrices, creep_saturation_map(creep), amplitude_index=0,
                      amplitude_scale=ymax if math.isfinite(ymax) else 1.0,
                      name=f"wheelset with creep {creep.label}")


class _ProfileTerms:
    """The profile's describing functions ``(alpha_e*, K_y, K_psi)`` at amplitudes ``Y``, remembered.

    They depend on ``Y`` only, while the balance evaluates its matrices at one set of
    amplitudes for every Newton iteration and speed: the last :attr:`SIZE` amplitude arrays
    are kept (compared by value), so each is evaluated once.
    """

    SIZE = 8

    def __init__(self, problem):
        self._problem = problem
        self._memo = {}

    def __call__(self, Y):
        Y = np.asarray(Y, dtype=float)
        key = (Y.shape, Y.tobytes())
        hit = self._memo.pop(key, None)
        if hit is None:
            pr = self._problem
            hit = tuple(np.array(v, dtype=float) for v in (pr.conicity(Y), pr.lateral_stiffness(Y),
                                                           pr.yaw_stiffness(Y)))
            for v in hit:
                v.setflags(write=False)
            while len(self._memo) >= self.SIZE:
                self._memo.pop(next(iter(self._memo)))
        self._memo[key] = hit  # most recent last
        return hit


def peak_modulus(V) -> float:
    """``max_theta |Re(V e^{j theta})|`` of a phasor vector: the ellipse's semi-major axis.

    For the creep loop's map input, the largest linear creep force over the cycle as a
    multiple of the normalising force (``mu N``; ``N`` for linear creep).
    """
    a, b = np.real(V), np.imag(V)
    c0 = 0.5 * (a @ a + b @ b)
    return float(np.sqrt(c0 + math.hypot(0.5 * (a @ a - b @ b), a @ b)))


def _yaw(states):
    psi = states[:, 2] / states[:, 0].real
    return np.abs(psi), np.angle(psi)


def creep_hunting_route(creep):
    """A hunting route ``(problem, V, Y) -> list of cycles`` shaped like those of :data:`dfhunt.wheelset.hunting.HUNTING_METHODS`.

    Every cycle of the balance at speed ``V`` on the amplitude grid ``Y``, with its
    stability from the perturbed balance and the yaw amplitude and phase from the
    solved phasors.
    """
    def route(problem, V, Y):
        res = balance_at_parameter(creep_loop(problem, creep), V, Y)
        out = []
        for c in res.cycles:
            X = c["states"][None, :]
            ya, yp = _yaw(X)
            out.append({"amplitude": c["amplitude"], "frequency": c["frequency"], "stable": c["stable"],
                        "residual": c["residual"], "yaw_amplitude": float(ya[0]) * c["amplitude"],
                        "yaw_phase": float(yp[0]), "growth_slope": c["growth_slope"],
                        "peak_creep_force": peak_modulus(c["map_input"])})
        return out

    return route


def creep_speed_route(creep, bracket_factors):
    """A speed-at-amplitude route ``(problem, Y) -> (V, omega, valid, reason)`` with saturated creep.

    ``bracket_factors`` (increasing, 1) times ``beta_e sqrt(k_psi / C)`` is the speed grid on
    which the linearized loop's loss of stability is bracketed (as in
    :mod:`dfhunt.wheelset.speed_at_amplitude`).  The route remembers its largest call on
    increasing amplitudes (the diagram's grid): amplitudes between two of its valid rows are
    continued from them (``start`` of :func:`~dfhunt.engine.vector_balance.balance_at_amplitudes`)
    instead of a fresh homotopy, which makes the fold refinement and speed tables cheap.
    """
    factors = np.asarray(bracket_factors, dtype=float)
    # the loop of the last problem, and the largest increasing-amplitude solution found with it
    # (the diagram's grid): later amplitudes inside it (fold refinement, speed tables) start from it
    memo = {"problem": None, "loop": None, "start": None}

    def route(problem, Y):
        p = problem.params
        Y = np.asarray(Y, dtype=float).ravel()
        if memo["problem"] is not problem:
            memo.update(problem=problem, loop=creep_loop(problem, creep), start=None)
        alpha = problem.conicity(Y)
        with np.errstate(invalid="ignore", divide="ignore"):
            scale = np.sqrt(p.r0 * p.l / alpha) * math.sqrt(p.k_psi / p.C)
        scale = np.where(np.isfinite(scale) & (alpha > 0), scale, np.nan)
        grid = np.where(np.isfinite(scale), scale, 1.0)[:, None] * factors[None, :]
        start = memo["start"]
        increasing = Y.size > 2 and bool(np.all(np.diff(Y) > 0))
        if start is None and increasing and Y.size >= 2 * CONTINUATION_STRIDE:
            # every CONTINUATION_STRIDE-th amplitude (and the last) from the linearized loop, the others
            # continued from the two around them
            coarse = np.unique(np.r_[np.arange(0, Y.size, CONTINUATION_STRIDE), Y.size - 1])
            start = balance_at_amplitudes(memo["loop"], Y[coarse], grid[coarse])
        sol = balance_at_amplitudes(memo["loop"], Y, grid, start=start)
        if increasing and (memo["start"] is None or Y.size > memo["start"].amplitude.size):
            memo["start"] = sol
        inside = np.asarray(problem.profile.in_domain(Y), dtype=bool)
        valid = sol.valid & np.isfinite(scale) & inside & (sol.parameter > 0)
        reason = np.where(valid, "", np.where(inside, np.where(
            sol.reason != "", sol.reason, "no stability boundary of the quasi-linear system at this amplitude"),
            "outside the profile's validity interval"))
        return (np.where(valid, sol.parameter, np.nan), np.where(valid, sol.frequency, np.nan), valid,
                reason.astype(str))

    return route


def creep_method(method, creep, default: str):
    """``(method, creep model)`` for a hunting function's ``method=`` and ``creep=`` arguments.

    ``method=None`` means ``default`` with linear creep and :data:`SATURATED_METHOD` with
    saturation; a route in :data:`REFUSED_ROUTES` refuses saturation with its reason.  The one
    rule of the route by creep law (:meth:`dfhunt.wheelset.model.HuntingModel.diagram_method`
    applies it to a model's resolved creep, which is not resolved again).
    """
    from ._laws import CreepModel, creep_model

    creep = creep if isinstance(creep, CreepModel) else creep_model(creep)
    if method is None:
        method = default if creep.is_linear else SATURATED_METHOD
    if not creep.is_linear and method in REFUSED_ROUTES:
        raise ValueError(
            f"method {method!r} cannot include creep saturation ({creep.label}): "
            f"{REFUSED_ROUTES[method]}; use method='harmonic-balance' (or linear creep).")
    return method, creep
