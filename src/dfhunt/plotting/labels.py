"""Point labels that never overlap and keep off the lines: a small deterministic label placer.

A plot labels a point (a Hopf point, a fold, a limit cycle) with :func:`point_label`; after
drawing, :func:`repel_labels` places the labels of an axes one after the other
(:func:`place_label`): each takes the first of its places (:data:`CANDIDATES`: its own offset,
mirrored left/right and up/down, then further away, nearest first) that keeps it inside the
axes and off the labels placed before it, the legend, the insets, the other texts, the lines
(within :data:`LINE_PAD` pixels: touching counts) and the markers; where no place is free, the
one that touches least.  Labels that still overlap (a crowd no place separates) are then moved
apart vertically: sorted by height, each label that overlaps one placed below it (their
horizontal extents intersect and their vertical gap is below ``spacing``, a fraction of the
axes height) is pushed up just above it; labels pushed past the top of the axes are placed
downwards from the top the same way.  Identical labels of one point (two diagrams sharing
their Hopf point) are drawn once.  A label placed away from its point, or moved further than
:data:`LEADER_MIN_SHIFT`, gets a thin leader line to its point.  The result depends only on
the labels and the axes, so a figure is reproducible; calling :func:`repel_labels` again
(another diagram drawn on the same axes) starts from the labels' own offsets.
"""

from __future__ import annotations

import weakref

import numpy as np

__all__ = ["point_label", "repel_labels", "refresh_labels", "managed_labels", "place_label", "LABEL_GID",
           "LABEL_SPACING", "LEADER_MIN_SHIFT", "LEADER_MIN_DISTANCE", "LINE_PAD", "CANDIDATES"]

#: ``gid`` of the labels :func:`repel_labels` manages.
LABEL_GID = "dfhunt-label"
#: ``gid`` of their leader lines.
LEADER_GID = "dfhunt-label-leader"
#: Smallest vertical gap between two labels whose horizontal extents overlap (axes fraction).
LABEL_SPACING = 0.01
#: A label moved further than this from its own offset gets a leader line (points).
LEADER_MIN_SHIFT = 6.0
#: A label moved away from its point gets a leader only if its box is further than this (points).
LEADER_MIN_DISTANCE = 10.0
#: A line this close to a label's box (display pixels) touches it: :func:`place_label` avoids it.
LINE_PAD = 2.0
#: Two labels with the same text closer than this (display pixels) are the same label.
DUPLICATE_TOLERANCE = 1.0

_OFFSETS: "weakref.WeakKeyDictionary" = weakref.WeakKeyDictionary()   # label -> its own offset (points)
_LEADERS: "weakref.WeakKeyDictionary" = weakref.WeakKeyDictionary()   # label -> its leader line
_HIDDEN: "weakref.WeakSet" = weakref.WeakSet()                         # duplicates hidden here
_FAR: "weakref.WeakSet" = weakref.WeakSet()                            # placed away from their point
_OWN: "weakref.WeakKeyDictionary" = weakref.WeakKeyDictionary()       # label -> offset asked for
_OWN_HA: "weakref.WeakKeyDictionary" = weakref.WeakKeyDictionary()    # label -> alignment asked for


def point_label(ax, xy, text: str, *, offset=(4.0, 4.0), **kwargs):
    """Label the data point ``xy`` with ``text``, ``offset`` points away; returns the annotation.

    ``kwargs`` go to :meth:`matplotlib.axes.Axes.annotate` (``fontsize``, ``color``, ``ha``,
    ``va`` ...).  The label is one of those :func:`repel_labels` keeps apart.
    """
    kwargs.setdefault("fontsize", 8)
    ann = ax.annotate(text, xy, xytext=tuple(offset), textcoords="offset points", **kwargs)
    ann.set_gid(LABEL_GID)
    _OFFSETS[ann] = _OWN[ann] = (float(offset[0]), float(offset[1]))
    _OWN_HA[ann] = ann.get_ha()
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
    markers, and the boxes of its legend, insets and other texts (not the managed labels)."""
    paths, points = [], []
    for ln in ax.lines:
        if not ln.get_visible() or ln.get_gid() == LEADER_GID:
            continue
        if ln.get_linestyle() not in ("None", "", " ", "none") and ln.get_linewidth() > 0:
            paths.append(ln.get_transform().transform_path(ln.get_path()))
        if ln.get_marker() not in (None, "None", "", " ", "none"):
            xy = ln.get_transform().transform(ln.get_xydata())
            points.append(xy[np.all(np.isfinite(xy), axis=1)])
    legend = ax.get_legend()
    boxes = [legend.get_window_extent()] if legend is not None and legend.get_visible() else []
    boxes += [child.get_tightbbox() for child in ax.child_axes if child.get_visible()]  # insets
    boxes += [_text_box(t) for t in ax.texts
              if t.get_visible() and t.get_gid() not in (LABEL_GID, LEADER_GID) and t.get_text().strip()]
    return paths, (np.concatenate(points) if points else np.empty((0, 2))), boxes


def _text_box(t):
    """The text's own box (an annotation's ``get_window_extent`` includes its arrow), at its
    current offset."""
    from matplotlib.text import Annotation, Text

    renderer = t.figure.canvas.get_renderer()
    if isinstance(t, Annotation):
        t.update_positions(renderer)
    return Text.get_window_extent(t, renderer)


def _padded(bbox, pad):
    from matplotlib.transforms import Bbox

    return Bbox.from_extents(bbox.x0 - pad, bbox.y0 - pad, bbox.x1 + pad, bbox.y1 + pad)


def _leader_segment(ax, xy, bbox):
    """The display segment a leader would draw: from the point ``xy`` (data) to the label's box."""
    from matplotlib.path import Path

    px, py = ax.transData.transform(xy)
    qx, qy = min(max(px, bbox.x0), bbox.x1), min(max(py, bbox.y0), bbox.y1)
    return Path([[px, py], [qx, qy]])


def _cost(ax, bbox, obstacles, placed=()) -> int:
    """How badly a label box sits: outside the axes (worst), on another label, the legend or an
    inset, then on lines and markers (within :data:`LINE_PAD` pixels: a line touching a label
    is as bad as one crossing it)."""
    paths, points, boxes = obstacles
    ab = ax.bbox
    cost = 1000 * int(bbox.x0 < ab.x0 or bbox.x1 > ab.x1 or bbox.y0 < ab.y0 or bbox.y1 > ab.y1)
    cost += 100 * sum(int(bbox.overlaps(b)) for b in list(boxes) + list(placed))
    near = _padded(bbox, LINE_PAD)
    cost += 10 * sum(int(p.intersects_bbox(near, filled=False)) for p in paths)
    if points.size:
        pad = 4.0  # markers are a few pixels wide
        cost += 10 * int(np.count_nonzero((points[:, 0] > bbox.x0 - pad) & (points[:, 0] < bbox.x1 + pad)
                                          & (points[:, 1] > bbox.y0 - pad) & (points[:, 1] < bbox.y1 + pad)))
    return cost


def _candidates():
    """Offsets tried after a label's own four sides: a grid of :data:`PLACE_STEP` points out to
    :data:`PLACE_RADIUS` around its point, nearest first (ties in a fixed order)."""
    n = int(PLACE_RADIUS // PLACE_STEP)
    k = np.arange(-n, n + 1) * PLACE_STEP
    dx, dy = (a.ravel() for a in np.meshgrid(k, k))
    r = np.hypot(dx, dy)
    keep = (r > 0) & (r <= PLACE_RADIUS)
    order = np.lexsort((dx[keep], -dy[keep], r[keep]))
    return tuple(zip(dx[keep][order].tolist(), dy[keep][order].tolist()))


#: Step and reach (points) of the grid of places :func:`place_label` tries beyond the four sides.
PLACE_STEP = 6.0
PLACE_RADIUS = 120.0
CANDIDATES = _candidates()


def _markers_on(segment, points, pad: float = 6.0) -> int:
    """How many marker ``points`` (display) a leader ``segment`` passes within ``pad`` pixels of,
    not counting the label's own point (its start)."""
    if not points.size:
        return 0
    a, b = np.asarray(segment[0], float), np.asarray(segment[1], float)
    d = b - a
    t = np.clip(((points - a) @ d) / max(float(d @ d), 1e-12), 0.0, 1.0)
    dist = np.hypot(*(points - (a + t[:, None] * d)).T)
    own = np.hypot(*(points - a).T) <= pad
    return int(np.count_nonzero((dist < pad) & ~own))


def _alignment(ha, dx, dy, flip=False):
    """Alignment of a label offset ``(dx, dy)`` from its point: away from the point."""
    if dx == 0:
        h = "center"
    elif flip:
        h = {"left": "right", "right": "left"}.get(ha, ha) if dx < 0 else ha
    else:
        h = "left" if dx > 0 else "right"
    return h, ("center" if dy == 0 else "baseline" if dy > 0 else "top")


def place_label(ax, label, obstacles=None, placed=()) -> None:
    """Put ``label`` where it is inside ``ax`` and overlaps neither the boxes ``placed`` (the
    labels placed before it) nor the legend, insets, other texts, lines and markers: its own
    offset, mirrored left/right and up/down, then the places of :data:`CANDIDATES` (nearest
    first); the first that touches nothing, else the one that touches least (a label placed
    away from its point gets a leader line to it)."""
    from matplotlib.transforms import Affine2D

    obstacles = _obstacles(ax) if obstacles is None else obstacles
    ox, oy = _OWN.get(label, _OFFSETS.get(label, label.xyann))
    ha = _OWN_HA.setdefault(label, label.get_ha())
    sides = [(sx * ox, sy * oy) for sx, sy in ((1, 1), (-1, 1), (1, -1), (-1, -1))]
    base = {}  # (ha, va) -> the label's box at offset (0, 0)
    px = ax.figure.dpi / 72.0
    best = None
    for k, (dx, dy) in enumerate(sides + list(CANDIDATES)):
        al = _alignment(ha, dx, dy, flip=k < 4)
        if al not in base:
            label.xyann = (0.0, 0.0)
            label.set_ha(al[0])
            label.set_va(al[1])
            base[al] = _text_box(label)
        box = base[al].transformed(Affine2D().translate(dx * px, dy * px))
        cost = _cost(ax, box, obstacles, placed)
        if best is not None and cost >= best[0]:
            continue
        if k >= 4:
            leader = _leader_segment(ax, label.xy, box)
            cost += 100 * sum(int(leader.intersects_bbox(b, filled=False)) for b in placed)
            cost += 10 * _markers_on(leader.vertices, obstacles[1])
        if best is None or cost < best[0]:
            best = (cost, k, (float(dx), float(dy)), al)
        if cost == 0:
            break
    label.xyann = best[2]
    label.set_ha(best[3][0])
    label.set_va(best[3][1])
    _OFFSETS[label] = best[2]
    if best[1] >= 4:  # moved away from its point: a leader shows which point it names
        _FAR.add(label)
    else:
        _FAR.discard(label)


def _duplicates(labels) -> list:
    """Hide the labels that repeat an earlier label's text at the same point; returns the rest."""
    keep, seen = [], []
    for a in labels:
        if not a.get_visible():
            continue
        p = a.axes.transData.transform(a.xy)
        if any(a.get_text() == t and abs(p[0] - q[0]) + abs(p[1] - q[1]) <= DUPLICATE_TOLERANCE
               for t, q in seen):
            a.set_visible(False)
            _HIDDEN.add(a)
            continue
        seen.append((a.get_text(), p))
        keep.append(a)
    return keep


def repel_labels(ax, labels=None, *, spacing: float = LABEL_SPACING, place: bool = True) -> list:
    """Place the labels of ``ax`` so that none overlaps another, the legend or a line; returns
    the visible ones.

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
        First put each label, in turn, where it is inside the axes and off the labels placed
        before it, the lines and the legend (:func:`place_label`); then any labels that still
        overlap are moved apart vertically.
    """
    labels = managed_labels(ax) if labels is None else list(labels)
    ax.get_xlim(), ax.get_ylim()  # bring the limits up to date: they place the labels
    if ax.get_axes_locator() is not None:
        ax.figure.draw_without_rendering()  # an inset is positioned at draw time
    for a in labels:  # start from the labels' own offsets (idempotent; later diagrams too)
        if a in _HIDDEN:
            a.set_visible(True)
            _HIDDEN.discard(a)
        _OWN.setdefault(a, _OFFSETS.get(a, a.xyann))
        a.xyann = _OWN[a]
        if a in _OWN_HA:
            a.set_ha(_OWN_HA[a])
        _OFFSETS[a] = _OWN[a]
        _FAR.discard(a)
    for a in labels:  # leaders of an earlier call are not obstacles of this one
        _leader(ax, a, False)
    _freeze_legend(ax)
    keep = _duplicates(labels)
    gap = spacing * ax.bbox.height
    if place:
        obstacles = _obstacles(ax)
        placed = []
        for a in keep:
            place_label(ax, a, obstacles, placed)
            placed.append(_padded(_text_box(a), gap / 2))
    boxes = [(b.x0, b.x1, b.y0, b.y1) for b in (_text_box(a) for a in keep)]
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
        moved = abs(dy) > LEADER_MIN_SHIFT or a in _FAR
        _leader(ax, a, moved and _distance(ax, a) * points_per_pixel > LEADER_MIN_DISTANCE)
    return keep


def refresh_labels(fig) -> None:
    """Place the labels of every axes of ``fig`` (and of their insets) again, for the figure's
    current layout: a ``tight_layout``, a new size or a longer title after plotting moves the
    lines under labels placed in offset points (:func:`repel_labels`, idempotent)."""
    for ax in fig.axes:
        for a in (ax, *ax.child_axes):
            if managed_labels(a):
                repel_labels(a)


def _freeze_legend(ax) -> None:
    """Pin a legend at ``loc='best'`` where it is now: matplotlib places such a legend again at
    draw time, without regard to the labels placed around it, and may put it on one."""
    legend = ax.get_legend()
    if legend is None or not legend.get_visible() or legend._get_loc() != 0:  # 0: 'best'
        return
    was = legend.get_window_extent()
    to_axes = ax.transAxes.inverted()
    legend.set_loc("lower left")
    legend.set_bbox_to_anchor(tuple(to_axes.transform((was.x0, was.y0))), transform=ax.transAxes)
    now = legend.get_window_extent()  # the same place, less the legend's border pad
    x, y = to_axes.transform((2 * was.x0 - now.x0, 2 * was.y0 - now.y0))
    legend.set_bbox_to_anchor((x, y), transform=ax.transAxes)


def _distance(ax, label) -> float:
    """Display distance (pixels) from a label's point to its box."""
    box = _text_box(label)
    px, py = ax.transData.transform(label.xy)
    return float(np.hypot(max(box.x0 - px, 0.0, px - box.x1), max(box.y0 - py, 0.0, py - box.y1)))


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
