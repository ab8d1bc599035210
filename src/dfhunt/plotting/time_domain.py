"""Plots of time-domain simulations (:class:`dfhunt.wheelset.time_domain.Simulation`)."""

from __future__ import annotations

import math

import numpy as np

from ._handle import PlotHandle, one_or_many

__all__ = ["simulation_plot"]


def simulation_plot(simulations, ax=None, *, labels=None, show_limits: bool = True,
                    **kwargs) -> PlotHandle:
    """Lateral displacement and yaw angle against time for one or more simulations.

    Parameters
    ----------
    simulations : Simulation or sequence of them
    ax : sequence of two matplotlib Axes, optional
        Axes for ``y`` and ``psi``; default a new figure with two stacked axes.
    labels : sequence of str, optional
        Legend labels (default: the initial lateral displacement).
    show_limits : bool, default True
        Draw the profile's validity limits ``+-max_amplitude`` on the ``y`` axes.
    **kwargs
        Passed to ``Axes.plot``.

    Returns
    -------
    PlotHandle
        ``lines[i]`` the artists of simulation ``i``; ``axes`` the two axes.
    """
    import matplotlib.pyplot as plt

    sims = one_or_many(simulations, "termination", "simulations", "Simulation")
    if ax is None:
        fig, axes = plt.subplots(2, 1, sharex=True, figsize=(7, 5))
    else:
        axes = np.ravel(ax)
        if axes.size != 2:
            raise ValueError(f"`ax` must hold two axes (y and psi); got {axes.size}.")
        fig = axes[0].figure
    lines = []
    for i, s in enumerate(sims):
        label = labels[i] if labels is not None else f"y(0) = {s.y[0]:.4g} {s.units['y']}"
        if s.termination == "left-profile":
            label += f" (left the profile at t = {s.event_time:.3g} {s.units['t']})"
        l1 = axes[0].plot(s.t, s.y, label=label, **kwargs)
        l2 = axes[1].plot(s.t, s.psi, color=l1[0].get_color(), **kwargs)
        lines.append(l1 + l2)
    s0 = sims[0]
    if show_limits and math.isfinite(s0.max_amplitude):
        for sgn in (1, -1):
            axes[0].axhline(sgn * s0.max_amplitude, color="0.5", ls=":", lw=1)
    axes[0].set_ylabel(f"lateral y [{s0.units['y']}]")
    axes[1].set_ylabel(f"yaw psi [{s0.units['psi']}]")
    axes[1].set_xlabel(f"time t [{s0.units['t']}]")
    axes[0].set_title(f"V = {s0.speed:g} {s0.units['y']}/{s0.units['t']}")
    legend = axes[0].legend(fontsize="small")
    out = np.empty(len(lines), dtype=object)
    out[:] = lines
    return PlotHandle(lines=out, axes=np.asarray(axes), figure=fig, legend=legend)
