"""Hunting limit cycles of the wheelset at a given speed, by three independent routes.

With the profile nonlinearities replaced by their describing functions at the
lateral amplitude ``Y`` — effective conicity ``alpha_e*(Y)``, lateral
gravitational stiffness ``K_g*(Y)`` (in series with ``params.k_track``, plus the
describing functions of any ``lateral_blocks``, e.g. a flange deadband spring)
and yaw gravitational stiffness ``K_a*(Y)`` — the wheelset is the quasi-linear
system ``x' = A(Y, V) x`` of :meth:`Wheelset.state_matrix`.  A (describing-function)
limit cycle of amplitude ``Y`` and frequency ``omega`` at speed ``V`` is a pair of
imaginary eigenvalues ``+-j omega`` of ``A(Y, V)``.  The routes, registered in
:data:`HUNTING_METHODS`:

``"closed-form"``
    The report's ``V_cr(Y1)`` curve (:func:`~dfhunt.wheelset.closed_form.critical_speed_curve`,
    Section 4) inverted: the amplitudes where ``V_cr(Y) = V``.
``"harmonic-balance"``
    The multi-block harmonic balance ``det(j omega I - A(Y, V)) = 0``, a complex
    equation in the two unknowns ``(Y, omega)``: bracketed by the sign changes of
    the spectral abscissa of ``A(Y, V)`` on the amplitude grid, refined by Newton's
    method on the determinant.
``"nyquist"``
    The conicity block in the loop around :meth:`Wheelset.conicity_loop`, with
    ``K_g*(Y)`` and ``K_a*(Y)`` inside the (amplitude-dependent) plant: the
    intersections of ``G_Y(j omega)`` with ``-1/alpha_e*(Y)``, found by the generic
    engine :func:`dfhunt.engine.limit_cycles.find_limit_cycles`.

All three find *every* cycle whose amplitude lies in the profile's validity
interval (bracketing on a fine vectorized grid, then refining), and agree to
about 1e-12 relative for the same conicity variant.  Two cycles closer together
than the grid spacing — within about 1e-8 (relative) of the speed of a fold — share
one grid cell and are not bracketed; refine ``amplitudes`` there.  Near the Hopf
point the amplitude is ill-conditioned (``V(Y) - V(0) ~ Y^2``), so the routes agree
only to ``eps / (Y dV/dY)`` relative.

Stability
---------
At speed ``V`` the quasi-linear system of amplitude ``Y`` is unstable exactly when
``V > V_cr(Y)`` (the Hurwitz determinant of the 4th-order model changes sign only
at ``V_cr``).  A cycle at ``Y*`` is therefore *stable* (orbitally, in the
describing-function sense) when ``dV_cr/dY > 0`` there: a larger amplitude sees a
stable quasi-linear system and decays back, a smaller one sees an unstable system
and grows.  This is the Loeb criterion of the Nyquist route and the sign of
``d Re(s)/dY < 0`` of the harmonic-balance route, which the tests cross-check.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Callable, ClassVar, Mapping

import numpy as np

from .._validation import as_amplitudes, check_kwargs, check_positive
from ..results import RecordResult, TabularResult, describe_blocks, to_jsonable
from ..engine.limit_cycles import ParametricPlant, find_limit_cycles
from .closed_form import critical_speed_curve
from .parameters import WheelsetParameters
from .plant import Wheelset
from .report_df import CONICITY_DF_VARIANTS, series_stiffness

__all__ = [
    "HuntingCycle", "HuntingLimitCycles", "hunting_limit_cycles", "HUNTING_METHODS",
    "DEFAULT_AMPLITUDE_POINTS", "default_amplitude_grid",
]

#: Number of points of the default amplitude grid over the profile's validity interval.
DEFAULT_AMPLITUDE_POINTS = 2001
#: Relative tolerance (of the amplitude) at which bracketed roots are accepted.
ROOT_XTOL_REL = 1e-15
#: Maximum number of iterations of the bracketed root refinement.
ROOT_MAXITER = 200
#: Relative step of central finite differences in Newton Jacobians (~ cbrt(eps)).
FD_REL_STEP = 6e-6
#: Newton iterations polishing a bracketed harmonic-balance root.
NEWTON_MAXITER = 30
#: Newton stops when the relative update of both unknowns is below this.
NEWTON_XTOL_REL = 1e-14


# ----------------------------------------------------------------------------
# results
# ----------------------------------------------------------------------------
@dataclass(frozen=True)
class HuntingCycle(RecordResult):
    """One hunting limit cycle (describing-function sense).

    Attributes
    ----------
    amplitude : float
        Lateral amplitude ``Y`` of the wheelset (length).
    frequency : float
        Angular frequency of the oscillation (rad/time).
    stable : bool
        Orbital stability in the describing-function sense (see the module docstring).
    speed : float
        Forward speed ``V`` (length/time).
    method : str
        Route that found the cycle.
    residual : float
        The route's own relative residual at the solution (1): ``|V_cr(Y)/V - 1|``
        (closed form), ``1/cond(j omega I - A)`` (harmonic balance) or
        ``|1 + G N|`` (Nyquist).
    effective_conicity : float
        ``alpha_e*(Y)`` (1).
    wavelength : float
        Hunting wavelength ``2 pi V / omega`` (length).
    yaw_amplitude : float
        Amplitude of the yaw angle ``psi`` in the cycle (rad), from the lateral equation
        of the quasi-linear model: ``psi = (k_y + K - m w^2 + j w 2 f_L/V) y / (2 f_L)``
        with ``K`` the lateral stiffness describing functions.
    yaw_phase : float
        Phase of ``psi`` relative to ``y`` (rad, in ``(-pi, pi]``; > 0: yaw leads).
    """

    amplitude: float
    frequency: float
    stable: bool
    speed: float
    method: str
    residual: float
    effective_conicity: float
    wavelength: float
    yaw_amplitude: float = math.nan
    yaw_phase: float = math.nan



@dataclass(frozen=True)
class HuntingLimitCycles(TabularResult):
    """Result of :func:`hunting_limit_cycles`: every cycle at one speed, sorted by amplitude.

    Attributes
    ----------
    cycles : tuple of HuntingCycle
        The cycles found in the searched amplitude interval (possibly none).
    speed : float
        Forward speed (length/time).
    method : str
        Route used (a key of :data:`HUNTING_METHODS`).
    conicity_df : str
        ``'report'`` or ``'sidf'`` (errata item 5).
    amplitude_range : (float, float)
        Searched amplitude interval (length).
    params, profile, lateral_blocks
        Inputs, for the record (and for :meth:`plot`).
    units : Mapping[str, str]
        Unit of every column and scalar.
    """

    cycles: tuple
    speed: float
    method: str
    conicity_df: str
    amplitude_range: tuple
    params: WheelsetParameters = field(repr=False)
    profile: object = field(repr=False)
    lateral_blocks: tuple = field(default=(), repr=False)
    units: Mapping[str, str] = field(default_factory=dict)

    def plot(self, ax=None, **kwargs):
        """Nyquist picture of the conicity loop at this speed; see
        :func:`dfhunt.plotting.nyquist.hunting_nyquist_plot`."""
        from ..plotting.nyquist import hunting_nyquist_plot

        return hunting_nyquist_plot(self, ax=ax, **kwargs)

    def nyquist_problem(self):
        """``(plant, block, amplitudes)`` of the Nyquist route at this speed (for plotting)."""
        prob = _QuasiLinearWheelset(self.params, self.profile, self.conicity_df,
                                    tuple(self.lateral_blocks))
        lo, hi = self.amplitude_range
        return prob.nyquist_plant(self.speed), prob.conicity_block(), np.linspace(lo, hi, 401)

    _columns: ClassVar[tuple[str, ...]] = (
        "amplitude", "frequency", "stable", "residual", "effective_conicity",
        "wavelength", "yaw_amplitude", "yaw_phase",
    )

    def __getattr__(self, name):
        # columns as arrays: result.amplitude, result.frequency, ...
        if name in type(self)._columns:
            cyc = object.__getattribute__(self, "cycles")
            dtype = bool if name == "stable" else float
            return np.array([getattr(c, name) for c in cyc], dtype=dtype)
        raise AttributeError(name)

    def __len__(self):
        return len(self.cycles)

    def __iter__(self):
        return iter(self.cycles)

    def __getitem__(self, i):
        return self.cycles[i]

    @property
    def stable_cycles(self) -> tuple:
        """The stable cycles only."""
        return tuple(c for c in self.cycles if c.stable)

    def to_dict(self) -> dict:
        """JSON-safe: ``{"cycles": [...], "speed", "method", ..., "units": {...}}``."""
        return {
            "cycles": [c.to_dict() for c in self.cycles],
            "speed": self.speed,
            "method": self.method,
            "conicity_df": self.conicity_df,
            "amplitude_range": list(self.amplitude_range),
            "params": self.params.to_dict(),
            "profile": self.profile.to_dict() if hasattr(self.profile, "to_dict") else str(self.profile),
            "lateral_blocks": describe_blocks(self.lateral_blocks),
            "units": dict(self.units),
        }


# ----------------------------------------------------------------------------
# the quasi-linear problem
# ----------------------------------------------------------------------------
@dataclass(frozen=True)
class _QuasiLinearWheelset:
    """The describing functions of one wheelset/profile/variant, vectorized in ``Y``."""

    params: WheelsetParameters
    profile: object
    conicity_df: str
    lateral_blocks: tuple

    def conicity(self, Y):
        """``alpha_e*(Y)`` (1)."""
        return np.asarray(self.profile.conicity_df(Y, self.conicity_df), dtype=float)

    def lateral_stiffness(self, Y):
        """``K_g*(Y)`` in series with ``k_track``, plus the lateral blocks' DFs (force/length)."""
        p = self.params
        k = series_stiffness(self.profile.gravitational_stiffness_df(Y, p.W, p.l), p.k_track)
        for blk in self.lateral_blocks:
            k = k + np.real(np.asarray(blk.describing_function(Y)))
        return k

    def yaw_stiffness(self, Y):
        """``K_a*(Y)`` (force length/rad)."""
        p = self.params
        return np.asarray(self.profile.yaw_gravitational_stiffness_df(Y, p.W, p.l), dtype=float)

    def state_matrix(self, Y, V):
        """Quasi-linear ``A(Y, V)``, shape ``broadcast(Y, V) + (4, 4)``."""
        return Wheelset(self.params).state_matrix(
            V, self.conicity(Y), self.lateral_stiffness(Y), self.yaw_stiffness(Y))

    def characteristic_determinant(self, Y, V, omega):
        """``det(j omega I - A(Y, V))`` (complex), broadcast over all arguments."""
        M = -self.state_matrix(Y, V).astype(complex)
        w = np.asarray(omega, dtype=float)
        shape = np.broadcast_shapes(M.shape[:-2], w.shape)
        M = np.broadcast_to(M, shape + (4, 4)).copy()
        idx = np.arange(4)
        M[..., idx, idx] += 1j * np.broadcast_to(w, shape)[..., None]
        return np.linalg.det(M)

    def inverse_condition(self, Y, V, omega):
        """``1 / cond(j omega I - A(Y, V))`` (1): zero exactly at a harmonic-balance solution."""
        M = -self.state_matrix(Y, V).astype(complex)
        w = np.broadcast_to(np.asarray(omega, dtype=float), M.shape[:-2])
        M = M + 1j * w[..., None, None] * np.eye(4)
        sv = np.linalg.svd(M, compute_uv=False)
        return sv[..., -1] / sv[..., 0]

    def conicity_block(self):
        """The conicity block of the Nyquist route: ``N(Y) = alpha_e*(Y)`` on the validity interval.

        The block library's :func:`dfhunt.nonlinearities.profile_terms.conicity_block`
        when available (a :class:`dfhunt.engine.block.Block`), else a minimal duck type.
        """
        try:
            from dfhunt.nonlinearities.profile_terms import conicity_block
        except ImportError:  # pragma: no cover - the block library is part of the distribution
            return _ConicityBlock(self)
        return conicity_block(self.profile, variant=self.conicity_df)

    def nyquist_plant(self, V):
        """``G_Y(s)`` from ``-delta_r_half`` to ``y`` with ``K_g*(Y)``, ``K_a*(Y)`` inside (parametric in Y).

        ``B`` and ``C`` are those of :meth:`Wheelset.conicity_loop`; the state matrix
        is :meth:`Wheelset.state_matrix` with the amplitude's stiffnesses.
        """
        ws = Wheelset(self.params)
        loop = ws.conicity_loop(V)
        return ParametricPlant.from_state_space(
            lambda Y: ws.state_matrix(V, 0.0, self.lateral_stiffness(Y), self.yaw_stiffness(Y)),
            loop.B, loop.C, loop.D, name=f"conicity loop, V={V:g}")


class _ConicityBlock:
    """Duck-typed engine block ``N(Y) = alpha_e*(Y)`` (memoryless, frequency independent)."""

    frequency_dependent = False
    memory = False
    breakpoints = ()

    def __init__(self, problem):
        self.problem = problem
        self.name = f"alpha_e* ({problem.conicity_df})"
        self.domain = (0.0, float(problem.profile.max_amplitude))

    def in_domain(self, Y):
        Y = np.asarray(Y, dtype=float)
        return (Y >= 0) & np.asarray(self.problem.profile.in_domain(Y), dtype=bool)

    def describing_function(self, Y, omega=None):
        return self.problem.conicity(Y)


def default_amplitude_grid(profile, points: int = DEFAULT_AMPLITUDE_POINTS) -> np.ndarray:
    """``points`` equally spaced amplitudes over ``[0, profile.max_amplitude]`` (length).

    Raises ``ValueError`` for a profile without a finite validity interval.
    """
    ymax = float(profile.max_amplitude)
    if not math.isfinite(ymax):
        raise ValueError(
            f"profile {getattr(profile, 'name', '')!r} has no finite validity interval, so there is "
            "no default amplitude grid; pass `amplitudes=` explicitly or give the profile a "
            "validity (PolynomialProfile(..., validity=(-Ymax, Ymax)); CLI: --max-amplitude)."
        )
    return np.linspace(0.0, ymax, int(points))


def _amplitude_grid(profile, amplitudes, L):
    if amplitudes is None:
        return default_amplitude_grid(profile)
    Y = np.unique(as_amplitudes(amplitudes, "amplitudes", L).ravel())
    if Y.size < 2:
        raise ValueError(
            f"`amplitudes` must hold at least two distinct values ({L}) to bracket limit cycles; "
            f"got {Y.size}."
        )
    out = ~profile.in_domain(Y)
    if np.any(out):
        raise ValueError(
            f"`amplitudes` must lie in the profile's validity interval |Y| <= "
            f"{profile.max_amplitude:g} {L}; got {Y[out][0]:g}. Beyond it the profile fit is not "
            "the wheel (errata item 10); restrict the grid."
        )
    return Y


def bracketed_roots(func: Callable, lo, hi, flo, fhi, *, xtol_rel: float = ROOT_XTOL_REL,
                    maxiter: int = ROOT_MAXITER):
    """Refine all sign-change brackets ``[lo, hi]`` of ``func`` at once (vectorized Illinois).

    ``func`` maps an array of abscissae to an array of values; ``flo`` and
    ``fhi`` have opposite signs.  Regula falsi with the Illinois modification
    (superlinear), safeguarded by bisection whenever a step would leave the
    bracket, stopped at ``|hi - lo| <= xtol_rel * |x|`` or an exact zero.
    """
    lo, hi = np.array(lo, dtype=float), np.array(hi, dtype=float)
    flo, fhi = np.array(flo, dtype=float), np.array(fhi, dtype=float)
    side = np.zeros(lo.shape, dtype=int)
    x = 0.5 * (lo + hi)
    for _ in range(maxiter):
        with np.errstate(invalid="ignore", divide="ignore"):
            x = (lo * fhi - hi * flo) / (fhi - flo)
        bad = ~np.isfinite(x) | (x <= lo) | (x >= hi)
        x = np.where(bad, 0.5 * (lo + hi), x)
        fx = np.asarray(func(x), dtype=float)
        same_lo = np.sign(fx) == np.sign(flo)
        # Illinois: halve the retained end's value when the same end is kept twice.
        hi_new = np.where(same_lo, hi, x)
        lo_new = np.where(same_lo, x, lo)
        fhi = np.where(same_lo, np.where(side == 1, 0.5 * fhi, fhi), fx)
        flo = np.where(same_lo, fx, np.where(side == -1, 0.5 * flo, flo))
        side = np.where(same_lo, 1, -1)
        lo, hi = lo_new, hi_new
        done = (fx == 0) | (hi - lo <= xtol_rel * np.abs(x))
        if np.all(done):
            break
        lo = np.where(fx == 0, x, lo)
        hi = np.where(fx == 0, x, hi)
    return x


def _sign_change_brackets(Y, f, valid):
    """Indices i with f[i], f[i+1] valid and of opposite sign (or f[i] == 0)."""
    ok = valid[:-1] & valid[1:]
    s = np.sign(f)
    return np.nonzero(ok & ((s[:-1] * s[1:] < 0) | ((s[:-1] == 0) & (s[1:] != 0))))[0]


# ----------------------------------------------------------------------------
# routes: each returns a list of dicts (amplitude, frequency, stable, residual)
# ----------------------------------------------------------------------------
def _closed_form_route(problem: _QuasiLinearWheelset, V: float, Y: np.ndarray) -> list[dict]:
    """Invert the report's ``V_cr(Y)`` curve: roots of ``V_cr(Y)/V - 1`` on the grid."""
    p = problem.params
    kw = dict(conicity_df=problem.conicity_df, lateral_blocks=problem.lateral_blocks)

    def g(y):
        c = critical_speed_curve(p, problem.profile, y, **kw)
        return c.V_cr / V - 1.0, c

    f, curve = g(Y)
    idx = _sign_change_brackets(Y, f, curve.valid & np.isfinite(f))
    if idx.size == 0:
        return []
    roots = bracketed_roots(lambda y: g(y)[0], Y[idx], Y[idx + 1], f[idx], f[idx + 1])
    fr, c = g(roots)
    # dV_cr/dY > 0 at the root  <=>  stable (module docstring); the bracket ends give the sign.
    stable = f[idx + 1] > f[idx]
    return [
        {"amplitude": float(y), "frequency": float(w), "stable": bool(s), "residual": float(abs(r))}
        for y, w, s, r in zip(roots, c.frequency, stable, fr)
    ]


def _newton2(fun, x, y, *, xtol_rel=NEWTON_XTOL_REL, maxiter=NEWTON_MAXITER):
    """Vectorized Newton on a complex residual ``fun(x, y)`` in two real unknowns.

    Central finite-difference Jacobian; returns ``x, y`` and the Loeb-type
    determinant ``U_x V_y - U_y V_x`` at the last iterate.
    """
    x = np.array(x, dtype=float)
    y = np.array(y, dtype=float)
    jac = np.full(x.shape, np.nan)
    for _ in range(maxiter):
        hx = FD_REL_STEP * np.abs(x)
        hy = FD_REL_STEP * np.abs(y)
        r = fun(x, y)
        rx = (fun(x + hx, y) - fun(x - hx, y)) / (2 * hx)
        ry = (fun(x, y + hy) - fun(x, y - hy)) / (2 * hy)
        jac = rx.real * ry.imag - ry.real * rx.imag
        with np.errstate(invalid="ignore", divide="ignore"):
            dx = -(ry.imag * r.real - ry.real * r.imag) / jac
            dy = -(-rx.imag * r.real + rx.real * r.imag) / jac
        dx = np.where(np.isfinite(dx), dx, 0.0)
        dy = np.where(np.isfinite(dy), dy, 0.0)
        x, y = x + dx, y + dy
        if np.all((np.abs(dx) <= xtol_rel * np.abs(x)) & (np.abs(dy) <= xtol_rel * np.abs(y))):
            break
    return x, y, jac


def _harmonic_balance_route(problem: _QuasiLinearWheelset, V: float, Y: np.ndarray) -> list[dict]:
    """``det(j omega I - A(Y, V)) = 0``: bracket on the spectral abscissa, polish by Newton."""

    def critical(y):
        ev = np.linalg.eigvals(problem.state_matrix(y, V))
        k = np.argmax(ev.real, axis=-1)
        lam = np.take_along_axis(ev, k[..., None], axis=-1)[..., 0]
        return lam.real, np.abs(lam.imag)

    sig, om = critical(Y)
    # a Hopf crossing needs a complex pair (a real eigenvalue through 0 is a static divergence)
    idx = _sign_change_brackets(Y, sig, np.isfinite(sig))
    idx = idx[(om[idx] > 0) & (om[idx + 1] > 0)]
    if idx.size == 0:
        return []
    y0 = bracketed_roots(lambda y: critical(y)[0], Y[idx], Y[idx + 1], sig[idx], sig[idx + 1])
    w0 = critical(y0)[1]
    y1, w1, loeb = _newton2(lambda y, w: problem.characteristic_determinant(y, V, w), y0, w0)
    res = problem.inverse_condition(y1, V, w1)
    return [
        {"amplitude": float(y), "frequency": float(w), "stable": bool(lb > 0), "residual": float(r)}
        for y, w, lb, r in zip(y1, w1, loeb, res)
    ]


def _nyquist_route(problem: _QuasiLinearWheelset, V: float, Y: np.ndarray) -> list[dict]:
    """Intersections of ``G_Y(j omega)`` with ``-1/alpha_e*(Y)`` by the generic SISO engine."""
    res = find_limit_cycles(problem.nyquist_plant(V), problem.conicity_block(), amplitudes=Y)
    if res.unconverged:
        raise ValueError(
            f"the Nyquist route left {len(res.unconverged)} candidate(s) unconverged at V = {V:g}: "
            f"{res.unconverged[:3]}; refine the amplitude grid or use method='harmonic-balance'."
        )
    return [
        {"amplitude": c.amplitude, "frequency": c.frequency, "stable": c.stable,
         "residual": c.residual}
        for c in res.cycles
    ]


#: Registry of hunting routes: name -> function(problem, speed, amplitude_grid) -> list of cycles.
HUNTING_METHODS: dict[str, Callable] = {
    "closed-form": _closed_form_route,
    "harmonic-balance": _harmonic_balance_route,
    "nyquist": _nyquist_route,
}


def hunting_limit_cycles(params: WheelsetParameters, profile, speed: float, *,
                         method: str = "closed-form", conicity_df: str = "report",
                         lateral_blocks=(), amplitudes=None, **kwargs) -> HuntingLimitCycles:
    """All hunting limit cycles of the wheelset at ``speed`` (describing-function analysis).

    Parameters
    ----------
    params : WheelsetParameters
    profile : PolynomialProfile or any object of the profile protocol
        In the length unit of ``params`` (:mod:`dfhunt.wheelset.profile`).
    speed : float
        Forward speed ``V`` (length/time), > 0.
    method : {'closed-form', 'harmonic-balance', 'nyquist'}, default 'closed-form'
        Route (module docstring); all agree to rounding.
    conicity_df : {'report', 'sidf'}, default 'report'
        Effective-conicity describing function (errata item 5).
    lateral_blocks : sequence, default ()
        Extra lateral-force blocks (e.g. a flange deadband spring) whose describing
        functions ``N(Y)`` (force/length) add to the lateral stiffness in every route.
    amplitudes : array_like, optional
        Amplitude grid (length) on which cycles are bracketed before refinement;
        default :data:`DEFAULT_AMPLITUDE_POINTS` points over
        ``[0, profile.max_amplitude]``.  Must lie in the validity interval.

    Returns
    -------
    HuntingLimitCycles
        ``.cycles`` sorted by amplitude.

    Raises
    ------
    ValueError
        Unknown ``method`` or ``conicity_df``, bad ``speed``, amplitudes outside the
        profile's validity interval, a profile in another length unit, or a profile
        without a finite validity interval and no ``amplitudes``.

    References
    ----------
    Garg, Section 4 (describing functions, computational scheme) and Appendix C.

    Examples
    --------
    >>> from dfhunt.wheelset import get_preset, get_profile
    >>> r = hunting_limit_cycles(get_preset("garg-base"), get_profile("garg-conical-new"), 150.0)
    >>> [(round(c.amplitude, 4), round(c.frequency, 3), c.stable) for c in r.cycles]
    [(0.1359, 22.949, False)]
    """
    check_kwargs(kwargs, "hunting_limit_cycles")
    p = params
    L, T = p.units.length, p.units.time
    V = check_positive(speed, "speed", f"{L}/{T}")
    if profile.length_unit != L:
        raise ValueError(
            f"profile length unit {profile.length_unit!r} differs from the parameters' {L!r}; "
            f"convert with profile.to_length_unit({L!r})."
        )
    if conicity_df not in CONICITY_DF_VARIANTS:
        raise ValueError(f"`conicity_df` must be one of {CONICITY_DF_VARIANTS}; got {conicity_df!r}.")
    try:
        route = HUNTING_METHODS[method]
    except KeyError:
        raise ValueError(
            f"unknown method {method!r}; available: {', '.join(HUNTING_METHODS)}"
        ) from None
    Y = _amplitude_grid(profile, amplitudes, L)
    problem = _QuasiLinearWheelset(p, profile, conicity_df, tuple(lateral_blocks))
    found = sorted(route(problem, V, Y), key=lambda c: c["amplitude"])
    Yc = np.array([c["amplitude"] for c in found])
    wc = np.array([c["frequency"] for c in found])
    alpha = problem.conicity(Yc)
    ratio = (p.k_y + problem.lateral_stiffness(Yc) - p.m * wc**2 + 1j * wc * 2.0 * p.f_L / V) / (2.0 * p.f_L)
    cycles = tuple(
        HuntingCycle(amplitude=c["amplitude"], frequency=c["frequency"], stable=c["stable"],
                     speed=V, method=method, residual=c["residual"],
                     effective_conicity=float(a), wavelength=2.0 * math.pi * V / c["frequency"],
                     yaw_amplitude=float(abs(q) * c["amplitude"]), yaw_phase=float(np.angle(q)))
        for c, a, q in zip(found, alpha, ratio)
    )
    units = {"amplitude": L, "frequency": f"rad/{T}", "stable": "", "speed": f"{L}/{T}",
             "residual": "1", "effective_conicity": "1", "wavelength": L, "yaw_amplitude": "rad",
             "yaw_phase": "rad"}
    return HuntingLimitCycles(
        cycles=cycles, speed=V, method=method, conicity_df=conicity_df,
        amplitude_range=(float(Y[0]), float(Y[-1])), params=p, profile=profile,
        lateral_blocks=tuple(lateral_blocks), units=units,
    )


# ----------------------------------------------------------------------------
# the speed at an amplitude (continuation in speed)
# ----------------------------------------------------------------------------
#: Speed grid for the starting brackets, as multiples of ``beta_e sqrt(k_psi / C)``.
SPEED_BRACKET_FACTORS = np.geomspace(1e-2, 1e2, 41)
#: Relative accuracy of the starting speeds; each route's Newton iteration then converges.
SPEED_START_XTOL_REL = 1e-4


def _speed_brackets(problem: _QuasiLinearWheelset, Y: np.ndarray):
    """Lowest stable->unstable crossing of the spectral abscissa in speed, refined; per amplitude.

    Returns ``V, omega`` (NaN where the quasi-linear system never loses stability on
    the bracket grid).  Used as starting values; each route then solves its own equation.
    """
    p = problem.params
    alpha = problem.conicity(Y)
    with np.errstate(invalid="ignore", divide="ignore"):
        scale = np.sqrt(p.r0 * p.l / alpha) * math.sqrt(p.k_psi / p.C)
    ok = np.isfinite(scale) & (alpha > 0)
    scale = np.where(ok, scale, 1.0)
    Vg = scale[:, None] * SPEED_BRACKET_FACTORS[None, :]

    def critical(y, v):
        ev = np.linalg.eigvals(problem.state_matrix(y, v))
        k = np.argmax(ev.real, axis=-1)
        lam = np.take_along_axis(ev, k[..., None], axis=-1)[..., 0]
        return lam.real, np.abs(lam.imag)

    sig, _ = critical(Y[:, None], Vg)
    cross = (sig[:, :-1] < 0) & (sig[:, 1:] >= 0)
    has = ok & cross.any(axis=1)
    j = np.argmax(cross, axis=1)
    rows = np.nonzero(has)[0]
    V = np.full(Y.shape, np.nan)
    W = np.full(Y.shape, np.nan)
    if rows.size:
        jr = j[rows]
        yr = Y[rows]
        v = bracketed_roots(lambda vv: critical(yr, vv)[0], Vg[rows, jr], Vg[rows, jr + 1],
                            sig[rows, jr], sig[rows, jr + 1], xtol_rel=SPEED_START_XTOL_REL)
        V[rows] = v
        W[rows] = critical(yr, v)[1]
    return V, W


def _speed_closed_form(problem, Y):
    c = critical_speed_curve(problem.params, problem.profile, Y, conicity_df=problem.conicity_df,
                             lateral_blocks=problem.lateral_blocks)
    return c.V_cr, c.frequency, c.valid, c.reason


def _flag_missing(problem, Y, V, W):
    valid = np.isfinite(V) & np.isfinite(W) & (W > 0) & np.asarray(problem.profile.in_domain(Y))
    reason = np.where(valid, "", "no stability boundary of the quasi-linear system at this amplitude")
    reason = np.where(np.asarray(problem.profile.in_domain(Y)), reason,
                      "outside the profile's validity interval")
    return valid, reason.astype(str)


def _speed_harmonic_balance(problem, Y):
    V0, W0 = _speed_brackets(problem, Y)
    V, W = V0.copy(), W0.copy()
    m = np.isfinite(V0)
    if np.any(m):
        v, w, _ = _newton2(lambda vv, ww: problem.characteristic_determinant(Y[m], vv, ww), V0[m], W0[m])
        V[m], W[m] = v, w
    return (V, W) + _flag_missing(problem, Y, V, W)


def _speed_nyquist(problem, Y):
    """``1 + alpha_e*(Y) G_{Y,V}(j omega) = 0`` for ``(V, omega)``; G from the conicity loop."""
    p = problem.params
    V0, W0 = _speed_brackets(problem, Y)
    V, W = V0.copy(), W0.copy()
    m = np.isfinite(V0)
    if np.any(m):
        ws = Wheelset(p)
        loop = ws.conicity_loop(float(np.nanmedian(V0)))  # B and C do not depend on V
        B = np.asarray(loop.B, dtype=complex)
        C = np.asarray(loop.C, dtype=complex)
        ym = Y[m]
        alpha = problem.conicity(ym)
        kg = problem.lateral_stiffness(ym)
        ka = problem.yaw_stiffness(ym)

        def residual(vv, ww):
            M = -ws.state_matrix(vv, 0.0, kg, ka).astype(complex)
            M = M + 1j * ww[..., None, None] * np.eye(4)
            x = np.linalg.solve(M, np.broadcast_to(B, M.shape[:-2] + B.shape))
            G = (C @ x)[..., 0, 0]
            return 1.0 + alpha * G

        v, w, _ = _newton2(residual, V0[m], W0[m])
        V[m], W[m] = v, w
    return (V, W) + _flag_missing(problem, Y, V, W)


#: Registry of speed-at-amplitude routes: name -> f(problem, Y) -> (V, omega, valid, reason).
SPEED_METHODS: dict[str, Callable] = {
    "closed-form": _speed_closed_form,
    "harmonic-balance": _speed_harmonic_balance,
    "nyquist": _speed_nyquist,
}


def critical_speed_at_amplitude(params: WheelsetParameters, profile, amplitudes, *,
                                method: str = "harmonic-balance", conicity_df: str = "report",
                                lateral_blocks=(), **kwargs):
    """Speed ``V(Y)`` at which a cycle of amplitude ``Y`` exists, by any route (vectorized).

    Parameters
    ----------
    params, profile, conicity_df, lateral_blocks
        As in :func:`hunting_limit_cycles`.
    amplitudes : array_like
        Lateral amplitudes ``Y`` (length), any shape, inside the validity interval.
    method : {'closed-form', 'harmonic-balance', 'nyquist'}
        ``'harmonic-balance'`` solves ``det(j omega I - A(Y, V)) = 0`` for ``(V, omega)``;
        ``'nyquist'`` solves ``1 + alpha_e*(Y) G_{Y,V}(j omega) = 0``; both start
        from the spectral abscissa's sign change on a speed grid.

    Returns
    -------
    dict
        ``speed`` (length/time), ``frequency`` (rad/time), ``valid`` (bool) and
        ``reason`` (str), each of the amplitudes' shape.
    """
    check_kwargs(kwargs, "critical_speed_at_amplitude")
    problem, route = _setup(params, profile, conicity_df, lateral_blocks, method, SPEED_METHODS)
    Y = as_amplitudes(amplitudes, "amplitudes", params.units.length)
    shape = Y.shape
    V, W, valid, reason = route(problem, Y.ravel())
    return {"speed": V.reshape(shape), "frequency": W.reshape(shape),
            "valid": np.asarray(valid).reshape(shape), "reason": np.asarray(reason).reshape(shape)}


def _setup(params, profile, conicity_df, lateral_blocks, method, registry):
    L = params.units.length
    if profile.length_unit != L:
        raise ValueError(
            f"profile length unit {profile.length_unit!r} differs from the parameters' {L!r}; "
            f"convert with profile.to_length_unit({L!r})."
        )
    if conicity_df not in CONICITY_DF_VARIANTS:
        raise ValueError(f"`conicity_df` must be one of {CONICITY_DF_VARIANTS}; got {conicity_df!r}.")
    try:
        route = registry[method]
    except KeyError:
        raise ValueError(f"unknown method {method!r}; available: {', '.join(registry)}") from None
    return _QuasiLinearWheelset(params, profile, conicity_df, tuple(lateral_blocks)), route


# ----------------------------------------------------------------------------
# the bifurcation diagram
# ----------------------------------------------------------------------------
#: Relative step (of the amplitude span) of the central difference locating folds.
FOLD_FD_REL_STEP = 1e-6
#: Relative amplitude tolerance of fold locations.
FOLD_XTOL_REL = 1e-10


@dataclass(frozen=True)
class Fold(RecordResult):
    """A fold (saddle-node of cycles) of the bifurcation diagram: ``dV/dY = 0``.

    Attributes
    ----------
    amplitude : float
        Lateral amplitude (length).
    speed : float
        Speed (length/time): a local maximum or minimum of ``V(Y)``.
    frequency : float
        Cycle frequency there (rad/time).
    kind : str
        ``'maximum'`` (cycles exist only below this speed nearby) or ``'minimum'``.
    """

    amplitude: float
    speed: float
    frequency: float
    kind: str



@dataclass(frozen=True)
class BifurcationDiagram(TabularResult):
    """Result of :func:`bifurcation_diagram`: limit-cycle amplitude against speed.

    One row per amplitude of the grid; the branch through the rows is the curve
    ``V(Y)`` (the speed at which a cycle of amplitude ``Y`` exists).

    Attributes
    ----------
    amplitude : ndarray
        Lateral amplitude ``Y`` (length).
    speed : ndarray
        Speed ``V(Y)`` (length/time); NaN where ``valid`` is False.
    frequency : ndarray
        Cycle frequency (rad/time).
    stable : ndarray of bool
        ``dV/dY > 0`` (module docstring).
    branch : ndarray of int
        Index of the branch (maximal run of valid rows of one stability), -1 if invalid.
    valid : ndarray of bool
    reason : ndarray of str
    hopf_speed : float
        ``V(0)``: the linear critical speed of the quasi-linear model at zero amplitude
        (length/time), where the cycles are born (Hopf bifurcation).
    hopf_frequency : float
        Frequency there (rad/time).
    hopf_kind : str
        ``'supercritical'`` (stable small cycles above ``hopf_speed``) or ``'subcritical'``.
    folds : tuple of Fold
    lowest_speed : float
        Lowest speed at which a limit cycle exists with amplitude inside the grid's
        valid range (length/time) — below it the wheelset has no hunting cycle.
    lowest_speed_amplitude : float
        Its amplitude (length).
    lowest_speed_at : str
        ``'hopf'``, ``'fold'`` or ``'validity limit'``.
    speed_table : tuple of dict
        For each requested speed (``speeds=``): ``{"speed", "amplitude", "frequency",
        "stable"}`` with one entry per cycle at that speed (amplitudes ascending),
        refined on the route's own equation; empty without ``speeds``.
    method, conicity_df : str
    params, profile
    units : Mapping[str, str]
    """

    amplitude: np.ndarray
    speed: np.ndarray
    frequency: np.ndarray
    stable: np.ndarray
    branch: np.ndarray
    valid: np.ndarray
    reason: np.ndarray
    hopf_speed: float
    hopf_frequency: float
    hopf_kind: str
    folds: tuple
    lowest_speed: float
    lowest_speed_amplitude: float
    lowest_speed_at: str
    method: str
    conicity_df: str
    params: WheelsetParameters = field(repr=False)
    profile: object = field(repr=False)
    lateral_blocks: tuple = field(default=(), repr=False)
    speed_table: tuple = ()
    units: Mapping[str, str] = field(default_factory=dict)

    _columns: ClassVar[tuple[str, ...]] = (
        "amplitude", "speed", "frequency", "stable", "branch", "valid", "reason",
    )

    @property
    def speed_window(self):
        """``(min, max)`` of the requested speeds (length/time), or None."""
        if not self.speed_table:
            return None
        v = [row["speed"] for row in self.speed_table]
        return (min(v), max(v))

    @property
    def branches(self) -> tuple:
        """``(amplitude, speed, stable)`` arrays of every branch, in amplitude order."""
        out = []
        for b in range(int(self.branch.max()) + 1 if self.branch.size else 0):
            m = self.branch == b
            out.append((self.amplitude[m], self.speed[m], bool(self.stable[m][0])))
        return tuple(out)

    def _metadata(self):
        return {
            "hopf_speed": to_jsonable(self.hopf_speed), "hopf_frequency": to_jsonable(self.hopf_frequency),
            "hopf_kind": self.hopf_kind, "folds": [f.to_dict() for f in self.folds],
            "lowest_speed": to_jsonable(self.lowest_speed),
            "lowest_speed_amplitude": to_jsonable(self.lowest_speed_amplitude),
            "lowest_speed_at": self.lowest_speed_at, "method": self.method,
            "conicity_df": self.conicity_df, "speed_table": to_jsonable(list(self.speed_table)),
            "params": self.params.to_dict(),
            "profile": self.profile.to_dict() if hasattr(self.profile, "to_dict") else str(self.profile),
            "lateral_blocks": describe_blocks(self.lateral_blocks),
        }

    def plot(self, ax=None, **kwargs):
        """Amplitude against speed; see :func:`dfhunt.plotting.bifurcation.bifurcation_plot`."""
        from ..plotting.bifurcation import bifurcation_plot

        return bifurcation_plot(self, ax=ax, **kwargs)


def bifurcation_diagram(params: WheelsetParameters, profile, *, conicity_df: str = "report",
                        method: str = "closed-form", amplitudes=None, speeds=None,
                        lateral_blocks=(), **kwargs) -> BifurcationDiagram:
    """Continuation in speed: the hunting limit cycles' amplitude against speed.

    Every amplitude ``Y`` of the grid gives the speed ``V(Y)`` at which a cycle of
    that amplitude exists (:func:`critical_speed_at_amplitude`); the curve is cut
    into stable (``dV/dY > 0``) and unstable branches at the folds
    (``dV/dY = 0``, located by a bracketed root of the centred derivative).

    Parameters
    ----------
    params, profile, conicity_df, lateral_blocks
        As in :func:`hunting_limit_cycles`.
    method : {'closed-form', 'harmonic-balance', 'nyquist'}, default 'closed-form'
    amplitudes : array_like, optional
        Amplitude grid (length), default :data:`DEFAULT_AMPLITUDE_POINTS` points over
        ``[0, profile.max_amplitude]``; it must start at 0 for the Hopf point.
    speeds : array_like, optional
        Speeds (length/time) at which the cycles are tabulated in
        :attr:`BifurcationDiagram.speed_table` (all brackets of all speeds refined
        at once); their range is also the plot's speed window.

    Returns
    -------
    BifurcationDiagram

    Examples
    --------
    >>> from dfhunt.wheelset import get_preset, get_profile
    >>> d = bifurcation_diagram(get_preset("garg-base"), get_profile("garg-conical-new"))
    >>> round(d.hopf_speed, 2), d.hopf_kind, [f.kind for f in d.folds]
    (181.12, 'supercritical', ['maximum'])
    """
    check_kwargs(kwargs, "bifurcation_diagram")
    problem, route = _setup(params, profile, conicity_df, lateral_blocks, method, SPEED_METHODS)
    L, T = params.units.length, params.units.time
    Y = _amplitude_grid(profile, amplitudes, L)
    if Y[0] != 0.0:
        raise ValueError(
            f"`amplitudes` must start at 0 ({L}) so that the diagram contains the Hopf point; "
            f"got {Y[0]:g}."
        )
    if speeds is not None:
        S = np.asarray(speeds, dtype=float).ravel()
        if S.size == 0 or not np.all(np.isfinite(S)) or np.any(S <= 0):
            raise ValueError(f"`speeds` must hold finite speeds > 0 ({L}/{T}); got {speeds!r}.")
    V, W, valid, reason = route(problem, Y)
    valid = np.asarray(valid, dtype=bool) & np.isfinite(V)
    V = np.where(valid, V, np.nan)
    W = np.where(valid, W, np.nan)

    dV = np.diff(V)
    # stability of each row: sign of the slope of V(Y) (forward difference at Y = 0, where
    # V is even in Y; centred elsewhere through the neighbouring differences)
    slope = np.empty_like(V)
    slope[0] = dV[0] if dV.size else np.nan
    slope[-1] = dV[-1] if dV.size else np.nan
    slope[1:-1] = np.where(np.isfinite(dV[:-1] + dV[1:]), dV[:-1] + dV[1:],
                           np.where(np.isfinite(dV[1:]), dV[1:], dV[:-1]))
    stable = valid & (slope > 0)

    # folds: sign changes of consecutive differences (interior rows)
    fin = np.isfinite(dV[:-1]) & np.isfinite(dV[1:])
    fidx = np.nonzero(fin & (np.sign(dV[:-1]) * np.sign(dV[1:]) < 0))[0] + 1
    folds = []
    if fidx.size:
        span = float(Y[-1] - Y[0])
        h = FOLD_FD_REL_STEP * span

        def deriv(y):
            return (route(problem, y + h)[0] - route(problem, y - h)[0]) / (2 * h)

        lo, hi = Y[fidx - 1], Y[fidx + 1]
        lo = np.maximum(lo, h)
        yf = bracketed_roots(deriv, lo, hi, deriv(lo), deriv(hi), xtol_rel=FOLD_XTOL_REL)
        vf, wf = route(problem, yf)[:2]
        for y, v, w, k in zip(yf, vf, wf, fidx):
            folds.append(Fold(float(y), float(v), float(w), "maximum" if dV[k - 1] > 0 else "minimum"))

    # branches: maximal runs of valid rows with one stability
    starts = valid & np.concatenate([[True], ~valid[:-1] | (stable[1:] != stable[:-1])])
    branch = np.where(valid, np.cumsum(starts) - 1, -1)

    hopf_v = float(V[0]) if valid[0] else math.nan
    hopf_w = float(W[0]) if valid[0] else math.nan
    hopf_kind = "supercritical" if (valid[0] and stable[0]) else ("subcritical" if valid[0] else "none")

    cand = []
    if valid[0]:
        cand.append((hopf_v, 0.0, "hopf"))
    cand += [(f.speed, f.amplitude, "fold") for f in folds if f.kind == "minimum"]
    last = np.nonzero(valid)[0]
    if last.size:
        k = last[-1]
        cand.append((float(V[k]), float(Y[k]), "validity limit"))
    if cand:
        low = min(cand, key=lambda c: c[0])
    else:
        low = (math.nan, math.nan, "none")
    units = {"amplitude": L, "speed": f"{L}/{T}", "frequency": f"rad/{T}", "stable": "",
             "branch": "", "valid": "", "reason": "", "hopf_speed": f"{L}/{T}",
             "hopf_frequency": f"rad/{T}", "lowest_speed": f"{L}/{T}",
             "lowest_speed_amplitude": L}
    table = () if speeds is None else _speed_table(problem, route, Y, V, valid, S)
    d = BifurcationDiagram(
        amplitude=Y, speed=V, frequency=W, stable=stable, branch=branch, valid=valid,
        reason=np.asarray(reason).astype(str), hopf_speed=hopf_v, hopf_frequency=hopf_w,
        hopf_kind=hopf_kind, folds=tuple(folds), lowest_speed=float(low[0]),
        lowest_speed_amplitude=float(low[1]), lowest_speed_at=low[2], method=method,
        conicity_df=conicity_df, params=params, profile=profile,
        lateral_blocks=tuple(lateral_blocks), speed_table=table, units=units,
    )
    return d


def _speed_table(problem, route, Y, V, valid, S):
    """Cycles at each speed of ``S``: all sign changes of ``V(Y) - S_k`` refined at once."""
    f = V[None, :] - S[:, None]
    ok = valid[None, :-1] & valid[None, 1:]
    sk, i = np.nonzero(ok & (np.sign(f[:, :-1]) * np.sign(f[:, 1:]) < 0))
    rows = [{"speed": float(v), "amplitude": [], "frequency": [], "stable": []} for v in S]
    if sk.size:
        target = S[sk]
        y = bracketed_roots(lambda yy: route(problem, yy)[0] - target, Y[i], Y[i + 1],
                            f[sk, i], f[sk, i + 1])
        w = route(problem, y)[1]
        order = np.lexsort((y, sk))
        for k in order:  # bookkeeping over the (few) cycles found
            r = rows[sk[k]]
            r["amplitude"].append(float(y[k]))
            r["frequency"].append(float(w[k]))
            r["stable"].append(bool(f[sk[k], i[k] + 1] > f[sk[k], i[k]]))
    return tuple(rows)
