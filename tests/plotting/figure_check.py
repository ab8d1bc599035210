"""A figure check that can be done honestly from the rendered figure (Agg, ``get_window_extent``).

:func:`figure_problems` lists, for a drawn figure:

* ``outside``: a text label of an axes (``ax.texts``: annotations, point labels) whose box
  leaves the axes (with ``tol`` pixels); labels of a declared margin column (gid
  :data:`MARGIN_GID`, the assessment plot's labels joined to their marks) must stay right
  of the axes and within their height instead;
* ``overlap``: two visible labels whose boxes intersect: point labels of any axes, the axes
  titles, the figure's suptitle, and the legends' boxes against the labels;
* ``not drawn``: a legend entry whose artist draws nothing inside the axes' view (invisible,
  no line and no marker, or no finite point within the limits);
* ``crossed``: a point label (gid :data:`LABEL_GID`: Hopf points, folds, cycles) whose box a
  line of its axes (solid, dashed or dotted; not the labels' leaders) passes through or
  touches (within :data:`TOUCH` pixels), or a leader line that runs through another label;
* ``covers``: a point label whose box covers a marker of its axes (a fold's square, a point);
* ``unlabelled``: an inset (a child axes with ticks) without an axis label on an axis that
  has tick labels.

It checks geometry only: a label beside a line may still be misread; that is for the eye.
"""

from __future__ import annotations

import itertools

import numpy as np

NONE_STYLES = (None, "None", "none", "", " ")
#: = dfhunt.plotting.studies.MARGIN_LABEL_GID
MARGIN_GID = "dfhunt-margin-label"
#: = dfhunt.plotting.labels.LABEL_GID and LEADER_GID
LABEL_GID = "dfhunt-label"
LEADER_GID = "dfhunt-label-leader"
#: A line closer than this to a label's box (display pixels) touches it.
TOUCH = 1.0


def _box(t):
    """The text's own box (an annotation's ``get_window_extent`` includes its arrow)."""
    from matplotlib.text import Text

    return Text.get_window_extent(t)


def _all_axes(fig):
    """The figure's axes and their insets (``child_axes``, which ``fig.axes`` leaves out)."""
    out = []
    for ax in fig.axes:
        out += [ax] + [c for c in ax.child_axes if c.get_visible()]
    return out


def _texts(fig):
    out = []
    for ax in _all_axes(fig):
        for t in ax.texts:
            if t.get_visible() and t.get_text().strip():
                out.append((ax, t))
    return out


def _drawn(artist, ax) -> bool:
    if not artist.get_visible() or (artist.get_alpha() is not None and artist.get_alpha() == 0):
        return False
    if hasattr(artist, "get_xydata"):  # Line2D
        line = artist.get_linestyle() not in NONE_STYLES and artist.get_linewidth() > 0
        marker = artist.get_marker() not in NONE_STYLES
        if not (line or marker):
            return False
        xy = artist.get_transform().transform(artist.get_xydata())
        if not marker:  # a line is drawn between two consecutive finite points
            fin = np.all(np.isfinite(xy), axis=1)
            pair = fin[:-1] & fin[1:]
            xy = np.concatenate([xy[:-1][pair], xy[1:][pair]]) if pair.any() else xy[:0]
    elif hasattr(artist, "get_offsets") and len(artist.get_offsets()):  # scatter
        xy = artist.get_offset_transform().transform(artist.get_offsets())
    elif hasattr(artist, "get_paths") and artist.get_paths():  # fills
        xy = np.concatenate([artist.get_transform().transform(p.vertices) for p in artist.get_paths()])
    elif hasattr(artist, "get_window_extent"):  # patches, containers
        b = artist.get_window_extent()
        xy = np.array([[b.x0, b.y0], [b.x1, b.y1]])
    else:
        return True
    xy = xy[np.all(np.isfinite(xy), axis=1)]
    b = ax.bbox
    inside = (xy[:, 0] >= b.x0 - 1) & (xy[:, 0] <= b.x1 + 1) & (xy[:, 1] >= b.y0 - 1) & (xy[:, 1] <= b.y1 + 1)
    return bool(inside.any())


def figure_problems(fig, *, tol: float = 1.0) -> list[str]:
    """What is wrong with the drawn figure ``fig`` (empty list: nothing found); see the module."""
    fig.draw_without_rendering()
    problems = []
    texts = _texts(fig)
    for ax, t in texts:
        b, a = _box(t), ax.bbox
        if t.get_gid() == MARGIN_GID:  # right of the axes, within their height
            if b.x0 < a.x1 - tol or b.y0 < a.y0 - tol or b.y1 > a.y1 + tol:
                problems.append(f"outside: margin label {t.get_text()!r} leaves the axes' margin")
        elif b.x0 < a.x0 - tol or b.x1 > a.x1 + tol or b.y0 < a.y0 - tol or b.y1 > a.y1 + tol:
            problems.append(f"outside: {t.get_text()!r} leaves its axes")
    boxes = [(repr(t.get_text()), _box(t)) for _, t in texts]
    for ax in fig.axes:
        if ax.title.get_visible() and ax.title.get_text():
            boxes.append((f"title {ax.title.get_text()!r}", ax.title.get_window_extent()))
    if fig._suptitle is not None and fig._suptitle.get_text():
        boxes.append(("suptitle", fig._suptitle.get_window_extent()))
    legends = []
    for ax in fig.axes:
        lg = ax.get_legend()
        if lg is not None and lg.get_visible():
            legends.append(("legend", lg.get_window_extent()))
    for (n1, b1), (n2, b2) in itertools.combinations(boxes + legends, 2):
        if n1 == n2 == "legend":
            continue
        if b1.overlaps(b2) and b1.width > 0 and b2.width > 0:
            problems.append(f"overlap: {n1} and {n2}")
    for ax in fig.axes:
        handles, labels = ax.get_legend_handles_labels()
        if ax.get_legend() is None:
            continue
        for h, lab in zip(handles, labels):
            if not _drawn(h, ax):
                problems.append(f"not drawn: legend entry {lab!r}")
    return problems + _crossed(texts) + _unlabelled_insets(fig)


def _crossed(texts) -> list[str]:
    """``crossed`` and ``covers``: point labels through whose box (padded by :data:`TOUCH`) a
    line of their axes runs, leaders through another label, labels on a marker."""
    from matplotlib.transforms import Bbox

    out = []
    labels = [(ax, t) for ax, t in texts if t.get_gid() == LABEL_GID]
    for ax, t in labels:
        b = _box(t)
        box = Bbox.from_extents(b.x0 - TOUCH, b.y0 - TOUCH, b.x1 + TOUCH, b.y1 + TOUCH)
        for ln in ax.lines:
            if not ln.get_visible() or ln.get_gid() == LEADER_GID:
                continue
            if ln.get_linestyle() not in NONE_STYLES and ln.get_linewidth() > 0:
                path = ln.get_transform().transform_path(ln.get_path())
                if path.intersects_bbox(box, filled=False):
                    out.append(f"crossed: {t.get_text()!r} by the line {ln.get_label()!r}")
                    break
        for ln in ax.lines:
            if ln.get_visible() and ln.get_marker() not in NONE_STYLES:
                xy = ln.get_transform().transform(ln.get_xydata())
                if np.any((xy[:, 0] > b.x0) & (xy[:, 0] < b.x1) & (xy[:, 1] > b.y0) & (xy[:, 1] < b.y1)):
                    out.append(f"covers: {t.get_text()!r} covers a marker of {ln.get_label()!r}")
                    break
    for ax in {id(a): a for a, _ in labels}.values():
        for leader in ax.texts:
            if leader.get_gid() != LEADER_GID or not leader.get_visible():
                continue
            seg = leader.arrow_patch.get_path() if leader.arrow_patch is not None else None
            if seg is None:
                continue
            seg = leader.arrow_patch.get_transform().transform_path(seg)
            for a, t in labels:
                own = tuple(leader.xy) == tuple(t.xy) and tuple(leader.xyann) == tuple(t.xyann)
                if a is ax and t.get_visible() and not own and seg.intersects_bbox(_box(t), filled=False):
                    out.append(f"crossed: {t.get_text()!r} by a leader line")
    return out


def _unlabelled_insets(fig) -> list[str]:
    """``unlabelled``: an inset whose ticks carry numbers but whose axis has no label."""
    out = []
    for ax in fig.axes:
        for child in ax.child_axes:
            if not child.get_visible():
                continue
            for name, axis, label in (("x", child.xaxis, child.get_xlabel()),
                                      ("y", child.yaxis, child.get_ylabel())):
                ticks = [t for t in axis.get_ticklabels() if t.get_visible() and t.get_text()]
                if ticks and not label.strip():
                    out.append(f"unlabelled: an inset's {name} axis has numbers but no label")
    return out
