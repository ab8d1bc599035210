"""Point labels that never overlap: a small deterministic label repel.

A plot labels a point (a Hopf point, a fold, a limit cycle) with
:func:`point_label`; after drawing, :func:`repel_labels` moves the labels of an
axes apart vertically: sorted by height, each label that overlaps one placed
below it (their horizontal extents intersect and their vertical gap is below
``spacing``, a fraction of the axes height) is pushed up just above it; labels
pushed past the top of the axes are then placed downwards from the top the same
way.  Identical labels of one point (two diagrams sharing their Hopf point)
are drawn once.  A label moved further than :data:`LEADER_MIN_SHIFT` from its
place gets a thin leader line to its point.  The result depends only on the
labels and the axes, so a figure is reproducible; calling :func:`repel_labels`
again (another diagram drawn on the same axes) starts from the labels' own
offsets.

Before the repel, each label picks the side of its point (its own offset, or
mirrored left/right and up/down: :func:`place_label`) that keeps it inside the
axes and off the lines, markers and legend drawn there; of the sides that do,
the first in that order.
"""

from __future__ import annotations

import weakref

import numpy as np

__all__ = ["point_label", "repel_labels", "managed_labels", "place_label", "LABEL_GID",
           "LABEL_SPACING", "LEADER_MIN_SHIFT"]

#: ``gid`` of the labels :func:`repel_labels` manages.
LABEL_GID = "dfhunt-label"
#: ``gid`` of their leader lines.
LEADER_GID = "dfhunt-label-leader"
#: Smallest vertical gap between two labels whose horizontal extents overlap (axes fraction).
LABEL_SPACING = 0.01
#: A label moved further than this from its own offset gets a leader line (points).
LEADER_MIN_SHIFT = 6.0
#: :func:`place_label` tries the label's vertical offset this many times further, if nearer fails.
PLACE_FAR = 3.0
#: Two labels with the same text closer than this (display pixels) are the same label.
DUPLICATE_TOLERANCE = 1.0

_OFFSETS: "weakref.WeakKeyDictionary" = weakref.WeakKeyDictionary()   # label -> its own offset (points)
_LEADERS: "weakref.WeakKeyDictionary" = weakref.WeakKeyDictionary()   # label -> its leader line
_HIDDEN: "weakref.WeakSet" = weakref.WeakSet()                         # duplicates hidden here
_FAR: "weakref.WeakSet" = weakref.WeakSet()                            # placed PLACE_FAR away


def point_label(ax, xy, text: str, *, offset=(4.0, 4.0), **kwargs):
    """Label the data point ``xy`` with ``text``, ``offset`` points away; returns the annotation.

    ``kwargs`` go to :meth:`matplotlib.axes.Axes.annotate` (``fontsize``, ``color``, ``ha``,
    ``va`` ...).  The label is one of those :func:`repel_labels` keeps apart.
    """
    kwargs.setdefault("fontsize", 8)
    ann = ax.annotate(text, xy, xytext=tuple(offset), textcoords="offset points", **kwargs)
    ann.set_gid(LABEL_GID)
    _OFFSETS[ann] = (float(offset[0]), float(offset[1]))
    return ann


def managed_labels(ax) -> list:
    """The labels of ``ax`` made by :func:`point_label` (visible or hidden as duplicates)."""
    return [t for t in ax.texts if t.get_gid() == LABEL_GID]


def _overlaps_x(a, b) -> bool:
    return a[0] < b[1] and b[0] < a[1]


def _sweep(boxes, order, gap, direction, cap=None):
    """Shift (pixels) of each box so that no two boxes overlapping in x are closer than ``gap``
    in y: boxes taken in ``order``, each moved ``direction`` (+1 up, -1 down) past the boxes
    already placed; with ``cap``, a box starts inside it (its top below the cap going down,
    its bottom above it going up)."""
    shift = np.zeros(len(boxes))
    placed = []
    for i in order:
        x0, x1, y0, y1 = boxes[i]
        s = 0.0
        if cap is not None:
            s = min(0.0, cap - y1) if direction < 0 else max(0.0, cap - y0)
        moved = True
        while moved:  # terminates: each move passes a placed box, which never moves again
            moved = False
            for j in placed:
                bj = boxes[j]
                lo, hi = bj[2] + shift[j], bj[3] + shift[j]
                if _overlaps_x((x0, x1), bj[:2]) and y0 + s < hi + gap and y1 + s > lo - gap:
                    s = (hi + gap - y0) if direction > 0 else (lo - gap - y1)
                    moved = True
        shift[i] = s
        placed.append(i)
    return shift


def _obstacles(ax):
    """Display-space paths of the lines of ``ax`` (not the labels' leaders), the points of its
    markers, and the boxes of its legend and insets."""
    paths, points = [], []
    for ln in ax.lines:
        if not ln.get_visible() or ln.get_gid() == LEADER_GID:
            continue
        if ln.get_linestyle() not in ("None", "", " ", "none"):
            paths.append(ln.get_transform().transform_path(ln.get_path()))
        if ln.get_marker() not in (None, "None", "", " ", "none"):
            xy = ln.get_transform().transform(ln.get_xydata())
            points.append(xy[np.all(np.isfinite(xy), axis=1)])
    legend = ax.get_legend()
    boxes = [legend.get_window_extent()] if legend is not None and legend.get_visible() else []
    boxes += [child.get_tightbbox() for child in ax.child_axes if child.get_visible()]  # insets
    return paths, (np.concatenate(points) if points else np.empty((0, 2))), boxes


def _cost(ax, bbox, obstacles) -> int:
    """How badly a label box sits: outside the axes (worst), on the legend, on lines/markers."""
    paths, points, boxes = obstacles
    ab = ax.bbox
    cost = 100 * int(bbox.x0 < ab.x0 or bbox.x1 > ab.x1 or bbox.y0 < ab.y0 or bbox.y1 > ab.y1)
    cost += 10 * sum(int(bbox.overlaps(b)) for b in boxes)
    cost += sum(int(p.intersects_bbox(bbox, filled=False)) for p in paths)
    if points.size:
        pad = 3.0  # markers are a few pixels wide
        cost += int(np.count_nonzero((points[:, 0] > bbox.x0 - pad) & (points[:, 0] < bbox.x1 + pad)
                                     & (points[:, 1] > bbox.y0 - pad) & (points[:, 1] < bbox.y1 + pad)))
    return cost


def place_label(ax, label, obstacles=None) -> None:
    """Put ``label`` on the side of its point where it is inside ``ax`` and crosses the fewest
    lines, markers and the legend: its own offset first, then mirrored left/right, up/down,
    then the same :data:`PLACE_FAR` times further up or down, sideways, or both, then centred
    above or below it (a label placed that far gets a leader line to its point)."""
    obstacles = _obstacles(ax) if obstacles is None else obstacles
    ox, oy = _OFFSETS.get(label, label.xyann)
    ha = label.get_ha()
    flip = {"left": "right", "right": "left", "center": "center"}
    best = None
    sides = ((1, 1), (-1, 1), (1, -1), (-1, -1))
    candidates = (sides + tuple((a, PLACE_FAR * b) for a, b in sides)
                  + tuple((PLACE_FAR * a, b) for a, b in sides)
                  + tuple((PLACE_FAR * a, PLACE_FAR * b) for a, b in sides))
    candidates += ((0, PLACE_FAR), (0, -PLACE_FAR), (0, 2 * PLACE_FAR), (0, -2 * PLACE_FAR))  # centred
    for k, (sx, sy) in enumerate(candidates):
        label.xyann = (sx * ox, sy * oy)
        label.set_ha("center" if sx == 0 else ha if sx > 0 else flip.get(ha, ha))
        label.set_va("baseline" if sy > 0 else "top")
        cost = _cost(ax, label.get_window_extent(), obstacles)
        if best is None or cost < best[0]:
            best = (cost, k, label.xyann, label.get_ha(), label.get_va())
        if cost == 0:
            break
    label.xyann = best[2]
    label.set_ha(best[3])
    label.set_va(best[4])
    _OFFSETS[label] = best[2]
    if best[1] >= len(sides):  # moved away from its point: a leader shows which point it names
        _FAR.add(label)
    else:
        _FAR.discard(label)


def repel_labels(ax, labels=None, *, spacing: float = LABEL_SPACING, place: bool = True) -> list:
    """Move the labels of ``ax`` vertically so that no two overlap; returns the visible ones.

    Parameters
    ----------
    ax : matplotlib Axes
        Draw everything (and set the limits) first: the labels are placed for the
        axes' current limits and size.
    labels : sequence of Annotation, optional
        Default: every label of ``ax`` made by :func:`point_label`.
    spacing : float, default :data:`LABEL_SPACING`
        Smallest vertical gap between two labels (fraction of the axes height).
    place : bool, default True
        First put each label on the side of its point that keeps it inside the axes and off
        the lines and legend (:func:`place_label`).
    """
    labels = managed_labels(ax) if labels is None else list(labels)
    ax.get_xlim(), ax.get_ylim()  # bring the limits up to date: they place the labels
    if ax.get_axes_locator() is not None:
        ax.figure.draw_without_rendering()  # an inset is positioned at draw time
    for a in labels:  # start from the labels' own offsets (idempotent; later diagrams too)
        if a in _HIDDEN:
            a.set_visible(True)
            _HIDDEN.discard(a)
        a.xyann = _OFFSETS.get(a, a.xyann)
    if place:
        obstacles = _obstacles(ax)
        for a in labels:
            if a.get_visible():
                place_label(ax, a, obstacles)
    keep, seen = [], []
    for a in labels:
        if not a.get_visible():
            continue
        b = a.get_window_extent()
        dup = any(a.get_text() == t and abs(b.x0 - c.x0) + abs(b.y0 - c.y0) <= DUPLICATE_TOLERANCE
                  for t, c in seen)
        if dup:
            a.set_visible(False)
            _HIDDEN.add(a)
            continue
        seen.append((a.get_text(), b))
        keep.append(a)
    boxes = [(b.x0, b.x1, b.y0, b.y1) for _, b in seen]
    gap = spacing * ax.bbox.height
    up = sorted(range(len(keep)), key=lambda i: (boxes[i][2], boxes[i][0], i))
    shift = _sweep(boxes, up, gap, +1)
    top = ax.bbox.y1
    if any(boxes[i][3] + shift[i] > top for i in range(len(keep))):
        down = sorted(range(len(keep)), key=lambda i: (-(boxes[i][3] + shift[i]), boxes[i][0], i))
        raised = [(b[0], b[1], b[2] + s, b[3] + s) for b, s in zip(boxes, shift)]
        shift = shift + _sweep(raised, down, gap, -1, cap=top)
    points_per_pixel = 72.0 / ax.figure.dpi
    for a, s in zip(keep, shift):
        ox, oy = _OFFSETS.get(a, a.xyann)
        dy = float(s) * points_per_pixel
        a.xyann = (ox, oy + dy)
        _leader(ax, a, abs(dy) > LEADER_MIN_SHIFT or a in _FAR)
    for a in labels:
        if a not in keep:
            _leader(ax, a, False)
    return keep


def _leader(ax, label, wanted: bool) -> None:
    """Give ``label`` a thin line to its point (or remove it)."""
    line = _LEADERS.pop(label, None)
    if line is not None:
        line.remove()
    if not wanted:
        return
    line = ax.annotate("", label.xy, xytext=label.xyann, textcoords="offset points",
                       arrowprops=dict(arrowstyle="-", lw=0.5, color=label.get_color(),
                                       shrinkA=0, shrinkB=2))
    line.set_gid(LEADER_GID)
    _LEADERS[label] = line
