"""The handle every dfhunt plot function returns (python-control's ControlPlot convention)."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

__all__ = ["PlotHandle", "get_axes", "one_or_many"]


@dataclass
class PlotHandle:
    """What a plot function drew: ``lines`` (array of lists of artists), ``axes``, ``figure``.

    Mirrors :class:`control.ControlPlot`; ``savefig`` is a convenience that
    never overwrites an existing file unless ``overwrite=True``.
    """

    lines: np.ndarray
    axes: np.ndarray
    figure: object
    legend: object = None
    extra: dict = field(default_factory=dict)

    def savefig(self, path, *, overwrite: bool = False, **kwargs):
        """Save the figure to ``path`` (refuses to replace a file unless ``overwrite``)."""
        import os

        if os.path.exists(path) and not overwrite:
            raise FileExistsError(
                f"{os.fspath(path)!r} exists; refusing to overwrite it (pass overwrite=True)."
            )
        kwargs.setdefault("dpi", 120)
        kwargs.setdefault("bbox_inches", "tight")
        self.figure.savefig(path, **kwargs)
        return path


def get_axes(ax=None, **subplot_kw):
    """Return ``(figure, axes)``: the given axes or a new figure with one axes."""
    import matplotlib.pyplot as plt

    if ax is None:
        fig, ax = plt.subplots(**subplot_kw)
    else:
        fig = ax.figure
    return fig, ax


def one_or_many(items, marker: str, name: str, kind: str = "", *, allow_empty: bool = False) -> list:
    """``items`` as a list: a single result (recognised by its attribute ``marker``) or a sequence.

    Raises ``ValueError`` naming the parameter ``name`` when the sequence is empty
    (unless ``allow_empty``).
    """
    if hasattr(items, marker):
        return [items]
    items = list(items)
    if not items and not allow_empty:
        what = f"; pass at least one {kind}" if kind else ""
        raise ValueError(f"`{name}` is empty{what}.")
    return items
