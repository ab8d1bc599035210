"""Limit cycles of SISO loops: intersections of ``G(j omega)`` with ``-1/N(A)``.

The loop is a linear plant ``G`` in negative feedback with a nonlinear block of
describing function ``N(A)`` (or ``N(A, omega)``).  A describing-function limit
cycle of amplitude ``A`` (at the block's input) and frequency ``omega`` solves the
harmonic-balance equation

.. math:: 1 + G(j\\omega)\\,N(A, \\omega) = 0 .

Method (:func:`find_limit_cycles`)
---------------------------------
1. With ``G = num/den``, the harmonic-balance function is replaced by the
   *entire* function ``F(A, omega) = den(j omega) + num(j omega) N(A, omega)``:
   it has the same zeros, but stays finite at poles of ``G`` on the imaginary
   axis, and equals ``den`` (never zero away from those poles) wherever ``N = 0``
   — so dead-zone, backlash-below-width or relay-below-threshold segments cannot
   create intersections.
2. ``F`` is evaluated on an amplitude x frequency grid (vectorized; amplitudes
   are restricted to the block's domain, where its describing function is
   defined).  Every grid cell around which the phase of ``F`` winds (a nonzero
   topological degree) contains a zero: no magnitude threshold is involved.
3. Each candidate is refined by Newton's method on ``r = 1 + G N`` in the two
   real unknowns ``(A, omega)`` until ``|r| <= tol`` (default 1e-12); candidates
   that do not converge are reported in ``unconverged``, never silently used.
4. Stability by the Loeb criterion: with ``F = U + jV`` (any analytic multiple
   of ``1 + G N``), the cycle is stable when
   ``dU/dA dV/domega - dU/domega dV/dA > 0``; the value is kept as ``loeb``.

The plant may depend on the amplitude (:class:`ParametricPlant`): the railway
wheelset, whose gravitational stiffness sits inside the plant, uses that.

References
----------
Gelb & Vander Velde, *Multiple-input describing functions and nonlinear system
design* (1968), ch. 2 (harmonic balance, Loeb's criterion).
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass, field
from typing import ClassVar, Mapping

import numpy as np

from .._validation import as_amplitudes, check_int, check_kwargs, check_positive
from ..results import RecordResult, ResultCollection
from .evaluator import DescribingFunctionEvaluator
from .loci import NyquistLoci, nyquist_loci
from .plant import ParametricPlant

__all__ = [
    "ParametricPlant", "LimitCycle", "LimitCycles", "find_limit_cycles",
    "LIMIT_CYCLE_AMPLITUDE_POINTS", "DEFAULT_OMEGA_POINTS", "RESIDUAL_TOL",
    "HARMONIC_BALANCE_MAX_ITERATIONS", "HARMONIC_BALANCE_FD_REL_STEP", "GRID_CHUNK_ELEMENTS",
]

#: Points of the default (log-spaced) amplitude grid of find_limit_cycles for a block that
#: declares breakpoints (wheelset.hunting has its own, finer, DEFAULT_AMPLITUDE_POINTS).
LIMIT_CYCLE_AMPLITUDE_POINTS = 600
#: Points of the default (log-spaced) frequency grid.
DEFAULT_OMEGA_POINTS = 1200
#: The default amplitude grid spans [min breakpoint / SPAN, max breakpoint * SPAN].
AMPLITUDE_SPAN = 1e3
#: Default amplitude range for a vectorized block that declares no breakpoints (block input unit).
FALLBACK_AMPLITUDE_RANGE = (1e-6, 1e6)
#: Points of that grid (200 per decade).
FALLBACK_AMPLITUDE_POINTS = 2401
#: The default frequency grid spans [min |pole, zero| / SPAN, max |pole, zero| * SPAN].
OMEGA_SPAN = 1e3
#: Extra frequency nodes around each lightly damped pole/zero: omega_p + t |Re p|, |t| <= this.
RESONANCE_HALF_WIDTH = 8.0
#: Number of extra nodes around each lightly damped pole/zero.
RESONANCE_POINTS = 33
#: Required |1 + G N| at a refined limit cycle.
RESIDUAL_TOL = 1e-12
#: Maximum Newton iterations per candidate (harmonic balance in (A, omega)).
HARMONIC_BALANCE_MAX_ITERATIONS = 60
#: Relative step of the central finite differences of the harmonic-balance Newton Jacobian in
#: (A, omega) (~ cbrt(eps)).
HARMONIC_BALANCE_FD_REL_STEP = 6e-6
#: Two refined cycles closer than this (relative, in A and omega) are the same cycle.
DEDUP_REL = 1e-7
#: Grid nodes (amplitudes x frequencies) evaluated at once when searching for winding cells: the
#: grid is processed in slices of about this many nodes (16 MB per complex array), so memory is
#: bounded whatever the grid sizes.
GRID_CHUNK_ELEMENTS = 1_000_000


# ----------------------------------------------------------------------------
# results
# ----------------------------------------------------------------------------
@dataclass(frozen=True, repr=False)
class LimitCycle(RecordResult):
    """One describing-function limit cycle of a SISO loop.

    Attributes
    ----------
    amplitude : float
        Amplitude ``A`` of the sinusoid at the block's input (unit of the block input).
    frequency : float
        Angular frequency ``omega`` (rad per time unit of ``G``).
    stable : bool
        Loeb criterion (module docstring).
    residual : float
        ``|1 + G(j omega) N(A, omega)|`` at the solution (1).
    loeb : float
        ``dU/dA dV/domega - dU/domega dV/dA`` of ``U + jV = 1 + G N`` (> 0: stable).
    gain : complex
        ``N(A, omega)``.
    plant_response : complex
        ``G(j omega)`` (at amplitude ``A`` for a parametric plant).
    """

    amplitude: float
    frequency: float
    stable: bool
    residual: float
    loeb: float
    gain: complex
    plant_response: complex

    _field_units: ClassVar[Mapping[str, str]] = {"amplitude": "block input",
                                                  "frequency": "rad/time", "residual": "1"}



@dataclass(frozen=True, repr=False)
class LimitCycles(ResultCollection):
    """Result of :func:`find_limit_cycles`: a sequence of :class:`LimitCycle` with array columns.

    ``len(result)``, ``result[i]`` and iteration give the cycles; ``result.amplitude``,
    ``result.frequency``, ``result.stable`` ... are the columns as arrays.

    Attributes
    ----------
    cycles : tuple of LimitCycle
        Every refined intersection, sorted by amplitude.
    unconverged : tuple of (float, float)
        ``(A, omega)`` of grid candidates whose Newton iteration did not reach
        ``tol`` (empty when all converged).
    amplitudes, omega : ndarray
        The search grids (block input unit; rad/time).
    plant : ParametricPlant
    block : object
        The block (or callable) searched.
    tol : float
    units : Mapping[str, str]
    loci : NyquistLoci
        ``G(j omega)`` on the searched frequencies (at each cycle's amplitude for a
        parametric plant) and ``-1/N`` on the searched amplitudes (at each cycle's
        frequency for a frequency-dependent block), with the cycles: what
        :meth:`plot` draws.
    """

    cycles: tuple
    unconverged: tuple
    amplitudes: np.ndarray = field(repr=False)
    omega: np.ndarray = field(repr=False)
    plant: ParametricPlant = field(repr=False)
    block: object = field(repr=False)
    tol: float = RESIDUAL_TOL
    units: Mapping[str, str] = field(default_factory=dict)
    loci: NyquistLoci = field(default=None, repr=False, compare=False)

    _columns = ("amplitude", "frequency", "stable", "residual", "loeb", "gain")
    _column_dtypes = {"stable": bool, "gain": complex}

    def to_dict(self) -> dict:
        """JSON-safe: ``{"cycles": [...], "unconverged": [...], "tol", "units"}``."""
        return {
            "cycles": [c.to_dict() for c in self.cycles],
            "unconverged": [list(u) for u in self.unconverged],
            "tol": self.tol,
            "units": dict(self.units),
        }

    def nyquist_loci(self) -> NyquistLoci:
        """:attr:`loci`, sampled now from the result's plant, block and grids if it was built
        without them."""
        if self.loci is not None:
            return self.loci
        return nyquist_loci(self.plant, self.block, self.amplitudes, self.omega,
                            cycle_amplitude=self.amplitude, cycle_frequency=self.frequency,
                            cycle_stable=self.stable, units=_loci_units(self.units))

    def plot(self, ax=None, **kwargs):
        """Nyquist curve, ``-1/N`` locus and intersections (:attr:`loci`); see
        :func:`dfhunt.plotting.nyquist.nyquist_plot`."""
        from ..plotting.nyquist import limit_cycle_plot

        return limit_cycle_plot(self, ax=ax, **kwargs)


def _loci_units(units) -> dict:
    return {"amplitude": units.get("amplitude", ""), "omega": units.get("frequency", "")}


# ----------------------------------------------------------------------------
# grids
# ----------------------------------------------------------------------------
def _default_amplitudes(df: DescribingFunctionEvaluator) -> np.ndarray:
    lo_d, hi_d = df.domain
    if not df.breakpoints:
        if not hasattr(df.block, "in_domain"):  # not a dfhunt block: no scale known at all
            raise ValueError(
                f"block {df.name!r} declares no `breakpoints`, so no default amplitude grid can be "
                "chosen; pass `amplitudes=` (e.g. np.geomspace(1e-3, 1e3, 600))."
            )
        # a dfhunt block without declared breakpoints (memory blocks): a wide documented range
        lo, hi = FALLBACK_AMPLITUDE_RANGE
        lo = max(lo, lo_d) if lo_d > 0 else lo
        hi = min(hi, hi_d)
        return np.concatenate([np.geomspace(lo, hi, FALLBACK_AMPLITUDE_POINTS), [lo_d] if lo_d > 0 else []])
    b = np.array(df.breakpoints)
    lo, hi = b.min() / AMPLITUDE_SPAN, b.max() * AMPLITUDE_SPAN
    lo = max(lo, lo_d) if lo_d > 0 else lo
    hi = min(hi, hi_d)
    grid = np.concatenate([np.geomspace(lo, hi, LIMIT_CYCLE_AMPLITUDE_POINTS), b,
                           [lo_d] if lo_d > 0 else []])
    return grid


def _default_omega(plant: ParametricPlant, amplitudes) -> np.ndarray:
    A = np.asarray(amplitudes)
    ref = np.unique(A[[0, A.size // 2, -1]])
    pz = plant.poles_and_zeros(ref)
    mags = np.abs(pz)
    mags = mags[mags > 0]
    if mags.size == 0:
        mags = np.array([1.0])
    grid = [np.geomspace(mags.min() / OMEGA_SPAN, mags.max() * OMEGA_SPAN, DEFAULT_OMEGA_POINTS)]
    # resolve lightly damped poles/zeros: nodes omega_p + t |Re p| around each
    for p in pz:
        if p.imag > 0 and abs(p.real) < abs(p.imag):
            t = np.linspace(-RESONANCE_HALF_WIDTH, RESONANCE_HALF_WIDTH, RESONANCE_POINTS)
            grid.append(p.imag + t * abs(p.real))
    w = np.concatenate(grid)
    return w[w > 0]


# ----------------------------------------------------------------------------
# the solver
# ----------------------------------------------------------------------------
def _grid_parts(polys, rows, n_rows, w):
    """``num, den`` on the grid rows ``rows`` (a slice) as matrix products with the powers of ``j omega``.

    ``polys`` are the plant's coefficient arrays on the whole amplitude grid (``(k,)``
    or ``(nA, k)``), computed once; ``n_rows`` is the number of rows in the slice.
    """
    s = 1j * w
    out = []
    for c in polys:
        c = c.reshape(-1, c.shape[-1])
        c = c if c.shape[0] == 1 else c[rows]
        powers = s[:, None] ** np.arange(c.shape[-1] - 1, -1, -1)  # (nw, k)
        out.append(np.broadcast_to(c @ powers.T, (n_rows, w.size)))   # (1 or rows, nw)
    return out


def _candidates(plant, df, A, w):
    """Grid cells around which ``F = den + num N`` winds, and grid nodes where ``F = 0``.

    The grid is processed in slices of about :data:`GRID_CHUNK_ELEMENTS` nodes (rows of
    amplitudes overlapping by one), so memory stays bounded whatever the grid; ``N`` of
    a frequency-independent block and the plant's coefficients are computed once for
    all amplitudes (a numeric block resolves its map once).

    Returns
    -------
    i, j : ndarray of int
        Lower-left node indices (amplitude, frequency) of the winding cells.
    zi, zj : ndarray of int
        Nodes where ``F`` vanishes exactly.
    """
    polys = [np.asarray(c, dtype=float) for c in plant.polynomials(A)]
    N_all = None if df.frequency_dependent else np.asarray(df.evaluate(A), dtype=complex).reshape(A.size)
    rows = max(2, GRID_CHUNK_ELEMENTS // max(w.size, 1))
    found_i, found_j, zero_i, zero_j = [], [], [], []
    start = 0
    while start < A.size - 1:
        stop = min(start + rows, A.size)
        sl = slice(start, stop)
        num, den = _grid_parts(polys, sl, stop - start, w)
        N = N_all[sl, None] if N_all is not None else df.evaluate(A[sl, None], w[None, :])
        F = den + num * N
        wind = _winding_cells(F)
        # cells touching a node where N is undefined (NaN from a scalar third-party block) are
        # outside the block's domain: no intersection can be claimed there
        bad = ~np.isfinite(F)
        wind[bad[:-1, :-1] | bad[1:, :-1] | bad[:-1, 1:] | bad[1:, 1:]] = 0
        i, j = np.nonzero(wind != 0)
        found_i.append(i + start)
        found_j.append(j)
        zi, zj = np.nonzero(F == 0)  # exact zeros on nodes; the overlapping last row is the next slice's
        keep = (zi < stop - start - 1) | (stop == A.size)
        zero_i.append(zi[keep] + start)
        zero_j.append(zj[keep])
        start = stop - 1
    cat = lambda parts: np.concatenate(parts) if parts else np.zeros(0, dtype=int)  # noqa: E731
    return cat(found_i), cat(found_j), cat(zero_i), cat(zero_j)


def _winding_cells(F):
    """Winding number of ``F`` around each grid cell (shape ``(nA-1, nw-1)``)."""
    with np.errstate(invalid="ignore", divide="ignore"):
        dA = np.angle(F[1:, :] / F[:-1, :])   # along A at fixed omega
        dw = np.angle(F[:, 1:] / F[:, :-1])   # along omega at fixed A
    # counter-clockwise in the (A, omega) plane: bottom (A up), right (omega up), top (A down), left (omega down)
    total = dA[:, :-1] + dw[1:, :] - dA[:, 1:] - dw[:-1, :]
    return np.rint(total / (2 * np.pi))


class _Residual:
    """``r(A, omega) = 1 + G N`` and its parts, vectorized."""

    def __init__(self, plant, df):
        self.plant, self.df = plant, df

    def __call__(self, A, w):
        G = self.plant.frequency_response(A, w)
        N = self.df.evaluate(A, w)
        return 1.0 + G * N, G, N


def _newton(res: _Residual, df, A, w, tol, maxiter, box):
    """Vectorized damped Newton on (A, omega) inside ``box = (A_lo, A_hi, w_lo, w_hi)``.

    Returns A, w, |r|, loeb, converged.  A step that would leave the box (the searched
    region) is halved like one that does not decrease ``|r|``: a cycle is never
    reported outside the grids the caller asked for.
    """
    a_lo, a_hi, w_lo, w_hi = box
    A = np.array(A, dtype=float)
    w = np.array(w, dtype=float)
    r = res(A, w)[0]
    active = np.ones(A.shape, dtype=bool)
    loeb = np.full(A.shape, np.nan)
    for _ in range(maxiter):
        hA = HARMONIC_BALANCE_FD_REL_STEP * A
        hw = HARMONIC_BALANCE_FD_REL_STEP * w
        Ap = np.where(df.in_domain(A + hA), A + hA, A)  # one-sided at the domain's ends
        Am = np.where(df.in_domain(A - hA), A - hA, A)
        with np.errstate(invalid="ignore", divide="ignore"):
            rA = (res(Ap, w)[0] - res(Am, w)[0]) / (Ap - Am)
            rw = (res(A, w + hw)[0] - res(A, w - hw)[0]) / (2 * hw)
        # 2x2 real Jacobian [[U_A, U_w], [V_A, V_w]]
        det = rA.real * rw.imag - rw.real * rA.imag
        loeb = np.where(active | np.isnan(loeb), det, loeb)
        # converged candidates keep iterating while |r| still decreases (polish to rounding)
        active = active & np.isfinite(det) & (det != 0)
        if not np.any(active):
            break
        with np.errstate(invalid="ignore", divide="ignore"):
            dA = -(rw.imag * r.real - rw.real * r.imag) / det
            dw = -(-rA.imag * r.real + rA.real * r.imag) / det
        # damping: halve the step until |r| decreases, staying in the domain and omega > 0
        step = np.ones(A.shape)
        accepted = np.zeros(A.shape, dtype=bool)
        newA, neww, newr = A.copy(), w.copy(), r.copy()
        for _k in range(30):
            tryA = A + step * dA
            tryw = w + step * dw
            okdom = np.isfinite(tryA) & np.isfinite(tryw) & (tryw > 0)
            okdom &= (tryA >= a_lo) & (tryA <= a_hi) & (tryw >= w_lo) & (tryw <= w_hi)
            okdom &= df.in_domain(np.where(okdom, tryA, A)) & (tryA > 0)
            with np.errstate(invalid="ignore", divide="ignore"):
                tr = np.where(okdom, res(np.where(okdom, tryA, A), np.where(okdom, tryw, w))[0], np.inf)
            good = active & ~accepted & okdom & (np.abs(tr) < np.abs(r))
            newA = np.where(good, tryA, newA)
            neww = np.where(good, tryw, neww)
            newr = np.where(good, tr, newr)
            accepted |= good
            if np.all(accepted | ~active):
                break
            step = np.where(accepted, step, 0.5 * step)
        stalled = active & ~accepted
        active = active & ~stalled
        A, w, r = newA, neww, newr
    return A, w, np.abs(r), loeb, np.abs(r) <= tol


def find_limit_cycles(G, block, amplitudes=None, omega=None, *, tol: float = RESIDUAL_TOL,
                      maxiter: int = HARMONIC_BALANCE_MAX_ITERATIONS, **kwargs) -> LimitCycles:
    """All describing-function limit cycles of the loop ``G`` / ``block`` (negative feedback).

    Solves ``1 + G(j omega) N(A, omega) = 0`` for every ``(A, omega)`` in the
    searched region (module docstring: entire-function reformulation, winding
    numbers on a grid, Newton refinement, Loeb stability).

    Parameters
    ----------
    G : control.TransferFunction, control.StateSpace or ParametricPlant
        Continuous-time SISO plant (poles on the imaginary axis allowed).
    block : dfhunt block, python-control DescribingFunctionNonlinearity, or callable
        Anything with ``describing_function(A[, omega])`` (a dfhunt block is
        vectorized and declares ``breakpoints``/``domain``; python-control's
        scalar blocks are adapted element-wise) or a callable ``N(A)`` /
        ``N(A, omega)`` vectorized over arrays.
    amplitudes : array_like, optional
        Amplitude grid (block input unit, > 0).  Default for a dfhunt block:
        :data:`LIMIT_CYCLE_AMPLITUDE_POINTS` log-spaced points over
        ``[min breakpoint / AMPLITUDE_SPAN, max breakpoint * AMPLITUDE_SPAN]`` inside
        its ``domain``, or :data:`FALLBACK_AMPLITUDE_RANGE` when it declares no
        breakpoints.  Amplitudes outside the domain are dropped (the describing
        function is undefined there), as are grid nodes where ``N`` is not finite.
    omega : array_like, optional
        Frequency grid (rad/time, > 0).  Default: log-spaced over the plant's
        pole/zero magnitudes with extra nodes at lightly damped resonances.
    tol : float, default 1e-12
        Required ``|1 + G N|`` at a cycle.
    maxiter : int, default 60
        Newton iterations per candidate.

    Returns
    -------
    LimitCycles
        ``.cycles`` (each with amplitude, frequency, stable, residual).

    Raises
    ------
    ValueError
        Non-SISO or discrete-time plant, bad grids, or ``amplitudes`` not given for a
        block that is not a dfhunt block and declares no ``breakpoints``.
    TypeError
        Unknown keyword arguments or a block of the wrong kind.

    Examples
    --------
    >>> import control, numpy as np
    >>> sat = control.saturation_nonlinearity(1.0)
    >>> res = find_limit_cycles(control.tf(8, [1, 2, 2, 1]), sat, np.geomspace(1.01, 100, 200))
    >>> [(round(c.amplitude, 6), round(c.frequency, 6), c.stable) for c in res.cycles]
    [(3.343999, 1.414214, True)]
    """
    check_kwargs(kwargs, "find_limit_cycles")
    tol = check_positive(tol, "tol")
    maxiter = check_int(maxiter, "maxiter", minimum=1)
    plant = G if isinstance(G, ParametricPlant) else ParametricPlant.from_lti(G)
    df = DescribingFunctionEvaluator(block)
    if amplitudes is None:
        A = _default_amplitudes(df)
    else:
        A = as_amplitudes(amplitudes, "amplitudes").ravel()
    A = np.unique(A[df.in_domain(A)])
    if A.size < 2:
        raise ValueError(
            "`amplitudes` must hold at least two distinct values inside the block's domain "
            f"{df.domain}; got {A.size}. Widen the grid."
        )
    if omega is None:
        w = _default_omega(plant, A)
    else:
        w = np.asarray(omega, dtype=float).ravel()
        if w.size < 2 or not np.all(np.isfinite(w)) or np.any(w <= 0):
            raise ValueError(
                "`omega` must hold at least two finite frequencies > 0 (rad/time); "
                "limit cycles have omega > 0."
            )
    w = np.unique(w)

    # 1-2: the entire function F = den + num N on the grid, winding numbers per cell (in slices)
    i, j, zi, zj = _candidates(plant, df, A, w)
    cA = np.concatenate([0.5 * (A[i] + A[i + 1]), A[zi]])
    cw = np.concatenate([np.sqrt(w[j] * w[j + 1]), w[zj]])

    res = _Residual(plant, df)
    box = (A[0], A[-1], w[0], w[-1])  # Newton stays inside the searched region
    cycles, unconverged = [], []
    if cA.size:
        rA, rw, rabs, loeb, conv = _newton(res, df, cA, cw, tol, maxiter, box)
        # a start at the cell centre can sit on a flat piece of N (e.g. below a saturation's
        # knee, where dN/dA = 0): retry those from the cell's four corners
        nc = i.size
        bad = np.nonzero(~conv[:nc])[0]
        if bad.size:
            ii, jj = i[bad], j[bad]
            sA = np.concatenate([A[ii], A[ii + 1], A[ii], A[ii + 1]])
            sw = np.concatenate([w[jj], w[jj], w[jj + 1], w[jj + 1]])
            owner = np.tile(bad, 4)
            keep = df.in_domain(sA) & (sA > 0)
            if np.any(keep):
                qA, qw, _, qloeb, qconv = _newton(res, df, sA[keep], sw[keep], tol, maxiter, box)
                for o, a, b, lb, ok in zip(owner[keep], qA, qw, qloeb, qconv):
                    if ok and not conv[o]:
                        rA[o], rw[o], loeb[o], conv[o] = a, b, lb, True
        order = np.lexsort((rw, rA))
        kept = []
        for k in order:
            if not conv[k]:
                unconverged.append((float(cA[k]), float(cw[k])))
                continue
            if any(abs(rA[k] - a) <= DEDUP_REL * a and abs(rw[k] - b) <= DEDUP_REL * b for a, b, _ in kept):
                continue
            kept.append((rA[k], rw[k], k))
        if kept:
            ka = np.array([k for *_, k in kept])
            r, Gv, Nv = res(rA[ka], rw[ka])
            for n, k in enumerate(ka):
                cycles.append(LimitCycle(
                    amplitude=float(rA[k]), frequency=float(rw[k]), stable=bool(loeb[k] > 0),
                    residual=float(abs(r[n])), loeb=float(loeb[k]), gain=complex(Nv[n]),
                    plant_response=complex(Gv[n]),
                ))
    if unconverged:
        warnings.warn(
            f"find_limit_cycles: {len(unconverged)} of {cA.size} candidate cells did not converge to "
            f"|1 + G N| <= {tol:g} inside the searched region (amplitudes {A[0]:g} .. {A[-1]:g}, omega "
            f"{w[0]:g} .. {w[-1]:g}); they are listed in .unconverged and cycles may be missing there "
            "(refine or widen the grids, or raise maxiter)", RuntimeWarning, stacklevel=2)
    units = {"amplitude": "block input", "frequency": "rad/time", "stable": "", "residual": "1",
             "loeb": "1/(amplitude rad/time)", "gain": "block output/input"}
    loci = nyquist_loci(plant, block, A, w, cycle_amplitude=[c.amplitude for c in cycles],
                        cycle_frequency=[c.frequency for c in cycles],
                        cycle_stable=[c.stable for c in cycles], units=_loci_units(units))
    return LimitCycles(cycles=tuple(cycles), unconverged=tuple(unconverged), amplitudes=A, omega=w,
                       plant=plant, block=block, tol=tol, units=units, loci=loci)
