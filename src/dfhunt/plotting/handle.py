"""The one handle every dfhunt plot returns: :class:`PlotHandle`, a python-control ``ControlPlot``.

``axes`` is always a 2-D array laid out like the figure's panels (one axes:
shape ``(1, 1)``; two stacked panels: ``(2, 1)``; an axes and its twin:
``(1, 2)``), and ``lines[i, j]`` is the list of artists the plot drew on
``axes[i, j]``, in drawing order — python-control's convention, so
``cplt.axes[0, 0]`` works the same on a dfhunt plot and on a
``control.nyquist_plot``.
"""

from __future__ import annotations

import os

import control
import numpy as np

__all__ = ["PlotHandle", "get_axes", "axes_grid", "one_or_many", "wrap_title", "SAVEFIG_DPI",
           "TITLE_WIDTH"]

#: Resolution of :meth:`PlotHandle.savefig` unless ``dpi=`` is given (dots per inch).
SAVEFIG_DPI = 120
#: Titles longer than this (characters) are broken into lines at their `` / `` separators.
TITLE_WIDTH = 64


def _flatten(obj):
    """Every artist in a nested structure of lists, tuples and object arrays, in order."""
    if obj is None:
        return []
    if isinstance(obj, np.ndarray):
        obj = obj.ravel().tolist()
    if isinstance(obj, (list, tuple)):
        out = []
        for item in obj:
            out += _flatten(item)
        return out
    return [obj]


def _axes_array(axes) -> np.ndarray:
    """``axes`` (one Axes, a sequence or an array) as a 2-D object array; 1-D sequences are a column."""
    if hasattr(axes, "figure") and not isinstance(axes, (list, tuple, np.ndarray)):
        axes = [[axes]]
    arr = np.empty(np.shape(np.asarray(axes, dtype=object)), dtype=object)
    arr[...] = np.asarray(axes, dtype=object)
    if arr.ndim == 1:
        arr = arr.reshape(-1, 1)
    if arr.ndim != 2 or arr.size == 0:
        raise ValueError(f"`axes` must be one Axes or a non-empty 1-D or 2-D array of them; got shape {arr.shape}.")
    return arr


class PlotHandle(control.ControlPlot):
    """What a dfhunt plot drew: ``lines``, ``axes`` (2-D), ``figure``, ``legend``.

    Parameters
    ----------
    lines : nested lists or array of matplotlib artists
        Everything the plot drew, in any nesting; the artists are sorted onto their
        axes, so that ``lines[i, j]`` is the list of artists on ``axes[i, j]``.
    axes : Axes or array of Axes
        The panels, as laid out (a 1-D sequence is a column of stacked panels).
    figure : matplotlib Figure, optional
        Default: the figure of ``axes[0, 0]``.
    legend : matplotlib Legend or array of them, optional

    Examples
    --------
    >>> import matplotlib; matplotlib.use("Agg")
    >>> import matplotlib.pyplot as plt
    >>> fig, ax = plt.subplots()
    >>> h = PlotHandle(ax.plot([0, 1], [0, 1]), ax)
    >>> h.axes.shape, len(h.lines[0, 0])
    ((1, 1), 1)
    >>> plt.close(fig)
    """

    def __init__(self, lines, axes, figure=None, legend=None):
        grid = _axes_array(axes)
        where = {id(a): idx for idx, a in np.ndenumerate(grid)}
        sorted_lines = np.empty(grid.shape, dtype=object)
        for idx in np.ndindex(grid.shape):
            sorted_lines[idx] = []
        for artist in _flatten(lines):
            idx = where.get(id(getattr(artist, "axes", None)), (0, 0))
            sorted_lines[idx].append(artist)
        super().__init__(sorted_lines, grid, figure if figure is not None else grid[0, 0].figure,
                         legend)

    def artists(self) -> list:
        """Every artist of the plot, panel by panel."""
        return [a for idx in np.ndindex(self.lines.shape) for a in self.lines[idx]]

    def savefig(self, path, *, overwrite: bool = True, **kwargs):
        """Save the figure to ``path`` atomically, replacing an existing image as matplotlib does.

        ``dpi`` defaults to :data:`SAVEFIG_DPI` and ``bbox_inches`` to ``'tight'``; other
        keywords go to :meth:`matplotlib.figure.Figure.savefig`.  Point labels are placed again
        for the figure's layout as it is now (:func:`~dfhunt.plotting.labels.refresh_labels`).
        The image is written under
        a temporary name beside ``path`` and renamed when complete
        (:func:`dfhunt.results.atomic_write`), so an interrupted save leaves no truncated
        file; the format is ``format=`` or the file name's suffix.  Returns ``path``.

        Like :meth:`matplotlib.figure.Figure.savefig`, an existing **regular file** is replaced
        (a rerun of a script just works); ``overwrite=False`` refuses it instead
        (``FileExistsError``; the CLI's outputs do this without ``--force``).  Whatever
        ``overwrite`` says, a device, a FIFO, a directory or a symbolic link at ``path`` is
        never replaced (``ValueError``, :func:`dfhunt.results.check_output_file`).
        """
        from ..results import atomic_write
        from .labels import refresh_labels

        refresh_labels(self.figure)  # for the layout as it is now (a tight_layout, a new size)
        kwargs.setdefault("dpi", SAVEFIG_DPI)
        kwargs.setdefault("bbox_inches", "tight")
        fmt = kwargs.pop("format", None) or os.path.splitext(os.fspath(path))[1][1:].lower() or None
        if fmt is None:
            import matplotlib

            fmt = matplotlib.rcParams["savefig.format"]
        atomic_write(path, lambda fh: self.figure.savefig(fh, format=fmt, **kwargs), overwrite=overwrite,
                     binary=True)
        return path

    def __repr__(self):
        n = sum(len(self.lines[idx]) for idx in np.ndindex(self.lines.shape))
        return f"<PlotHandle: {self.axes.shape[0]}x{self.axes.shape[1]} axes, {n} artists>"


def get_axes(ax=None, **subplot_kw):
    """Return ``(figure, axes)``: the given axes or a new figure with one axes."""
    import matplotlib.pyplot as plt

    if ax is None:
        fig, ax = plt.subplots(**subplot_kw)
    else:
        fig = ax.figure
    return fig, ax


def axes_grid(ax, shape, *, what: str = "", **subplot_kw):
    """``(figure, axes)`` with ``axes`` a 2-D array of ``shape``: a new figure, or the given axes.

    ``ax`` may be None (new figure, ``plt.subplots(*shape, squeeze=False, **subplot_kw)``)
    or any array-like of ``shape[0] * shape[1]`` axes (reshaped).  ``what`` names the
    panels in the error raised for a wrong number of axes.
    """
    import matplotlib.pyplot as plt

    if ax is None:
        fig, axes = plt.subplots(*shape, squeeze=False, **subplot_kw)
        return fig, axes
    flat = np.ravel(np.asarray(ax, dtype=object))
    n = shape[0] * shape[1]
    if flat.size != n:
        panels = f" ({what})" if what else ""
        raise ValueError(f"`ax` must hold {n} axes{panels}; got {flat.size}.")
    axes = np.empty(n, dtype=object)
    axes[:] = list(flat)
    return axes[0].figure, axes.reshape(shape)


def wrap_title(*parts: str, width: int = TITLE_WIDTH) -> str:
    """Join title parts (e.g. a heading and a result's ``setting``) into lines of at most
    ``width`` characters, breaking at the parts and at the settings' `` / `` separators."""
    pieces = []
    for part in (p for p in parts if p):
        bits = part.split(" / ")
        pieces += [(b, i > 0) for i, b in enumerate(bits)]
    lines, cur = [], ""
    for text, continued in pieces:
        sep = " / " if continued else ": "
        if cur and len(cur) + len(sep) + len(text) <= width:
            cur += sep + text
        else:
            if cur:
                lines.append(cur + (" /" if continued else ""))
            cur = text
    if cur:
        lines.append(cur)
    return "\n".join(lines)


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
