"""Plots of a vehicle: its describing-function bifurcation diagram (every wheelset's and the frame's
amplitude against speed), its parameter study, and its exact orbits (one period, the branch in speed)."""

from __future__ import annotations

import numpy as np

from .handle import PlotHandle, get_axes, wrap_title
from .labels import point_label, repel_labels
from .orbits import by_stability

__all__ = ["vehicle_bifurcation_plot", "vehicle_study_plot", "vehicle_orbit_plot", "vehicle_branch_plot",
           "vehicle_analysis_plot"]

#: Title of a vehicle's diagram, followed by its setting (vehicle, profile, flange).
VEHICLE_BIFURCATION_TITLE = "Hunting limit cycles of a vehicle"


def vehicle_bifurcation_plot(diagram, ax=None, *, coordinates=None, annotate: bool = True, **kwargs):
    """Draw a :class:`~dfhunt.vehicle.VehicleBifurcationDiagram`.

    One curve per lateral coordinate (every wheelset, then the bodies), stable solid and unstable
    dashed; the Hopf point, the folds and the lowest speed are marked on the leading wheelset's
    curve.

    Parameters
    ----------
    diagram : VehicleBifurcationDiagram
    ax : matplotlib Axes, optional
    coordinates : sequence of str, optional
        The lateral coordinates drawn (default every ``y_*``: wheelsets first).
    annotate : bool, default True
        Label the Hopf point, folds and lowest speed.
    **kwargs
        Passed to ``ax.plot``.

    Returns
    -------
    PlotHandle
    """
    fig, ax = get_axes(ax)
    v = diagram.vehicle
    L, S = diagram.units.get("amplitude", ""), diagram.units.get("speed", "")
    if coordinates is None:
        wheel = [f"y_{w.name}" for w in v.wheelsets]
        coordinates = wheel + [q for q in v.coordinates if q.startswith("y_") and q not in wheel]
    lines = []
    for q in coordinates:
        amp = diagram.coordinate_amplitude(q)
        colour = None
        for b in range(int(diagram.branch.max()) + 1 if diagram.branch.size else 0):
            m = diagram.branch == b
            stable = bool(diagram.stable[m][0])
            label = f"{q}, {'stable' if stable else 'unstable'}"
            if any(ln.get_label() == label for ln in lines):
                label = None
            kw = dict(kwargs, color=colour) if colour is not None else dict(kwargs)
            (ln,) = ax.plot(diagram.speed[m], amp[m], ls="-" if stable else "--", label=label, **kw)
            colour = ln.get_color()
            lines.append(ln)
    c = lines[0].get_color() if lines else "k"
    marks = []
    if np.isfinite(diagram.hopf_speed):
        lines += ax.plot([diagram.hopf_speed], [0.0], "o", color=c, mfc="white")
        marks.append((diagram.hopf_speed, 0.0, f"Hopf {diagram.hopf_speed:.2f} {S} ({diagram.hopf_kind})",
                      (-6, 6), "right"))
    for f in diagram.folds:
        lines += ax.plot([f.speed], [f.amplitude], "s", color=c, ms=5)
        marks.append((f.speed, f.amplitude, f"fold {f.speed:.2f} {S}", (6, 4), "left"))
    low = diagram.lowest_speed
    if np.isfinite(low) and diagram.lowest_speed_at == "validity limit":
        lines += ax.plot([low], [diagram.lowest_speed_amplitude], "v", color=c, ms=5)
        marks.append((low, diagram.lowest_speed_amplitude, f"lowest {low:.2f} {S}", (6, -10), "left"))
    end_v = float(getattr(diagram.speeds, "balance_end_speed", np.nan))
    if np.isfinite(end_v):  # the balance ends inside the validity (not a speed): say where
        end_y = float(diagram.speeds.balance_end_amplitude)
        lines += ax.plot([end_v], [end_y], ">", color=c, ms=5)
        marks.append((end_v, end_y, f"balance ends {end_v:.2f} {S}", (-6, 8), "right"))
    for b in diagram.lateral_blocks:
        clearance = getattr(b, "clearance", None)
        if clearance is not None and np.isfinite(clearance):
            ax.axhline(clearance, color="0.4", lw=0.8, ls="-.", label=f"flange clearance {clearance:g} {L}")
    ax.set_xlabel(f"speed V [{S}]")
    ax.set_ylabel(f"limit-cycle amplitude [{L}]")
    ax.set_title(wrap_title(VEHICLE_BIFURCATION_TITLE, diagram.setting), fontsize=10)
    legend = ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.12), ncol=2, fontsize=8, frameon=False)
    if annotate:
        for x, y, text, offset, ha in marks:
            lines.append(point_label(ax, (x, y), text, offset=offset, ha=ha, fontsize=8, color=c))
        repel_labels(ax)
    return PlotHandle(lines, ax, fig, legend)


def vehicle_study_plot(study, ax=None, **kwargs):
    """Hopf, fold and lowest speeds of a :class:`~dfhunt.studies.vehicle_study.VehicleParameterStudy`
    against its first varied parameter (a missing fold speed, e.g. at a balance end, is a gap).

    Returns
    -------
    PlotHandle
    """
    fig, ax = get_axes(ax)
    name = study.varied[0]
    x = np.asarray(study.values[name], dtype=float)
    order = np.argsort(x, kind="stable")
    S = study.units.get("hopf_speed", "")
    lines = []
    for key, style, label in (("hopf_speed", "o-", "Hopf (linear critical speed)"),
                              ("fold_speed", "s--", "fold speed (highest with a cycle)"),
                              ("lowest_speed", "v-.", "lowest speed with a cycle")):
        (ln,) = ax.plot(x[order], np.asarray(getattr(study, key), dtype=float)[order], style,
                        label=label, **kwargs)
        lines.append(ln)
    unit = study.units.get(name, "")
    ax.set_xlabel(f"{name} [{unit}]" if unit else name)
    ax.set_ylabel(f"speed [{S}]")
    ax.set_title(wrap_title("Hunting speeds of a vehicle", f"{study.vehicle}, varying {name}"), fontsize=10)
    legend = ax.legend(fontsize=8)
    return PlotHandle(lines, ax, fig, legend)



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
    convention), a dot at each computed orbit; one colour per lateral coordinate (leading
    wheelset first).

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
        # the computed orbits themselves: the curves join them, the dots say where they are
        ax.plot(V, amp, ".", color=f"C{i}", ms=3, label=f"{len(V)} orbits computed" if i == 0 else None)
    ax.set_xlabel(f"speed V [{branch.units['speed']}]")
    ax.set_ylabel(f"amplitude [{branch.units['amplitude_' + first.lead]}]")
    ax.set_title(f"{branch.vehicle}: exact orbits (Floquet stability)", fontsize=10)
    legend = ax.legend(fontsize="small")
    return PlotHandle([[lines]], np.array([[ax]]), fig, legend)


def vehicle_analysis_plot(analysis, fig=None) -> PlotHandle:
    """One panel per diagram of a :class:`~dfhunt.studies.VehicleAnalysis`
    (:func:`vehicle_bifurcation_plot`), each titled with its conicity describing function.

    Parameters
    ----------
    analysis : VehicleAnalysis
    fig : matplotlib Figure, optional
        An empty figure to draw on (default a new one, 6.5 x 5.5 in per panel).

    Returns
    -------
    PlotHandle
        ``axes[0, k]``: the k-th diagram.
    """
    import matplotlib.pyplot as plt

    from .labels import refresh_labels

    n = len(analysis.diagrams)
    if fig is None:
        fig = plt.figure(figsize=(6.5 * n, 5.5))
    axes = fig.subplots(1, n, squeeze=False)
    lines = []
    for d, ax in zip(analysis.diagrams, axes[0]):
        lines.append(d.plot(ax=ax).artists())
        ax.set_title(f"{ax.get_title()}\n({d.conicity_df} conicity DF)", fontsize=9)
    fig.tight_layout()
    refresh_labels(fig)  # the layout moved the lines under the labels placed before it
    return PlotHandle(lines, axes, fig)
