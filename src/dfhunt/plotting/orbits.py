"""Plots of exact periodic orbits, orbit branches and the describing-function accuracy table."""

from __future__ import annotations

import numpy as np

from ._handle import PlotHandle, get_axes, one_or_many

__all__ = ["orbit_plot", "orbits_plot", "branch_plot", "accuracy_plot"]

#: Line style of stable / unstable cycles (the bifurcation-diagram convention).
STABILITY_STYLE = {True: "-", False: "--"}


def _objects(x):
    out = np.empty(len(x), dtype=object)
    out[:] = x
    return out


def orbit_plot(orbits, ax=None, **kwargs) -> PlotHandle:
    """Orbits in the ``(y, psi)`` plane (solid stable, dashed unstable).

    Parameters
    ----------
    orbits : WheelsetOrbit or sequence of them
    ax : matplotlib Axes, optional
    **kwargs
        Passed to ``Axes.plot``.

    Returns
    -------
    PlotHandle
    """
    orbits = one_or_many(orbits, "floquet_multipliers", "orbits", "WheelsetOrbit")
    fig, ax = get_axes(ax)
    lines = []
    for o in orbits:
        kind = "stable" if o.stable else "unstable"
        lbl = f"V={o.speed:.5g}, Y={o.amplitude:.4g} {o.units['y']} ({kind})"
        y = np.append(o.y, o.y[:1])
        psi = np.append(o.psi, o.psi[:1])
        lines.append(ax.plot(y, psi, ls=STABILITY_STYLE[bool(o.stable)], label=lbl, **kwargs))
    u = orbits[0].units
    ax.set_xlabel(f"lateral y [{u['y']}]")
    ax.set_ylabel(f"yaw psi [{u['psi']}]")
    legend = ax.legend(fontsize="small")
    return PlotHandle(lines=_objects(lines), axes=np.array([ax]), figure=fig, legend=legend)


def orbits_plot(result, ax=None, **kwargs) -> PlotHandle:
    """All orbits of a :class:`~dfhunt.wheelset.orbits.WheelsetOrbits` in the ``(y, psi)`` plane."""
    if not len(result):
        fig, ax = get_axes(ax)
        ax.set_title(f"no periodic orbit at V = {result.speed:g}")
        return PlotHandle(lines=_objects([]), axes=np.array([ax]), figure=fig)
    return orbit_plot(list(result.orbits), ax=ax, **kwargs)


def branch_plot(branches, ax=None, *, predictions=None, labels=None, **kwargs) -> PlotHandle:
    """Bifurcation diagram: amplitude of the exact orbits against speed.

    Parameters
    ----------
    branches : SpeedBranch or sequence of them
    ax : matplotlib Axes, optional
    predictions : mapping label -> (speed, amplitude, stable) arrays, optional
        Describing-function curves to overlay (e.g. ``CriticalSpeedCurve``
        columns ``V_cr``, ``Y1``).
    labels : sequence of str, optional
    **kwargs
        Passed to ``Axes.plot``.

    Returns
    -------
    PlotHandle
    """
    branches = one_or_many(branches, "stop_reasons", "branches", allow_empty=True)
    fig, ax = get_axes(ax)
    lines = []
    for i, b in enumerate(branches):
        lbl = labels[i] if labels is not None else "exact orbits"
        arts = []
        st = np.asarray(b.stable, dtype=bool)
        for flag in (True, False):
            # connect neighbours across a stability change
            m = st == flag
            m = m | np.r_[m[1:], False] | np.r_[False, m[:-1]]
            v = np.where(m, b.amplitude, np.nan)
            arts += ax.plot(b.speed, v, ls=STABILITY_STYLE[flag], color="k",
                            label=f"{lbl} ({'stable' if flag else 'unstable'})", **kwargs)
        lines.append(arts)
    for name, (V, Y, stable) in (predictions or {}).items():
        st = np.asarray(stable, dtype=bool)
        lines.append(ax.plot(np.where(st, V, np.nan), Y, label=f"{name} (stable)")
                     + ax.plot(np.where(~st, V, np.nan), Y, ls="--", label=f"{name} (unstable)"))
    if branches:
        u = branches[0].units
        ax.set_xlabel(f"speed V [{u['speed']}]")
        ax.set_ylabel(f"amplitude max|y| [{u['amplitude']}]")
    legend = ax.legend(fontsize="small")
    return PlotHandle(lines=_objects(lines), axes=np.array([ax]), figure=fig, legend=legend)


def accuracy_plot(table, ax=None, **kwargs) -> PlotHandle:
    """Exact and predicted amplitudes against speed, and the relative amplitude errors.

    Parameters
    ----------
    table : DFAccuracyTable
    ax : sequence of two matplotlib Axes, optional
    **kwargs
        Passed to ``Axes.plot``.

    Returns
    -------
    PlotHandle
    """
    import matplotlib.pyplot as plt

    if ax is None:
        fig, axes = plt.subplots(2, 1, sharex=True, figsize=(7, 6))
    else:
        axes = np.ravel(ax)
        if axes.size != 2:
            raise ValueError(f"`ax` must hold two axes; got {axes.size}.")
        fig = axes[0].figure
    u = table.units
    lines = []
    markers = {True: "o", False: "s"}
    for flag in (True, False):
        m = table.stable == flag
        kind = "stable" if flag else "unstable"
        lines.append(axes[0].plot(table.speed[m], table.amplitude[m], markers[flag], color="k",
                                  mfc="none", label=f"exact orbit ({kind})", **kwargs))
        for v in table.variants:
            lines.append(axes[0].plot(table.speed[m], table.predicted_amplitude[v][m],
                                      markers[flag], ms=4, label=f"DF '{v}' ({kind})", **kwargs))
            lines.append(axes[1].plot(table.speed[m], 100 * table.amplitude_error[v][m],
                                      markers[flag], ms=4, label=f"'{v}' ({kind})", **kwargs))
    axes[1].axhline(0.0, color="0.5", lw=1)
    axes[0].set_ylabel(f"amplitude [{u['amplitude']}]")
    axes[1].set_ylabel("amplitude error [%]")
    axes[1].set_xlabel(f"speed V [{u['speed']}]")
    legend = axes[0].legend(fontsize="x-small", ncol=2)
    axes[1].legend(fontsize="x-small", ncol=2)
    return PlotHandle(lines=_objects(lines), axes=np.asarray(axes), figure=fig, legend=legend)
