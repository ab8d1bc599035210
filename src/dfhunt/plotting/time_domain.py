"""Plots of time-domain simulations (:class:`dfhunt.wheelset.time_domain.Simulation`)."""

from __future__ import annotations

import math

from .handle import PlotHandle, axes_grid, one_or_many, wrap_title

__all__ = ["simulation_plot"]


def simulation_plot(simulations, ax=None, *, labels=None, show_limits: bool = True,
                    **kwargs) -> PlotHandle:
    """Lateral displacement and yaw angle against time for one or more simulations.

    Parameters
    ----------
    simulations : Simulation or sequence of them
    ax : two matplotlib Axes (any array-like), optional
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
        ``axes`` shape ``(2, 1)``: ``y`` above ``psi``; ``lines[0, 0]`` and ``lines[1, 0]``
        their curves, one per simulation in order.
    """
    sims = one_or_many(simulations, "termination", "simulations", "Simulation")
    fig, grid = axes_grid(ax, (2, 1), what="y and psi", sharex=True, figsize=(7, 5))
    axes = grid[:, 0]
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
            axes[0].axhline(sgn * s0.max_amplitude, color="0.5", ls=":", lw=1,
                            label=f"validity limit \u00b1{s0.max_amplitude:.4g} {s0.units['y']}"
                            if sgn > 0 else None)
    axes[0].set_ylabel(f"lateral y [{s0.units['y']}]")
    axes[1].set_ylabel(f"yaw psi [{s0.units['psi']}]")
    axes[1].set_xlabel(f"time t [{s0.units['t']}]")
    title = f"V = {s0.speed:g} {s0.units['y']}/{s0.units['t']}"
    axes[0].set_title(wrap_title(title, s0.setting), fontsize=10)
    legend = axes[0].legend(fontsize="small")
    return PlotHandle(lines, grid, fig, legend)
