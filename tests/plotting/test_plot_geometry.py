"""Geometry plots draw what the results hold and return handles."""

import matplotlib

matplotlib.use("Agg")

import numpy as np  # noqa: E402
import pytest  # noqa: E402

from dfhunt.geometry import (  # noqa: E402
    DeltaRTable, ProfileData, contact_geometry, equivalent_conicity, fit_profile,
)
from dfhunt.plotting.geometry import conicity_plot, contact_plot, profile_plot  # noqa: E402


def test_geometry_plots():
    import matplotlib.pyplot as plt

    yw = np.linspace(-70, 60, 261)
    cone = ProfileData(yw, 0.05 * yw, "wheel", "cone")
    g = contact_geometry(cone, None, np.linspace(-3, 3, 7), knife_edge=True)
    h = g.plot()
    np.testing.assert_allclose(h.lines[0, 0][0].get_ydata(), g.delta_r)
    h2 = contact_plot(g, "contact_angle_right", reference=(g.y, g.contact_angle_right))
    assert h2.axes[0, 0].get_ylabel().endswith("[rad]")
    r = equivalent_conicity(DeltaRTable.cone(0.1, 5), [1.0, 2.0, 6.0])
    h3 = r.plot()
    assert np.isnan(h3.lines[0, 0][0].get_ydata()[-1])
    h4 = conicity_plot([r], reference=([1.0, 2.0], [0.1, 0.1]))
    assert len(h4.lines[0, 0]) == 2  # the result and the reference points
    h5 = profile_plot(cone)
    assert h5.figure is not None
    f = fit_profile(yw, 0.05 * yw, degree=[1, 2, 3])
    assert f.plot().axes.shape == (1, 2)
    with pytest.raises(ValueError, match="quantity"):
        contact_plot(g, "nonsense")
    plt.close("all")


def test_label_keyword_accepted():
    import matplotlib.pyplot as plt

    yw = np.linspace(-70, 60, 261)
    g = contact_geometry(ProfileData(yw, 0.05 * yw, "wheel"), None, [-1.0, 0.0, 1.0], knife_edge=True)
    h = g.plot(label="cone")
    assert h.lines[0, 0][0].get_label() == "cone"
    with pytest.raises(ValueError, match="one entry per curve"):
        contact_plot([g, g], labels=["a"])
    plt.close("all")
