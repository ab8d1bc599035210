"""The one plot handle: a python-control ControlPlot with 2-D axes, per-axes lines and savefig."""

import matplotlib

matplotlib.use("Agg")

import control  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

from dfhunt.plotting import PlotHandle  # noqa: E402
from dfhunt.plotting.handle import axes_grid, wrap_title  # noqa: E402


@pytest.fixture(autouse=True)
def _close():
    yield
    plt.close("all")


def test_is_a_control_plot_with_2d_axes_and_lines_sorted_onto_them():
    fig, (top, bottom) = plt.subplots(2, 1)
    a = top.plot([0, 1], [0, 1])
    b = bottom.plot([0, 1], [1, 0]) + bottom.plot([0, 1], [2, 2])
    h = PlotHandle([b, [a]], [top, bottom], fig)   # any nesting, any order
    assert isinstance(h, control.ControlPlot)
    assert h.axes.shape == (2, 1) and h.axes[0, 0] is top and h.axes[1, 0] is bottom
    assert h.lines.shape == (2, 1)
    assert h.lines[0, 0] == a and h.lines[1, 0] == b
    assert h.artists() == a + b and h.figure is fig
    one = PlotHandle(a, top)
    assert one.axes.shape == (1, 1) and one.figure is fig


def test_a_grid_keeps_its_layout():
    fig, grid = axes_grid(None, (2, 3))
    assert grid.shape == (2, 3)
    h = PlotHandle([], grid)
    assert h.axes.shape == (2, 3) and all(h.lines[i] == [] for i in np.ndindex(2, 3))
    fig2, again = axes_grid(list(grid.ravel()), (3, 2))
    assert again.shape == (3, 2) and again[2, 1] is grid[1, 2] and fig2 is fig
    with pytest.raises(ValueError, match="must hold 2 axes \\(y and psi\\); got 6"):
        axes_grid(grid, (2, 1), what="y and psi")


def test_bad_axes_are_refused():
    with pytest.raises(ValueError, match="non-empty"):
        PlotHandle([], [])


def test_savefig_replaces_an_image_as_matplotlib_does_and_refuses_on_request(tmp_path):
    fig, ax = plt.subplots()
    h = PlotHandle(ax.plot([0, 1]), ax)
    path = tmp_path / "f.png"
    assert h.savefig(path) == path
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    before = path.stat().st_size
    h.savefig(path, dpi=50)  # a rerun of a script: replaced (issue 23, item 7)
    assert 0 < path.stat().st_size < before
    with pytest.raises(FileExistsError, match="overwrite=True"):
        h.savefig(path, overwrite=False)
    link = tmp_path / "link.png"
    link.symlink_to(path)
    with pytest.raises(ValueError, match="symbolic link"):
        h.savefig(link)
    assert link.is_symlink() and path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_every_result_plot_returns_the_same_handle_type():
    from dfhunt.geometry import fit_profile
    from dfhunt.wheelset import get_preset, get_profile, simulate

    yw = np.linspace(-70, 60, 261)
    f = fit_profile(yw, 0.05 * yw, degree=[1, 2, 3])
    h = f.plot()
    assert type(h) is PlotHandle and h.axes.shape == (1, 2)  # the axes and its twin
    assert len(h.lines[0, 0]) == 2 and len(h.lines[0, 1]) == 1
    s = simulate(get_preset("garg-base"), get_profile("garg-conical-new"), 150.0,
                 [0.01, 0, 0, 0], (0.0, 0.5))
    h = s.plot()
    assert type(h) is PlotHandle and h.axes.shape == (2, 1)
    np.testing.assert_array_equal(h.lines[0, 0][0].get_ydata(), s.y)
    np.testing.assert_array_equal(h.lines[1, 0][0].get_ydata(), s.psi)
    fig, axes = plt.subplots(1, 2)
    h = s.plot(ax=axes)   # user axes: any array-like of two
    assert h.axes[0, 0] is axes[0] and h.axes[1, 0] is axes[1]


def test_titles_break_at_the_setting_separators():
    t = wrap_title("Hunting limit cycles", "law-brand / poly:0,0.05,0,2.5344 / flange: clearance 0.03 ft,"
                   " k_f 200000 lbf/ft", width=64)
    assert t.splitlines() == ["Hunting limit cycles: law-brand / poly:0,0.05,0,2.5344 /",
                              "flange: clearance 0.03 ft, k_f 200000 lbf/ft"]
    assert wrap_title("Hunting limit cycles", "") == "Hunting limit cycles"
    assert wrap_title("a / b") == "a / b"
