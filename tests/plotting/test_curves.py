"""Figures of the report's scheme: no line hidden under another, the reference lines explained."""

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

from dfhunt.plotting.curves import critical_speed_plot  # noqa: E402
from dfhunt.wheelset import critical_speed_curve, flange_contact, get_preset, get_profile  # noqa: E402

P, PROF = get_preset("garg-base"), get_profile("garg-conical-new")
Y = np.linspace(0.001, 0.185, 200)


@pytest.fixture(autouse=True)
def _close():
    yield
    plt.close("all")


def curves(**kw):
    return [critical_speed_curve(P, PROF, Y, conicity_df=v, **kw) for v in ("report", "sidf")]


def data_lines(h):
    """The curves' lines (labelled by their conicity describing functions)."""
    return [a for a in h.lines[0, 0] if a.get_label().startswith("conicity DF")]


@pytest.mark.parametrize("quantity", ["K_g", "K_a"])
def test_gravitational_terms_coincide_and_the_plot_says_why(quantity):
    # K_g* and K_a* are profile terms: the conicity describing function does not enter them
    cs = curves()
    np.testing.assert_array_equal(getattr(cs[0], quantity), getattr(cs[1], quantity))
    h = critical_speed_plot(cs, quantity)
    (line,) = data_lines(h)
    label = line.get_label()
    assert "report = sidf" in label and "identical" in label and "does not depend on the conicity DF" in label


def test_different_curves_get_different_line_styles():
    h = critical_speed_plot(curves(), "V_cr")
    a, b = data_lines(h)
    assert a.get_linestyle() != b.get_linestyle()
    assert [a.get_label(), b.get_label()] == ["conicity DF: report", "conicity DF: sidf"]
    assert h.axes[0, 0].get_title() == "garg-base / garg-conical-new"


def test_reference_levels_and_marks_are_explained_in_the_legend():
    cs = curves()
    h = critical_speed_plot(cs, "V_cr", levels=[(184.16, "cone model")],
                            marks=[(0.0, 181.12, "Y1 -> 0 limit")])
    labels = [t.get_text() for t in h.legend.get_texts()]
    assert "cone model" in labels and "Y1 -> 0 limit" in labels


def test_flange_figures_name_the_flange():
    fl = flange_contact(0.1, 2e5, params=P)
    h = critical_speed_plot(curves(lateral_blocks=[fl]), "V_cr")
    title = h.axes[0, 0].get_title().replace("\n", " ")
    assert "flange: clearance 0.1 ft, k_f 200000 lbf/ft" in title


def test_report_figures(tmp_path, monkeypatch, capsys):
    """``dfhunt report``: the V_cr figure explains why the cone's line (report Section 3,
    184.160 ft/s, errata item 2) lies above the curve's start, the profile's Hopf point."""
    import dfhunt.plotting.curves as curves_module
    from dfhunt.cli import main

    drawn = {}
    original = curves_module.critical_speed_plot

    def recording(cs, quantity, **kw):
        h = drawn[quantity] = original(cs, quantity, **kw)
        return h

    monkeypatch.setattr(curves_module, "critical_speed_plot", recording)
    out = tmp_path / "r"
    assert main(["report", "--out", str(out)]) == 0
    assert (out / "V_cr.png").stat().st_size > 10_000
    labels = [t.get_text() for t in drawn["V_cr"].legend.get_texts()]
    assert "Section 3 cone model (conicity 0.05), no gravitational stiffness: 184.160 ft/s" in labels
    assert any("the profile's Hopf speed (with its gravitational stiffness)" in t for t in labels)
    assert "report = sidf" in data_lines(drawn["K_g"])[0].get_label()
    assert main(["report", "--out", str(tmp_path / "f"), "--flange", "0.1:2e5"]) == 0
    for h in drawn.values():
        assert "flange: clearance 0.1 ft" in h.axes[0, 0].get_title().replace("\n", " ")
    capsys.readouterr()
