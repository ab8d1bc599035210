"""Bifurcation diagrams: limit-cycle amplitude against speed (matplotlib imported lazily)."""

from __future__ import annotations

import numpy as np

__all__ = ["bifurcation_plot"]

#: Half-width (relative to the speed) of the plot window when a single speed is requested.
SINGLE_SPEED_PAD = 0.05


def bifurcation_plot(diagram, ax=None, *, label: str | None = None, color=None, speeds=None,
                     annotate: bool = True, **kwargs):
    """Draw a :class:`~dfhunt.wheelset.hunting.BifurcationDiagram`.

    Stable branches are solid, unstable dashed; the Hopf point (linear critical
    speed), the folds and the lowest speed with a limit cycle are marked.

    Parameters
    ----------
    diagram : BifurcationDiagram
    ax : matplotlib Axes, optional
    label : str, optional
        Legend label of the branches (default: the conicity variant).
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
    control.ControlPlot
        ``.lines[0, 0]`` (list of artists), ``.axes[0, 0]``, ``.figure``.
    """
    import control
    import matplotlib.pyplot as plt

    if ax is None:
        fig, ax = plt.subplots()
    else:
        fig = ax.figure
    L = diagram.units.get("amplitude", "")
    S = diagram.units.get("speed", "")
    lab = label if label is not None else f"{diagram.conicity_df} DF ({diagram.method})"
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
    if np.isfinite(diagram.hopf_speed):
        (h,) = ax.plot([diagram.hopf_speed], [0.0], "o", color=c, mfc="white")
        lines.append(h)
        if annotate:
            ax.annotate(f"Hopf {diagram.hopf_speed:.2f} {S}", (diagram.hopf_speed, 0.0),
                        textcoords="offset points", xytext=(-60, 8), fontsize=8, color=c)
    for f in diagram.folds:
        (fm,) = ax.plot([f.speed], [f.amplitude], "s", color=c, ms=5)
        lines.append(fm)
        if annotate:
            ax.annotate(f"fold {f.speed:.2f} {S}", (f.speed, f.amplitude),
                        textcoords="offset points", xytext=(4, 4), fontsize=8, color=c)
    if np.isfinite(diagram.lowest_speed):
        vl = ax.axvline(diagram.lowest_speed, color=c, lw=0.7, ls=":")
        lines.append(vl)
        if annotate:
            ax.annotate(f"lowest {diagram.lowest_speed:.2f} {S}\n({diagram.lowest_speed_at})",
                        (diagram.lowest_speed, diagram.lowest_speed_amplitude),
                        textcoords="offset points", xytext=(4, -24), fontsize=8, color=c)
    window = speeds if speeds is not None else diagram.speed_window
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
    ax.set_title("Hunting limit cycles: bifurcation diagram")
    ax.legend(loc="best", fontsize=8)
    arr = np.empty((1, 1), dtype=object)
    arr[0, 0] = lines
    return control.ControlPlot(arr, np.array([[ax]], dtype=object), fig)
