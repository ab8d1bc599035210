"""The contact search of one wheel on its rail: where the vertical gap between the (rolled)
wheel and the rail is smallest, for every lateral displacement at once.

:func:`dfhunt.geometry.contact.contact_geometry` builds one :class:`ContactSide` per side.
The search visits only the wheel samples near zeros of the gap's slope (a coarse stage over
blocks of pieces, then exact polishing), so no dense displacement x rail-point matrix is built;
its result equals the exhaustive minimum bit for bit (``tests/geometry/test_contact.py``).
"""

from __future__ import annotations

import math

import numpy as np

from ._setup import ContactSetup, gauge_point
from ..profiles import ProfileData

__all__ = ["ContactSide", "profile_spline", "GAP_ROUNDING", "PIECE_BLOCK", "MIN_TURNED_RISE"]

#: Bound (mm) on the rounding error of one computed gap sample, per unit of ``1 + steepest rail
#: slope``.  Measured against extended precision the error stays below 2.3e-11 mm (S1002, EN 15302,
#: upright UIC60 rails with slopes up to 330; roll up to 0.012 rad), over 10^4 times less.  The
#: search looks at every wheel sample within one spacing of a point where the gap's slope along
#: the wheel can be below ``2 GAP_ROUNDING (1 + max rail slope) / resolution``: no other sample
#: can be a local minimum of the computed samples.
GAP_ROUNDING = 1e-9
#: Pieces per block in the coarse stage of the search.
PIECE_BLOCK = 16
#: Smallest rise of the rail coordinate per unit wheel coordinate, ``cos(roll) - |sin(roll)| *
#: steepest wheel slope``, the search accepts: the rolled wheel must stay a graph over the rail.
MIN_TURNED_RISE = 1e-3


def _expand(first, last):
    """Ragged ranges ``first[i] .. last[i]`` (inclusive) flattened: ``(owner i, value)`` pairs."""
    count = np.maximum(last - first + 1, 0)
    owner = np.repeat(np.arange(first.size), count)
    start = np.cumsum(count) - count
    return owner, first[owner] + (np.arange(owner.size) - start[owner])


def _first_per_row(row, *keys):
    """Index (into the arrays) of the first element of each row after sorting by ``keys``.

    ``row`` must be sorted; returns ``(rows present, positions)`` — the element with the
    smallest ``keys[0]``, ties broken by ``keys[1]``, ... (``np.argmin`` semantics when the
    last key is the sample index).
    """
    order = np.lexsort(tuple(reversed(keys)) + (row,))
    r = row[order]
    head = np.ones(r.size, dtype=bool)
    head[1:] = r[1:] != r[:-1]
    return r[head], order[head]


def _quadratic_range(A, B, C, xa, xb):
    """Range ``(lo, hi)`` of ``A x^2 + B x + C`` over ``xa <= x <= xb``: spanned by the values
    at the ends and at the vertex, if inside."""
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
        xv = np.where(A != 0, -B / (2.0 * np.where(A != 0, A, 1.0)), xa)
    xv = np.clip(np.nan_to_num(xv, nan=0.0), xa, xb)
    fa = (A * xa + B) * xa + C
    fb = (A * xb + B) * xb + C
    fv = (A * xv + B) * xv + C
    return np.minimum(np.minimum(fa, fb), fv), np.maximum(np.maximum(fa, fb), fv)


def _meets(lo, hi, eps):
    """Whether the intervals ``[lo, hi]`` and ``[-eps, eps]`` intersect."""
    return (lo <= eps) & (hi >= -eps)


def _turned(slope, angle):
    """Slope ``tan(atan(slope) + angle)`` of a line of ``slope`` turned by ``angle`` (rad)."""
    return np.tan(np.arctan(slope) + angle)


class _Pieces:
    """A cubic spline's pieces: knots, coefficients, slope range per piece and per block of
    :data:`PIECE_BLOCK` pieces, and (``heights=True``) height range per piece."""

    def __init__(self, spl, heights: bool = False):
        self.x, self.c = spl.x, spl.c
        c, dx = spl.c, np.diff(spl.x)
        self.lo, self.hi = _quadratic_range(3.0 * c[0], 2.0 * c[1], c[2], 0.0, dx)
        starts = np.arange(0, dx.size, PIECE_BLOCK)
        self.block_lo = np.minimum.reduceat(self.lo, starts)
        self.block_hi = np.maximum.reduceat(self.hi, starts)
        self.steepest = float(max(-self.lo.min(), self.hi.max()))
        if heights:  # the cubic's range: its ends and the zeros of its slope A x^2 + B x + C
            A, B, C = 3.0 * c[0], 2.0 * c[1], c[2]
            with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
                qq = -0.5 * (B + np.copysign(np.sqrt(B * B - 4.0 * A * C), B))  # stable roots
                xs = [np.zeros_like(dx), dx, qq / A, C / qq]
            z = np.stack([self.height(np.arange(dx.size), np.clip(np.nan_to_num(x, nan=0.0), 0.0, dx))
                          for x in xs])
            self.z_lo, self.z_hi = z.min(axis=0), z.max(axis=0)

    def height(self, p, x):
        """Height of piece ``p`` at ``x`` from its left knot."""
        c = self.c
        return ((c[0, p] * x + c[1, p]) * x + c[2, p]) * x + c[3, p]

    def slope_range(self, p, xa, xb):
        """Range of the slope of piece ``p`` over ``xa <= x <= xb`` (from its left knot)."""
        c = self.c
        return _quadratic_range(3.0 * c[0, p], 2.0 * c[1, p], c[2, p], xa, xb)


class ContactSide:
    """One wheel on one rail, in the rail's local frame.

    The contact search is defined on the wheel samples ``yw`` (spacing
    ``setup.resolution``): for each displacement the sample with the smallest
    vertical gap wins (the first on ties), the parabola through it and its
    neighbours refines it, and the lowest other local minimum of the sampled
    gap farther than ``jump_threshold`` along the wheel is the competing
    contact.  :meth:`solve` evaluates only the samples that can be either.
    """

    def __init__(self, wheel: ProfileData, rail: ProfileData, setup: ContactSetup, radius: float,
                 cache: dict | None = None):
        if wheel.kind != "wheel":
            raise ValueError(f"profile {wheel.name!r} is a {wheel.kind} profile; a wheel is needed.")
        if rail is None and not setup.knife_edge:
            raise ValueError("`rail` is None: a rail profile is needed unless knife_edge=True.")
        if rail is not None and rail.kind != "rail" and not setup.knife_edge:
            raise ValueError(f"profile {rail.name!r} is a {rail.kind} profile; a rail is needed.")
        cache = {} if cache is None else cache
        if setup.rail_inclination and not setup.knife_edge:
            key = ("rotated", id(rail), setup.rail_inclination)
            if key not in cache:
                cache[key] = (rail, rail.rotated(setup.rail_inclination))
            rail = cache[key][1]
        self.wheel, self.rail = wheel, rail
        self.zw, yw, self.dzw = profile_spline(wheel, cache, derivative=True)
        n = int(math.floor((yw[-1] - yw[0]) / setup.resolution)) + 1
        self.yw = yw[0] + setup.resolution * np.arange(n)
        self.zeta = self.zw(self.yw) - radius  # wheel surface below the axle (wheelset frame)
        self.radius = radius
        self.h = setup.resolution
        self.jump_threshold = setup.jump_threshold
        d = 0.5 * setup.measuring_circle_spacing  # wheel origin from the track centre
        if setup.knife_edge:
            self.knife = True
            self.dw = 0.0
            self.y_knife = setup.knife_edge_position
            self.zr = None
        else:
            self.knife = False
            self.zr, yr, _ = profile_spline(rail, cache)
            self.yr_lo, self.yr_hi = float(yr[0]), float(yr[-1])
            key = ("gauge point", id(rail), setup.gauge_depth)
            if key not in cache:
                cache[key] = (rail, gauge_point(rail, setup.gauge_depth))
            y_gp, _ = cache[key][1]
            c = 0.5 * setup.gauge - y_gp  # rail origin from the track centre
            self.dw = d - c  # wheel origin in rail coordinates, centred wheelset
            self.eta = d + self.yw  # wheel samples from the track centre (outward)
            self.wheel_pieces = _Pieces(self.zw, heights=True)
            self.rail_pieces = _Pieces(self.zr)
            # slope of the gap below which a sample may be a local minimum of the sampled gap
            # (see _candidates): rounding of one gap sample <= GAP_ROUNDING (1 + max rail slope)
            self.slope_tol = 2.0 * GAP_ROUNDING * (1.0 + self.rail_pieces.steepest) / self.h
        self.d = d

    # -- exact samples of the search ------------------------------------------------
    def _rail_y(self, u, cs, sn, k):
        """Rail coordinate (mm) of wheel sample ``k`` at displacement ``u``, roll ``(cos, sin)``.

        The wheel point (``eta = d + yw`` outward, ``zeta``) turned by the roll; these are
        the operations of the search on every sample, so that the samples are bit-identical.
        """
        return cs * self.eta[k] - sn * self.zeta[k] - self.d + self.dw + u

    def _gap(self, u, cs, sn, k):
        """Vertical gap (mm; inf off the rail data) of wheel sample ``k``, and its rail ``y``."""
        yr = self._rail_y(u, cs, sn, k)
        zwt = sn * self.eta[k] + cs * self.zeta[k]
        inside = (yr >= self.yr_lo) & (yr <= self.yr_hi)
        g = np.where(inside, zwt - self.zr(np.clip(yr, self.yr_lo, self.yr_hi)), np.inf)
        return g, yr

    def _first_sample(self, u, cs, sn, above_lo: bool):
        """First sample (0 .. M) whose rail ``y`` is ``>= yr_lo`` (or ``> yr_hi``), per row.

        The rail coordinate of the samples never decreases along the wheel (it rises by
        about ``resolution`` per sample, checked by the caller through the turned wheel's
        slopes), so a vectorized bisection finds it exactly.
        """
        M = self.yw.size
        lo = np.zeros(u.size, dtype=np.intp)
        hi = np.full(u.size, M, dtype=np.intp)
        while True:
            act = lo < hi
            if not act.any():
                return lo
            mid = (lo + hi) // 2
            yr = self._rail_y(u, cs, sn, np.minimum(mid, M - 1))
            hit = (yr >= self.yr_lo) if above_lo else (yr > self.yr_hi)
            hi = np.where(act & hit, mid, hi)
            lo = np.where(act & ~hit, mid + 1, lo)

    # -- where the gap's slope along the wheel can vanish ---------------------------------
    def _block_pairs(self, s_min, s_max, slope_lo, slope_hi, eps):
        """Pairs ``(p, q)`` of wheel and rail pieces that can meet for a shift of the rail
        coordinate against the wheel's in ``[s_min, s_max]`` and whose slopes (the wheel's
        within ``[slope_lo(w), slope_hi(w)]``) can come within ``eps``: blocks first."""
        W, R, nb = self.wheel_pieces, self.rail_pieces, PIECE_BLOCK
        xw, xr = W.x, R.x
        nw, nq = xw.size - 1, xr.size - 1
        p0 = np.arange(0, nw, nb)
        p1 = np.minimum(p0 + nb, nw)
        qa = np.clip(np.searchsorted(xr, xw[p0] + s_min, "right") - 2, 0, nq - 1)
        qb = np.clip(np.searchsorted(xr, xw[p1] + s_max, "left"), 0, nq - 1)
        ib, jb = _expand(qa // nb, qb // nb)
        near = _meets(slope_lo(W.block_lo[ib]) - R.block_hi[jb], slope_hi(W.block_hi[ib]) - R.block_lo[jb],
                      2 * eps)
        ib, jb = ib[near], jb[near]
        off = np.arange(nb)
        p = (ib[:, None, None] * nb + off[None, :, None] + 0 * off[None, None, :]).ravel()
        q = (jb[:, None, None] * nb + 0 * off[None, :, None] + off[None, None, :]).ravel()
        ok = (p < nw) & (q < nq)
        p, q = p[ok], q[ok]
        sa = xr[q] - xw[p + 1]  # the pieces overlap for shifts sa <= s <= sb
        sb = xr[q + 1] - xw[p]
        ok = (_meets(slope_lo(W.lo[p]) - R.hi[q], slope_hi(W.hi[p]) - R.lo[q], 2 * eps)
              & (sb >= s_min) & (sa <= s_max))
        return p[ok], q[ok], sa[ok], sb[ok]

    def _candidates(self, s, kf, kl):
        """Without roll: samples that may be local minima of the sampled gap, ``(row, k)``.

        The gap along the wheel, ``G(t) = z_w(t) - r - z_r(t + s)``, is piecewise cubic, a
        wheel piece ``p`` against a rail piece ``q`` where they overlap once shifted by
        ``s``.  A sample ``k`` can only be a local minimum of the computed samples (``g[k]
        < g[k-1]``, ``g[k] <= g[k+1]``, each within ``delta`` of ``G``) if ``|G'|`` gets
        below ``eps = 2 delta / h`` somewhere in ``[t[k-1], t[k+1]]``.  Such places are
        found exactly, coarse to fine: blocks of pieces whose slope ranges come within
        ``eps`` of each other, pairs of pieces, the rows ``s`` for which the pair overlaps,
        then the range of the quadratic ``G'`` on the overlap and on each sample interval
        of it.  Neither wheel nor rail is evaluated.
        """
        W, R = self.wheel_pieces, self.rail_pieces
        xw, cw, xr, cr = W.x, W.c, R.x, R.c
        eps = self.slope_tol
        t_lo, t_hi = self.yw[kf], self.yw[kl]
        same = lambda w: w  # noqa: E731 - the wheel's slopes, unturned
        p, q, sa, sb = self._block_pairs(float(s.min()), float(s.max()), same, same, eps)
        # the rows (shifts) for which each pair overlaps
        order = np.argsort(s, kind="stable")
        ss = s[order]
        i3, j = _expand(np.searchsorted(ss, sa, "left"), np.searchsorted(ss, sb, "right") - 1)
        r, p, q = order[j], p[i3], q[i3]
        sr = s[r]
        lo = np.maximum(np.maximum(xw[p], xr[q] - sr), t_lo[r])
        L = np.minimum(np.minimum(xw[p + 1], xr[q + 1] - sr), t_hi[r]) - lo
        ok = L >= 0
        r, p, q, sr, lo, L = r[ok], p[ok], q[ok], sr[ok], lo[ok], L[ok]
        # G'(lo + x) = A x^2 + B x + C on 0 <= x <= L
        al = lo - xw[p]
        be = lo + sr - xr[q]
        a0, a1, a2 = cw[0, p], cw[1, p], cw[2, p]
        b0, b1, b2 = cr[0, q], cr[1, q], cr[2, q]
        A = 3.0 * (a0 - b0)
        B = (6.0 * a0 * al + 2.0 * a1) - (6.0 * b0 * be + 2.0 * b1)
        C = ((3.0 * a0 * al + 2.0 * a1) * al + a2) - ((3.0 * b0 * be + 2.0 * b1) * be + b2)
        keep = _meets(*_quadratic_range(A, B, C, 0.0, L), eps)
        A, B, C, lo, L, r = A[keep], B[keep], C[keep], lo[keep], L[keep], r[keep]
        # the sample intervals [t[j], t[j+1]] of those pieces on which |G'| <= eps somewhere
        y0, h = self.yw[0], self.h
        i4, j = _expand(np.floor((lo - y0) / h).astype(np.intp),
                        np.floor((lo + L - y0) / h).astype(np.intp))
        xa = np.maximum(y0 + j * h - lo[i4], 0.0)
        xb = np.maximum(np.minimum(y0 + (j + 1) * h - lo[i4], L[i4]), xa)
        hit = _meets(*_quadratic_range(A[i4], B[i4], C[i4], xa, xb), eps)
        # samples j and j + 1 border such an interval; one more each side covers rounding
        return np.repeat(r[i4][hit], 4), (j[hit][:, None] + np.arange(-1, 3)).ravel()

    def _candidates_rolled(self, u, ph, cs, sn, kf, kl):
        """With roll: samples that may be local minima of the sampled gap, ``(row, k)``.

        The turned wheel point of wheel coordinate ``t`` is at rail coordinate ``Y(t) =
        cos(phi) (d + t) - sin(phi) zeta(t) + c``; ``G(t) = Z(t) - z_r(Y(t))`` has the
        slope ``G' = Y' (T - z_r'(Y))`` with ``T = tan(atan(zeta') + phi)`` the turned
        wheel's slope and ``Y' = cos(phi) - sin(phi) zeta' > 0``.  As without roll
        (:meth:`_candidates`), blocks, pairs of pieces and rows are screened by ranges;
        on each overlap and each sample interval, ``T``, ``Y`` and ``z_r'`` are bounded by
        their exact ranges (monotone in ``zeta'``, monotone in ``t``, a quadratic), and the
        interval is kept if ``T - z_r'`` can come within ``eps / min Y'`` of zero.
        """
        W, R = self.wheel_pieces, self.rail_pieces
        xw, xr = W.x, R.x
        d, radius, margin = self.d, self.radius, 1e-9
        t_lo, t_hi = self.yw[kf], self.yw[kl]
        c = -d + self.dw + u  # Y(t) = cs (d + t) - sn zeta(t) + c
        y_slope = float(np.min(cs - np.abs(sn) * W.steepest))  # lower bound of Y' (see solve)
        eps = self.slope_tol / y_slope
        z_lo, z_hi = float(W.z_lo.min()) - radius, float(W.z_hi.max()) - radius
        # shift s(t) = Y(t) - t = (cs - 1) (d + t) - sn zeta(t) + d + c of each row, whole wheel
        cm, c0 = cs - 1.0, c + d
        a0, a1 = cm * (d + xw[0]), cm * (d + xw[-1])
        s_lo = np.minimum(a0, a1) + np.minimum(-sn * z_lo, -sn * z_hi) + c0 - margin
        s_hi = np.maximum(a0, a1) + np.maximum(-sn * z_lo, -sn * z_hi) + c0 + margin
        p, q, sa, sb = self._block_pairs(float(s_lo.min()), float(s_hi.max()),
                                         lambda w: _turned(w, float(ph.min())),
                                         lambda w: _turned(w, float(ph.max())), eps)
        # the rows whose shifts can make each pair overlap
        order = np.argsort(s_lo, kind="stable")
        sl = s_lo[order]
        width = float(np.max(s_hi - s_lo))
        i3, j = _expand(np.searchsorted(sl, sa - width, "left"), np.searchsorted(sl, sb, "right") - 1)
        r, p, q = order[j], p[i3], q[i3]
        ok = s_hi[r] >= sa[i3]
        r, p, q = r[ok], p[ok], q[ok]
        # the wheel coordinates of piece p that can lie over rail piece q (shift over piece p)
        zp_lo, zp_hi = W.z_lo[p] - radius, W.z_hi[p] - radius
        a0, a1 = cm[r] * (d + xw[p]), cm[r] * (d + xw[p + 1])
        sp_lo = np.minimum(a0, a1) + np.minimum(-sn[r] * zp_lo, -sn[r] * zp_hi) + c0[r] - margin
        sp_hi = np.maximum(a0, a1) + np.maximum(-sn[r] * zp_lo, -sn[r] * zp_hi) + c0[r] + margin
        lo = np.maximum(np.maximum(xw[p], xr[q] - sp_hi), t_lo[r])
        hi = np.minimum(np.minimum(xw[p + 1], xr[q + 1] - sp_lo), t_hi[r])
        ok = lo <= hi
        r, p, q, lo, hi = r[ok], p[ok], q[ok], lo[ok], hi[ok]
        keep = self._rolled_meets(r, p, q, ph, cs, sn, c, lo, hi, eps)
        r, p, q, lo, hi = r[keep], p[keep], q[keep], lo[keep], hi[keep]
        # the sample intervals [t[j], t[j+1]] of those overlaps
        y0, h = self.yw[0], self.h
        i4, j = _expand(np.floor((lo - y0) / h).astype(np.intp), np.floor((hi - y0) / h).astype(np.intp))
        xa = np.maximum(y0 + j * h, lo[i4])
        xb = np.maximum(np.minimum(y0 + (j + 1) * h, hi[i4]), xa)
        hit = self._rolled_meets(r[i4], p[i4], q[i4], ph, cs, sn, c, xa, xb, eps)
        return np.repeat(r[i4][hit], 4), (j[hit][:, None] + np.arange(-1, 3)).ravel()

    def _rolled_meets(self, r, p, q, ph, cs, sn, c, ta, tb, eps):
        """Whether ``T - z_r'(Y)`` (see :meth:`_candidates_rolled`) can be within ``eps`` of
        zero for wheel coordinates ``ta <= t <= tb`` in wheel piece ``p``, with ``Y`` in rail
        piece ``q``, for row ``r``."""
        W, R = self.wheel_pieces, self.rail_pieces
        xa, xb = ta - W.x[p], tb - W.x[p]
        w_lo, w_hi = W.slope_range(p, xa, xb)
        t_lo, t_hi = _turned(w_lo, ph[r]), _turned(w_hi, ph[r])
        za, zb = W.height(p, xa) - self.radius, W.height(p, xb) - self.radius
        ya = cs[r] * (self.d + ta) - sn[r] * za + c[r] - 1e-9  # Y rises with t
        yb = cs[r] * (self.d + tb) - sn[r] * zb + c[r] + 1e-9
        ya, yb = np.maximum(ya, R.x[q]), np.minimum(yb, R.x[q + 1])
        r_lo, r_hi = R.slope_range(q, ya - R.x[q], np.maximum(ya, yb) - R.x[q])
        return (ya <= yb) & _meets(t_lo - r_hi, t_hi - r_lo, eps)

    # -- the search -----------------------------------------------------------------
    def solve(self, u, phi, side_sign, competing: bool = True):
        """Contact for outward displacements ``u`` (mm) and roll ``phi`` (rad, + raises the right).

        Returns ``(y_wheel, y_rail, gap, reason, second_gap, y_wheel2)``; with
        ``competing=False`` the last two are NaN (not searched).
        """
        if self.knife:
            yc = self.y_knife - u
            ok = (yc >= self.yw[0]) & (yc <= self.yw[-1])
            ycc = np.clip(yc, self.yw[0], self.yw[-1])
            gap = np.zeros_like(u)
            reason = np.where(ok, "", "knife edge outside the wheel profile data")
            return ycc, ycc + u, gap, reason, np.full(u.shape, np.nan), np.full(u.shape, np.nan)
        ph = phi * side_sign
        rolled = bool(np.any(ph != 0))
        if rolled and np.min(np.cos(ph) - np.abs(np.sin(ph)) * self.wheel_pieces.steepest) < MIN_TURNED_RISE:
            raise ValueError(
                f"a wheelset roll of {float(np.max(np.abs(phi))):.3g} rad turns the steepest part of "
                f"wheel profile {self.wheel.name!r} (slope {self.wheel_pieces.steepest:.3g}) to the "
                "vertical, so the wheel is no longer a graph over the rail; the roll iteration went "
                "astray. Check the set-up (gauge, flange_back_spacing, profiles) or solve without `roll`."
            )
        out_y, y_rail, gap, edge, sep, y2 = self._solve(u, ph, rolled, competing)
        reason = np.where(edge, "contact at the end of the wheel or rail profile data "
                                "(flange climbing or profile data too short)", "")
        return out_y, y_rail, gap, reason, sep, y2

    def _solve(self, u, ph, rolled, competing):
        """The search on the few samples that can matter (exactly the result on every sample).

        The global minimum of the sampled gap is its first smallest local minimum or a
        sample at an end of the part of the wheel over the rail; the competing contact is
        a local minimum: the candidates hold all of them.  Each is tested with the search's
        own comparisons on its exactly evaluated neighbours.
        """
        n, M = u.size, self.yw.size
        cs, sn = np.cos(ph), np.sin(ph)
        kf = self._first_sample(u, cs, sn, True)       # first sample over the rail data
        kl = self._first_sample(u, cs, sn, False) - 1  # last one
        ok = np.flatnonzero(kf <= kl)                  # rows with some sample over the rail
        if ok.size == 0:
            rc = kc = np.zeros(0, dtype=np.intp)
        elif rolled:
            rc, kc = self._candidates_rolled(u[ok], ph[ok], cs[ok], sn[ok], kf[ok], kl[ok])
        else:
            rc, kc = self._candidates(self.dw + u[ok], kf[ok], kl[ok])
        rc = ok[np.r_[rc, np.arange(ok.size), np.arange(ok.size)]]
        kc = np.clip(np.r_[kc, kf[ok], kl[ok]], kf[rc], kl[rc])
        key = np.unique(rc * M + kc)
        rc, kc = key // M, key % M
        uc, cc, sc = u[rc], cs[rc], sn[rc]
        g, _ = self._gap(uc, cc, sc, kc)
        gm, _ = self._gap(uc, cc, sc, np.maximum(kc - 1, 0))
        gp, _ = self._gap(uc, cc, sc, np.minimum(kc + 1, M - 1))
        local_min = (kc >= 1) & (kc <= M - 2) & (g < gm) & (g <= gp)
        # global minimum: first smallest sample (as np.argmin over the row; 0 off the rail)
        k = np.zeros(n, dtype=np.intp)
        rr, pos = _first_per_row(rc, g, kc)
        k[rr] = kc[pos]
        g_min = np.full(n, np.inf)
        g_min[rr] = g[pos]
        # parabola through the three samples about it
        km = np.clip(k, 1, M - 2)
        g0, yr_m = self._gap(u, cs, sn, km - 1)
        g1, yr_k = self._gap(u, cs, sn, km)
        g2, yr_p = self._gap(u, cs, sn, km + 1)
        y_wheel, y_rail, gap, edge = self._refine(k, g0, g1, g2, yr_m, yr_k, yr_p)
        sep = np.full(n, np.nan)
        y2 = np.full(n, np.nan)
        if competing:  # the lowest local minimum farther than jump_threshold along the wheel
            far = np.abs(self.yw[kc] - self.yw[k[rc]]) > self.jump_threshold
            g_far = np.where(far & local_min, g, np.inf)
            rr, pos = _first_per_row(rc, g_far, kc)
            dg = g_far[pos] - g_min[rr]
            fin = np.isfinite(dg)
            sep[rr[fin]] = dg[fin]
            y2[rr[fin]] = self.yw[kc[pos[fin]]]
        return y_wheel, y_rail, gap, edge, sep, y2

    def _refine(self, k, g0, g1, g2, yr_m, yr_k, yr_p):
        """Parabolic refinement about sample ``km = clip(k, 1, M - 2)`` from its three gaps."""
        M = self.yw.size
        km = np.clip(k, 1, M - 2)
        with np.errstate(invalid="ignore", divide="ignore"):  # inf gaps: no rail under the wheel
            den = g0 - 2.0 * g1 + g2
            off = np.where(np.isfinite(den) & (den > 0), 0.5 * (g0 - g2) / den, 0.0)
            off = np.clip(off, -0.5, 0.5)
            y_wheel = self.yw[km] + off * self.h
            yr_n = np.where(off >= 0, yr_p, yr_m)
            y_rail = yr_k + np.abs(off) * (yr_n - yr_k)
            gap = np.where(np.isfinite(den) & (den > 0), g1 - 0.125 * (g0 - g2) * off * 2, g1)
        edge = (k == 0) | (k == M - 1) | ~np.isfinite(g0) | ~np.isfinite(g2)
        return y_wheel, y_rail, gap, edge


def profile_spline(profile: ProfileData, cache: dict, derivative: bool = False):
    """``(spline, graph y, derivative or None)`` of a profile, computed once per call."""
    key = ("spline", id(profile))
    if key not in cache:
        ys, _ = profile.graph()
        cache[key] = (profile, profile.spline(), ys, None)
    prof, spl, ys, der = cache[key]
    if derivative and der is None:
        der = spl.derivative()
        cache[key] = (prof, spl, ys, der)
    return spl, ys, der
