"""Equivalent conicity ``tan gamma_e`` from a rolling-radius-difference table ``Delta_r(y)``.

Two methods, kept in one registry (:data:`CONICITY_METHODS`):

``'en15302'`` — the EN 15302 integration method.
    Klingel's nonlinear kinematic equation of a free wheelset,
    ``d^2y/dx^2 = -Delta_r(y) / (2 r0 e)``, has the first integral
    ``(dy/dx)^2 = (F(y_hi) - F(y)) / (r0 e)`` with ``F(y) = int_{y_eq}^y Delta_r``.
    A cycle between the turning points ``y_lo < y_eq < y_hi`` (``F(y_lo) =
    F(y_hi)``, amplitude ``A = (y_hi - y_lo)/2``) has the kinematic wavelength

    .. math:: \\lambda = 2\\sqrt{r_0 e}\\int_{y_{lo}}^{y_{hi}} \\frac{dy}{\\sqrt{F(y_{hi}) - F(y)}}

    and the equivalent conicity is the conicity of the cone with the same
    wavelength (Klingel's formula ``lambda = 2 pi sqrt(r0 e / tan gamma_e)``):
    ``tan gamma_e = (2 pi)^2 r0 e / lambda^2`` — independent of ``r0`` and ``e``.
    The integral is computed with the substitution ``y = y_eq + (y_end - y_eq)
    sin(theta)``, which removes the inverse-square-root singularities at the
    turning points, and composite Gauss-Legendre quadrature; ``F`` is the exact
    integral of the linearly interpolated table.  ``y_eq`` is the zero of
    ``Delta_r`` nearest ``y = 0``, so asymmetric tables (unequal wheel radii,
    different left and right profiles) are handled.

``'harmonic'`` — harmonic linearisation.
    The (dual-input) describing function of ``Delta_r/2``: for
    ``y = B + A sin(theta)``,
    ``tan gamma_e = (1/(pi A)) int_0^{2 pi} Delta_r(B + A sin theta)/2 sin(theta) dtheta``
    with the bias ``B`` solving ``<Delta_r(B + A sin theta)> = 0`` (the cycle
    mean of the rolling-radius difference vanishes on a straight track).  For
    an odd ``Delta_r`` ``B = 0`` and this is the sinusoidal-input describing
    function, the report's ``'sidf'`` conicity (errata item 5).

Amplitudes whose cycle needs ``Delta_r`` outside the table are *out of range*:
their conicity is NaN with ``valid = False`` and a reason — the table is never
extrapolated.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Callable, ClassVar, Mapping

import numpy as np

from .._validation import as_amplitudes, check_kwargs, check_positive
from ..results import TabularResult
from .delta_r import DeltaRTable, as_delta_r_table

__all__ = [
    "EquivalentConicity",
    "equivalent_conicity",
    "CONICITY_METHODS",
    "EN15302_TOLERANCE_ABS",
    "EN15302_TOLERANCE_REL",
    "en15302_tolerance",
]

#: EN 15302 acceptance tolerance on tan(gamma_e): |error| <= min(ABS, REL * reference).
EN15302_TOLERANCE_ABS = 0.05
EN15302_TOLERANCE_REL = 0.5
#: Gauss-Legendre panels x nodes per quarter cycle of the EN 15302 integral.
EN15302_PANELS = 48
EN15302_NODES_PER_PANEL = 8
#: Uniform nodes per cycle of the harmonic-linearisation quadrature.
HARMONIC_NODES = 2048
#: Bisection steps of the harmonic method's bias; 2^-60 of the bracket is below rounding.
BISECTION_STEPS = 60


def en15302_tolerance(reference):
    """EN 15302 acceptance band ``min(0.05, 0.5 * reference)`` on ``tan gamma_e``.

    >>> float(en15302_tolerance(0.06)), float(en15302_tolerance(0.3))
    (0.03, 0.05)
    """
    ref = np.asarray(reference, dtype=float)
    return np.minimum(EN15302_TOLERANCE_ABS, EN15302_TOLERANCE_REL * ref)


@dataclass(frozen=True, repr=False)
class EquivalentConicity(TabularResult):
    """Equivalent conicity against amplitude.

    Attributes
    ----------
    amplitude : ndarray
        Lateral amplitude ``A`` (length unit): half the peak-to-peak motion.
    conicity : ndarray
        ``tan gamma_e`` (dimensionless); NaN where ``valid`` is False.
    wavelength : ndarray
        Kinematic wavelength ``lambda`` (length unit) for ``r0``, ``e``
        (``'en15302'``: from the integral; ``'harmonic'``: Klingel's formula
        with the harmonic conicity); ``inf`` where ``tan gamma_e <= 0`` (no kinematic
        oscillation), NaN where ``valid`` is False.
    y_min, y_max : ndarray
        Extremes of the wheelset's lateral cycle (length unit).
    bias : ndarray
        Centre of the cycle (``'harmonic'``: the bias ``B``; ``'en15302'``: the
        equilibrium ``y_eq``) (length unit).
    valid : ndarray of bool
    reason : ndarray of str
        Why an entry is invalid ('' if valid), e.g. out of the table's range.
    method : str
    r0, e : float
        Nominal rolling radius and half the distance between the contact
        points used for ``wavelength`` (length unit).
    table : DeltaRTable
    units : Mapping[str, str]
    notes : tuple of str
        What the computation found worth saying, e.g. a flat band of ``Delta_r = 0``
        (a neutral equilibrium: conicity 0 while the cycle stays inside it), or how the
        profiles behind the table were normalised.
    """

    amplitude: np.ndarray
    conicity: np.ndarray
    wavelength: np.ndarray
    y_min: np.ndarray
    y_max: np.ndarray
    bias: np.ndarray
    valid: np.ndarray
    reason: np.ndarray
    method: str
    r0: float
    e: float
    table: DeltaRTable = field(repr=False)
    units: Mapping[str, str] = field(default_factory=dict)
    notes: tuple = ()

    _columns: ClassVar[tuple[str, ...]] = (
        "amplitude", "conicity", "valid", "reason", "wavelength", "y_min", "y_max", "bias",
    )

    def _metadata(self):
        return {"method": self.method, "r0": self.r0, "e": self.e, "table": self.table.name,
                "table_range": list(self.table.y_range), "notes": list(self.notes)}

    @property
    def max_valid_amplitude(self) -> float:
        """Largest amplitude of the grid with a valid result (NaN if none)."""
        a = self.amplitude[self.valid]
        return float(a.max()) if a.size else math.nan

    def plot(self, ax=None, **kwargs):
        """Plot ``tan gamma_e`` against amplitude; see :func:`dfhunt.plotting.geometry.conicity_plot`."""
        from ..plotting.geometry import conicity_plot

        return conicity_plot(self, ax=ax, **kwargs)


# -- helpers on the piecewise-quadratic F ------------------------------------------------
class _PotentialF:
    """``F(y) = int_{y_eq}^{y} Delta_r`` of the linearly interpolated table, exact.

    The zeros of ``Delta_r`` inside segments are inserted as nodes, so that ``F``
    is monotone on every segment.
    """

    def __init__(self, table: DeltaRTable, y_eq: float):
        y, d = table.y, table.delta_r
        sc = np.flatnonzero(d[:-1] * d[1:] < 0)
        z = y[sc] - d[sc] * (y[sc + 1] - y[sc]) / (d[sc + 1] - d[sc])
        extra = np.concatenate([z, [y_eq]])
        extra = extra[~np.isin(extra, y)]
        yy = np.concatenate([y, extra])
        order = np.argsort(yy, kind="stable")
        yy = yy[order]
        dd = np.interp(yy, y, d)
        dd[np.isin(yy, z)] = 0.0
        keep = np.r_[True, np.diff(yy) > 0]
        yy, dd = yy[keep], dd[keep]
        self.y, self.d = yy, dd
        self.h = np.diff(yy)
        self.s = np.diff(dd) / self.h
        F = np.concatenate([[0.0], np.cumsum(0.5 * (dd[:-1] + dd[1:]) * self.h)])
        i0 = int(np.argmin(np.abs(yy - y_eq)))
        self.F = F - F[i0]
        self.i0 = i0
        self.y_eq = float(yy[i0])
        # running maxima of F walking outwards from y_eq (non-decreasing): first crossings
        self.run_r = np.maximum.accumulate(self.F[i0:])
        self.run_l = np.maximum.accumulate(self.F[:i0 + 1][::-1])

    def __call__(self, yq):
        i = np.clip(np.searchsorted(self.y, yq, side="right") - 1, 0, self.y.size - 2)
        t = yq - self.y[i]
        return self.F[i] + self.d[i] * t + 0.5 * self.s[i] * t * t

    @property
    def energy_limit(self) -> float:
        """Largest level whose turning points both lie inside the table."""
        return float(min(self.run_r[-1], self.run_l[-1]))

    def _segments(self, E):
        """Segments ``(k_r, k_l)`` of the turning points at level ``E``: ``[y_kr, y_kr+1]`` on
        the right (F increasing), ``[y_kl, y_kl+1]`` on the left (F decreasing in y)."""
        i0 = self.i0
        k_r = np.clip(np.searchsorted(self.run_r, E, side="left"), 1, self.run_r.size - 1) + i0 - 1
        k_l = i0 - np.clip(np.searchsorted(self.run_l, E, side="left"), 1, self.run_l.size - 1)
        return k_r, k_l

    def level_of_width(self, width, E_max: float):
        """The level ``E`` in ``[0, E_max]`` whose turning points are ``width`` apart.

        ``G(E) = y_hi(E) - y_lo(E)`` is non-decreasing; between the levels where either
        turning point enters another segment (the running maxima of ``F``, evaluated at once)
        both lie on fixed segments, where ``F`` is quadratic, and ``G(E) = width`` is the
        quadratic ``F_r(y_lo + width) = F_l(y_lo)`` — solved exactly, no iteration.  A width
        beyond ``G(E_max)`` gives ``E_max``; one inside a jump of ``G`` (a turning point
        leaping across a dip of ``F``) the level of the jump.
        """
        levels = np.unique(np.concatenate([[0.0, E_max], self.run_r, self.run_l]))
        levels = levels[(levels >= 0.0) & (levels <= E_max)]
        G = np.maximum.accumulate(self.turning_point(levels, +1) - self.turning_point(levels, -1))
        if levels.size < 2:
            return np.full(np.shape(width), float(levels[0]) if levels.size else 0.0)
        j = np.clip(np.searchsorted(G, width, side="right") - 1, 0, levels.size - 2)
        Ea, Eb = levels[j], levels[j + 1]
        k_r, k_l = self._segments(0.5 * (Ea + Eb))
        y, F, d, s = self.y, self.F, self.d, self.s
        # right: F = F_r + d_r t + s_r t^2/2 at y_kr + t; left: F = F_l + d_l u + s_l u^2/2 at
        # y_kl+1 - u; t + u = D.  F_right(t) - F_left(D - t), increasing in t, vanishes at the root
        Fr, dr, sr = F[k_r], d[k_r], s[k_r]
        Fl, dl, sl = F[k_l + 1], -d[k_l + 1], s[k_l]
        D = width - (y[k_r] - y[k_l + 1])
        a2 = 0.5 * (sr - sl)
        a1 = dr + dl + sl * D
        a0 = Fr - Fl - dl * D - 0.5 * sl * D * D
        t_lo = np.maximum(0.0, D - self.h[k_l])
        t_hi = np.maximum(np.minimum(self.h[k_r], D), t_lo)
        with np.errstate(invalid="ignore", divide="ignore"):
            q = -0.5 * (a1 + np.copysign(np.sqrt(np.maximum(a1 * a1 - 4.0 * a2 * a0, 0.0)), a1))
            roots = np.stack([np.where(a2 != 0, q / a2, np.nan), np.where(q != 0, a0 / q, -a0 / a1)])
        miss = np.where(np.isfinite(roots), np.abs(np.clip(roots, t_lo, t_hi) - roots), np.inf)
        t = np.clip(np.take_along_axis(roots, np.argmin(miss, axis=0)[None], axis=0)[0], t_lo, t_hi)
        t = np.where(np.isfinite(t), t, t_lo)
        E = np.clip(Fr + t * (dr + 0.5 * sr * t), Ea, Eb)
        E = np.where(width >= G[-1], E_max, E)
        return np.where(width <= G[0], levels[0], E)

    def turning_point(self, E, side: int):
        """First ``y`` from ``y_eq`` towards ``side`` (+1 right, -1 left) with ``F(y) = E``."""
        i0 = self.i0
        if side > 0:
            j = np.clip(np.searchsorted(self.run_r, E, side="left"), 1, self.run_r.size - 1) + i0
            k = j - 1  # segment [y_k, y_j], F increasing there
            c = E - self.F[k]
            di = self.d[k]
            disc = np.maximum(di * di + 2.0 * self.s[k] * c, 0.0)
            den = di + np.sqrt(disc)
            t = np.where(den > 0, 2.0 * c / np.where(den > 0, den, 1.0), 0.0)
            return self.y[k] + np.clip(t, 0.0, self.h[k])
        m = np.clip(np.searchsorted(self.run_l, E, side="left"), 1, self.run_l.size - 1)
        k = i0 - m  # segment [y_k, y_{k+1}], F decreasing in y there
        c = E - self.F[k + 1]
        dk = -self.d[k + 1]
        disc = np.maximum(dk * dk + 2.0 * self.s[k] * c, 0.0)
        den = dk + np.sqrt(disc)
        u = np.where(den > 0, 2.0 * c / np.where(den > 0, den, 1.0), 0.0)
        return self.y[k + 1] - np.clip(u, 0.0, self.h[k])


def _equilibrium(table: DeltaRTable):
    """Stable (or neutral) equilibrium nearest y = 0 as an interval ``(lo, hi)``, or None.

    Candidates are the rising zeros of ``Delta_r`` — a point where it passes from negative
    to positive (``lo == hi``) — and its *neutral bands*: maximal runs of table nodes where
    ``Delta_r`` is exactly 0 with ``Delta_r < 0`` before and ``> 0`` after (a table end counts
    as either: ``Delta_r == 0`` everywhere, a cylindrical wheelset, is one band).  The
    candidate closest to ``y = 0`` (distance 0 if it contains it) is returned.
    """
    y, d = table.y, table.delta_r
    n = y.size
    seg = np.flatnonzero((d[:-1] < 0) & (d[1:] > 0))  # sign change inside a segment
    roots = y[seg] - d[seg] * (y[seg + 1] - y[seg]) / (d[seg + 1] - d[seg])
    zero = (d == 0).astype(np.int8)
    edges = np.flatnonzero(np.diff(np.r_[0, zero, 0]))
    first, last = edges[0::2], edges[1::2] - 1  # node index ranges of the zero runs (inclusive)
    before = np.where(first > 0, d[np.maximum(first - 1, 0)], -1.0)
    after = np.where(last < n - 1, d[np.minimum(last + 1, n - 1)], 1.0)
    rising = (before < 0) & (after > 0)
    lo = np.concatenate([roots, y[first[rising]]])
    hi = np.concatenate([roots, y[last[rising]]])
    if lo.size == 0:
        return None
    dist = np.maximum.reduce([lo, -hi, np.zeros_like(lo)])
    k = int(np.argmin(dist))
    return float(lo[k]), float(hi[k])


def _gauss_quarter():
    """Composite Gauss-Legendre nodes and weights on [0, pi/2]."""
    x, w = np.polynomial.legendre.leggauss(EN15302_NODES_PER_PANEL)
    edges = np.linspace(0.0, 0.5 * math.pi, EN15302_PANELS + 1)
    a, b = edges[:-1, None], edges[1:, None]
    nodes = (0.5 * (b - a) * x[None, :] + 0.5 * (a + b)).ravel()
    weights = (0.5 * (b - a) * w[None, :]).ravel()
    return nodes, weights


#: Relative mismatch of the cycle width above which an amplitude has no cycle (gap between wells).
CYCLE_WIDTH_RTOL = 1e-6


def _band_note(band, unit) -> str:
    lo, hi = band
    return (f"Delta_r vanishes on [{lo:g}, {hi:g}] {unit} (a flat band): a neutral equilibrium; cycles "
            f"of amplitude up to {0.5 * (hi - lo):g} {unit} stay inside it and have conicity 0 (free "
            "lateral drift, infinite wavelength); beyond it the conicity rises")


def _en15302(table: DeltaRTable, A: np.ndarray):
    shape = A.shape
    A = A.ravel()
    n = A.size
    nan = np.full(n, np.nan)
    reasons = np.full(n, "", dtype=object)
    eq = _equilibrium(table)
    if eq is None:
        reasons[:] = ("Delta_r has no rising zero and no flat band at zero in the table: no stable "
                      "equilibrium, no oscillation (a mirrored wheel profile gives this: check the "
                      "profiles' frame, dfhunt.geometry.check_frame; CLI: --normalize-wheel)")
        return nan, nan.copy(), nan.copy(), nan.copy(), reasons, shape, ()
    band_lo, band_hi = eq
    half_band = 0.5 * (band_hi - band_lo)
    centre = 0.5 * (band_lo + band_hi)
    notes = (_band_note(eq, table.length_unit),) if band_hi > band_lo else ()
    P = _PotentialF(table, centre)
    E_max = P.energy_limit
    A_max = max(half_band, 0.5 * float(P.turning_point(np.array([E_max]), +1)[0]
                                       - P.turning_point(np.array([E_max]), -1)[0]))
    inside = A <= half_band  # the cycle stays in the flat band: no restoring force at all
    # energy level of G(E) = y_hi - y_lo = 2A (non-decreasing in E; G(0+) = band width)
    target = 2.0 * np.minimum(A, A_max)
    E = P.level_of_width(target, E_max)
    y_hi = P.turning_point(E, +1)
    y_lo = P.turning_point(E, -1)
    width_ok = np.abs((y_hi - y_lo) - target) <= CYCLE_WIDTH_RTOL * np.maximum(target, 1.0) + 1e-9
    th, w = _gauss_quarter()
    s, c = np.sin(th), np.cos(th)
    # the cycle integral int dy / sqrt(E - F): across the flat band (F = 0) exactly, and on each
    # side a quarter-cycle substitution y = y_edge + (y_end - y_edge) sin(theta) from the band's
    # edge (the equilibrium point itself when there is no band), which removes the turning point's
    # inverse-square-root singularity
    with np.errstate(divide="ignore", invalid="ignore"):
        integral = np.where(band_hi > band_lo, (band_hi - band_lo) / np.sqrt(E), 0.0)
    for y_end, y_edge in ((y_hi, band_hi), (y_lo, band_lo)):
        L = (y_end - y_edge)[:, None]
        yq = y_edge + L * s[None, :]
        gap = E[:, None] - P(yq)
        with np.errstate(divide="ignore", invalid="ignore"):
            f = np.abs(L) * c[None, :] / np.sqrt(np.where(gap > 0, gap, np.nan))
        integral = integral + np.sum(np.where(np.isfinite(f), f, 0.0) * w[None, :], axis=1)
    with np.errstate(divide="ignore", invalid="ignore"):
        tan_ge = (math.pi / integral) ** 2  # (2 pi)^2 / (2 I)^2
    out_r = A > A_max * (1.0 + 1e-12)
    reasons[~width_ok & ~out_r & ~inside] = ("no cycle of this amplitude: the turning point jumps "
                                             "across a neighbouring equilibrium of Delta_r")
    end_r = P.run_r[-1] <= P.run_l[-1]
    end = table.y[-1] if end_r else table.y[0]
    reasons[out_r] = (f"out of range: the cycle needs Delta_r beyond y = {end:g} {table.length_unit} "
                      f"(the table's end); largest supported amplitude {A_max:.6g} {table.length_unit}")
    reasons[A == 0] = "amplitude 0: no cycle"
    ok_inside = inside & (A > 0)
    tan_ge = np.where(ok_inside, 0.0, tan_ge)
    y_lo = np.where(ok_inside, centre - A, y_lo)
    y_hi = np.where(ok_inside, centre + A, y_hi)
    bad = reasons != ""
    tan_ge = np.where(bad, np.nan, tan_ge)
    y_lo = np.where(bad, np.nan, y_lo)
    y_hi = np.where(bad, np.nan, y_hi)
    return tan_ge, y_lo, y_hi, np.full(n, centre), reasons, shape, notes


def _harmonic(table: DeltaRTable, A: np.ndarray):
    shape = A.shape
    A = A.ravel()
    n = A.size
    K = HARMONIC_NODES
    th = (np.arange(K) + 0.5) * (2.0 * math.pi / K)
    s = np.sin(th)
    ya, yb = table.y_range
    reasons = np.full(n, "", dtype=object)
    fits = 2.0 * A <= (yb - ya)
    lo = np.where(fits, ya + A, 0.0)
    hi = np.where(fits, yb - A, 0.0)

    def mean_dr(B):
        return np.mean(np.interp(B[:, None] + A[:, None] * s[None, :], table.y, table.delta_r), axis=1)

    m0 = mean_dr(np.zeros(n))
    m_lo, m_hi = mean_dr(lo), mean_dr(hi)
    bracket = fits & (m_lo <= 0) & (m_hi >= 0)
    # symmetric (odd) tables: B = 0 exactly when the mean vanishes there
    exact0 = fits & (lo <= 0) & (hi >= 0) & (np.abs(m0) <= 1e-14 * (1.0 + np.max(np.abs(table.delta_r))))
    B = np.zeros(n)
    todo = np.flatnonzero(bracket & ~exact0)  # only asymmetric cycles need a bias search
    if todo.size:
        a, b, At = lo[todo], hi[todo], A[todo]
        for _ in range(BISECTION_STEPS):
            mid = 0.5 * (a + b)
            pos = np.mean(np.interp(mid[:, None] + At[:, None] * s[None, :], table.y,
                                    table.delta_r), axis=1) > 0
            b = np.where(pos, mid, b)
            a = np.where(pos, a, mid)
        B[todo] = 0.5 * (a + b)
    yq = B[:, None] + A[:, None] * s[None, :]
    f = 0.5 * np.interp(yq, table.y, table.delta_r)
    with np.errstate(divide="ignore", invalid="ignore"):
        N = 2.0 * np.mean(f * s[None, :], axis=1) / A
    span = f"[{ya:g}, {yb:g}] {table.length_unit}"
    reasons[~fits] = f"out of range: the cycle is wider than the table {span}"
    reasons[fits & ~bracket & ~exact0] = (
        f"out of range: no bias keeps the cycle inside the table {span} with zero mean Delta_r")
    # a neutral band (Delta_r == 0 on an interval): a cycle inside it has zero mean Delta_r for
    # every bias that keeps it there, and a zero first harmonic; report the band's centre
    eq = _equilibrium(table)
    notes = ()
    if eq is not None and eq[1] > eq[0]:
        notes = (_band_note(eq, table.length_unit),)
        inside = (A <= 0.5 * (eq[1] - eq[0])) & (A > 0)
        N = np.where(inside, 0.0, N)
        B = np.where(inside, 0.5 * (eq[0] + eq[1]), B)
        reasons[inside] = ""
    reasons[A == 0] = "amplitude 0: no cycle"
    bad = reasons != ""
    N = np.where(bad, np.nan, N)
    B = np.where(bad, np.nan, B)
    return N, B - A, B + A, B, reasons, shape, notes


#: Equivalent-conicity methods: name -> function(table, amplitudes) -> (tan_ge, y_min, y_max, bias,
#: reasons, shape, notes).
CONICITY_METHODS: dict[str, Callable] = {"en15302": _en15302, "harmonic": _harmonic}


def equivalent_conicity(delta_r, amplitudes, method: str = "en15302", *, r0: float = 460.0,
                        e: float = 750.0, **kwargs) -> EquivalentConicity:
    """Equivalent conicity ``tan gamma_e`` against amplitude (vectorized).

    Parameters
    ----------
    delta_r : DeltaRTable, (y, delta_r) pair, or object with ``delta_r_table()``
        The rolling-radius-difference function (mm unless the table says otherwise).
    amplitudes : array_like
        Lateral amplitudes (table's length unit), any shape, >= 0.
    method : {'en15302', 'harmonic'}, default 'en15302'
        See the module docstring and :data:`CONICITY_METHODS`.
    r0 : float, default 460
        Nominal rolling radius (length unit), for the reported wavelength only.
    e : float, default 750
        Half the distance between the contact points (length unit), for the
        reported wavelength only.

    Returns
    -------
    EquivalentConicity
        ``conicity`` has the shape of ``amplitudes``; out-of-range amplitudes are
        NaN with ``valid = False`` and a reason.

    Raises
    ------
    ValueError
        Unknown method, negative or non-finite amplitudes, a malformed table.

    References
    ----------
    EN 15302 (integration method); W. Klingel (1883); Garg, Section 4 and errata
    item 5 (describing function of ``Delta_r/2``).

    Examples
    --------
    >>> t = DeltaRTable.cone(0.15, 8.0)
    >>> r = equivalent_conicity(t, [1.0, 4.0, 9.0])
    >>> [round(float(v), 6) for v in r.conicity[:2]], bool(r.valid[2])
    ([0.15, 0.15], False)
    >>> cubic = DeltaRTable(np.linspace(-5, 5, 1001), 2 * (0.1 * np.linspace(-5, 5, 1001) ** 3))
    >>> round(float(equivalent_conicity(cubic, 2.0, "harmonic").conicity), 4)   # 3/4 * 0.1 * 2^2
    0.3
    """
    check_kwargs(kwargs, "equivalent_conicity")
    try:
        impl = CONICITY_METHODS[method]
    except (KeyError, TypeError):
        raise ValueError(
            f"`method` must be one of {sorted(CONICITY_METHODS)}; got {method!r}. 'en15302' is the "
            "standard's integration method, 'harmonic' the describing function of Delta_r/2."
        ) from None
    table = as_delta_r_table(delta_r)
    unit = table.length_unit
    r0 = check_positive(r0, "r0", unit)
    e = check_positive(e, "e", unit)
    A = as_amplitudes(amplitudes, "amplitudes", unit)
    with np.errstate(over="ignore", invalid="ignore"):  # overflowing rows are flagged just below
        tan_ge, y_min, y_max, bias, reasons, shape, notes = impl(table, A)
    # a valid row has finite numbers: a table of huge Delta_r can overflow the quadrature
    overflow = (reasons == "") & ~(np.isfinite(tan_ge) & np.isfinite(y_min) & np.isfinite(y_max)).ravel()
    if overflow.any():
        reasons = np.where(overflow, "the conicity overflowed: |Delta_r| up to "
                           f"{float(np.max(np.abs(table.delta_r))):.3g} {unit} is not a wheel-rail geometry",
                           reasons)
        tan_ge = np.where(overflow.reshape(tan_ge.shape), np.nan, tan_ge)
    with np.errstate(divide="ignore", invalid="ignore"):
        # no kinematic oscillation when tan_ge <= 0 (a neutral band, or a harmonic conicity of a
        # Delta_r that falls with y): the wavelength is infinite, never NaN
        lam = np.where(tan_ge <= 0, np.inf, 2.0 * math.pi * np.sqrt(r0 * e / np.where(tan_ge > 0, tan_ge, np.nan)))
    valid = (reasons == "")
    return EquivalentConicity(
        amplitude=A, conicity=tan_ge.reshape(shape), wavelength=lam.reshape(shape),
        y_min=y_min.reshape(shape), y_max=y_max.reshape(shape), bias=bias.reshape(shape),
        valid=valid.reshape(shape), reason=reasons.astype(str).reshape(shape), method=method,
        r0=r0, e=e, table=table, notes=tuple(notes),
        units={"amplitude": unit, "conicity": "1", "valid": "", "reason": "", "wavelength": unit,
               "y_min": unit, "y_max": unit, "bias": unit},
    )
