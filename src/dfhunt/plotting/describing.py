"""Plots of describing functions against amplitude (matplotlib imported lazily)."""

from __future__ import annotations

import numpy as np

from .handle import PlotHandle, get_axes, one_or_many

__all__ = ["describing_function_curve_plot"]


def describing_function_curve_plot(curves, ax=None, *, parts=("real", "imag"), labels=None,
                                   logx: bool = False, title: str | None = None, **kwargs) -> PlotHandle:
    """Plot ``Re N`` and/or ``Im N`` against the amplitude for one or more curves.

    Parameters
    ----------
    curves : DescribingFunctionCurve or sequence of them
        From :func:`dfhunt.engine.describing.describing_function_curve`.
    ax : matplotlib Axes, optional
    parts : sequence of {'real', 'imag', 'abs'}, default ('real', 'imag')
        Which parts of ``N`` to draw; ``Im N`` is skipped for curves where it is
        identically zero (static blocks).
    labels : sequence of str, optional
        Legend labels (default: the block names).
    logx : bool, default False
        Logarithmic amplitude axis.
    title : str, optional
    **kwargs
        Passed to ``Axes.plot``.

    Returns
    -------
    PlotHandle
        ``lines[0, 0]`` holds the drawn lines.
    """
    curves = one_or_many(curves, "amplitude", "curves", "DescribingFunctionCurve")
    valid = {"real": np.real, "imag": np.imag, "abs": np.abs}
    bad = [p for p in parts if p not in valid]
    if bad:
        raise ValueError(f"`parts` must be drawn from {sorted(valid)}; got {bad}.")
    if labels is not None and len(labels) != len(curves):
        raise ValueError(f"`labels` has {len(labels)} entries for {len(curves)} curves.")
    fig, ax = get_axes(ax)
    lines = []
    styles = {"real": "-", "imag": "--", "abs": ":"}
    for k, c in enumerate(curves):
        name = labels[k] if labels is not None else c.block
        for p in parts:
            y = valid[p](c.N)
            if p == "imag" and not np.any(y):
                continue
            tag = {"real": "Re N", "imag": "Im N", "abs": "|N|"}[p]
            (ln,) = ax.plot(c.amplitude, y, styles[p], label=f"{name}: {tag}", **kwargs)
            lines.append(ln)
    unit_a = curves[0].units.get("amplitude", "")
    unit_n = curves[0].units.get("N", "")
    ax.set_xlabel("amplitude A" + (f" ({unit_a})" if unit_a else ""))
    ax.set_ylabel("describing function N" + (f" ({unit_n})" if unit_n else ""))
    if logx:
        ax.set_xscale("log")
    ax.axhline(0.0, color="0.8", lw=0.6, zorder=0)
    legend = ax.legend() if lines else None
    if title:
        ax.set_title(title)
    return PlotHandle(lines, ax, fig, legend)
