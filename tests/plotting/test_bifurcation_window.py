"""A bifurcation plot asked for a single speed shows the whole diagram with that speed marked."""

import warnings

import matplotlib

matplotlib.use("Agg")

from dfhunt.wheelset import get_preset, get_profile  # noqa: E402
from dfhunt.wheelset.bifurcation import bifurcation_diagram  # noqa: E402


def test_single_speed_window():
    d = bifurcation_diagram(get_preset("garg-base"), get_profile("garg-conical-new"),
                            conicity_df="sidf", speeds=[200.0])
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        h = d.plot()
    ax = h.axes.ravel()[0]
    lo, hi = ax.get_xlim()
    v = d.speed[d.valid]
    assert lo < v.min() and hi > 200.0 and lo < hi
