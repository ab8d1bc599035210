"""Bifurcation diagrams: limit-cycle amplitude against speed (matplotlib imported lazily)."""

from __future__ import annotations

import numpy as np

from .handle import PlotHandle, get_axes, wrap_title
from .labels import point_label, repel_labels

__all__ = ["bifurcation_plot", "BIFURCATION_TITLE"]

#: Title of a bifurcation diagram, followed by the diagram's setting (preset, profile, flange).
BIFURCATION_TITLE = "Hunting limit cycles"

#: Half-width (relative to the speed) of the plot window when a single speed is requested.
SINGLE_SPEED_PAD = 0.05


#: With a saturated balance that ends inside the validity, the speed axis spans the Hopf speed,
#: the folds and the lowest speed, widened by this factor at each end.
BALANCE_END_SPEED_MARGIN = 1.1


def bifurcation_plot(diagram, ax=None, *, label: str | None = None, color=None, speeds=None,
                     annotate: bool = True, **kwargs):
    """Draw a :class:`~dfhunt.wheelset.bifurcation.BifurcationDiagram`.

    Stable branches are solid, unstable dashed; the Hopf point (linear critical
    speed), the folds and the lowest speed with a limit cycle are marked and
    labelled (labels kept apart by :func:`~dfhunt.plotting.labels.repel_labels`,
    also across several diagrams drawn on one axes).  The title names the
    diagram's setting: preset, profile and extra blocks such as the flange.

    Parameters
    ----------
    diagram : BifurcationDiagram
    ax : matplotlib Axes, optional
        Draw on these axes (e.g. a second conicity variant over a first).
    label : str, optional
        Legend label of the branches (default: the conicity variant and route).
    color : optional
        Colour of all branches.
    speeds : (float, float), optional
        Speed window of the x axis (length/time); default the diagram's ``speeds``.
    annotate : bool, default True
        Label the Hopf point, folds and lowest speed.
    **kwargs
        Passed to ``ax.plot`` for the branches.

    Returns
    -------
    PlotHandle
        ``axes`` shape ``(1, 1)``; ``lines[0, 0]`` the branches, markers and labels.
    """
    fig, ax = get_axes(ax)
    L = diagram.units.get("amplitude", "")
    S = diagram.units.get("speed", "")
    title = wrap_title(BIFURCATION_TITLE, diagram.setting)
    previous = ax.get_title()
    mixed = bool(previous) and previous != title  # diagrams of different settings on one axes
    lab = label if label is not None else f"{diagram.conicity_df} DF ({diagram.method})"
    if mixed and label is None and diagram.setting:
        lab = f"{diagram.setting}: {lab}"
    lines = []
    first_s = first_u = True
    for Y, V, stable in diagram.branches:
        # join to the previous row so that branches meet at the folds
        kw = dict(kwargs)
        if color is not None:
            kw.setdefault("color", color)
        elif lines:
            kw.setdefault("color", lines[0].get_color())
        name = None
        if stable and first_s:
            name, first_s = f"{lab}, stable", False
        elif not stable and first_u:
            name, first_u = f"{lab}, unstable", False
        (ln,) = ax.plot(V, Y, ls="-" if stable else "--", label=name, **kw)
        lines.append(ln)
    c = lines[0].get_color() if lines else "k"
    marks = []   # (x, y, text, offset, alignment)
    low, at = diagram.lowest_speed, diagram.lowest_speed_at
    is_low = " = lowest speed"  # the lowest speed at the Hopf point or a fold: one label
    if np.isfinite(diagram.hopf_speed):
        lines += ax.plot([diagram.hopf_speed], [0.0], "o", color=c, mfc="white")
        tag = is_low if at == "hopf" and low == diagram.hopf_speed else ""
        marks.append((diagram.hopf_speed, 0.0, f"Hopf {diagram.hopf_speed:.2f} {S}{tag}", (-6, 6),
                      "right"))
    for f in diagram.folds:
        lines += ax.plot([f.speed], [f.amplitude], "s", color=c, ms=5)
        tag = is_low if at == "fold" and low == f.speed else ""
        marks.append((f.speed, f.amplitude, f"fold {f.speed:.2f} {S}{tag}", (5, 3), "left"))
    if np.isfinite(low):
        lines.append(ax.axvline(low, color=c, lw=0.7, ls=":"))
        if at not in ("hopf", "fold"):
            marks.append((low, diagram.lowest_speed_amplitude, f"lowest {low:.2f} {S} ({at})",
                          (5, -12), "left"))
    window = speeds if speeds is not None else diagram.speed_window
    end = getattr(diagram, "balance_end", None)
    if end is not None and window is None:
        # a saturated balance that stops inside the validity climbs steeply to a grid-dependent
        # speed (docs/creep.md): the axis ends a little beyond the speeds that mean something,
        # shared by every diagram drawn on these axes, and an arrow says where the branch goes
        keys = [v for v in [diagram.hopf_speed, low] + [f.speed for f in diagram.folds] if np.isfinite(v)]
        lo = min(keys) / BALANCE_END_SPEED_MARGIN if keys else 0.0
        hi = BALANCE_END_SPEED_MARGIN * max(keys) if keys else end["speed"]
        lo = min(lo, getattr(ax, "dfhunt_balance_end_xlim", (np.inf, -np.inf))[0])
        hi = max(hi, getattr(ax, "dfhunt_balance_end_xlim", (np.inf, -np.inf))[1])
        ax.dfhunt_balance_end_xlim = (lo, hi)
        if end["speed"] > hi:
            ax.set_xlim(lo, hi)
            marks.append((hi, end["amplitude"], f"branch goes on to {end['speed']:.0f} {S} where the "
                          "balance ends (grid-dependent) \u2192", (-4, 0), "right"))
    if window is not None:
        lo, hi = float(min(window)), float(max(window))
        if hi - lo <= SINGLE_SPEED_PAD * max(abs(hi), 1.0):
            # one speed: show the whole diagram together with that speed, marked
            ax.axvline(lo, color="gray", ls=":", lw=1)
            v = diagram.speed[diagram.valid]
            if v.size:
                lo, hi = min(lo, float(v.min())), max(hi, float(v.max()))
            pad = SINGLE_SPEED_PAD * max(hi - lo, abs(hi), 1.0)
            lo, hi = lo - pad, hi + pad
        ax.set_xlim(lo, hi)
    ax.set_xlabel(f"speed V [{S}]")
    ax.set_ylabel(f"limit-cycle amplitude Y [{L}]")
    ax.set_title(f"{BIFURCATION_TITLE}: several settings" if mixed else title, fontsize=10)
    legend = ax.legend(loc="best", fontsize=8)
    if annotate:
        for x, y, text, offset, ha in marks:
            lines.append(point_label(ax, (x, y), text, offset=offset, ha=ha, fontsize=8, color=c))
        repel_labels(ax)
    return PlotHandle(lines, ax, fig, legend)
