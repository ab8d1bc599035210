"""Nyquist plots with ``-1/N`` loci and limit-cycle intersections (matplotlib imported lazily).

Every picture is drawn from a :class:`~dfhunt.engine.loci.NyquistLoci` — the sampled
``G(j omega)`` curves, ``-1/N(A)`` loci and cycles a result carries
(:attr:`LimitCycles.loci <dfhunt.engine.limit_cycles.LimitCycles>`) or computes in
its own module (:meth:`HuntingLimitCycles.nyquist_loci
<dfhunt.wheelset.hunting.HuntingLimitCycles.nyquist_loci>`); nothing is evaluated here.
"""

from __future__ import annotations

import numpy as np

from .handle import PlotHandle, get_axes, wrap_title
from .labels import point_label, repel_labels

__all__ = ["nyquist_plot", "limit_cycle_plot", "hunting_nyquist_plot"]

#: Curves are hidden beyond this multiple of the region of interest (poles on the axis).
CLIP_FACTOR = 20.0
#: Half-width of the view as a multiple of the largest |point of interest|.
VIEW_MARGIN = 1.6
#: Half-width of the zoomed view (``zoom=True``) relative to the distance of its centre from 0.
ZOOM_HALF_WIDTH = 0.25


#: An amplitude tick closer than this fraction of the view's width to a labelled cycle is not
#: labelled (the two labels would sit on each other).
TICK_CYCLE_GAP = 0.05


def nyquist_plot(loci, ax=None, *, amplitude_ticks: int = 6, label_cycles: bool = True,
                 title: str | None = None, zoom: bool = False, **kwargs) -> PlotHandle:
    """Nyquist curves ``G(j omega)``, the ``-1/N(A)`` loci with amplitude ticks, and the cycles.

    Parameters
    ----------
    loci : NyquistLoci
        What to draw (:func:`dfhunt.engine.loci.nyquist_loci`).  One ``G`` curve per
        cycle for an amplitude-dependent plant, one locus per cycle for a
        frequency-dependent block.
    ax : matplotlib Axes, optional
    amplitude_ticks : int, default 6
        Number of labelled amplitude marks along each ``-1/N`` locus (evenly spaced in
        arc length over the part in view).
    label_cycles : bool, default True
        Label every intersection with ``A``, ``omega`` and its stability.
    title : str, optional
    zoom : bool, default False
        Centre the view on the cycles (or, without any, on the middle of the locus)
        instead of showing the critical point ``-1`` and the origin.
    **kwargs
        Passed to the Nyquist curves' ``ax.plot``.

    Returns
    -------
    PlotHandle
        ``axes`` shape ``(1, 1)``.  Stable cycles are filled circles, unstable ones open.
    """
    fig, ax = get_axes(ax)
    A = loci.amplitude
    units = getattr(loci, "units", None) or {}
    # a unit symbol ('ft', 'rad/s'), not a description ('block input': the block's own unit)
    ua, uw = (f" {units[k]}" if units.get(k) not in (None, "", "1") and " " not in units[k] else ""
              for k in ("amplitude", "omega"))
    responses = list(loci.cycle_response)
    L_all = loci.minus_inverse_N
    lines = []

    # region of interest: the cycles, the critical point -1, the origin
    pts = [complex(-1.0)] + responses
    R = VIEW_MARGIN * max(abs(p) for p in pts)
    if zoom:
        mid = L_all[0, A.size // 2]
        centre = float(np.mean([p.real for p in responses])) if responses else float(mid.real)
        half = ZOOM_HALF_WIDTH * abs(centre) if centre else R
        view = (centre - half, centre + half, -half, half)
    else:
        view = (-R, R, -R, R)
    R_view = max(abs(v) for v in view)
    clip = CLIP_FACTOR * R_view

    def clipped(z):
        z = np.asarray(z, dtype=complex)
        return np.where(np.abs(z) <= clip, z, np.nan)

    for a, G in zip(loci.plant_amplitude, loci.G):
        G = clipped(G)
        lab = "G(jω)" if not np.isfinite(a) else f"G(jω; A={a:.4g}{ua})"
        (ln,) = ax.plot(G.real, G.imag, label=lab, **kwargs)
        (ln2,) = ax.plot(G.real, -G.imag, ls="--", color=ln.get_color(), lw=0.8)
        lines += [ln, ln2]

    def in_view(z):
        return (z.real >= view[0]) & (z.real <= view[1]) & (z.imag >= view[2]) & (z.imag <= view[3])

    for wf, L in zip(loci.locus_frequency, L_all):
        L = clipped(L)
        lab = "−1/N(A)" if not np.isfinite(wf) else f"−1/N(A, ω={wf:.4g}{uw})"
        lab += f", ticks: A in{ua}" if ua else ""
        (ln,) = ax.plot(L.real, L.imag, color="C3", label=lab)
        lines.append(ln)
        good = np.nonzero(np.isfinite(L))[0]
        good = good[in_view(L[good])]
        if amplitude_ticks and good.size:
            # ticks evenly spaced along the drawn locus (arc length), so a stretch where
            # -1/N stands still (e.g. a saturation below its limit) gets one tick, not a pile
            pts = L[good]
            arc = np.concatenate([[0.0], np.cumsum(np.abs(np.diff(pts)))])
            targets = np.linspace(0.0, arc[-1], amplitude_ticks)
            idx = good[np.unique(np.searchsorted(arc, targets).clip(0, good.size - 1))]
            lines += ax.plot(L[idx].real, L[idx].imag, "|", color="C3", ms=8)
            for n, k in enumerate(idx):
                if label_cycles and any(abs(L[k] - z) < TICK_CYCLE_GAP * (view[1] - view[0])
                                        for z in responses):
                    continue  # the cycle's own label gives its amplitude: no tick label on it
                lines.append(point_label(ax, (L[k].real, L[k].imag), f"A={A[k]:.3g}",
                                         offset=(3, -10 if n % 2 == 0 else 5), fontsize=7,
                                         color="C3"))

    for a, wc, stable, z in zip(loci.cycle_amplitude, loci.cycle_frequency, loci.cycle_stable,
                                responses):
        lines += ax.plot([z.real], [z.imag], "o", color="k", mfc="k" if stable else "white", ms=7,
                         zorder=5)
        if label_cycles:
            lines.append(point_label(ax, (z.real, z.imag),
                                     f"A={a:.5g}{ua}\nω={wc:.5g}{uw}\n{'stable' if stable else 'unstable'}",
                                     offset=(6, 6), fontsize=8))
    lines += ax.plot([-1], [0], "+", color="r")
    lines.append(ax.axhline(0, color="0.7", lw=0.5))
    lines.append(ax.axvline(0, color="0.7", lw=0.5))
    ax.set_xlim(view[0], view[1])
    ax.set_ylim(view[2], view[3])
    ax.set_xlabel("Re G(jω), Re −1/N [1]")
    ax.set_ylabel("Im G(jω), Im −1/N [1]")
    ax.set_title(title if title is not None else "Nyquist plot and −1/N locus", fontsize=10)
    legend = ax.legend(loc="best", fontsize=8)
    repel_labels(ax)
    return PlotHandle(lines, ax, fig, legend)


def limit_cycle_plot(result, ax=None, **kwargs) -> PlotHandle:
    """The Nyquist picture of a :class:`~dfhunt.engine.limit_cycles.LimitCycles` result.

    Draws :attr:`result.loci <dfhunt.engine.limit_cycles.LimitCycles.loci>`: ``G`` on the
    searched frequencies (at each cycle's amplitude for a plant that depends on the
    amplitude), ``-1/N`` on the searched amplitudes (at each cycle's frequency for a
    frequency-dependent block) and the cycles.  Keywords as :func:`nyquist_plot`.
    """
    return nyquist_plot(result.nyquist_loci(), ax=ax, **kwargs)


def hunting_nyquist_plot(result, ax=None, *, zoom: bool = True, **kwargs) -> PlotHandle:
    """Nyquist picture of a :class:`~dfhunt.wheelset.hunting.HuntingLimitCycles` result.

    The conicity loop ``G_Y(j omega)`` at each cycle's amplitude and the locus
    ``-1/alpha_e*(Y)``, with the result's cycles marked (filled: stable), from
    :meth:`~dfhunt.wheelset.hunting.HuntingLimitCycles.nyquist_loci`.

    Parameters
    ----------
    result : HuntingLimitCycles
    ax : matplotlib Axes, optional
    zoom : bool, default True
        Centre the view on the cycles (the loop's values there are ~ -1/alpha_e, far from -1).
    **kwargs
        Passed to :func:`nyquist_plot`.

    Returns
    -------
    PlotHandle
    """
    S = result.units.get("speed", "")
    head = f"V = {result.speed:g} {S} ({result.conicity_df} conicity DF, {result.method})"
    kwargs.setdefault("title", f"{head}\n{wrap_title(result.setting)}" if result.setting else head)
    return nyquist_plot(result.nyquist_loci(), ax=ax, zoom=zoom, **kwargs)
