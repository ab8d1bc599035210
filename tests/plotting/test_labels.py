"""The label repel: no two label bounding boxes overlap (renderer's get_window_extent)."""

import itertools

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

from dfhunt.plotting.labels import (  # noqa: E402
    LABEL_SPACING,
    LEADER_GID,
    LEADER_MIN_DISTANCE,
    managed_labels,
    point_label,
    repel_labels,
)


@pytest.fixture(autouse=True)
def _close():
    yield
    plt.close("all")


def boxes(ax):
    renderer = ax.figure.canvas.get_renderer()
    return [t.get_window_extent(renderer) for t in managed_labels(ax) if t.get_visible()]


def overlapping(ax) -> list:
    bb = boxes(ax)
    return [(i, j) for i, j in itertools.combinations(range(len(bb)), 2) if bb[i].overlaps(bb[j])]


def crowded(seed=0, n=14):
    """Labels of points packed into a small corner of the axes (texts of several lengths)."""
    rng = np.random.default_rng(seed)
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.set_xlim(0, 10)
    ax.set_ylim(0, 10)
    pts = np.column_stack([rng.uniform(2, 3, n), rng.uniform(4, 4.6, n)])
    for k, (x, y) in enumerate(pts):
        point_label(ax, (x, y), f"label {k} " + "x" * (k % 5))
    return fig, ax


def test_crowded_labels_overlap_before_and_not_after():
    fig, ax = crowded()
    assert overlapping(ax)  # the test can fail: they do overlap as placed
    shown = repel_labels(ax)
    assert len(shown) == 14 and overlapping(ax) == []
    fig.savefig(__import__("io").BytesIO(), format="png")  # a real draw keeps them apart
    assert overlapping(ax) == []


def test_the_vertical_gap_is_the_spacing():
    fig, ax = crowded(n=6)
    repel_labels(ax, spacing=0.05)
    bb = sorted(boxes(ax), key=lambda b: b.y0)
    gap = 0.05 * ax.bbox.height
    for a, b in zip(bb, bb[1:]):
        if a.x0 < b.x1 and b.x0 < a.x1:
            assert b.y0 - a.y1 >= gap - 1e-6
    assert LABEL_SPACING < 0.05


def test_deterministic_and_idempotent():
    _, ax1 = crowded(seed=3)
    _, ax2 = crowded(seed=3)
    repel_labels(ax1)
    repel_labels(ax2)
    first = [t.xyann for t in managed_labels(ax1)]
    assert first == [t.xyann for t in managed_labels(ax2)]
    repel_labels(ax1)  # again (another diagram drawn): the same places, not further
    assert [t.xyann for t in managed_labels(ax1)] == first


def test_labels_apart_stay_put_and_moved_ones_get_a_leader():
    fig, ax = plt.subplots()
    ax.set_xlim(0, 10)
    ax.set_ylim(0, 10)
    far = [point_label(ax, (1, 1), "far left"), point_label(ax, (8, 8), "far right")]
    repel_labels(ax)
    assert [t.xyann for t in far] == [(4.0, 4.0), (4.0, 4.0)]
    assert not [t for t in ax.texts if t.get_gid() == LEADER_GID]
    # four labels of one point fit its four sides; the other four are placed further away
    # and each of those gets a leader to the point
    pile = [point_label(ax, (5, 5), f"pile {k}") for k in range(8)]
    repel_labels(ax)
    assert overlapping(ax) == []
    px = ax.transData.transform((5, 5))
    far = [t for t in pile if _distance_pt(ax, t, px) > LEADER_MIN_DISTANCE]
    leaders = [t for t in ax.texts if t.get_gid() == LEADER_GID]
    assert len(far) >= 4 and len(leaders) == len(far)
    assert {tuple(np.round(a.xyann, 6)) for a in leaders} == {tuple(np.round(t.xyann, 6)) for t in far}


def _distance_pt(ax, t, p):
    b = boxes_of(ax, t)
    d = np.hypot(max(b.x0 - p[0], 0, p[0] - b.x1), max(b.y0 - p[1], 0, p[1] - b.y1))
    return d * 72.0 / ax.figure.dpi


def boxes_of(ax, t):
    from matplotlib.text import Text

    t.update_positions(ax.figure.canvas.get_renderer())
    return Text.get_window_extent(t, ax.figure.canvas.get_renderer())


def test_identical_labels_of_one_point_are_drawn_once():
    fig, ax = plt.subplots()
    ax.set_xlim(0, 10)
    ax.set_ylim(0, 10)
    a = point_label(ax, (5, 0.5), "Hopf 181.12 ft/s")
    b = point_label(ax, (5, 0.5), "Hopf 181.12 ft/s")
    c = point_label(ax, (5, 0.5), "fold 184.09 ft/s")
    shown = repel_labels(ax)
    assert shown == [a, c] and a.get_visible() and not b.get_visible()


def test_a_stack_at_the_top_is_brought_back_inside():
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.set_xlim(0, 10)
    ax.set_ylim(0, 10)
    for k in range(5):
        point_label(ax, (5, 9.6), f"near the top {k}")
    repel_labels(ax)
    assert overlapping(ax) == []
    assert max(b.y1 for b in boxes(ax)) <= ax.bbox.y1 + 1e-6


def test_bifurcation_labels_of_two_diagrams_never_overlap():
    from dfhunt.wheelset import bifurcation_diagram, get_preset, get_profile

    params, profile = get_preset("garg-base"), get_profile("garg-conical-new")
    fig, ax = plt.subplots(figsize=(7, 5))
    for v in ("report", "sidf"):
        h = bifurcation_diagram(params, profile, conicity_df=v).plot(ax=ax)
    # the hunting region (181-185 ft/s of 85-190) is zoomed in an inset, which labels its points
    assert len(ax.child_axes) == 1
    texts = [t.get_text() for a in (ax, *ax.child_axes) for t in managed_labels(a) if t.get_visible()]
    # both Hopf points are the same point: one label; two folds, two lowest speeds
    assert sorted(t.split()[0] for t in texts) == ["Hopf", "fold", "fold", "lowest", "lowest"]
    assert overlapping(ax) == [] and overlapping(ax.child_axes[0]) == []
    assert h.axes[0, 0] is ax


def test_flange_diagram_labels_never_overlap_and_the_title_names_the_flange():
    from dfhunt.studies import law_brand_profile
    from dfhunt.wheelset import bifurcation_diagram, flange_contact, get_preset

    params = get_preset("law-brand")
    fl = flange_contact(0.03, 2e5, params=params)
    fig, ax = plt.subplots(figsize=(7, 5))
    diagrams = [bifurcation_diagram(params, law_brand_profile(2.5344), conicity_df=v,
                                    lateral_blocks=[fl]) for v in ("report", "sidf")]
    for d in diagrams:
        h = d.plot(ax=ax)
    assert overlapping(ax) == []
    title = h.axes[0, 0].get_title()
    assert "law-brand" in title and "law-brand-cubic:2.5344" in title
    assert "flange: clearance 0.03 ft, k_f 200000 lbf/ft" in title.replace("\n", " ")
    # the lowest speed is a fold here (the flange branch appears there): one label says both
    assert [d.lowest_speed_at for d in diagrams] == ["fold", "fold"]
    # the Hopf point and those folds lie within 2.2 ft/s of each other (124.46 .. 126.56 ft/s):
    # they are drawn and labelled in the inset near the Hopf point (its axis gives the unit)
    (inset,) = ax.child_axes
    assert "V [ft/s]" == inset.get_xlabel() and "near the Hopf point" in inset.get_title()
    lowest = [t.get_text() for a in (ax, inset) for t in managed_labels(a) if "lowest" in t.get_text()]
    assert lowest == [f"fold {d.lowest_speed:.2f}\n= lowest" for d in diagrams]


def test_a_best_legend_is_pinned_where_the_labels_were_placed_around_it():
    """matplotlib places a loc='best' legend again at every draw, blind to the labels (and after
    a layout change elsewhere): repel_labels pins it where it was when the labels avoided it."""
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot([0, 10], [0, 10], label="a line")
    ax.set_xlim(0, 10)
    ax.set_ylim(0, 10)
    legend = ax.legend(loc="best")
    before = legend.get_window_extent().transformed(ax.transAxes.inverted())
    lab = point_label(ax, (8, 1.5), "a label near the legend", offset=(-4, 4), ha="right")
    repel_labels(ax)
    fig.set_size_inches(8, 3)  # a new layout: a 'best' legend would move
    fig.draw_without_rendering()
    after = legend.get_window_extent().transformed(ax.transAxes.inverted())
    assert legend._get_loc() != 0
    assert np.allclose([after.x0, after.y0], [before.x0, before.y0], atol=0.02)
    assert not boxes_of(ax, lab).overlaps(legend.get_window_extent())
