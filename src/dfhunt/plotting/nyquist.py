"""Nyquist plots with ``-1/N`` loci and limit-cycle intersections (matplotlib imported lazily)."""

from __future__ import annotations

import numpy as np

__all__ = ["limit_cycle_plot", "hunting_nyquist_plot"]

#: Curves are hidden beyond this multiple of the region of interest (poles on the axis).
CLIP_FACTOR = 20.0
#: Half-width of the view as a multiple of the largest |point of interest|.
VIEW_MARGIN = 1.6


def _handle(lines, ax, fig):
    import control

    arr = np.empty((1, 1), dtype=object)
    arr[0, 0] = lines
    return control.ControlPlot(arr, np.array([[ax]], dtype=object), fig)


def limit_cycle_plot(result, ax=None, *, amplitude_ticks: int = 6, label_cycles: bool = True,
                     title: str | None = None, **kwargs):
    """Nyquist curve of ``G``, the ``-1/N(A)`` locus with amplitude ticks, and the cycles.

    Parameters
    ----------
    result : dfhunt.engine.limit_cycles.LimitCycles
        Output of :func:`~dfhunt.engine.limit_cycles.find_limit_cycles`.  For a
        plant that depends on the amplitude the Nyquist curve is drawn at each
        cycle's amplitude; for a frequency-dependent ``N`` the locus is drawn at
        each cycle's frequency.
    ax : matplotlib Axes, optional
    amplitude_ticks : int, default 6
        Number of labelled amplitude marks along the ``-1/N`` locus.
    label_cycles : bool, default True
        Annotate every intersection with ``A`` and ``omega``.
    title : str, optional
    **kwargs
        Passed to the Nyquist curve's ``ax.plot``.

    Returns
    -------
    control.ControlPlot
        ``.lines[0, 0]`` (list of artists), ``.axes[0, 0]``, ``.figure``.
        Stable cycles are filled circles, unstable ones open circles.
    """
    import matplotlib.pyplot as plt

    from ..engine import DescribingFunctionEvaluator as _DescribingFunction

    if ax is None:
        fig, ax = plt.subplots()
    else:
        fig = ax.figure
    df = _DescribingFunction(result.block)
    plant = result.plant
    w = result.omega
    A = result.amplitudes
    cycles = result.cycles
    lines = []

    # region of interest: the cycles, the critical point -1, the origin
    pts = [complex(-1.0)] + [c.plant_response for c in cycles]
    R = VIEW_MARGIN * max(abs(p) for p in pts)
    clip = CLIP_FACTOR * R

    def clipped(z):
        z = np.asarray(z, dtype=complex)
        return np.where(np.abs(z) <= clip, z, np.nan)

    num, _ = plant.polynomials(A[:1])
    parametric = num.ndim > 1
    curve_amplitudes = [c.amplitude for c in cycles] if parametric else [None]
    if parametric and not curve_amplitudes:
        curve_amplitudes = [A[len(A) // 2]]
    for a in curve_amplitudes:
        G = clipped(plant.frequency_response(A[0] if a is None else a, w))
        lab = "G(jω)" if a is None else f"G(jω; A={a:.4g})"
        (ln,) = ax.plot(G.real, G.imag, label=lab, **kwargs)
        (ln2,) = ax.plot(G.real, -G.imag, ls="--", color=ln.get_color(), lw=0.8)
        lines += [ln, ln2]

    loci_w = [c.frequency for c in cycles] if df.frequency_dependent else [None]
    if df.frequency_dependent and not loci_w:
        loci_w = [float(np.sqrt(w[0] * w[-1]))]
    for wf in loci_w:
        N = df.evaluate(A, None if wf is None else np.full(A.shape, wf))
        ok = np.isfinite(N) & (N != 0)
        with np.errstate(divide="ignore", invalid="ignore"):
            L = clipped(np.where(ok, -1.0 / np.where(ok, N, 1.0), np.nan))
        lab = "−1/N(A)" if wf is None else f"−1/N(A, ω={wf:.4g})"
        (ln,) = ax.plot(L.real, L.imag, color="C3", label=lab)
        lines.append(ln)
        good = np.nonzero(ok & np.isfinite(L))[0]
        if amplitude_ticks and np.any(np.abs(L[good]) <= R):
            # ticks evenly spaced along the drawn locus (arc length), so a stretch where
            # -1/N stands still (e.g. a saturation below its limit) gets one tick, not a pile
            good = good[np.abs(L[good]) <= R]  # only where the locus is in view
            pts = L[good]
            arc = np.concatenate([[0.0], np.cumsum(np.abs(np.diff(pts)))])
            targets = np.linspace(0.0, arc[-1], amplitude_ticks)
            idx = good[np.unique(np.searchsorted(arc, targets).clip(0, good.size - 1))]
            idx = idx[np.isfinite(L[idx])]
            (tk,) = ax.plot(L[idx].real, L[idx].imag, "|", color="C3", ms=8)
            lines.append(tk)
            for n, k in enumerate(idx):  # labels alternate below/above the locus: no overlap
                ax.annotate(f"A={A[k]:.3g}", (L[k].real, L[k].imag), textcoords="offset points",
                            xytext=(3, -10 if n % 2 == 0 else 5), fontsize=7, color="C3")

    for n, c in enumerate(cycles):
        z = c.plant_response
        (mk,) = ax.plot([z.real], [z.imag], "o", color="k",
                        mfc="k" if c.stable else "white", ms=7, zorder=5)
        lines.append(mk)
        if label_cycles:
            ax.annotate(f"A={c.amplitude:.5g}\nω={c.frequency:.5g}\n"
                        f"{'stable' if c.stable else 'unstable'}",
                        (z.real, z.imag), textcoords="offset points",
                        xytext=(6, 6) if n % 2 == 0 else (6, -42), fontsize=8)
    ax.plot([-1], [0], "+", color="r")
    ax.axhline(0, color="0.7", lw=0.5)
    ax.axvline(0, color="0.7", lw=0.5)
    ax.set_xlim(-R, R)
    ax.set_ylim(-R, R)
    ax.set_xlabel("Re")
    ax.set_ylabel("Im")
    ax.set_title(title if title is not None else "Nyquist plot and −1/N locus")
    ax.legend(loc="best", fontsize=8)
    return _handle(lines, ax, fig)


def hunting_nyquist_plot(result, ax=None, *, zoom: bool = True, **kwargs):
    """Nyquist picture of a :class:`~dfhunt.wheelset.hunting.HuntingLimitCycles` result.

    The conicity loop ``G_Y(j omega)`` at each cycle's amplitude and the locus
    ``-1/alpha_e*(Y)``, with the result's cycles marked (filled: stable).

    Parameters
    ----------
    result : HuntingLimitCycles
    ax : matplotlib Axes, optional
    zoom : bool, default True
        Centre the view on the cycles (the loop's values there are ~ -1/alpha_e, far from -1).
    **kwargs
        Passed to :func:`limit_cycle_plot`.

    Returns
    -------
    control.ControlPlot
    """
    from ..engine.limit_cycles import LimitCycle, LimitCycles

    plant, block, Y = result.nyquist_problem()
    cycles = []
    for c in result.cycles:
        G = complex(plant.frequency_response(c.amplitude, c.frequency))
        N = complex(np.asarray(block.describing_function(c.amplitude)))
        cycles.append(LimitCycle(c.amplitude, c.frequency, c.stable, abs(1 + G * N), float("nan"), N, G))
    w = np.geomspace(1.0, 1e3, 800)
    res = LimitCycles(cycles=tuple(cycles), unconverged=(), amplitudes=Y[Y > 0], omega=w, plant=plant,
                      block=block)
    kwargs.setdefault("title", f"V = {result.speed:g} {result.units.get('speed', '')} "
                               f"({result.conicity_df} conicity DF, {result.method})")
    h = limit_cycle_plot(res, ax=ax, **kwargs)
    if zoom:
        axis = h.axes[0, 0]
        pts = [c.plant_response for c in cycles] or [complex(-1.0 / float(np.real(
            np.asarray(block.describing_function(Y[len(Y) // 2])))))]
        x0 = float(np.mean([p.real for p in pts]))
        half = 0.25 * abs(x0)
        axis.set_xlim(x0 - half, x0 + half)
        axis.set_ylim(-half, half)
    return h
