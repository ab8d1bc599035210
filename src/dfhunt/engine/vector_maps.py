"""Static vector maps ``phi: R^k -> R^k`` and their first harmonics on elliptic inputs.

The nonlinearities of the vector harmonic balance (:mod:`dfhunt.engine.vector_balance`).

First harmonic of the vector map
--------------------------------
With the map's input ``v(theta) = Re(V e^{j theta})``, ``V = C X`` in ``C^k``, its
first harmonic is ``Phi(V) = (1/pi) int_0^{2 pi} phi(v(theta)) e^{-j theta} d theta``
(a linear map gives ``K V``; a SISO static block ``N(|V|) V``).  It is evaluated by
quadrature over the cycle, vectorized over all cycles at once, with its real
Jacobian ``dPhi/d(Re V, Im V)`` from the same quadrature of the map's Jacobian
(exact derivatives for Newton's method):

* :class:`RadialMap` ``phi(v) = rho(|v|) v/|v|`` (an isotropic saturation, e.g. a
  creep law): the radial law is resolved once in ``r`` by the engine's kink-aware
  :func:`~dfhunt.engine.resolve.resolve_map` (declared breakpoints seed it); each
  kink ``r_k`` becomes the angles where ``|v(theta)| = r_k`` on each ellipse (closed
  form: ``|v|^2 = c_0 + R cos(2 theta - psi_0)``), the extrema of ``|v|`` are segment
  edges too (each quarter period cut into :data:`RADIAL_SUBSEGMENTS`), and a
  Gauss-Legendre rule integrates every smooth segment; towards a near-degenerate
  ellipse (``|v|`` almost 0 at its minimum, a near-kink of ``|v|``) the segments are
  graded geometrically.  Only non-empty (cycle, segment) pairs are evaluated, all at
  once; half-wave symmetry halves the work.
* :class:`DiagonalMap` — ``k`` SISO blocks, ``phi_i(v) = f_i(v_i)``:
  ``Phi_i = N_i(|V_i|) V_i`` with each block's own describing function, so the balance
  reduces *exactly* to the multi-block harmonic balance.
* :class:`FunctionMap` — any smooth vectorized map: composite Gauss-Legendre over the
  whole cycle (declare the structure with the classes above when the map has kinks).
"""

from __future__ import annotations

import math

import numpy as np

from .block import Block, FunctionBlock
from .resolve import resolve_map
from .rules import gauss_legendre_01

__all__ = ["VectorMap", "RadialMap", "DiagonalMap", "FunctionMap", "GRADING_RATIO", "MAX_GRADING_LEVELS",
           "RADIAL_NODES", "RADIAL_SUBSEGMENTS", "RESOLVE_SPAN_FACTOR", "FUNCTION_MAP_SEGMENTS", "FUNCTION_MAP_NODES",
           "DIAGONAL_FD_REL_STEP"]

#: Ratio of consecutive graded segments towards the minimum of ``|v|`` on a thin ellipse.
GRADING_RATIO = 0.25
#: Largest number of graded segments per side (``GRADING_RATIO ** 24 ~ 4e-15``).
MAX_GRADING_LEVELS = 24
#: Gauss-Legendre nodes per theta-segment of a radial map, and segments per quarter period
#: (between the extrema of ``|v|``) besides the kinks: 1e-14 against brute-force quadrature
#: for Polach's law, 1e-15 against adaptive quadrature for Shen-Hedrick-Elkins.
RADIAL_NODES = 20
RADIAL_SUBSEGMENTS = 2
#: A radial law is resolved up to this multiple of the largest radius asked for (then reused).
RESOLVE_SPAN_FACTOR = 2.0
#: Segments and Gauss nodes per segment over the cycle for a generic (smooth) map.
FUNCTION_MAP_SEGMENTS = 16
FUNCTION_MAP_NODES = 20
#: Relative step of the central difference of a SISO describing function in its amplitude.
DIAGONAL_FD_REL_STEP = 6e-6


# ---------------------------------------------------------------------------------------------
# vector maps
# ---------------------------------------------------------------------------------------------
class VectorMap:
    """A static map ``phi: R^k -> R^k`` with its first harmonic on elliptic inputs.

    Subclasses implement ``_map(v)`` (``v`` of shape ``(..., k)``), ``_linearization()``
    (the ``k x k`` Jacobian at 0) and ``_first_harmonic(V, jacobian)`` for a 2-D complex
    ``V`` of shape ``(N, k)``, returning ``Phi`` ``(N, k)`` and, with ``jacobian``, the
    complex ``(N, k, 2k)`` array ``dPhi/d(Re V_1..Re V_k, Im V_1..Im V_k)``.
    """

    name: str = "vector map"
    dimension: int = 1

    def __call__(self, v):
        """``phi(v)`` for ``v`` of shape ``(..., k)``."""
        a = self._check(np.asarray(v, dtype=float), "v")
        return np.asarray(self._map(a), dtype=float)

    def linearization(self) -> np.ndarray:
        """Jacobian of ``phi`` at the origin, ``(k, k)``."""
        return np.asarray(self._linearization(), dtype=float).reshape(self.dimension, self.dimension)

    def first_harmonic(self, V, *, jacobian: bool = False):
        """First harmonic ``Phi(V)`` of ``phi(Re(V e^{j theta}))`` (complex, shape of ``V``).

        Parameters
        ----------
        V : array_like of complex, shape ``(..., k)``
            Phasors of the map's input.
        jacobian : bool
            Also return ``dPhi/d(Re V, Im V)``, shape ``(..., k, 2k)``.
        """
        V = self._check(np.asarray(V, dtype=complex), "V")
        shape = V.shape
        flat = V.reshape(-1, self.dimension)
        out = self._first_harmonic(flat, jacobian)
        if jacobian:
            phi, jac = out
            return phi.reshape(shape), jac.reshape(shape + (2 * self.dimension,))
        return out.reshape(shape)

    def _check(self, a, what):
        if a.ndim == 0 or a.shape[-1] != self.dimension:
            raise ValueError(
                f"vector map {self.name!r} has dimension {self.dimension}: `{what}` must have shape "
                f"(..., {self.dimension}); got {a.shape}.")
        if a.size and not np.all(np.isfinite(a)):
            raise ValueError(f"`{what}` of vector map {self.name!r} must be finite.")
        return a

    def _linearization(self):
        k = self.dimension
        h = 1e-6
        E = np.eye(k)
        return np.stack([(self._map(h * E[j]) - self._map(-h * E[j])) / (2 * h) for j in range(k)], axis=-1)

    def to_dict(self) -> dict:
        """JSON-safe description: ``map`` (name), ``class``, ``dimension``."""
        return {"map": self.name, "class": type(self).__name__, "dimension": self.dimension}


def _jacobian_columns(J, c, s):
    """``dPhi/dRe V_j`` and ``dPhi/dIm V_j`` integrands: ``J[..., :, j] * (c or -s) * e^{-j t}``."""
    e = c - 1j * s
    re = J * (c * e)[..., None, None]
    im = J * (-s * e)[..., None, None]
    return np.concatenate([re, im], axis=-1)


class RadialMap(VectorMap):
    """``phi(v) = rho(|v|) v / |v|``: an isotropic static vector map (e.g. creep saturation).

    Parameters
    ----------
    radial : callable or Block
        ``rho(r)`` for ``r >= 0`` (vectorized), ``rho(0) = 0``; a static
        :class:`~dfhunt.engine.block.Block` is used through its map.
    dimension : int, default 2
    ratio : callable, optional
        ``rho(r)/r`` (finite at 0); default ``rho(r)/r`` with the slope at 0 for ``r = 0``.
    slope : callable, optional
        ``rho'(r)``; default 5-point differences.
    breakpoints : sequence of float, optional
        ``r`` values where ``rho`` is non-smooth (default: a Block's own).
    name : str, optional

    Examples
    --------
    On a circle ``|v|`` is constant, so the first harmonic is ``rho(r)/r * V`` exactly:

    >>> m = RadialMap(lambda r: np.tanh(r))
    >>> V = np.array([2.0, -2.0j])
    >>> bool(np.allclose(m.first_harmonic(V), np.tanh(2.0) / 2.0 * V, rtol=1e-14))
    True
    """

    def __init__(self, radial, dimension: int = 2, *, ratio=None, slope=None, breakpoints=None,
                 name=None):
        if isinstance(radial, Block):
            if radial.memory or radial.frequency_dependent:
                raise ValueError(f"block {radial.name!r} is not static; a radial map needs rho(r).")
            if breakpoints is None:
                breakpoints = tuple(radial.breakpoints)
            name = name or radial.name
            s0 = radial.slope_at_origin
            fn = radial.__call__
        elif callable(radial):
            fn = radial
            s0 = None
        else:
            raise ValueError(f"`radial` must be a callable rho(r) or a static Block; got {type(radial).__name__}.")
        if int(dimension) != dimension or dimension < 1:
            raise ValueError(f"`dimension` must be a positive integer; got {dimension!r}.")
        self.dimension = int(dimension)
        self.name = name or getattr(radial, "__name__", "radial map")
        self._rho = fn
        self._ratio_fn = ratio
        self._slope_fn = slope
        self._bp = () if breakpoints is None else tuple(float(b) for b in np.ravel(breakpoints))
        if s0 is None:
            s0 = float(self._slope(np.zeros(1))[0])
        self._s0 = float(s0)

    def _radial(self, r):
        return np.asarray(self._rho(r), dtype=float)

    def _levels(self, top):
        """The non-smooth radii in ``[0, top]`` or beyond: declared breakpoints and the kinks found.

        The radial law is resolved once (:func:`~dfhunt.engine.resolve.resolve_map`) on
        ``[0, RESOLVE_SPAN_FACTOR * top]`` and again only when a larger ``top`` is asked for: the
        balance evaluates the first harmonic at every Newton iteration, on nearly the same radii.
        """
        known = getattr(self, "_resolved", None)
        if known is None or top > known[0]:
            span = RESOLVE_SPAN_FACTOR * top
            res = resolve_map(lambda x: np.sign(x) * self._radial(np.abs(x)), 0.0, span, seeds=self._bp)
            known = (span, np.unique(np.concatenate([res.singular, np.asarray(self._bp, dtype=float)])))
            self._resolved = known
        return known[1]

    def _ratio(self, r):
        if self._ratio_fn is not None:
            return np.asarray(self._ratio_fn(r), dtype=float)
        small = r <= 0
        rr = np.where(small, 1.0, r)
        return np.where(small, self._s0, self._radial(rr) / rr)

    def _slope(self, r):
        if self._slope_fn is not None:
            return np.asarray(self._slope_fn(r), dtype=float)
        h = 1e-4 * np.maximum(1.0, r)
        f = lambda x: np.sign(x) * self._radial(np.abs(x))  # noqa: E731  (odd extension)
        return (8.0 * (f(r + h) - f(r - h)) - (f(r + 2 * h) - f(r - 2 * h))) / (12.0 * h)

    def _map(self, v):
        r = np.sqrt(np.sum(v * v, axis=-1))
        return v * self._ratio(r)[..., None]

    def _linearization(self):
        return self._s0 * np.eye(self.dimension)

    def _first_harmonic(self, V, jacobian):
        k = self.dimension
        N = V.shape[0]
        phi = np.zeros((N, k), dtype=complex)
        jac = np.zeros((N, k, 2 * k), dtype=complex)
        a, b = V.real, V.imag
        aa, bb, ab = np.sum(a * a, -1), np.sum(b * b, -1), np.sum(a * b, -1)
        c0 = 0.5 * (aa + bb)
        c1, c2 = 0.5 * (aa - bb), -ab
        R = np.hypot(c1, c2)
        rmax = np.sqrt(c0 + R)
        live = rmax > 0
        I = np.eye(k)
        if (~live).any():  # a zero input: the linearization (its first harmonic is J_0 V = 0)
            jac[~live] = np.concatenate([self._s0 * I, 1j * self._s0 * I], axis=-1)
        if not live.any():
            return (phi, jac) if jacobian else phi
        a, b, c0, R, rmax = a[live], b[live], c0[live], R[live], rmax[live]
        c1, c2 = c1[live], c2[live]
        rmin = np.sqrt(np.maximum(c0 - R, 0.0))
        theta_max = 0.5 * np.arctan2(c2, c1)
        levels = self._levels(float(rmax.max()))
        levels = levels[(levels > 0) & (levels < rmax.max())]
        # angles (from theta_max, in [0, pi)) where |v| crosses each level: |v|^2 = c0 + R cos(2 t)
        with np.errstate(invalid="ignore", divide="ignore"):
            cosv = (levels[None, :] ** 2 - c0[:, None]) / R[:, None]
        inside = (levels[None, :] > rmin[:, None]) & (levels[None, :] < rmax[:, None]) & (R[:, None] > 0)
        d = np.where(inside, 0.5 * np.arccos(np.clip(cosv, -1.0, 1.0)), 0.0)
        half = 0.5 * np.pi
        # graded edges towards the minimum of |v| (theta_max + pi/2) on a thin ellipse
        with np.errstate(invalid="ignore", divide="ignore"):
            delta = np.where(R > 0, rmin / np.sqrt(2.0 * np.maximum(R, 1e-300)), np.inf)
            need = np.where((delta > 0) & (delta < half),
                            np.ceil(np.log(delta / half) / math.log(GRADING_RATIO)), 0.0)
        K = int(min(MAX_GRADING_LEVELS, need.max(initial=0.0)))
        graded = half * GRADING_RATIO ** np.arange(1, K + 1)
        use = np.arange(1, K + 1)[None, :] <= need[:, None]  # each ellipse only as deep as it needs
        g = np.concatenate([np.where(use, half - graded, half), np.where(use, half + graded, half)], axis=1)
        rel = np.concatenate([np.zeros((a.shape[0], 1)), np.full((a.shape[0], 1), half),
                              np.full((a.shape[0], 1), np.pi), d, np.where(inside, np.pi - d, 0.0), g],
                             axis=1)
        rel = np.sort(rel, axis=1)
        h = np.diff(rel, axis=1)
        # each quarter period (|v| monotone between its extrema) cut into RADIAL_SUBSEGMENTS
        extra = np.arange(1, 2 * RADIAL_SUBSEGMENTS) * (half / RADIAL_SUBSEGMENTS)
        rel = np.sort(np.concatenate([rel, np.broadcast_to(extra, (rel.shape[0], extra.size))], axis=1),
                      axis=1)
        h = np.diff(rel, axis=1)
        u, w = gauss_legendre_01(RADIAL_NODES)
        # only the non-empty (cycle, segment) pairs are evaluated, all at once; np.nonzero lists
        # them row by row, so each live cycle's nodes are one contiguous run of the flat arrays
        row, seg = np.nonzero(h > 0)
        hh = h[row, seg]
        t = ((theta_max[row] + rel[row, seg])[:, None] + hh[:, None] * u).ravel()  # (pairs * n,)
        wt = ((2.0 / np.pi) * hh[:, None] * w).ravel()                             # weights of (2/pi) int_0^pi
        first = np.searchsorted(row, np.arange(a.shape[0])) * RADIAL_NODES       # each cycle's first node
        c, s = np.cos(t), np.sin(t)
        v = [a[row, i].repeat(RADIAL_NODES) * c - b[row, i].repeat(RADIAL_NODES) * s for i in range(k)]
        r2 = v[0] * v[0]
        for vi in v[1:]:
            r2 = r2 + vi * vi
        r = np.sqrt(r2)
        eps = self._ratio(r)
        live_rows = np.nonzero(live)[0]
        wc, ws = wt * c, wt * s

        def total(f):  # sum of a node quantity over each cycle's nodes
            return np.add.reduceat(f, first)

        for i in range(k):  # the (few) channels: Phi_i = int eps v_i (cos - j sin)
            ev = eps * v[i]
            phi[live_rows, i] = total(ev * wc) - 1j * total(ev * ws)
        if not jacobian:
            return phi
        # J = eps I + (S' - eps) n n^T; dPhi/dRe V_l = int J[:, l] cos e, dPhi/dIm V_l = -int J[:, l] sin e
        with np.errstate(invalid="ignore", divide="ignore"):
            G = np.where(r > 0, (self._slope(r) - eps) / r2, 0.0)
        wcc, wcs, wss = wc * c, wc * s, ws * s
        for i in range(k):
            Gv = G * v[i]
            for l in range(i, k):
                F = Gv * v[l] + eps if l == i else Gv * v[l]
                cc, cs, ss = total(F * wcc), total(F * wcs), total(F * wss)
                for x, y in ((i, l), (l, i)) if l != i else ((i, i),):
                    jac[live_rows, x, y] = cc - 1j * cs
                    jac[live_rows, x, k + y] = -cs + 1j * ss
        return phi, jac

    def to_dict(self):
        out = super().to_dict()
        out["breakpoints"] = list(self._bp)
        return out


class DiagonalMap(VectorMap):
    """``k`` SISO blocks, ``phi_i(v) = f_i(v_i)``: ``Phi_i = N_i(|V_i|) V_i`` (exact reduction).

    Parameters
    ----------
    blocks : sequence of Block or callable
        Frequency-independent blocks (a plain callable becomes a
        :class:`~dfhunt.engine.block.FunctionBlock`).
    """

    def __init__(self, blocks, *, name=None):
        blks = []
        for i, b in enumerate(blocks):
            if not isinstance(b, Block):
                if not callable(b):
                    raise ValueError(f"`blocks[{i}]` must be a Block or a callable; got {type(b).__name__}.")
                b = FunctionBlock(b)
            if b.frequency_dependent:
                raise ValueError(f"`blocks[{i}]` ({b.name!r}) depends on the frequency; not supported here.")
            blks.append(b)
        if not blks:
            raise ValueError("`blocks` must hold at least one block.")
        self.blocks = tuple(blks)
        self.dimension = len(blks)
        self.name = name or "diag(" + ", ".join(b.name for b in blks) + ")"

    def _map(self, v):
        return np.stack([b(v[..., i]) for i, b in enumerate(self.blocks)], axis=-1)

    def _linearization(self):
        return np.diag([b.slope_at_origin for b in self.blocks])

    def _first_harmonic(self, V, jacobian):
        k = self.dimension
        r = np.abs(V)
        Nv = np.stack([np.asarray(b.describing_function(r[:, i]), dtype=complex)
                       for i, b in enumerate(self.blocks)], axis=-1)
        phi = Nv * V
        if not jacobian:
            return phi
        h = DIAGONAL_FD_REL_STEP
        dN = np.zeros_like(Nv)
        pos = r > 0
        for i, b in enumerate(self.blocks):  # loop over the (few) channels
            m = pos[:, i]
            if m.any():
                ri = r[m, i]
                dN[m, i] = (np.asarray(b.describing_function(ri * (1 + h)))
                            - np.asarray(b.describing_function(ri * (1 - h)))) / (2 * h * ri)
        with np.errstate(invalid="ignore", divide="ignore"):
            ure = np.where(pos, V.real / np.where(pos, r, 1.0), 0.0)
            uim = np.where(pos, V.imag / np.where(pos, r, 1.0), 0.0)
        jac = np.zeros(V.shape + (2 * k,), dtype=complex)
        idx = np.arange(k)
        jac[:, idx, idx] = Nv + dN * ure * V
        jac[:, idx, k + idx] = 1j * Nv + dN * uim * V
        return phi, jac

    def to_dict(self):
        out = super().to_dict()
        out["blocks"] = [b.to_dict() for b in self.blocks]
        return out


class FunctionMap(VectorMap):
    """A smooth static vector map from a vectorized callable ``phi(v)``, ``v`` of shape ``(..., k)``.

    Its first harmonic is integrated by composite Gauss-Legendre over the whole
    cycle (:data:`FUNCTION_MAP_SEGMENTS` x :data:`FUNCTION_MAP_NODES` nodes): exact to
    rounding for smooth maps; for maps with kinks use :class:`RadialMap` or
    :class:`DiagonalMap`, which locate them.

    Parameters
    ----------
    func : callable
    dimension : int
    jacobian : callable, optional
        ``dphi/dv`` of shape ``(..., k, k)``; default central differences.
    """

    def __init__(self, func, dimension: int, *, jacobian=None, name=None):
        if not callable(func):
            raise ValueError(f"`func` must be callable; got {type(func).__name__}.")
        if int(dimension) != dimension or dimension < 1:
            raise ValueError(f"`dimension` must be a positive integer; got {dimension!r}.")
        self.func = func
        self.dimension = int(dimension)
        self._jac = jacobian
        self.name = name or getattr(func, "__name__", "function map")

    def _map(self, v):
        out = np.asarray(self.func(v), dtype=float)
        if out.shape != v.shape:
            raise ValueError(f"vector map {self.name!r} returned shape {out.shape} for input {v.shape}.")
        return out

    def _jacobian(self, v):
        if self._jac is not None:
            return np.asarray(self._jac(v), dtype=float)
        k = self.dimension
        h = 1e-6 * np.maximum(1.0, np.abs(v))
        cols = []
        for j in range(k):  # loop over the (few) input components
            e = np.zeros(k)
            e[j] = 1.0
            hj = h[..., j:j + 1]
            cols.append((self._map(v + hj * e) - self._map(v - hj * e)) / (2 * hj))
        return np.stack(cols, axis=-1)

    def _first_harmonic(self, V, jacobian):
        u, w = gauss_legendre_01(FUNCTION_MAP_NODES)
        m = FUNCTION_MAP_SEGMENTS
        hseg = 2.0 * np.pi / m
        t = (np.arange(m)[:, None] + u[None, :]).ravel() * hseg
        wt = np.tile(w, m) * hseg / np.pi
        c, s = np.cos(t), np.sin(t)
        v = V.real[:, None, :] * c[:, None] - V.imag[:, None, :] * s[:, None]
        e = (c - 1j * s) * wt
        phi = np.einsum("mtk,t->mk", self._map(v), e)
        if not jacobian:
            return phi
        J = self._jacobian(v)
        cols = _jacobian_columns(J, np.broadcast_to(c, v.shape[:-1]), np.broadcast_to(s, v.shape[:-1]))
        return phi, np.einsum("mtkl,t->mkl", cols, wt)


