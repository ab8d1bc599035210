"""Plots of periodic orbits (engine and wheelset), orbit branches and the describing-function accuracy table."""

from __future__ import annotations

import numpy as np

from .handle import PlotHandle, axes_grid, get_axes, one_or_many, wrap_title

__all__ = ["orbit_plot", "orbits_plot", "branch_plot", "accuracy_plot", "periodic_orbit_plot", "by_stability",
           "orbit_branch_plot", "STABILITY_STYLE", "orbit_analysis_plot"]

#: Line style of stable / unstable cycles (the bifurcation-diagram convention).
STABILITY_STYLE = {True: "-", False: "--"}


def by_stability(ax, x, y, stable, **kwargs) -> list:
    """``y`` against ``x`` solid where ``stable``, dashed elsewhere, joined across a change."""
    st = np.asarray(stable, dtype=bool)
    out = []
    label = kwargs.pop("label", None)
    for flag in (True, False):
        m = st == flag
        if not m.any():
            continue
        m = m | np.r_[m[1:], False] | np.r_[False, m[:-1]]  # connect neighbours across a change
        kind = "stable" if flag else "unstable"
        ym = np.where(m, y, np.nan)
        fin = np.isfinite(ym) & np.isfinite(np.asarray(x, dtype=float))
        alone = fin & ~np.r_[False, fin[:-1]] & ~np.r_[fin[1:], False]
        kw = dict(kwargs)
        if alone.any():  # a line through one point draws nothing: mark the isolated points
            kw.setdefault("marker", "o" if flag else "s")
            kw.setdefault("ms", 4)
            kw.setdefault("markevery", [int(i) for i in np.flatnonzero(alone)])
            if not flag:
                kw.setdefault("mfc", "none")
        out += ax.plot(x, ym, ls=STABILITY_STYLE[flag],
                       label=f"{label} ({kind})" if label else kind, **kw)
    return out


def periodic_orbit_plot(orbit, ax=None, *, phase=None, components=None, labels=None,
                        **kwargs) -> PlotHandle:
    """One period of a :class:`~dfhunt.engine.periodic.PeriodicOrbit` (solid stable, dashed not).

    Parameters
    ----------
    orbit : PeriodicOrbit
    ax : matplotlib Axes, optional
    phase : (int, int), optional
        Draw state component ``phase[1]`` against ``phase[0]`` (a closed curve) instead of
        the time histories.
    components : sequence of int, optional
        State components drawn against time (default all).
    labels : sequence of str, optional
        Names of the state components (default ``x0, x1, ...``).
    **kwargs
        Passed to ``Axes.plot``.

    Returns
    -------
    PlotHandle
        ``axes`` shape ``(1, 1)``.
    """
    n = orbit.states.shape[0]
    names = list(labels) if labels is not None else [f"x{k}" for k in range(n)]
    if len(names) != n:
        raise ValueError(f"`labels` needs one name per state component ({n}); got {len(names)}.")
    fig, ax = get_axes(ax)
    ls = STABILITY_STYLE[bool(orbit.stable)]
    status = ("stable" if orbit.stable else "unstable") if orbit.converged else "not converged"
    p = "" if orbit.parameter is None else f", parameter {orbit.parameter:.6g}"
    lines = []
    if phase is not None:
        i, j = (int(k) for k in phase)
        for k in (i, j):
            if not 0 <= k < n:
                raise ValueError(f"`phase` components must be in 0..{n - 1}; got {phase!r}.")
        x = np.append(orbit.states[i], orbit.states[i][:1])
        y = np.append(orbit.states[j], orbit.states[j][:1])
        lines += ax.plot(x, y, ls=ls, label=f"T = {orbit.period:.6g}{p}", **kwargs)
        ax.set_xlabel(names[i])
        ax.set_ylabel(names[j])
    else:
        comps = range(n) if components is None else [int(k) for k in components]
        for k in comps:
            if not 0 <= k < n:
                raise ValueError(f"`components` must be in 0..{n - 1}; got {k}.")
            lines += ax.plot(orbit.time, orbit.states[k], ls=ls, label=names[k], **kwargs)
        ax.set_xlabel("time t (time unit of the system)")
        ax.set_ylabel("state")
    ax.set_title(f"periodic orbit: T = {orbit.period:.6g}{p} ({status}, "
                 f"max |mu| = {orbit.max_nontrivial_modulus:.4g})", fontsize=10)
    ax.grid(True, alpha=0.3)
    legend = ax.legend(fontsize="small")
    return PlotHandle(lines, ax, fig, legend)


def orbit_branch_plot(branch, ax=None, *, component=None, label=None, **kwargs) -> PlotHandle:
    """A family of periodic orbits (:class:`~dfhunt.engine.periodic.OrbitBranch`) against its parameter.

    Parameters
    ----------
    branch : OrbitBranch
    ax : matplotlib Axes, optional
    component : int, optional
        Draw ``max |x_component|`` of every orbit (:meth:`~dfhunt.engine.periodic.orbit.OrbitBranch.max_abs`) instead of
        the period.
    label : str, optional
    **kwargs
        Passed to ``Axes.plot``.

    Returns
    -------
    PlotHandle
        Solid where the orbits are Floquet-stable, dashed where not; ``axes`` ``(1, 1)``.
    """
    fig, ax = get_axes(ax)
    if component is None:
        y, what = branch.periods, "period T (time unit of the system)"
    else:
        y, what = branch.max_abs(int(component)), f"max |x{int(component)}| (state unit)"
    lines = by_stability(ax, branch.parameters, y, branch.stable,
                          label=label or f"{branch.method} continuation", color="k", **kwargs)
    ax.set_xlabel("parameter")
    ax.set_ylabel(what)
    ax.set_title(f"{len(branch)} orbits; stopped: {branch.stop_reason}", fontsize=10)
    ax.grid(True, alpha=0.3)
    legend = ax.legend(fontsize="small") if lines else None
    return PlotHandle(lines, ax, fig, legend)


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
    settings = {o.setting for o in orbits}
    if len(settings) == 1 and orbits[0].setting:
        ax.set_title(wrap_title(orbits[0].setting), fontsize=10)
    legend = ax.legend(fontsize="small")
    return PlotHandle(lines, ax, fig, legend)


def orbits_plot(result, ax=None, **kwargs) -> PlotHandle:
    """All orbits of a :class:`~dfhunt.wheelset.orbits.WheelsetOrbits` in the ``(y, psi)`` plane."""
    if not len(result):
        fig, ax = get_axes(ax)
        ax.set_title(f"no periodic orbit at V = {result.speed:g}")
        return PlotHandle([], ax, fig)
    return orbit_plot(list(result.orbits), ax=ax, **kwargs)


def orbit_analysis_plot(analysis, ax=None, **kwargs) -> PlotHandle:
    """An :class:`~dfhunt.studies.orbits.OrbitAnalysis`: its branch (amplitude against speed,
    :meth:`SpeedBranch.plot`) when it followed one, else its orbits in the ``(y, psi)`` plane
    (:func:`orbit_plot`); an empty axes saying so when it found none."""
    if analysis.branch is not None:
        return analysis.branch.plot(ax=ax, **kwargs)
    if not analysis.orbits:
        fig, ax = get_axes(ax)
        ax.set_title("no periodic orbit at V = " + ", ".join(f"{v:g}" for v in analysis.speeds))
        return PlotHandle([], ax, fig)
    return orbit_plot(list(analysis.orbits), ax=ax, **kwargs)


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
        # on top of the DF curves (zorder): where they agree the exact orbits would be hidden
        lines += by_stability(ax, b.speed, b.amplitude, b.stable, label=lbl, color="k", zorder=3,
                               **kwargs)
    for name, (V, Y, stable) in (predictions or {}).items():
        st = np.asarray(stable, dtype=bool)
        for flag, ls, kind in ((True, "-", "stable"), (False, "--", "unstable")):
            v = np.where(st == flag, V, np.nan)
            drawn = np.isfinite(v) & np.isfinite(np.asarray(Y, dtype=float))
            lines += ax.plot(v, Y, ls=ls, label=f"{name} ({kind})" if drawn.any() else "_nolegend_")
    if branches:
        u = branches[0].units
        ax.set_xlabel(f"speed V [{u['speed']}]")
        ax.set_ylabel(f"amplitude max|y| [{u['amplitude']}]")
        if branches[0].setting:
            ax.set_title(wrap_title(branches[0].setting), fontsize=10)
    legend = ax.legend(fontsize="small")
    return PlotHandle(lines, ax, fig, legend)


def accuracy_plot(table, ax=None, **kwargs) -> PlotHandle:
    """Exact and predicted amplitudes against speed, and the relative amplitude errors.

    Parameters
    ----------
    table : DFComparison (a DFAccuracyTable, ...)
    ax : two matplotlib Axes (any array-like), optional
    **kwargs
        Passed to ``Axes.plot``.

    Returns
    -------
    PlotHandle
    """
    fig, grid = axes_grid(ax, (2, 1), what="amplitudes and errors", sharex=True, figsize=(7, 6))
    axes = grid[:, 0]
    u = getattr(table, "units", {}) or {}
    lines, missing = [], []
    markers = {True: "o", False: "s"}
    for flag in (True, False):
        m = table.stable == flag
        kind = "stable" if flag else "unstable"
        lines.append(axes[0].plot(table.speed[m], table.amplitude[m], markers[flag], color="k",
                                  mfc="none", label=_if_any(table.amplitude[m], f"exact orbit ({kind})"),
                                  **kwargs))
        for v in table.variants:
            pred = table.predicted_amplitude[v][m]
            lines.append(axes[0].plot(table.speed[m], pred, markers[flag], ms=4,
                                      label=_if_any(pred, f"DF '{v}' ({kind})"), **kwargs))
            err = 100 * table.amplitude_error[v][m]
            lines.append(axes[1].plot(table.speed[m], err, markers[flag], ms=4,
                                      label=_if_any(err, f"'{v}' ({kind})"), **kwargs))
            if m.any() and not np.isfinite(pred).any():
                missing.append(f"'{v}' ({kind})")
    axes[1].axhline(0.0, color="0.5", lw=1)
    axes[0].set_ylabel(f"amplitude [{u.get('amplitude', '')}]")
    axes[1].set_ylabel("amplitude error [%]")
    axes[1].set_xlabel(f"speed V [{u.get('speed', '')}]")
    if table.setting:
        axes[0].set_title(wrap_title(table.setting), fontsize=10)
    legend = axes[0].legend(fontsize="x-small", ncol=2)
    if any(ln.get_label()[:1] != "_" for ln in axes[1].lines):
        axes[1].legend(fontsize="x-small", ncol=2)
    if missing:  # the legend lists only what is drawn; say what the DF did not predict
        lines.append(axes[1].text(0.02, 0.04, "no DF cycle at these speeds: " + ", ".join(missing),
                                  transform=axes[1].transAxes, fontsize="x-small", color="0.3"))
    return PlotHandle(lines, grid, fig, legend)


def _if_any(values, label: str) -> str:
    """``label``, or ``'_nolegend_'`` when ``values`` has no finite entry (nothing is drawn)."""
    return label if np.isfinite(np.asarray(values, dtype=float)).any() else "_nolegend_"
