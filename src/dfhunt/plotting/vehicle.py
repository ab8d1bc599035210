"""Plots of a vehicle's exact orbits (:mod:`dfhunt.vehicle`): one period, and the branch in speed."""

from __future__ import annotations

import numpy as np

from .handle import PlotHandle, get_axes
from .orbits import by_stability

__all__ = ["vehicle_orbit_plot", "vehicle_branch_plot"]


def _lateral(coordinates) -> list:
    """``(state index, name)`` of every lateral displacement (``y_f``, ``y_1``, ...)."""
    return [(2 * i, q) for i, q in enumerate(coordinates) if q.startswith("y_")]


def vehicle_orbit_plot(orbit, ax=None, **kwargs) -> PlotHandle:
    """Every lateral displacement of a :class:`~dfhunt.vehicle.VehicleOrbit` over one period.

    Returns
    -------
    PlotHandle
        ``lines[0, 0]``: one line per lateral coordinate, in the vehicle's order.
    """
    fig, ax = get_axes(ax, figsize=(7, 4))
    o = orbit.orbit
    L, T = orbit.units["amplitude_" + orbit.lead], orbit.units["period"]
    lines = []
    for k, q in _lateral(orbit.coordinates):
        lines += ax.plot(o.time, o.states[k], label=q, **kwargs)
    ax.set_xlabel(f"time t [{T}]")
    ax.set_ylabel(f"lateral displacement [{L}]")
    state = "stable" if orbit.stable else "unstable"
    ax.set_title(f"{orbit.vehicle}: exact orbit at V = {orbit.speed:.6g} {orbit.units['speed']} "
                 f"({state}, max |mu| = {orbit.max_multiplier:.3g})", fontsize=10)
    legend = ax.legend(fontsize="small")
    return PlotHandle([[lines]], np.array([[ax]]), fig, legend)


def vehicle_branch_plot(branch, ax=None, **kwargs) -> PlotHandle:
    """Each lateral amplitude of a :class:`~dfhunt.vehicle.VehicleOrbitBranch` against speed.

    Solid where the orbits are stable, dashed where unstable (the bifurcation-diagram
    convention); one colour per lateral coordinate (leading wheelset first).

    Returns
    -------
    PlotHandle
        ``lines[0, 0]``: the curves, stable and unstable parts of each coordinate in turn.
    """
    fig, ax = get_axes(ax, figsize=(7, 4.5))
    if not branch.orbits:
        raise ValueError(f"the branch of {branch.vehicle!r} has no orbits to plot ({branch.end}).")
    first = branch.orbits[0]
    V, stable = branch.speeds, branch.stable
    lines = []
    order = sorted(_lateral(first.coordinates), key=lambda kq: kq[1] != first.lead)
    for i, (k, q) in enumerate(order):
        amp = np.array([o.amplitudes[q] for o in branch.orbits])
        lines += by_stability(ax, V, amp, stable, label=f"max |{q}|", color=f"C{i}", **kwargs)
    ax.set_xlabel(f"speed V [{branch.units['speed']}]")
    ax.set_ylabel(f"amplitude [{branch.units['amplitude_' + first.lead]}]")
    ax.set_title(f"{branch.vehicle}: exact orbits (Floquet stability)", fontsize=10)
    legend = ax.legend(fontsize="small")
    return PlotHandle([[lines]], np.array([[ax]]), fig, legend)
