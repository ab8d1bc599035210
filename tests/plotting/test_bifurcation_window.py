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
    # the marked speed says what it is
    assert "requested speed 200 ft/s" in [t.get_text() for t in h.legend.get_texts()]


def test_a_saturated_balance_end_does_not_squash_the_speed_axis():
    """With she:0.3 the balance's last rows climb to a grid-dependent speed (hundreds of ft/s):
    the axis spans the Hopf point, the folds and the lowest speed of both diagrams drawn on it,
    and a label says where the branch goes; a linear-creep diagram keeps matplotlib's limits."""
    import matplotlib.pyplot as plt
    import numpy as np

    p, prof = get_preset("garg-base"), get_profile("garg-conical-new")
    Y = np.linspace(0.0, 0.185, 121)
    fig, ax = plt.subplots()
    diagrams = [bifurcation_diagram(p, prof, conicity_df=v, amplitudes=Y, creep="she:0.3")
                for v in ("report", "sidf")]
    for d in diagrams:
        d.plot(ax=ax)
    lo, hi = ax.get_xlim()
    speeds = [s for d in diagrams for s in [d.hopf_speed, d.lowest_speed] + [f.speed for f in d.folds]]
    assert all(d.balance_end["speed"] > hi for d in diagrams)
    assert lo < min(speeds) and max(speeds) < hi < 1.2 * max(speeds)
    texts = [t.get_text().replace("\n", " ") for t in ax.texts]
    assert sum("where the balance ends (grid-dependent)" in t for t in texts) == 2
    plt.close(fig)
    fig, ax = plt.subplots()
    linear = bifurcation_diagram(p, prof, conicity_df="sidf", amplitudes=Y)
    linear.plot(ax=ax)
    assert linear.balance_end is None and ax.get_xlim()[0] < linear.lowest_speed < 90.0
    plt.close(fig)


def test_the_assessment_plot_keeps_its_axis_on_the_reported_speeds():
    import matplotlib.pyplot as plt
    import numpy as np

    from dfhunt.studies import assess

    a = assess(get_preset("garg-base"), get_profile("garg-conical-new"), conicity_df="sidf",
               amplitudes=np.linspace(0.0, 0.185, 121), creep="she:0.3")
    h = a.plot()
    lo, hi = h.axes.ravel()[0].get_xlim()
    r = a.describing_function["sidf"]
    assert lo < r["lowest_speed"] < a.hopf_speed < r["fold_speed"] < hi < 1.2 * r["fold_speed"]
    assert a.diagrams["sidf"].balance_end["speed"] > hi
    plt.close(h.figure)
