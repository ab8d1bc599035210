"""The automated figure check (tests/plotting/figure_check.py): it finds what it claims to find,
and every result's ``.plot()`` and the bifurcation figures pass it."""

import importlib.util
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402



def _load(path, name):
    spec = importlib.util.spec_from_file_location(name, path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


HERE = Path(__file__).resolve().parent
figure_problems = _load(HERE / "figure_check.py", "dfhunt_figure_check").figure_problems


@pytest.fixture(autouse=True)
def _close():
    yield
    plt.close("all")


def _axes():
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.set_xlim(0, 10)
    ax.set_ylim(0, 10)
    return fig, ax


def test_a_label_outside_the_axes_is_found():
    fig, ax = _axes()
    ax.annotate("fold 185.14 ft/s", (9.8, 5), xytext=(5, 3), textcoords="offset points")
    assert figure_problems(fig) == ["outside: 'fold 185.14 ft/s' leaves its axes"]


def test_overlapping_labels_and_a_label_on_the_title_are_found():
    fig, ax = _axes()
    ax.set_title("a title")
    ax.text(2, 5, "lowest 86.84 ft/s")
    ax.text(2.2, 5.1, "lowest 103.27 ft/s")
    ax.text(4.5, 10.3, "on the title", clip_on=False)
    p = figure_problems(fig)
    assert "overlap: 'lowest 86.84 ft/s' and 'lowest 103.27 ft/s'" in p
    assert "overlap: 'on the title' and title 'a title'" in p


def test_a_legend_entry_that_draws_nothing_is_found():
    fig, ax = _axes()
    ax.plot([1, 2], [1, 2], label="drawn")
    ax.plot([5], [5], label="one point, no marker")          # a line through one point
    ax.plot([1, 2], [np.nan, np.nan], label="all NaN")
    ax.plot([20, 30], [1, 2], label="off the view")
    ax.plot([3], [3], "o", label="a marker")
    ax.legend()
    assert figure_problems(fig) == [
        "not drawn: legend entry 'one point, no marker'", "not drawn: legend entry 'all NaN'",
        "not drawn: legend entry 'off the view'"]


def test_a_point_label_crossed_by_a_dotted_line_is_found_and_a_leader_is_not():
    from dfhunt.plotting.labels import point_label, repel_labels

    fig, ax = _axes()
    ax.axvline(5.5, ls=":", label="lowest")
    point_label(ax, (5, 5), "a long label across the line", offset=(2, 2))
    p = figure_problems(fig)
    assert p == ["crossed: 'a long label across the line' by the line 'lowest'"]
    fig, ax = _axes()
    ax.plot([0, 10], [5, 5], ls="--")
    for k in range(4):  # labels pushed away from their points get leaders, which cross nothing
        point_label(ax, (1 + k * 0.01, 5), f"label {k}", offset=(3, 3))
    repel_labels(ax)
    assert not [q for q in figure_problems(fig) if q.startswith("crossed")]


def test_an_inset_without_axis_labels_is_found():
    fig, ax = _axes()
    inset = ax.inset_axes((0.5, 0.5, 0.4, 0.4))
    inset.plot([1, 2], [1, 2])
    assert figure_problems(fig) == ["unlabelled: an inset's x axis has numbers but no label",
                                    "unlabelled: an inset's y axis has numbers but no label"]
    inset.set_xlabel("V [ft/s]")
    inset.set_ylabel("Y [ft]")
    assert figure_problems(fig) == []


def test_the_nyquist_picture_states_its_units():
    from dfhunt.wheelset import get_preset, get_profile, hunting_limit_cycles

    h = hunting_limit_cycles(get_preset("garg-base"), get_profile("garg-conical-new"), 183.5).plot()
    assert figure_problems(h.figure) == []
    legend = [t.get_text() for t in h.legend.get_texts()]
    assert any("ticks: A in ft" in t for t in legend) and any("A=0.05702 ft" in t for t in legend)
    texts = [t.get_text() for t in h.axes[0, 0].texts if t.get_visible()]
    assert any("ft\nω=" in t and "rad/s" in t for t in texts)
    assert "[1]" in h.axes[0, 0].get_xlabel()


RESULTS_TESTS = _load(HERE.parent / "test_results.py", "dfhunt_test_results")
PLOTTED = [n for n in RESULTS_TESTS.NAMES if RESULTS_TESTS.RESULTS[n].no_plot_reason is None]


@pytest.mark.parametrize("name", PLOTTED)
def test_every_result_plot_passes_the_figure_check(name):
    h = RESULTS_TESTS.example(name).plot()
    assert figure_problems(h.figure) == []


def test_the_default_bifurcation_figure_passes_and_zooms_the_hunting_region():
    from dfhunt.wheelset import bifurcation_diagram, get_preset, get_profile

    fig, ax = plt.subplots(figsize=(7, 5))
    for v in ("report", "sidf"):
        bifurcation_diagram(get_preset("garg-base"), get_profile("garg-conical-new"),
                            conicity_df=v).plot(ax=ax)
    assert figure_problems(fig) == []
    (inset,) = ax.child_axes
    lo, hi = inset.get_xlim()
    assert lo < 181.12 and hi > 185.14 and hi - lo < 15  # 181-185 ft/s readable


def test_unresolved_folds_are_drawn_unlabelled_and_listed_in_the_legend():
    import dataclasses

    from dfhunt.plotting.labels import managed_labels
    from dfhunt.wheelset import bifurcation_diagram, get_preset, get_profile

    d = bifurcation_diagram(get_preset("garg-base"), get_profile("garg-conical-new"))
    f = dataclasses.replace(d.folds[0], resolved=False, resolution="not resolved: test")
    h = dataclasses.replace(d, folds=(f,)).plot()
    assert figure_problems(h.figure) == []
    texts = [t.get_text() for a in h.figure.axes for t in managed_labels(a) if t.get_visible()]
    assert not any("fold" in t for t in texts)
    assert any("folds of the table's grid (not resolved)" in t.get_text()
               for t in h.legend.get_texts())


def test_a_label_touching_a_line_on_a_marker_or_under_a_leader_is_found():
    from dfhunt.plotting.labels import LEADER_GID, point_label

    fig, ax = _axes()
    lab = point_label(ax, (2, 5), "touching", offset=(4, 4))
    fig.draw_without_rendering()
    b = lab.get_window_extent()
    y = ax.transData.inverted().transform((0, b.y0 - 0.5))[1]  # half a pixel below its box
    ax.axhline(y, label="under")
    ax.plot([7], [7], "s", label="a fold")
    point_label(ax, (7, 7), "on the fold", offset=(-10, -3))
    lead = ax.annotate("", (6, 1), xytext=(9, 4), arrowprops=dict(arrowstyle="-"))
    lead.set_gid(LEADER_GID)
    point_label(ax, (7.2, 2.2), "under a leader", offset=(0, 0))
    p = figure_problems(fig)
    assert len(p) == 3, p
    assert "crossed: 'touching' by the line 'under'" in p
    assert "covers: 'on the fold' covers a marker of 'a fold'" in p
    assert "crossed: 'under a leader' by a leader line" in p


def _cli_figures(monkeypatch, args):
    """The figures a CLI command saves, each with the figure check's findings at save time."""
    from matplotlib.figure import Figure

    from dfhunt.cli import main

    found = []
    orig = Figure.savefig

    def savefig(self, fname, *a, **k):  # as saved: after any layout the command made
        found.append((getattr(fname, "name", str(fname)), figure_problems(self)))
        return orig(self, fname, *a, **k)

    monkeypatch.setattr(Figure, "savefig", savefig)
    assert main(args) == 0
    return found


LAW_BRAND = ["--preset", "law-brand", "--profile", "poly:0,0.05,0,2.5344", "--max-amplitude", "0.3",
             "--flange", "0.03:2e5"]


@pytest.mark.parametrize("args", [
    # docs/flange.md's command and the narrower window (folds 255.98 / 268.76 ft/s
    # beyond it): the fold labels were crossed by the other diagram's branch
    ["bifurcation", *LAW_BRAND, "--speeds", "100:300:50"],
    ["bifurcation", *LAW_BRAND, "--speeds", "150:250:50"],
    # notebook 08: the saturated balance's end label and the lowest speed beside a speed marker
    ["bifurcation", "--creep", "she:0.3", "--set", "k_track=inf", "--conicity-df", "sidf",
     "--amplitudes", "0:0.185:0.00125", "--speeds", "179.5,183,186"],
    # the pair: the lowest-speed labels run up their dotted lines among the branches
    ["bifurcation", "--profile", "wheel=s1002,rail=uic60"],
    ["bifurcation", "--profile", "wheel=s1002,rail=uic60", "--creep-coefficients", "preset"],
    ["assess", "--profile", "wheel=s1002,rail=uic60"],
    ["assess", "--profile", "wheel=s1002,rail=uic60", "--creep-coefficients", "preset"],
    # a vehicle's two panels: tight_layout after plotting moved the branches under the labels
    ["bifurcation", "--preset", "cooperrider-dytsi"],
], ids=["law-brand-docs", "law-brand-150-250", "nb08-she0.3", "pair", "pair-preset-creep",
        "assess-pair", "assess-pair-preset-creep", "vehicle"])
def test_the_cli_figures_pass_the_figure_check(monkeypatch, tmp_path, capsys, args):
    """Every figure the command saves, checked as saved (the CLI writes PNGs through
    matplotlib's Figure.savefig, after its own layout)."""
    found = _cli_figures(monkeypatch, [*args, "--out", str(tmp_path / "out")])
    assert found and all(p == [] for _, p in found), found


def test_a_figure_resized_after_plotting_is_saved_with_its_labels_placed_again(tmp_path):
    """PlotHandle.savefig places the labels again for the layout as it is when saved."""
    from dfhunt.studies import law_brand_profile
    from dfhunt.wheelset import bifurcation_diagram, flange_contact, get_preset

    params = get_preset("law-brand")
    fl = flange_contact(0.03, 2e5, params=params)
    fig, ax = plt.subplots(figsize=(7, 5))
    for v in ("report", "sidf"):
        h = bifurcation_diagram(params, law_brand_profile(2.5344), conicity_df=v,
                                lateral_blocks=[fl]).plot(ax=ax)
    fig.set_size_inches(9, 4)  # after plotting: the labels sat where the lines now run
    moved = figure_problems(fig)
    h.savefig(tmp_path / "f.png")
    assert moved and figure_problems(fig) == []


def test_the_vehicle_branch_marks_each_computed_orbit(tmp_path):
    """The exact branch's curves join its orbits; a dot marks each one (where the continuation
    actually computed), one legend entry says how many."""
    branch = RESULTS_TESTS.example("VehicleOrbitBranch")
    h = branch.plot()
    dots = [ln for ln in h.axes[0, 0].get_lines() if ln.get_marker() == "."]
    assert dots and all(len(ln.get_xdata()) == len(branch.orbits) for ln in dots)
    np.testing.assert_array_equal(dots[0].get_xdata(), branch.speeds)
    assert f"{len(branch.orbits)} orbits computed" in [t.get_text() for t in h.legend.get_texts()]
    assert figure_problems(h.figure) == []
