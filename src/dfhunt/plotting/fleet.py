"""Plots of a fleet assessment: the distributions of conicity and of the lowest hunting speed."""

from __future__ import annotations

import numpy as np

from .handle import PlotHandle, axes_grid

__all__ = ["fleet_histograms", "FLEET_HISTOGRAM_COLUMNS"]

#: Columns drawn by :func:`fleet_histograms`, with their axis labels.
FLEET_HISTOGRAM_COLUMNS = {
    "conicity_3mm": r"equivalent conicity at 3 mm, $\tan\gamma_e$ (EN 15302)",
    "lowest_speed": "lowest speed with a limit cycle",
}


def fleet_histograms(result, axes=None, *, bins: int = 30, **kwargs) -> PlotHandle:
    """Histograms of ``conicity_3mm`` and ``lowest_speed`` of a
    :class:`~dfhunt.studies.fleet.FleetResult`, side by side.

    Parameters
    ----------
    result : FleetResult
    axes : two matplotlib axes, optional
        Default: a new figure with two axes side by side.
    bins : int, default 30
    **kwargs
        Passed to ``Axes.hist``.

    Returns
    -------
    PlotHandle
        ``axes`` of shape ``(1, 2)``; ``lines[0, j]`` the bars of histogram ``j``; the title of
        each states how many rows had no value (failed, or NaN with a reason).
    """
    from matplotlib.ticker import MaxNLocator

    if not hasattr(result, "lowest_speed"):
        raise ValueError(f"`result` must be a FleetResult; got {type(result).__name__}.")
    fig, grid = axes_grid(axes, (1, 2), what="histograms", figsize=(11, 4))
    kwargs.setdefault("edgecolor", "white")
    lines = []
    for ax, (col, label) in zip(grid.ravel(), FLEET_HISTOGRAM_COLUMNS.items()):
        v = np.asarray(getattr(result, col), dtype=float)
        finite = v[np.isfinite(v)]
        _, _, bars = ax.hist(finite, bins=bins, **kwargs)
        lines.append(list(bars))
        unit = result.units.get(col, "")
        ax.set_xlabel(label + (f" [{unit}]" if unit else ""))
        ax.set_ylabel("profiles")
        ax.yaxis.set_major_locator(MaxNLocator(integer=True))
        ax.set_title(f"{finite.size} of {v.size} profiles"
                     + (f" ({v.size - finite.size} without a value)" if finite.size < v.size else ""),
                     fontsize="medium")
        ax.grid(True, alpha=0.3)
    setting = getattr(result, "setting", "")
    if setting:  # which suspension, rail and conicity DF the histograms are of
        fig.suptitle(f"Fleet: {setting}", fontsize="medium")
    return PlotHandle(lines, grid, fig)
