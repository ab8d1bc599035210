"""The Nyquist pictures draw the loci the results carry: nothing is evaluated while plotting.

Expected curves come from closed forms: the plant ``8 / (s^3 + 2 s^2 + 2 s + 1)`` evaluated
directly, the saturation's describing function ``(2/pi)(asin(1/A) + sqrt(1 - 1/A^2)/A)``
(Gelb & Vander Velde), and the harmonic-balance condition ``G = -1/N`` at a cycle.
"""

import matplotlib

matplotlib.use("Agg")

import control  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

from dfhunt.engine import ParametricPlant, find_limit_cycles, nyquist_loci  # noqa: E402
from dfhunt.engine.limit_cycles import LimitCycle  # noqa: E402
from dfhunt.plotting.labels import managed_labels  # noqa: E402


@pytest.fixture(autouse=True)
def _close():
    yield
    plt.close("all")


def G_exact(w):
    s = 1j * np.asarray(w)
    return 8.0 / (s ** 3 + 2 * s ** 2 + 2 * s + 1)


def saturation_df(A):
    A = np.asarray(A, dtype=float)
    r = 1.0 / np.maximum(A, 1.0)
    return np.where(A <= 1.0, 1.0, (2 / np.pi) * (np.arcsin(r) + r * np.sqrt(1 - r * r)))


class Counting:
    """A callable N(A) and a plant that count their evaluations."""

    def __init__(self):
        self.n_block = self.n_plant = 0

    def block(self, A):
        self.n_block += 1
        return saturation_df(A)

    def plant(self):
        num, den = np.array([8.0]), np.array([1.0, 2.0, 2.0, 1.0])

        def coefficients(A):
            self.n_plant += 1
            return num, den

        return ParametricPlant(coefficients)


def test_the_plot_draws_the_result_loci_and_evaluates_nothing():
    c = Counting()
    res = find_limit_cycles(c.plant(), c.block, np.geomspace(1.01, 100, 300))
    assert len(res) == 1 and res.loci is not None
    c.n_block = c.n_plant = 0
    h = res.plot(amplitude_ticks=4)
    assert (c.n_block, c.n_plant) == (0, 0)  # drawing computed nothing
    ax = h.axes[0, 0]
    G_line, locus = (next(ln for ln in h.lines[0, 0] if ln.get_label() == lab)
                     for lab in ("G(jω)", "−1/N(A)"))
    w = res.loci.omega
    G = G_exact(w)
    shown = np.isfinite(G_line.get_xdata())
    assert shown.sum() > 0.9 * w.size
    np.testing.assert_allclose(G_line.get_xdata()[shown], G.real[shown], rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(G_line.get_ydata()[shown], G.imag[shown], rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(locus.get_xdata(), -1.0 / saturation_df(res.amplitudes), rtol=1e-12)
    np.testing.assert_array_equal(locus.get_ydata(), 0.0)
    # the cycle: G(j sqrt 2) = -8/3 (exact), marked and labelled
    np.testing.assert_allclose(res.loci.cycle_response, [-8.0 / 3.0], rtol=1e-9)
    labels = [t.get_text() for t in managed_labels(ax)]
    assert sum("stable" in t for t in labels) == 1 and sum(t.startswith("A=") for t in labels) >= 4


def test_loci_of_a_frequency_dependent_block_are_one_per_cycle():
    def N(A, w):
        return 1.0 / A + 1j * w / (1.0 + A)

    A = np.array([0.5, 1.0, 2.0])
    loci = nyquist_loci(control.tf(1, [1, 1]), N, A, [0.1, 1.0, 10.0],
                        cycle_amplitude=[1.0, 2.0], cycle_frequency=[3.0, 4.0],
                        cycle_stable=[True, False])
    assert loci.frequency_dependent and not loci.parametric
    assert loci.N.shape == (2, 3) and loci.G.shape == (1, 3)
    np.testing.assert_allclose(loci.N[1], 1 / A + 4j / (1 + A), rtol=1e-15)
    np.testing.assert_allclose(loci.cycle_response, [1 / (1 + 3j), 1 / (1 + 4j)], rtol=1e-15)
    np.testing.assert_allclose(loci.minus_inverse_N, -1 / loci.N, rtol=1e-15)
    h = loci.plot()
    names = [ln.get_label() for ln in h.lines[0, 0]]
    assert "−1/N(A, ω=3)" in names and "−1/N(A, ω=4)" in names
    with pytest.raises(ValueError, match="one entry per cycle"):
        nyquist_loci(control.tf(1, [1, 1]), N, A, [1.0], cycle_amplitude=[1.0])


def test_hunting_picture_builds_no_fake_records(monkeypatch):
    from dfhunt.wheelset import get_preset, get_profile, hunting_limit_cycles

    r = hunting_limit_cycles(get_preset("garg-base"), get_profile("garg-conical-new"), 183.5)

    def refuse(*args, **kwargs):
        raise AssertionError("the Nyquist picture must not build LimitCycle records")

    monkeypatch.setattr(LimitCycle, "__init__", refuse)
    loci = r.nyquist_loci()
    h = r.plot()
    # one conicity loop per cycle, each through its cycle: G = -1/alpha_e* there (harmonic balance)
    assert loci.parametric and loci.G.shape[0] == len(r) == 2
    np.testing.assert_allclose(loci.cycle_response, -1.0 / r.effective_conicity, rtol=1e-6)
    # the loop curves are the plant's own frequency response, as python-control evaluates it
    plant, _, _ = r.nyquist_problem()
    for a, G in zip(loci.plant_amplitude, loci.G):
        tf = plant.at(a)
        np.testing.assert_allclose(G, tf(1j * loci.omega), rtol=1e-9)
    ax = h.axes[0, 0]
    assert "garg-base / garg-conical-new" in ax.get_title()
    assert sum("stable" in t.get_text() for t in managed_labels(ax)) == 2


def test_a_limit_cycles_result_without_loci_samples_them_when_drawn():
    import dataclasses

    res = find_limit_cycles(control.tf(8, [1, 2, 2, 1]), control.saturation_nonlinearity(1.0),
                            np.geomspace(1.01, 100, 100))
    bare = dataclasses.replace(res, loci=None)
    again = bare.nyquist_loci()
    np.testing.assert_allclose(again.N, res.loci.N, rtol=1e-14)
    np.testing.assert_allclose(again.cycle_response, res.loci.cycle_response, rtol=1e-14)
