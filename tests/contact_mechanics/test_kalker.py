"""Kalker's coefficients: the table at its nodes, the interpolation against hand computations,
the asymptotes' limits, and f11, f22, f23 from their definition."""

import math

import numpy as np
import pytest

from dfhunt.contact_mechanics import creep_coefficients, kalker_coefficients

# a few entries of Kalker (1990), Table E.3, typed from the book's layout (a/b, nu, C11, C22, C23)
NODES = [(0.1, 0.0, 2.51, 2.51, 0.334), (0.5, 0.25, 3.62, 3.01, 0.929), (1.0, 0.5, 5.20, 3.98, 1.63),
         (1 / 0.1, 0.25, 11.7, 12.8, 14.6), (1 / 0.3, 0.5, 7.34, 7.51, 5.01),
         (1 / 0.7, 0.0, 3.82, 3.82, 1.76), (1.0, 0.0, 3.40, 3.40, 1.33)]


@pytest.mark.parametrize("ratio, nu, c11, c22, c23", NODES)
def test_table_nodes(ratio, nu, c11, c22, c23):
    got = [float(c) for c in kalker_coefficients(ratio, nu)]
    assert got == pytest.approx([c11, c22, c23], rel=1e-12)


def test_interpolation_by_hand():
    # a/b = 0.45, nu = 0.3: linear in g between 0.4 and 0.5 (half-way), then the quadratic of 1/C
    # through nu = 0, 0.25, 0.5 (Lagrange weights at nu = 0.3: -0.08, 0.96, 0.12)
    c = {0.0: (2.78 + 2.88) / 2, 0.25: (3.53 + 3.62) / 2, 0.5: (4.82 + 4.83) / 2}  # C11
    w = {0.0: 8 * (0.3 - 0.25) * (0.3 - 0.5), 0.25: -16 * 0.3 * (0.3 - 0.5), 0.5: 8 * 0.3 * 0.05}
    assert sum(w.values()) == pytest.approx(1.0)
    c11 = 1 / sum(w[k] / c[k] for k in c)
    assert float(kalker_coefficients(0.45, 0.3)[0]) == pytest.approx(c11, rel=1e-12)
    # b/a = 0.25 (a/b = 4), nu = 0.25 (a node in nu): linear in g only, C23 = (6.63 + 4.32) / 2
    assert float(kalker_coefficients(4.0, 0.25)[2]) == pytest.approx((6.63 + 4.32) / 2, rel=1e-12)


def test_asymptotes():
    # a << b: C11 -> pi^2 / (4 (1 - nu)), C22 -> pi^2 / 4, C23 ~ pi sqrt(g) / (3 (1 - nu)) at nu = 0
    g = 1e-6
    c11, c22, c23 = (float(v) for v in kalker_coefficients(g, 0.0))
    assert c11 == pytest.approx(math.pi**2 / 4, rel=1e-12) and c22 == pytest.approx(math.pi**2 / 4)
    assert c23 == pytest.approx(math.pi * math.sqrt(g) / 3, rel=1e-12)
    assert float(kalker_coefficients(g, 0.25)[0]) == pytest.approx(math.pi**2 / 3, rel=1e-12)
    # a >> b: g C11 ln(16/g^2) / (2 pi) -> 1 (leading order), slowly
    r = np.array([1e4, 1e8, 1e16])
    c11 = kalker_coefficients(r, 0.28)[0]
    lead = c11 / r * np.log(16 * r**2) / (2 * math.pi)
    assert np.all(np.diff(np.abs(lead - 1)) < 0) and abs(lead[-1] - 1) < 0.05


def test_asymptotes_meet_the_table_within_a_few_percent():
    # the slender formulas are asymptotes: at the table's edge g = 0.1 they are within 8 %
    for nu in (0.0, 0.25, 0.28, 0.5):
        for r in (0.1, 10.0):
            tab = np.array(kalker_coefficients(r, nu))
            asy = np.array(kalker_coefficients(r * (1 - 1e-12) if r < 1 else r * (1 + 1e-12), nu))
            assert np.all(np.abs(asy / tab - 1) < 0.08), (nu, r, asy, tab)


def test_continuous_inside_the_table():
    r = np.linspace(0.1, 10.0, 2001)
    for c in kalker_coefficients(r, 0.28):
        assert np.all(np.isfinite(c)) and np.max(np.abs(np.diff(c))) < 0.05


def test_creep_coefficients_definition():
    a, b, E, nu = 0.006, 0.004, 2.1e11, 0.28
    G = E / (2 * (1 + nu))
    c11, c22, c23 = (float(v) for v in kalker_coefficients(a / b, nu))
    f11, f22, f23 = (float(v) for v in creep_coefficients(a, b, E, nu))
    assert f11 == pytest.approx(G * a * b * c11, rel=1e-14)
    assert f22 == pytest.approx(G * a * b * c22, rel=1e-14)
    assert f23 == pytest.approx(G * (a * b) ** 1.5 * c23, rel=1e-14)
    assert np.isnan(creep_coefficients(np.nan, b)[0])


@pytest.mark.parametrize("args, msg", [((-1.0,), "axis_ratio"), ((0.0,), "axis_ratio"),
                                       ((1.0, 0.7), "poisson")])
def test_bad_input(args, msg):
    with pytest.raises(ValueError, match=msg):
        kalker_coefficients(*args)
