"""Plots of parameter studies and of the stability assessment (matplotlib imported lazily).

* :func:`family_plot` — a column of a family of critical-speed curves against ``Y1``,
  one curve per member (:class:`~dfhunt.wheelset.closed_form.CriticalSpeedCurve` of a family);
* :func:`bifurcation_family_plot` — ``V(Y1)`` of every member of a
  :class:`~dfhunt.wheelset.family_diagrams.BifurcationFamily`, stable solid, unstable
  dashed, folds marked;
* :func:`study_family_plot` — the same for a
  :class:`~dfhunt.studies.parameter_studies.ParameterStudy` (the report's Figures 6-4 to 6-6);
* :func:`study_peak_plot` — the peak (fold), Hopf and lowest speeds against the varied
  parameter (the report's Figure 6-7);
* :func:`assessment_plot` — the bifurcation diagrams of an assessment with every reported
  speed marked and labelled in a column beside the axes (labels never overlap).
"""

from __future__ import annotations

import math

import numpy as np

from .._validation import check_choice
from .handle import PlotHandle, get_axes

__all__ = ["family_plot", "bifurcation_family_plot", "study_family_plot", "study_peak_plot",
           "assessment_plot", "member_label", "ASSESSMENT_LABEL_GAP"]

#: Smallest vertical distance between two labels of :func:`assessment_plot` (axes fraction).
ASSESSMENT_LABEL_GAP = 0.075
#: A parameter axis spanning more than this ratio is drawn logarithmically by default.
LOG_RATIO = 20.0
#: Names of the speeds of a study, for legends.
SPEED_LABELS = {
    "fold_speed": "peak critical speed (fold: highest speed with a cycle)",
    "hopf_speed": "linear critical speed (Hopf, $Y_1 \\to 0$)",
    "lowest_speed": "lowest speed with a cycle",
}
_STYLES = {"fold_speed": "-", "hopf_speed": "--", "lowest_speed": ":"}


def member_label(params, index, names=None, units=None) -> str:
    """``'k_y = 2000 lbf/ft'`` (joined by commas) for member ``index`` of a parameter family."""
    names = params.varied if names is None else names
    parts = []
    for n in names:
        v = float(params.values_of(n)[index])
        unit = (units or {}).get(n, params.unit_of(n))
        parts.append(f"{n} = {v:g} {unit}".rstrip())
    return ", ".join(parts)


def family_plot(curve, quantity: str = "V_cr", ax=None, *, show_invalid: bool = False, **kwargs):
    """One curve per member of a family of critical-speed curves, ``quantity`` against ``Y1``.

    Parameters
    ----------
    curve : CriticalSpeedCurve
        Of a parameter family (``curve.is_family``).
    quantity : str, default 'V_cr'
    ax : matplotlib Axes, optional
    show_invalid : bool, default False
        Passed to :func:`dfhunt.plotting.curves.critical_speed_plot`.

    Returns
    -------
    PlotHandle
    """
    from .curves import critical_speed_plot

    members = [curve.member(idx) for idx in np.ndindex(*curve.params.shape)]
    labels = [member_label(curve.params, idx) for idx in np.ndindex(*curve.params.shape)]
    return critical_speed_plot(members, quantity, ax=ax, labels=labels, show_invalid=show_invalid,
                               **kwargs)


def _curve_family(ax, params, amplitude, speed, stable, fold_v, fold_y, names, units, kwargs):
    """Draw ``speed`` (S + (n,)) against ``amplitude``, one colour per member; returns the lines."""
    import matplotlib.pyplot as plt

    lines = []
    cmap = plt.get_cmap("viridis")
    n = max(params.size, 1)
    for k, idx in enumerate(np.ndindex(*params.shape)):
        color = cmap(k / max(n - 1, 1))
        v = np.asarray(speed[idx], dtype=float)
        st = np.asarray(stable[idx], dtype=bool)
        up = np.where(st, v, np.nan)
        down = np.where(~st, v, np.nan)
        # join the stable and unstable parts at their boundaries
        edge = np.flatnonzero(np.diff(st.astype(int)) != 0)
        for e in edge:
            up[e + 1] = v[e + 1] if not st[e + 1] else up[e + 1]
            down[e] = v[e] if st[e] else down[e]
        (a,) = ax.plot(amplitude, up, "-", color=color, label=member_label(params, idx, names, units),
                       **kwargs)
        (b,) = ax.plot(amplitude, down, "--", color=color, **kwargs)
        group = [a, b]
        if fold_v is not None and np.isfinite(fold_v[idx]):
            (m,) = ax.plot([fold_y[idx]], [fold_v[idx]], "o", color=color, ms=4)
            group.append(m)
        lines.append(group)
    return lines


def bifurcation_family_plot(family, ax=None, **kwargs) -> PlotHandle:
    """``V(Y1)`` of every member of a :class:`~dfhunt.wheelset.family_diagrams.BifurcationFamily`.

    Stable rows solid, unstable dashed, the peak (``fold_speed``) of each member marked.
    """
    fig, ax = get_axes(ax)
    lines = _curve_family(ax, family.params, family.amplitude, family.speed, family.stable,
                          family.fold_speed, family.fold_amplitude, None, family.units, kwargs)
    preset = getattr(family.params, "name", "") or "wheelset"
    prof = getattr(family.profile, "name", "") if hasattr(family, "profile") else ""
    _finish_family(ax, family.units, f"{preset}{' on ' + prof if prof else ''}: closed-form "
                                     f"bifurcation diagrams, {family.conicity_df} DF")
    return PlotHandle(np.array(lines, dtype=object), np.array([[ax]]), fig, ax.get_legend())


def _creep_suffix(result) -> str:
    """``', creep she:0.3'`` for a result with a saturating creep law, else ``''``."""
    creep = getattr(result, "creep", None)
    return f", creep {creep.label}" if creep is not None and creep.law.saturates else ""


def _finish_family(ax, units, title):
    """Labels, title and a legend whose first entries say what the styles mean."""
    from matplotlib.lines import Line2D

    ax.set_xlabel(f"limit-cycle amplitude $Y_1$ [{units.get('amplitude', '')}]")
    ax.set_ylabel(f"critical speed $V_{{cr}}$ [{units.get('speed', units.get('fold_speed', ''))}]")
    ax.set_title(title, fontsize="medium")
    ax.grid(True, alpha=0.3)
    handles, labels = ax.get_legend_handles_labels()
    key = [Line2D([], [], color="0.3", ls="-"), Line2D([], [], color="0.3", ls="--"),
           Line2D([], [], color="0.3", ls="none", marker="o", ms=4)]
    key_labels = ["solid: stable cycles", "dashed: unstable cycles", "dot: fold (peak speed)"]
    # below the axes: inside, a legend of one entry per member covers the curves wherever it goes
    ax.legend(key + handles, key_labels + labels, fontsize="x-small", loc="upper center",
              bbox_to_anchor=(0.5, -0.12), ncol=3, frameon=False)


def study_family_plot(study, ax=None, **kwargs) -> PlotHandle:
    """``V_cr`` against ``Y1``, one curve per value of a :class:`~dfhunt.studies.ParameterStudy`.

    The report's Figures 6-4 to 6-6: stable parts solid, unstable dashed, each curve's
    peak (the refined fold) marked.
    """
    fig, ax = get_axes(ax)
    lines = _curve_family(ax, study.params, study.amplitude, study.speed, study.stable,
                          study.fold_speed, study.fold_amplitude, study.varied, study.units, kwargs)
    prof = getattr(study.profile, "name", "")
    preset = getattr(study.params, "name", "") or "wheelset"
    _finish_family(ax, study.units, f"{preset} on {prof}: {', '.join(study.varied)} varied "
                                    f"({study.conicity_df} DF, {study.method}{_creep_suffix(study)})")
    return PlotHandle(np.array(lines, dtype=object), np.array([[ax]]), fig, ax.get_legend())


def study_peak_plot(study, ax=None, *, speeds=("fold_speed", "hopf_speed", "lowest_speed"),
                    parameter: str | None = None, logx: bool | None = None, **kwargs) -> PlotHandle:
    """The speeds of every member against the varied parameter (the report's Figure 6-7).

    Parameters
    ----------
    study : ParameterStudy
    ax : matplotlib Axes, optional
    speeds : sequence of str
        Any of ``'fold_speed'`` (the peak of ``V_cr(Y1)``), ``'hopf_speed'``, ``'lowest_speed'``.
    parameter : str, optional
        The varied field on the x axis (default: the first).  For a grid, one line per
        combination of the other axes.
    logx : bool, optional
        Logarithmic x axis (default: when the values span more than :data:`LOG_RATIO`).

    Returns
    -------
    PlotHandle
    """
    import matplotlib.pyplot as plt

    speeds = [check_choice(s, {k: k for k in SPEED_LABELS}, "speed") for s in speeds]
    name = study.varied[0] if parameter is None else parameter
    x_all = study.values(name)
    fig, ax = get_axes(ax)
    lines = []
    if study.grid and len(study.shape) > 1:
        axis = study.varied.index(name)
        xs = np.moveaxis(x_all, axis, -1).reshape(-1, study.shape[axis])
        groups = [(np.moveaxis(np.asarray(getattr(study, s)), axis, -1).reshape(-1, study.shape[axis]), s)
                  for s in speeds]
        others = [n for n in study.varied if n != name]
        first = np.moveaxis(np.stack([study.values(n) for n in others], -1), axis, -2)
        first = first.reshape(-1, study.shape[axis], len(others))[:, 0, :]
        cmap = plt.get_cmap("viridis")
        for g in range(xs.shape[0]):
            lab = ", ".join(f"{n} = {first[g, j]:g} {study.units.get(n, '')}" for j, n in enumerate(others))
            color = cmap(g / max(xs.shape[0] - 1, 1))
            for arr, s in groups:
                (ln,) = ax.plot(xs[g], arr[g], _STYLES[s], marker="o", ms=3, color=color,
                                label=f"{lab}: {s.replace('_', ' ')}", **kwargs)
                lines.append([ln])
    else:
        x = np.ravel(x_all)
        for s in speeds:
            (ln,) = ax.plot(x, np.ravel(getattr(study, s)), _STYLES[s], marker="o", ms=4,
                            label=SPEED_LABELS[s], **kwargs)
            lines.append([ln])
    finite = x_all[np.isfinite(x_all)]
    if logx is None:
        logx = finite.size > 1 and finite.min() > 0 and finite.max() / finite.min() > LOG_RATIO
    if logx:
        ax.set_xscale("log")
    others = [n for n in study.varied if n != name and not (study.grid and len(study.shape) > 1)]
    xlabel = f"{name} [{study.units.get(name, '')}]"
    if others:
        xlabel += " (with " + ", ".join(others) + " varied alongside)"
    ax.set_xlabel(xlabel)
    ax.set_ylabel(f"speed [{study.units['fold_speed']}]")
    ax.set_title(f"{getattr(study.profile, 'name', '')}: speeds against {name} "
                 f"({study.conicity_df} DF{_creep_suffix(study)})", fontsize="medium")
    ax.grid(True, alpha=0.3, which="both")
    ax.legend(fontsize="x-small", loc="best")
    return PlotHandle(np.array(lines, dtype=object), np.array([[ax]]), fig, ax.get_legend())


#: ``gid`` of the labels of the assessment plot's column right of the axes (outside by design).
MARGIN_LABEL_GID = "dfhunt-margin-label"


def _spread(targets, lo=0.04, hi=0.96, gap=ASSESSMENT_LABEL_GAP):
    """Label heights (axes fraction) near ``targets``, in their order, at least ``gap`` apart.

    Sorted top to bottom, pushed down where they crowd, then shifted back inside
    ``[lo, hi]``; if they cannot fit the gap shrinks to share the height evenly.
    """
    t = np.asarray(targets, dtype=float)
    n = t.size
    if n == 0:
        return t
    gap = min(gap, (hi - lo) / max(n - 1, 1))
    order = np.argsort(-t, kind="stable")
    y = np.minimum(t[order], hi)
    for i in range(1, n):
        y[i] = min(y[i], y[i - 1] - gap)
    if y[-1] < lo:
        # push up from the bottom only as far as needed (shifting all of them moved the top
        # labels above the axes, onto the title)
        y[-1] = lo
        for i in range(n - 2, -1, -1):
            y[i] = max(y[i], y[i + 1] + gap)
        if y[0] > hi:
            y = np.linspace(hi, lo, n)
    out = np.empty(n)
    out[order] = y
    return out


def assessment_plot(assessment, ax=None, *, annotate: bool = True, **kwargs) -> PlotHandle:
    """The bifurcation diagrams of a :class:`~dfhunt.studies.StabilityAssessment`, speeds marked.

    Every conicity describing function's branches (amplitude against speed, stable
    solid, unstable dashed) and, when computed, the exact orbit branch (points); the
    Hopf point, each fold (highest speed with a cycle) and each lowest speed are
    marked and labelled in a column to the right of the axes, joined to their marks,
    so that no two labels overlap.

    Returns
    -------
    PlotHandle
        ``labels`` holds the label texts (matplotlib ``Annotation``), in the order of the marks.
    """
    import matplotlib.pyplot as plt

    fig, ax = get_axes(ax, figsize=(8.5, 5))
    u, L = assessment.units["speed"], assessment.units["amplitude"]
    cycle = plt.rcParams["axes.prop_cycle"].by_key().get("color", ["C0", "C1", "C2"])
    lines, marks = [], []
    for k, (v, d) in enumerate(assessment.diagrams.items()):
        color = cycle[k % len(cycle)]
        first = {True: True, False: True}
        for Y, V, stable in d.branches:
            lab = None
            if first[stable]:
                lab = f"{v} DF, {'stable' if stable else 'unstable'}"
                first[stable] = False
            (ln,) = ax.plot(V, Y, "-" if stable else "--", color=color, label=lab, **kwargs)
            lines.append(ln)
        r = assessment.describing_function[v]
        grid = {k: " (not resolved by the table)" if r.get(f"{k}_resolved") is False else ""
                for k in ("fold_speed", "lowest_speed")}
        marks.append((r["fold_speed"], r["fold_amplitude"],
                      f"{v}: fold {r['fold_speed']:.2f} {u}{grid['fold_speed']}", color, "s"))
        marks.append((r["lowest_speed"], r["lowest_speed_amplitude"],
                      f"{v}: lowest {r['lowest_speed']:.2f} {u}{grid['lowest_speed']}", color, "v"))
    if assessment.exact is not None and assessment.exact_result is not None:
        br = assessment.exact_result.branch
        color = "k"
        (ln,) = ax.plot(br.speed[br.stable], br.amplitude[br.stable], "o", color=color, ms=3,
                        label="exact orbits, stable")
        (ln2,) = ax.plot(br.speed[~br.stable], br.amplitude[~br.stable], "o", color=color, ms=3,
                         mfc="white", label="exact orbits, unstable")
        lines += [ln, ln2]
        e = assessment.exact
        marks.append((e["fold_speed"], e["fold_amplitude"], f"exact: fold {e['fold_speed']:.2f} {u}",
                      color, "s"))
        marks.append((e["lowest_speed"], e["lowest_speed_amplitude"],
                      f"exact: lowest {e['lowest_speed']:.2f} {u}", color, "v"))
    marks.append((assessment.hopf_speed, 0.0, f"Hopf {assessment.hopf_speed:.2f} {u} "
                  f"({assessment.hopf_kind})", "0.3", "o"))
    marks = [m for m in marks if m[0] is not None and math.isfinite(m[0]) and math.isfinite(m[1])]
    for x, y, _, color, marker in marks:
        (mk,) = ax.plot([x], [y], marker, color=color, ms=7, mfc="none", mew=1.5, zorder=5)
        lines.append(mk)
    ends = [d.balance_end for d in assessment.diagrams.values() if getattr(d, "balance_end", None)]
    if ends and marks:
        # a saturated balance climbs to a grid-dependent end speed (docs/creep.md): keep the axis
        # on the reported speeds instead of squashing them against it
        from .bifurcation import BALANCE_END_SPEED_MARGIN

        xs = [m[0] for m in marks]
        hi = BALANCE_END_SPEED_MARGIN * max(xs)
        if max(e["speed"] for e in ends) > hi:
            ax.set_xlim(min(xs) / BALANCE_END_SPEED_MARGIN, hi)
    ax.set_xlabel(f"speed V [{u}]")
    ax.set_ylabel(f"limit-cycle amplitude $Y_1$ [{L}]")
    name = getattr(assessment.profile, "name", "")
    ax.set_title(f"Stability assessment: {assessment.params.name or 'wheelset'} on {name}"
                 + (f" (creep {assessment.creep.label})" if _creep_suffix(assessment) else ""),
                 fontsize="medium")
    ax.grid(True, alpha=0.3)
    # below the axes: inside, it covers branches (the S1002 one near 76 ft/s)
    ax.legend(fontsize="x-small", loc="upper center", bbox_to_anchor=(0.5, -0.12), ncol=3,
              frameon=False)
    texts = []
    if annotate and marks:
        fig.canvas.draw()  # data limits settled: place the labels in axes fraction
        to_axes = ax.transData + ax.transAxes.inverted()
        heights = [to_axes.transform((x, y))[1] for x, y, *_ in marks]
        ys = _spread(heights)
        for (x, y, text, color, _), ty in zip(marks, ys):
            texts.append(ax.annotate(
                text, xy=(x, y), xycoords="data", xytext=(1.03, ty), textcoords="axes fraction",
                va="center", ha="left", fontsize=8, color=color, annotation_clip=False,
                arrowprops=dict(arrowstyle="-", color=color, lw=0.6, alpha=0.7)))
            texts[-1].set_gid(MARGIN_LABEL_GID)
    handle = PlotHandle(lines + texts, ax, fig, ax.get_legend())
    handle.labels = texts
    return handle
