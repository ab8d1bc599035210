"""Plots of the flange-contact study (:mod:`dfhunt.studies.law_brand`); matplotlib imported lazily."""

from __future__ import annotations

import math

import numpy as np

from .handle import PlotHandle, axes_grid
from .labels import point_label, repel_labels

__all__ = ["flange_study_plot", "flange_accuracy_plot"]

_KINDS = ("bifurcation", "curves")
_VARIANT_COLORS = {"report": "tab:blue", "sidf": "tab:red"}


def _panels(n, ax, figsize):
    """``(figure, grid, panels)``: a 2-column grid of axes (unused cells hidden) and its first
    ``n`` cells in reading order; or the given axes (a 1-D sequence becomes one row)."""
    if ax is None:
        cols = 2 if n > 1 else 1
        rows = int(math.ceil(n / cols))
        fig, grid = axes_grid(None, (rows, cols), figsize=figsize or (5.5 * cols, 4.2 * rows))
        for a in grid.ravel()[n:]:
            a.set_visible(False)
        return fig, grid, grid.ravel()[:n]
    given = np.asarray(ax, dtype=object)
    shape = given.shape if given.ndim == 2 else (1, given.size)
    if given.size != n:
        raise ValueError(f"`ax` must hold {n} axes (one per a3); got {given.size}.")
    fig, grid = axes_grid(ax, shape)
    return fig, grid, grid.ravel()


def flange_study_plot(study, kind: str = "bifurcation", ax=None, *, exact=None, speeds=None,
                      annotate: bool = True, figsize=None) -> PlotHandle:
    """One panel per cubic ``a3``: every conicity variant with (solid) and without (grey) flange.

    Parameters
    ----------
    study : FlangeStudy
    kind : {'bifurcation', 'curves'}
        ``'bifurcation'``: amplitude (ft) against speed (ft/s), stable branches solid,
        unstable dashed, the contact (triangle up) and loss (triangle down) points of
        the flange branch marked; ``'curves'``: the closed form's ``V_cr`` against ``Y1``.
    ax : sequence of matplotlib Axes, optional
        One per ``a3``; default a new 2-column grid.
    exact : mapping a3 -> DFAccuracyTable, SpeedBranch or FlangeBranchComparison, optional
        Exact periodic orbits to overlay (``'bifurcation'`` only): filled circles
        Floquet-stable, open circles unstable.
    speeds : (float, float), optional
        Speed window (ft/s) of the bifurcation panels.
    annotate : bool, default True
        Write the loss speed of every flange branch beside its marker.
    figsize : (float, float), optional

    Returns
    -------
    PlotHandle
        ``axes`` the panel grid (2 columns; a cell without an ``a3`` is hidden), ``lines[i, j]``
        the artists of panel ``axes[i, j]``.
    """
    if kind not in _KINDS:
        raise ValueError(f"`kind` must be one of {_KINDS}; got {kind!r}.")
    a3s = study.a3_values
    fig, grid, axes = _panels(len(a3s), ax, figsize)
    L = study.units.get("contact_amplitude", "ft")
    S = study.units.get("contact_speed", "ft/s")
    lines = []
    for a, a3 in zip(axes, a3s):
        arts = []
        for c in study.cases:
            if c.a3 != a3:
                continue
            col = _VARIANT_COLORS.get(c.conicity_df, None)
            if not c.flange and col is not None:  # the variant's colour, faded: two DFs stay apart
                col = _faded(col)
            elif not c.flange:
                col = "0.6"
            lw = 1.5 if c.flange else 1.0
            tag = f"{c.conicity_df}" + (", flange" if c.flange else ", no flange")
            if kind == "curves":
                ok = c.curve.valid
                arts += a.plot(c.curve.Y1[ok], c.curve.V_cr[ok], color=col, lw=lw,
                               ls="-" if c.flange else "--", label=tag)
                continue
            branches = c.diagram.branches
            # the legend entry goes on a stable branch when there is one (solid = stable)
            labelled = next((k for k, b in enumerate(branches) if b[2]), 0)
            for k, (Yb, Vb, stable) in enumerate(branches):
                arts += a.plot(Vb, Yb, color=col, lw=lw, ls="-" if stable else "--",
                               label=tag if k == labelled else None)
            if c.flange and math.isfinite(c.contact_speed):
                arts += a.plot([c.contact_speed], [c.contact_amplitude], "^", color=col, ms=6)
                arts += a.plot([c.climb_speed], [c.climb_amplitude], "v", color=col, ms=6)
                if annotate:  # placed with the other labels, off the lines (repel_labels below)
                    arts.append(point_label(a, (c.climb_speed, c.climb_amplitude),
                                            f"lost {c.climb_speed:.1f} {S}", offset=(-5, 4), ha="right",
                                            fontsize=7, color=col))
        if kind == "bifurcation":
            arts.append(a.axhline(study.clearance, color="k", lw=0.7, ls=":",
                                  label=f"flange clearance {study.clearance:g} {L}"))
            arts.append(a.axhline(study.max_amplitude, color="k", lw=0.7, ls="-.",
                                  label=f"validity limit {study.max_amplitude:g} {L} (flange climb)"))
            if exact is not None and a3 in exact:
                t = exact[a3]
                for flag, mfc, name in ((True, "k", "exact, Floquet-stable"),
                                        (False, "none", "exact, Floquet-unstable")):
                    m = np.asarray(t.stable) == flag
                    if m.any():
                        arts += a.plot(np.asarray(t.speed)[m], np.asarray(t.amplitude)[m], "o",
                                       color="k", mfc=mfc, ms=4, label=name)
            if speeds is not None:
                a.set_xlim(*speeds)
            a.set_ylim(0.0, 1.05 * study.max_amplitude)
            a.set_xlabel(f"speed V [{S}]")
            a.set_ylabel(f"limit-cycle amplitude Y [{L}]")
        else:
            arts.append(a.axvline(study.clearance, color="k", lw=0.7, ls=":",
                                  label=f"flange clearance {study.clearance:g} {L}"))
            a.set_xlabel(f"amplitude Y1 [{L}]")
            a.set_ylabel(f"critical speed V_cr [{S}]")
        a.set_title(f"a3 = {a3:g} ft^-2 (flange clearance {study.clearance:g} {L}, "
                    f"k_f {study.stiffness:g} {study.units.get('stiffness', 'lbf/ft')})", fontsize=9)
        if annotate and kind == "bifurcation":
            repel_labels(a)
        lines.append(arts)
    # one legend for all panels, below them: inside, a legend of eight entries covers branches
    # (and exact orbits) wherever it goes
    entries = {}
    for a in axes:
        for handle, name in zip(*a.get_legend_handles_labels()):
            entries.setdefault(name, handle)
    legend = fig.legend(list(entries.values()), list(entries), loc="upper center", bbox_to_anchor=(0.5, 0.0),
                        ncol=4, fontsize="small", frameon=False)
    return PlotHandle(lines, grid, fig, legend)


def flange_accuracy_plot(tables, ax=None, *, figsize=None) -> PlotHandle:
    """Describing-function errors along the flange branch against the exact orbits.

    Parameters
    ----------
    tables : mapping a3 -> DFAccuracyTable
        E.g. from :func:`dfhunt.studies.law_brand_orbits.flange_branch_accuracy`.
    ax : sequence of two matplotlib Axes, optional
        Amplitude-error and frequency-error axes.
    figsize : (float, float), optional

    Returns
    -------
    PlotHandle
        ``axes`` shape ``(2, 1)``: relative amplitude error (%) above relative frequency
        error (%) against speed:
        one colour per variant, one marker per ``a3``, filled = stable orbit, open = unstable.
    """
    if not tables:
        raise ValueError("`tables` is empty; pass {a3: DFAccuracyTable, ...}.")
    fig, grid = axes_grid(ax, (2, 1), what="amplitude and frequency errors", sharex=True,
                          figsize=figsize or (7, 6))
    axes = grid[:, 0]
    markers = "osD^vP*X"
    lines = []
    S = "ft/s"
    for k, (a3, t) in enumerate(tables.items()):
        S = t.units.get("speed", S)
        mk = markers[k % len(markers)]
        for v in t.variants:
            col = _VARIANT_COLORS.get(v)
            for flag in (True, False):
                m = t.stable == flag
                if not m.any():
                    continue
                kw = dict(color=col, marker=mk, ls="none", mfc=col if flag else "none", ms=5)
                name = f"{v}, a3={a3:g} ({'stable' if flag else 'unstable'})"
                lines += axes[0].plot(t.speed[m], 100 * t.amplitude_error[v][m], label=name, **kw)
                lines += axes[1].plot(t.speed[m], 100 * t.frequency_error[v][m], **kw)
    for a in axes:
        a.axhline(0.0, color="0.5", lw=0.8)
    axes[0].set_ylabel("amplitude error (DF - exact)/exact [%]")
    axes[1].set_ylabel("frequency error [%]")
    axes[1].set_xlabel(f"speed V [{S}]")
    axes[0].set_title("Describing function along the flange branch", fontsize=9)
    legend = axes[0].legend(fontsize="x-small", ncol=2)
    return PlotHandle(lines, grid, fig, legend)


def _faded(color, amount: float = 0.55):
    """``color`` mixed with white (``amount`` of white)."""
    from matplotlib.colors import to_rgb

    return tuple(amount + (1 - amount) * v for v in to_rgb(color))
