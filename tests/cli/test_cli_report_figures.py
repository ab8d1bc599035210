"""`dfhunt report` on a wheel-rail pair prints what its figures show: the peak on the figures'
grid beside the table rows' one, each invalid row's reason once, no Section 3 cone line."""

import pytest

from dfhunt.cli import main


def test_report_on_a_pair_prints_the_figure_grid_and_each_reason_once(tmp_path, capsys, monkeypatch):
    monkeypatch.setenv("MPLBACKEND", "Agg")
    code = main(["report", "--profile", "wheel=s1002,rail=uic60", "--out", str(tmp_path / "r")])
    out = capsys.readouterr().out
    assert code == 0
    lines = out.splitlines()
    grid = [ln for ln in lines if ln.strip().startswith("fig. grid ")]
    assert len(grid) == 2  # one per conicity DF: the table keeps 4 valid rows of 20
    # the figures' peak is at the Hopf point printed above (the table rows' peak is below 115)
    hopf_line = [ln for ln in lines if "Hopf point" in ln][0]
    hopf = float(hopf_line.split("):")[1].split()[0])
    peaks = [float(ln.split()[2]) for ln in grid]
    rows = [float(ln.split()[1]) for ln in lines if ln.strip().startswith(("report ", "sidf "))]
    assert all(abs(p / hopf - 1) < 0.01 for p in peaks) and all(v < 0.9 * hopf for v in rows)
    invalid = [ln for ln in lines if ln.strip().startswith("invalid (")]
    assert len(invalid) == 1 and "every conicity DF" in invalid[0]
    assert invalid[0].count("0.045") == 1 and "outside the profile's validity" in invalid[0]


def test_the_cone_line_is_drawn_only_for_a_profile_it_describes(tmp_path, monkeypatch):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from dfhunt.plotting import curves

    drawn = []
    real = curves.critical_speed_plot

    def spy(*a, **k):
        drawn.append(k.get("levels", ()))
        return real(*a, **k)

    monkeypatch.setattr(curves, "critical_speed_plot", spy)
    assert main(["report", "--profile", "wheel=s1002,rail=uic60", "--out", str(tmp_path / "a")]) == 0
    assert drawn[0] == ()
    drawn.clear()
    assert main(["report", "--out", str(tmp_path / "b")]) == 0
    assert "Section 3 cone" in drawn[0][0][1] and drawn[0][0][0] == pytest.approx(184.16, abs=5e-3)
    plt.close("all")


def test_finer_pair_profiles_recompute_the_contact_on_finer_grids():
    import argparse

    import numpy as np

    from dfhunt.cli._profiles import PAIR_Y_GRID_MM, finer_pair_profiles
    from dfhunt.geometry.sources import profile_source
    from dfhunt.geometry.fold_resolution import table_grid_step
    from dfhunt.wheelset import get_preset

    p = get_preset("garg-base")
    assert finer_pair_profiles(argparse.Namespace(profile="cone:0.05"), p) is None
    text = "wheel=s1002,rail=uic60"
    base = profile_source(text, "ft").profile
    finer = finer_pair_profiles(argparse.Namespace(profile=text), p)
    h = PAIR_Y_GRID_MM[2] / 304.8
    assert table_grid_step(base) == pytest.approx(h, rel=1e-6)
    assert [table_grid_step(f) / h for f in finer] == pytest.approx([0.5, 0.25], rel=1e-6)
    # the same pair: equal on the base grid's points (rigid contact recomputed, not interpolated)
    y = base.y_grid[np.abs(base.y_grid) < 0.03]
    np.testing.assert_allclose(finer[1].delta_r(y), base.delta_r(y), rtol=0, atol=1e-9)
