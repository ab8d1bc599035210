"""Bifurcation diagrams: limit-cycle amplitude against speed (matplotlib imported lazily)."""

from __future__ import annotations

import re

import numpy as np

from .handle import PlotHandle, get_axes, wrap_title
from .labels import point_label, repel_labels

__all__ = ["bifurcation_plot", "bifurcation_analysis_plot", "BIFURCATION_TITLE"]

#: Title of a bifurcation diagram, followed by the diagram's setting (preset, profile, flange).
BIFURCATION_TITLE = "Hunting limit cycles"

#: Half-width (relative to the speed) of the plot window when a single speed is requested.
SINGLE_SPEED_PAD = 0.05


#: Top of the legend below the axes (axes fraction, under the x label).
LEGEND_BELOW = -0.12

#: With a saturated balance that ends inside the validity, the speed axis spans the Hopf speed,
#: the folds and the lowest speed, widened by this factor at each end.
BALANCE_END_SPEED_MARGIN = 1.1


def bifurcation_plot(diagram, ax=None, *, label: str | None = None, color=None, speeds=None,
                     annotate: bool = True, **kwargs):
    """Draw a :class:`~dfhunt.wheelset.bifurcation.BifurcationDiagram`.

    Stable branches are solid, unstable dashed; the Hopf point (linear critical
    speed), the folds and the lowest speed with a limit cycle are marked and
    labelled (labels kept apart by :func:`~dfhunt.plotting.labels.repel_labels`,
    also across several diagrams drawn on one axes).  The title names the
    diagram's setting: preset, profile and extra blocks such as the flange.

    Parameters
    ----------
    diagram : BifurcationDiagram
    ax : matplotlib Axes, optional
        Draw on these axes (e.g. a second conicity variant over a first).
    label : str, optional
        Legend label of the branches (default: the conicity variant and route).
    color : optional
        Colour of all branches.
    speeds : (float, float), optional
        Speed window of the x axis (length/time); default the diagram's ``speeds``.
    annotate : bool, default True
        Label the Hopf point, folds and lowest speed.
    **kwargs
        Passed to ``ax.plot`` for the branches.

    Returns
    -------
    PlotHandle
        ``axes`` shape ``(1, 1)``; ``lines[0, 0]`` the branches, markers and labels.
    """
    fig, ax = get_axes(ax)
    L = diagram.units.get("amplitude", "")
    S = diagram.units.get("speed", "")
    title = wrap_title(BIFURCATION_TITLE, diagram.setting)
    previous = ax.get_title()
    mixed = bool(previous) and previous != title  # diagrams of different settings on one axes
    lab = label if label is not None else f"{diagram.conicity_df} DF ({diagram.method})"
    if mixed and label is None and diagram.setting:
        lab = f"{diagram.setting}: {lab}"
    lines = []
    first_s = first_u = True
    for Y, V, stable in diagram.branches:
        # join to the previous row so that branches meet at the folds
        kw = dict(kwargs)
        if color is not None:
            kw.setdefault("color", color)
        elif lines:
            kw.setdefault("color", lines[0].get_color())
        name = None
        if stable and first_s:
            name, first_s = f"{lab}, stable", False
        elif not stable and first_u:
            name, first_u = f"{lab}, unstable", False
        (ln,) = ax.plot(V, Y, ls="-" if stable else "--", label=name, **kw)
        lines.append(ln)
    c = lines[0].get_color() if lines else "k"
    low = diagram.lowest_speed
    marks = _mark_points(ax, diagram, c, lab, S, lines)   # (x, y, text, offset, alignment)
    window = speeds if speeds is not None else diagram.speed_window
    end = getattr(diagram, "balance_end", None)
    if end is not None and window is None:
        # a saturated balance that stops inside the validity climbs steeply to a grid-dependent
        # speed (docs/creep.md): the axis ends a little beyond the speeds that mean something,
        # shared by every diagram drawn on these axes, and an arrow says where the branch goes
        keys = [v for v in [diagram.hopf_speed, low] + [f.speed for f in diagram.folds] if np.isfinite(v)]
        lo = min(keys) / BALANCE_END_SPEED_MARGIN if keys else 0.0
        hi = BALANCE_END_SPEED_MARGIN * max(keys) if keys else end["speed"]
        lo = min(lo, getattr(ax, "dfhunt_balance_end_xlim", (np.inf, -np.inf))[0])
        hi = max(hi, getattr(ax, "dfhunt_balance_end_xlim", (np.inf, -np.inf))[1])
        ax.dfhunt_balance_end_xlim = (lo, hi)
        if end["speed"] > hi:
            ax.set_xlim(lo, hi)
            marks.append((hi, end["amplitude"], _balance_end_text(end, S), (-4, -12), "right"))
    if window is not None:
        lo, hi = float(min(window)), float(max(window))
        if hi - lo <= SINGLE_SPEED_PAD * max(abs(hi), 1.0):
            # one speed: show the whole diagram together with that speed, marked
            # the asked speeds, named in the legend (once per axes): a line, or a light band
            # that labels may sit on
            name = None if getattr(ax, "dfhunt_window_marked", False) else (
                f"requested speed {lo:g} {S}" if hi == lo else f"requested speeds {lo:g}\u2013{hi:g} {S}")
            if hi == lo:
                ax.axvline(lo, color="gray", ls=":", lw=1, label=name)
            else:
                ax.axvspan(lo, hi, color="0.9", zorder=0, label=name)
            ax.dfhunt_window_marked = True
            v = diagram.speed[diagram.valid]
            if end is not None:
                # not up to the grid-dependent end of a saturated balance: the speeds that mean
                # something, and an arrow that says where the branch goes
                keys = [x for x in [diagram.hopf_speed, low] + [f.speed for f in diagram.folds]
                        if np.isfinite(x)]
                v = np.array(keys + [BALANCE_END_SPEED_MARGIN * max(keys + [hi])])
                marks.append((float(v.max()), end["amplitude"], _balance_end_text(end, S), (-4, -12),
                              "right"))
            if v.size:
                lo, hi = min(lo, float(v.min())), max(hi, float(v.max()))
            pad = SINGLE_SPEED_PAD * max(hi - lo, abs(hi), 1.0)
            lo, hi = lo - pad, hi + pad
        if speeds is None:
            lo, hi = _with_key_speeds(ax, diagram, lo, hi)
        ax.set_xlim(lo, hi)
    _clearance_lines(ax, diagram, L)
    ax.set_xlabel(f"speed V [{S}]")
    ax.set_ylabel(f"limit-cycle amplitude Y [{L}]")
    _secondary_amplitude_axis(ax, diagram, L)
    ax.set_title(f"{BIFURCATION_TITLE}: several settings" if mixed else title, fontsize=10)
    # below the axes: a legend inside covers branches or labels wherever it goes
    legend = ax.legend(loc="upper center", bbox_to_anchor=(0.5, LEGEND_BELOW), ncol=2, fontsize=8,
                       frameon=False)
    # the inset's artists stay off the handle (its lines are those of ``ax``): ax.child_axes
    _, zoomed = _hunting_zoom(ax, diagram, c, kwargs, annotate)
    if annotate:
        for x, y, text, offset, ha, *more in marks:
            if zoomed and (x, y) in zoomed:
                continue  # labelled in the hunting-region inset
            lines.append(point_label(ax, (x, y), text, offset=offset, ha=ha, fontsize=8, color=c,
                                     **(more[0] if more else {})))
        repel_labels(ax)
    return PlotHandle(lines, ax, fig, legend)


def bifurcation_analysis_plot(analysis, ax=None, **kwargs):
    """Draw every diagram of a :class:`~dfhunt.studies.bifurcation.BifurcationAnalysis`
    on one axes (:func:`bifurcation_plot` each, in order); with saturated creep the law is
    added to the title.

    Parameters
    ----------
    analysis : BifurcationAnalysis
    ax : matplotlib Axes, optional
        Default: a new 7 x 5 in figure.
    **kwargs
        Passed to :func:`bifurcation_plot` for every diagram.

    Returns
    -------
    PlotHandle
        ``axes`` shape ``(1, 1)``; the artists of every diagram.
    """
    fig, ax = get_axes(ax, figsize=(7, 5))
    handles = [bifurcation_plot(d, ax=ax, **kwargs) for d in analysis.diagrams]
    creep = analysis.creep
    if not creep.is_linear:
        ax.set_title(f"{ax.get_title()} ({creep.note})".strip(), fontsize=9)
    return PlotHandle([h.artists() for h in handles], ax, fig, handles[-1].legend)


#: A window from the diagram's tabulated speeds is widened by this fraction beyond the Hopf point
#: and the resolved folds it would hide (the tabulated speeds are shaded).
KEY_SPEED_MARGIN = 0.05


def _with_key_speeds(ax, diagram, lo, hi):
    """The speed window of the tabulated speeds widened to the Hopf point and the folds (not
    those flagged unresolved): a window that hides them hides the diagram's main result."""
    keys = [diagram.hopf_speed] + [f.speed for f in diagram.folds
                                   if getattr(f, "resolved", None) is not False]
    keys = [v for v in keys if np.isfinite(v)]
    prev = getattr(ax, "dfhunt_key_window", None)
    if prev is not None:
        lo, hi = min(lo, prev[0]), max(hi, prev[1])
    if keys and (min(keys) < lo or max(keys) > hi):
        if prev is None:
            ax.axvspan(lo, hi, color="0.92", zorder=0, label="tabulated speeds")
        span = max(hi, max(keys)) - min(lo, min(keys))
        lo = min(lo, min(keys) - KEY_SPEED_MARGIN * span)
        hi = max(hi, max(keys) + KEY_SPEED_MARGIN * span)
    ax.dfhunt_key_window = (lo, hi)
    return lo, hi


def _clearance_lines(ax, diagram, L):
    """A dotted line at each lateral block's clearance (the flange), labelled in the legend."""
    done = getattr(ax, "dfhunt_clearances", set())
    for b in getattr(diagram, "lateral_blocks", ()) or ():
        c = getattr(b, "clearance", None)
        if c is None or not np.isfinite(c) or c in done:
            continue
        ax.axhline(c, color="0.4", lw=0.8, ls="-.", zorder=1,
                   label=f"flange clearance {c:g} {L}")
        done.add(c)
    ax.dfhunt_clearances = done


def _mark_points(ax, diagram, c, lab, S, lines):
    """Draw the Hopf point, the folds (those of a table's grid hollow) and the lowest speed;
    returns their labels ``(x, y, text, offset, alignment[, annotate keywords])``; the artists go
    to ``lines``.  The lowest speed's label runs up its dotted line (rotated), so that it crosses
    no other speed's line."""
    marks = []
    low, at = diagram.lowest_speed, diagram.lowest_speed_at
    is_low = " = lowest speed"  # the lowest speed at the Hopf point or a fold: one label
    if np.isfinite(diagram.hopf_speed):
        lines += ax.plot([diagram.hopf_speed], [0.0], "o", color=c, mfc="white")
        tag = is_low if at == "hopf" and low == diagram.hopf_speed else ""
        if getattr(diagram, "hopf_resolved", None) is False:  # moves with the table's grid
            refined = getattr(diagram, "hopf_speed_refined", np.nan)
            tag += ("\n(table's grid; finer tables: about " f"{refined:.2f})" if np.isfinite(refined)
                    else "\n(not resolved by the table)")
        marks.append((diagram.hopf_speed, 0.0, f"Hopf {diagram.hopf_speed:.2f} {S}{tag}", (-6, 6),
                      "right"))
    unresolved = [f for f in diagram.folds if getattr(f, "resolved", None) is False]
    if unresolved:
        # folds of the table's grid, not of the pair: marked small and hollow, not labelled
        lines += ax.plot([f.speed for f in unresolved], [f.amplitude for f in unresolved], "s",
                         color=c, mfc="none", ms=4, mew=0.8, ls="none",
                         label=f"{lab}: {len(unresolved)} folds of the table's grid (not resolved)")
    for f in diagram.folds:
        if getattr(f, "resolved", None) is False:
            continue
        lines += ax.plot([f.speed], [f.amplitude], "s", color=c, ms=5)
        tag = is_low if at == "fold" and low == f.speed else ""
        marks.append((f.speed, f.amplitude, f"fold {f.speed:.2f} {S}{tag}", (5, 3), "left"))
    if np.isfinite(low):
        lines.append(ax.axvline(low, color=c, lw=0.7, ls=":"))
        if at not in ("hopf", "fold"):
            # the label names the dotted line, which spans the height: at its foot, clear of
            # the large-amplitude branches that start at this speed
            marks.append((low, 0.0, f"lowest {low:.2f} {S} ({at})", (3, 4), "left", {"rotation": 90}))
    return marks


def _balance_end_text(end, S):
    """The label of a saturated balance's end beyond the axis (short: it must fit the axes)."""
    return f"goes on to {end['speed']:.0f} {S},\nwhere the balance ends\n(grid-dependent) \u2192"


def source_length_unit(profile) -> str | None:
    """The length unit a profile came in before it was converted (its ``notes`` say
    "converted from mm to ft"), or None."""
    for note in getattr(profile, "notes", ()) or ():
        m = re.search(r"converted from (\w+) to (\w+)", str(note))
        if m:
            return m.group(1)
    return None


def _secondary_amplitude_axis(ax, diagram, L):
    """A right-hand amplitude axis in the unit the profile came in (mm tables on a ft preset)."""
    from ..units import LENGTH_UNITS, length_factor

    src = source_length_unit(diagram.profile)
    if src is None or src == L or L not in LENGTH_UNITS or src not in LENGTH_UNITS:
        return
    if getattr(ax, "dfhunt_secondary_unit", None) == src:
        return
    f = length_factor(L, src)
    sec = ax.secondary_yaxis("right", functions=(lambda y: y * f, lambda y: y / f))
    sec.set_ylabel(f"Y [{src}]")
    ax.dfhunt_secondary_unit = src


#: The hunting region (Hopf speed to the fold that ends it) gets a zoomed inset when it spans
#: less than this fraction of the speed axis.
ZOOM_FRACTION = 0.08
#: Candidate places of the inset (axes fraction: x0, y0, width, height), first free one used.
ZOOM_PLACES = ((0.1, 0.1, 0.36, 0.4), (0.5, 0.1, 0.36, 0.4), (0.1, 0.52, 0.36, 0.4),
               (0.5, 0.52, 0.36, 0.4), (0.3, 0.3, 0.36, 0.4), (0.08, 0.56, 0.28, 0.36),
               (0.64, 0.56, 0.28, 0.36), (0.36, 0.56, 0.28, 0.36), (0.1, 0.5, 0.2, 0.36))


def _hunting_range(diagram):
    """``(hopf, fold speed, fold amplitude)`` of the region next to the Hopf point bounded by
    the first fold (not flagged unresolved): above a supercritical Hopf point its maximum (the
    hunting region), below a subcritical one its minimum (where the stable centre and cycles
    coexist, the Law & Brand flange case); None without one."""
    kind, above = {"supercritical": ("maximum", True), "subcritical": ("minimum", False)}.get(
        diagram.hopf_kind, (None, None))
    near = [f for f in diagram.folds if f.kind == kind and getattr(f, "resolved", None) is not False
            and np.isfinite(diagram.hopf_speed) and (f.speed > diagram.hopf_speed) == above]
    if not near:
        return None
    f = min(near, key=lambda g: g.amplitude)
    return diagram.hopf_speed, f.speed, f.amplitude


def _hunting_zoom(ax, diagram, color, kwargs, annotate):
    """Redraw the hunting regions of the diagrams on ``ax`` in an inset when they are slivers;
    returns the artists and the points ``(speed, amplitude)`` labelled there."""
    rng = _hunting_range(diagram)
    store = getattr(ax, "dfhunt_zoom", None)
    if rng is None and store is None:
        return [], set()
    store = store or {"items": [], "inset": None}
    if rng is not None:
        store["items"].append((diagram, color, rng, kwargs))
    ax.dfhunt_zoom = store
    lo = min(min(r[:2]) for _, _, r, _ in store["items"])
    hi = max(max(r[:2]) for _, _, r, _ in store["items"])
    x0, x1 = ax.get_xlim()
    if hi - lo >= ZOOM_FRACTION * (x1 - x0):
        return [], set()
    if store["inset"] is not None:
        store["inset"].remove()
        store["inset"] = None
    place = _free_place(ax)
    if place is None:
        return [], set()
    inset = ax.inset_axes(place)
    store["inset"] = inset
    drawn, zoomed = [], set()
    top = 0.0
    S = diagram.units.get("speed", "")
    for d, c, (v0, v1, a1), kw in store["items"]:
        for Y, V, stable in d.branches:
            drawn += inset.plot(V, Y, ls="-" if stable else "--", color=c, lw=kw.get("lw", 1.2))
        drawn += inset.plot([v0], [0.0], "o", color=c, mfc="white", ms=4)
        drawn += inset.plot([v1], [a1], "s", color=c, ms=4)
        top = max(top, a1)
        zoomed |= {(v0, 0.0), (v1, a1)}
    if annotate:  # the unit is the inset's axis label: short labels fit the small axes
        for d, c, (v0, v1, a1), kw in store["items"]:
            drawn.append(point_label(inset, (v0, 0.0), f"Hopf {v0:.2f}", offset=(5, 4),
                                     ha="left", fontsize=7, color=c))
            tag = "\n= lowest" if d.lowest_speed == v1 else ""
            drawn.append(point_label(inset, (v1, a1), f"fold {v1:.2f}{tag}", offset=(5, 2),
                                     ha="left", fontsize=7, color=c))
    pad = 0.2 * (hi - lo)
    if all(r[1] > r[0] for _, _, r, _ in store["items"]):
        inset.set_xlim(lo - pad, hi + 6 * pad)  # room for the fold labels right of the folds
    else:  # folds below the Hopf point: room on both sides
        inset.set_xlim(lo - 3 * pad, hi + 3 * pad)
    inset.set_ylim(-0.08 * 1.6 * top, 1.6 * top)
    inset.tick_params(labelsize=6)
    inset.set_xlabel(f"V [{S}]", fontsize=6, labelpad=1)
    inset.set_ylabel(f"Y [{diagram.units.get('amplitude', '')}]", fontsize=6, labelpad=1)
    what = "hunting region" if all(r[1] > r[0] for _, _, r, _ in store["items"]) else "near the Hopf point"
    inset.set_title(f"{what} {lo:.1f}\u2013{hi:.1f} {diagram.units.get('speed', '')}", fontsize=7)
    inset.grid(alpha=0.3)
    if annotate:
        repel_labels(inset)
    return drawn, zoomed


def _free_place(ax):
    """The first of :data:`ZOOM_PLACES` that no line of ``ax`` crosses and the legend leaves free."""
    from matplotlib.transforms import Bbox

    ax.figure.canvas.draw_idle()
    legend = ax.get_legend()
    lbox = legend.get_window_extent() if legend is not None else None
    paths = [ln.get_transform().transform_path(ln.get_path()) for ln in ax.lines if ln.get_visible()
             and ln.get_linestyle() not in ("None", "none", "", " ")]
    marks = [ln.get_transform().transform(ln.get_xydata()) for ln in ax.lines if ln.get_visible()
             and ln.get_marker() not in (None, "None", "none", "", " ")]
    for x, y, w, h in ZOOM_PLACES:
        box = Bbox.from_bounds(x, y - 0.1, w, h + 0.1).transformed(ax.transAxes)  # with its ticks
        if lbox is not None and box.overlaps(lbox):
            continue
        if any(p.intersects_bbox(box, filled=False) for p in paths):
            continue
        if any(np.any((m[:, 0] > box.x0) & (m[:, 0] < box.x1) & (m[:, 1] > box.y0) & (m[:, 1] < box.y1))
               for m in marks):
            continue
        return (x, y, w, h)
    return None
