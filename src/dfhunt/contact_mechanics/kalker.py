"""Kalker's linear creep coefficients of an elliptical contact, and the creep coefficients of a wheel.

Kalker's linear theory of rolling contact gives the creep forces of a Hertzian ellipse at small
creepages as ``F_x = -f11 xi_x``, ``F_y = -f22 xi_y - f23 phi`` with

.. math::

    f_{11} = G a b\\, C_{11},\\qquad f_{22} = G a b\\, C_{22},\\qquad f_{23} = G (a b)^{3/2} C_{23},

``G = E / (2 (1 + nu))`` the shear modulus, ``a`` the semi-axis along the rolling direction and
``b`` the lateral one, and the dimensionless coefficients ``C11`` (longitudinal), ``C22``
(lateral), ``C23`` (lateral-spin) functions of ``a/b`` and Poisson's ratio ``nu``.

The coefficients are Kalker's Table E.3 (J. J. Kalker, *Three-Dimensional Elastic Bodies in
Rolling Contact*, Kluwer 1990), shipped as ``dfhunt/data/contact/kalker_table_E3.csv`` (from the
CONTACT program of E. A. H. Vollebregt, Apache-2.0), evaluated by the rule CONTACT uses
(``m_hertz.f90``, ``linrol``):

* ``g = min(a/b, b/a)``; the table of ``a <= b`` (``g = a/b``) or of ``a > b`` (``g = b/a``);
* for ``0.1 <= g <= 1``: linear interpolation in ``g`` between the nodes ``0.1, 0.2, ..., 1``,
  then, in ``nu``, the quadratic through the three tabulated ``nu = 0, 0.25, 0.5`` *of 1/C*
  (Lagrange: ``1/C(nu) = 8 (nu - 1/4)(nu - 1/2)/C_0 - 16 nu (nu - 1/2)/C_1 + 8 nu (nu - 1/4)/C_2``),
  which reproduces every table entry at its node;
* for ``g < 0.1`` (slender ellipses): Kalker's asymptotes.  ``a < b`` (``g = a/b -> 0``):
  ``C11 = pi^2 / (4 (1 - nu))``, ``C22 = pi^2 / 4``,
  ``C23 = pi sqrt(g) / (3 (1 - nu)) (1 + nu (ln(16/g) - 5))``; ``a > b`` (``g = b/a -> 0``), with
  ``L = ln(16/g^2)``: ``C11 = 2 pi / ((L - 2 nu) g) (1 + (3 - ln 4)/(L - 2 nu))``,
  ``C22 = 2 pi / g (1 + (1 - nu)(3 - ln 4)/((1 - nu) L + 2 nu)) / ((1 - nu) L + 2 nu)``,
  ``C23 = 2 pi / (3 g^(3/2) ((1 - nu) L - 2 + 4 nu))``.

The asymptotes and the table's first column do not meet exactly (CONTACT switches at
``g = 0.101``; here at the node ``g = 0.1``, so that the table is reproduced at every node): at
``nu = 0.28`` the coefficients jump there by -0.4, -2.1, -5.3 % (``a < b``) and -3.7, -2.3, -0.0 %
(``a > b``) for ``C11, C22, C23``; at most 6 % over ``nu = 0 .. 0.5``
(``tests/contact_mechanics/test_kalker.py`` bounds them by 8 %).
"""

from __future__ import annotations

import csv
import functools
import math
from importlib import resources

import numpy as np

from .hertz import STEEL_POISSON, STEEL_YOUNGS_MODULUS, check_material

__all__ = ["kalker_coefficients", "kalker_table", "creep_coefficients", "KALKER_NU_NODES",
           "KALKER_G_NODES", "KALKER_ASYMPTOTE_BELOW"]

#: Poisson's ratios of Kalker's Table E.3.
KALKER_NU_NODES = (0.0, 0.25, 0.5)
#: Semi-axis ratios ``g = min(a/b, b/a)`` of the table.
KALKER_G_NODES = tuple(round(0.1 * i, 1) for i in range(1, 11))
#: Below this ``g`` the slender-ellipse asymptotes replace the table.
KALKER_ASYMPTOTE_BELOW = 0.1


@functools.lru_cache(maxsize=None)
def kalker_table() -> dict:
    """Kalker's Table E.3 from the package data: ``{'a_le_b' | 'a_gt_b': array (10 g, 3 nu, 3 C)}``.

    The rows of each array are ``g = 0.1 .. 1`` (:data:`KALKER_G_NODES`), the columns
    ``nu = 0, 0.25, 0.5`` and the last axis ``C11, C22, C23`` (dimensionless).
    """
    path = resources.files("dfhunt").joinpath("data", "contact", "kalker_table_E3.csv")
    out = {"a_le_b": np.full((10, 3, 3), np.nan), "a_gt_b": np.full((10, 3, 3), np.nan)}
    with path.open("r", encoding="utf-8") as fh:
        for row in csv.DictReader(fh):
            i = KALKER_G_NODES.index(round(float(row["g"]), 1))
            j = KALKER_NU_NODES.index(float(row["nu"]))
            out[row["ellipse"]][i, j] = [float(row["C11"]), float(row["C22"]), float(row["C23"])]
    if any(np.isnan(v).any() for v in out.values()):  # pragma: no cover - the shipped file is whole
        raise RuntimeError(f"{path}: Kalker's table is incomplete")
    for v in out.values():
        v.setflags(write=False)
    return out


def _asymptotes(g, nu, a_le_b):
    """Kalker's slender-ellipse asymptotes ``(C11, C22, C23)`` (module docstring)."""
    with np.errstate(divide="ignore", invalid="ignore"):
        s11 = np.full_like(g, math.pi ** 2 / (4.0 * (1.0 - nu)))
        s22 = np.full_like(g, math.pi ** 2 / 4.0)
        s23 = math.pi * np.sqrt(g) / (3.0 * (1.0 - nu)) * (1.0 + nu * (np.log(16.0 / g) - 5.0))
        L = np.log(16.0 / g ** 2)
        c = 3.0 - math.log(4.0)
        l11 = 2.0 * math.pi / ((L - 2.0 * nu) * g) * (1.0 + c / (L - 2.0 * nu))
        d = (1.0 - nu) * L + 2.0 * nu
        l22 = 2.0 * math.pi / g * (1.0 + (1.0 - nu) * c / d) / d
        l23 = 2.0 * math.pi / (3.0 * g ** 1.5 * ((1.0 - nu) * L - 2.0 + 4.0 * nu))
    return (np.where(a_le_b, s11, l11), np.where(a_le_b, s22, l22), np.where(a_le_b, s23, l23))


def _tabulated(g, nu, a_le_b):
    """The table's ``(C11, C22, C23)``: linear in ``g``, quadratic in ``1/C`` through the ``nu`` nodes."""
    t = kalker_table()
    tab = np.where(a_le_b[..., None, None, None], t["a_le_b"][None], t["a_gt_b"][None])  # (n,10,3,3)
    x = np.clip(10.0 * g, 1.0, 10.0) - 1.0          # 0 .. 9 along the nodes
    i = np.minimum(np.floor(x).astype(np.intp), 8)
    w = (x - i)[:, None, None]
    rows = np.arange(g.size)
    c = (1.0 - w) * tab[rows, i] + w * tab[rows, i + 1]  # (n, 3 nu, 3 C)
    l0 = 8.0 * (nu - 0.25) * (nu - 0.5)
    l1 = -16.0 * nu * (nu - 0.5)
    l2 = 8.0 * nu * (nu - 0.25)
    inv = l0 / c[:, 0] + l1 / c[:, 1] + l2 / c[:, 2]
    return tuple(1.0 / inv[:, j] for j in range(3))


def kalker_coefficients(axis_ratio, poisson: float = STEEL_POISSON):
    """Kalker's ``(C11, C22, C23)`` (dimensionless) for semi-axis ratios ``a/b`` (any shape).

    Parameters
    ----------
    axis_ratio : array_like
        ``a / b`` (1), ``a`` the semi-axis along the rolling direction, > 0 and finite.
    poisson : float, default 0.28
        Poisson's ratio (1), in [0, 0.5].

    Returns
    -------
    C11, C22, C23 : ndarray
        Longitudinal, lateral and lateral-spin coefficients, the shape of ``axis_ratio``.

    Examples
    --------
    At a table node the table itself (``a = b``, ``nu = 0.25``: 4.12, 3.67, 1.47):

    >>> [round(float(c), 12) for c in kalker_coefficients(1.0, 0.25)]
    [4.12, 3.67, 1.47]
    """
    _, nu = check_material(STEEL_YOUNGS_MODULUS, poisson)
    r = np.asarray(axis_ratio, dtype=float)
    if r.size and not (np.all(np.isfinite(r)) and np.all(r > 0)):
        raise ValueError("`axis_ratio` (a/b) must be finite and > 0.")
    flat = r.ravel()
    a_le_b = flat <= 1.0
    g = np.where(a_le_b, flat, 1.0 / np.where(flat > 0, flat, 1.0))
    tab = _tabulated(g, nu, a_le_b)
    asy = _asymptotes(np.where(g < KALKER_ASYMPTOTE_BELOW, g, 0.05), nu, a_le_b)
    slender = g < KALKER_ASYMPTOTE_BELOW
    return tuple(np.where(slender, s, t).reshape(r.shape) for s, t in zip(asy, tab))


def creep_coefficients(a, b, youngs_modulus: float = STEEL_YOUNGS_MODULUS,
                       poisson: float = STEEL_POISSON):
    """Kalker's creep coefficients ``(f11, f22, f23)`` of contact ellipses (SI units, any shape).

    Parameters
    ----------
    a, b : array_like
        Semi-axes (m), ``a`` along the rolling direction; NaN rows (no Hertz patch) stay NaN.
    youngs_modulus : float, default 2.1e11
        Young's modulus (Pa).
    poisson : float, default 0.28
        Poisson's ratio (1).

    Returns
    -------
    f11, f22 : ndarray
        Longitudinal and lateral creep coefficients (N): ``G a b C11``, ``G a b C22``.
    f23 : ndarray
        Lateral-spin creep coefficient (N m): ``G (a b)^(3/2) C23``.

    Examples
    --------
    A 5 mm circle of steel (``nu = 0.28``): ``f11 = G a^2 C11(1, 0.28)``.

    >>> f11, f22, f23 = creep_coefficients(0.005, 0.005)
    >>> G = 2.1e11 / (2 * 1.28)
    >>> round(float(f11) / (G * 0.005**2 * float(kalker_coefficients(1.0)[0])), 12)
    1.0
    """
    E, nu = check_material(youngs_modulus, poisson)
    a_, b_ = np.broadcast_arrays(np.asarray(a, dtype=float), np.asarray(b, dtype=float))
    ok = np.isfinite(a_) & np.isfinite(b_) & (a_ > 0) & (b_ > 0)
    if np.any(~ok & ~(np.isnan(a_) | np.isnan(b_))):
        raise ValueError("the semi-axes `a` and `b` must be > 0 and finite (m), or NaN (no patch).")
    C11, C22, C23 = kalker_coefficients(np.where(ok, a_ / np.where(ok, b_, 1.0), 1.0), nu)
    G = E / (2.0 * (1.0 + nu))
    ab = np.where(ok, a_ * b_, np.nan)
    return G * ab * C11, G * ab * C22, G * ab ** 1.5 * C23
