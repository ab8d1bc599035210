"""Hertz's elliptical contact of two elastic bodies, solved exactly with complete elliptic integrals.

Two bodies of the same material touch where their undeformed gap is ``h(x, y) = A x^2 + B y^2``
(``A``, ``B`` the *relative curvatures*: half the sums of the two bodies' principal curvatures
in the directions ``x``, ``y``; ``x`` is the rolling direction of a wheel on a rail).  Pressed
together by a normal load ``N`` they touch on an ellipse of semi-axes ``a`` (along ``x``) and
``b`` (along ``y``) under the pressure ``p0 sqrt(1 - x^2/a^2 - y^2/b^2)`` (Hertz 1882; Johnson,
*Contact Mechanics*, 1985, Section 4.2).  With ``k = b_minor / a_major <= 1`` the ratio of the
semi-axes, ``m = e^2 = 1 - k^2`` the squared eccentricity and ``K(m)``, ``E(m)`` the complete
elliptic integrals of the first and second kind (scipy's parameter convention), the shape is the
root of the *eccentricity equation*

.. math::

    \\frac{A_{\\min}}{A_{\\max}} = \\frac{k^2\\,(K - E)}{E - k^2 K}

(``A_min``, ``A_max`` the smaller and larger of ``A``, ``B``; the major axis lies along the
smaller curvature).  Its right-hand side is evaluated without cancellation as a ratio of
Carlson's symmetric integrals, ``R_D(0, k^2, 1) / R_D(0, 1, k^2)`` (from ``K - E = (m/3)
R_D(0, k^2, 1)`` and ``E - k^2 K = (m k^2/3) R_D(0, 1, k^2)``, DLMF 19.25.1), accurate from the
circle to the slenderest ellipse, and the equation is solved by a vectorized, bracketed Newton
iteration on ``log k`` from Greenwood's approximation ``k ~ (A_min/A_max)^(2/3)``, with the
exact slope ``d log r / d log k = 2 - (k^2 - r^2) / (r (1 - k^2))`` (from Legendre's derivatives
of ``K`` and ``E``, DLMF 19.4.1): 2 to 4 steps to rounding.  Then, with
``E* = E_Y / (2 (1 - nu^2))`` the contact modulus of two bodies of Young's modulus ``E_Y`` and
Poisson's ratio ``nu``, ``c = sqrt(a b)`` and ``rho = 2 / (A + B)``,

.. math::

    c^3 = \\frac{3 N \\rho E(m)}{4 \\pi E^* \\sqrt{k}},\\qquad
    b_{\\rm minor} = c \\sqrt{k},\\quad a_{\\rm major} = c / \\sqrt{k},\\qquad
    p_0 = \\frac{3 N}{2 \\pi a b},\\qquad \\delta = \\frac{2 k c^2 K(m)}{\\rho E(m)},

``delta`` the approach of distant points of the two bodies.  For equal curvatures (``k = 1``,
``K = E = pi/2``) these are Hertz's circle: ``a^3 = 3 N R / (4 E*)`` with ``R = 1/(2A)``,
``delta = a^2 / R``.  The classic coefficients ``m``, ``n`` of the tables
(``a_major = m (3 N / (4 E* (A + B)))^(1/3)``, ``b_minor = n (...)^(1/3)``) follow from the same quantities (:func:`hertz_coefficients`), with no table lookup.

A gap that is not convex (``A <= 0`` or ``B <= 0``: a conformal contact) has no Hertz patch; its
rows are flagged (``valid`` False, ``reason`` saying which curvature), never given a number.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import ClassVar, Mapping

import numpy as np

from .._validation import check_positive
from ..results import TabularResult

__all__ = ["HertzContact", "hertz_contact", "hertz_coefficients", "eccentricity_ratio",
           "STEEL_YOUNGS_MODULUS", "STEEL_POISSON", "YOUNGS_MODULUS_RANGE", "POISSON_RANGE",
           "check_material"]

#: Young's modulus of steel (Pa), the default of every contact-mechanics function.
STEEL_YOUNGS_MODULUS = 2.1e11
#: Poisson's ratio of steel (1), the default.
STEEL_POISSON = 0.28
#: Young's moduli (Pa) accepted: from soft polymers to the stiffest solids; a value outside
#: is a unit slip (GPa or N/mm^2 given for Pa).
YOUNGS_MODULUS_RANGE = (1e6, 1.5e12)
#: Poisson's ratios accepted: Kalker's table covers 0 .. 0.5 (an isotropic solid has at most 0.5).
POISSON_RANGE = (0.0, 0.5)
#: Smallest semi-axis ratio ``k`` returned: a curvature ratio below :data:`MIN_CURVATURE_RATIO`
#: (about 2.3e-198) gives this ``k``.
MIN_AXIS_RATIO = 1e-100
#: ``A_min / A_max`` of the ellipse of axis ratio :data:`MIN_AXIS_RATIO`: ``k^2 (ln(4/k) - 1)``,
#: the slender limit of the eccentricity equation (exact to rounding there, relative O(k^2 ln k)).
MIN_CURVATURE_RATIO = MIN_AXIS_RATIO ** 2 * (math.log(4.0 / MIN_AXIS_RATIO) - 1.0)
#: The Newton iteration stops when its step on ``log k`` is below this (the next step, quadratic,
#: would be below 1e-20).
NEWTON_STEP_TOLERANCE = 1e-11
#: Below this squared eccentricity the slope uses its circle limit 3/2 (its formula cancels there);
#: the iteration stays convergent (linearly, by a factor O(m) per step).
SLOPE_CIRCLE_BELOW = 1e-6
#: Newton steps allowed; the iteration takes 2 to 4 (a bracket keeps every step inside the root's
#: interval, halving it when a Newton step would leave it).
MAX_NEWTON_STEPS = 60


def check_material(youngs_modulus, poisson) -> tuple[float, float]:
    """``(E, nu)`` checked: ``E`` in :data:`YOUNGS_MODULUS_RANGE` (Pa), ``nu`` in :data:`POISSON_RANGE`.

    Raises ``ValueError`` naming ``youngs_modulus`` or ``poisson``, why and how to fix.
    """
    E = check_positive(youngs_modulus, "youngs_modulus", "Pa")
    lo, hi = YOUNGS_MODULUS_RANGE
    if not lo <= E <= hi:
        raise ValueError(f"`youngs_modulus` = {E:g} Pa lies outside [{lo:g}, {hi:g}] Pa: it is in Pa "
                         f"(steel {STEEL_YOUNGS_MODULUS:g} Pa); was it given in GPa or N/mm^2?")
    try:
        nu = float(poisson)
    except (TypeError, ValueError):
        raise ValueError(f"`poisson` must be a number in [0, 0.5]; got {poisson!r}.") from None
    lo, hi = POISSON_RANGE
    if not (math.isfinite(nu) and lo <= nu <= hi):
        raise ValueError(f"`poisson` = {nu!r} lies outside [{lo:g}, {hi:g}], the range of Kalker's "
                         f"creep-coefficient table (steel {STEEL_POISSON:g}).")
    return E, nu


def eccentricity_ratio(k):
    """``A_min / A_max`` of an ellipse of semi-axis ratio ``k = minor/major`` in (0, 1] (any shape).

    The right-hand side of the eccentricity equation (module docstring), as
    ``R_D(0, k^2, 1) / R_D(0, 1, k^2)`` (no cancellation near the circle, no loss of ``k^2`` in
    ``1 - k^2`` for a slender ellipse); 1 at ``k = 1``.
    """
    from scipy.special import elliprd

    q = np.square(np.asarray(k, dtype=float))
    return elliprd(0.0, q, 1.0) / elliprd(0.0, 1.0, q)


def _axis_ratio(ratio):
    """``k`` with ``eccentricity_ratio(k) = ratio`` for ``ratio`` in (0, 1]: a bracketed Newton
    iteration on ``s = log k`` from Greenwood's ``k = ratio^(2/3)`` (module docstring).

    Every element iterates on its own (a converged one is frozen), so its ``k`` does not depend on
    the other elements of the call.
    """
    from scipy.special import elliprd

    ratio = np.asarray(ratio, dtype=float)
    free = (ratio < 1.0) & (ratio > MIN_CURVATURE_RATIO)
    target = np.log(np.where(free, ratio, 1.0))
    lo, hi = np.full(ratio.shape, math.log(MIN_AXIS_RATIO)), np.zeros(ratio.shape)
    s = np.maximum(target / 1.5, lo)
    active = free
    for _ in range(MAX_NEWTON_STEPS):
        q = np.exp(2.0 * s)
        r = elliprd(0.0, q, 1.0) / elliprd(0.0, 1.0, q)
        m = 1.0 - q
        with np.errstate(invalid="ignore", divide="ignore"):
            slope = np.where(m > SLOPE_CIRCLE_BELOW, 2.0 - (q - r * r) / (r * m), 1.5)
        g = np.log(r) - target  # log r rises with s
        lo, hi = np.where(g < 0.0, s, lo), np.where(g > 0.0, s, hi)
        new = s - g / slope
        new = np.where((new > lo) & (new < hi), new, 0.5 * (lo + hi))
        step = np.abs(new - s)
        s = np.where(active, new, s)
        active = active & (step > NEWTON_STEP_TOLERANCE) & (g != 0.0)
        if not active.any():
            break
    else:  # pragma: no cover - the bracket shrinks at every step
        raise RuntimeError(f"the eccentricity equation did not converge for ratio = "
                           f"{ratio[active][0]!r} in {MAX_NEWTON_STEPS} steps")
    return np.where(ratio >= 1.0, 1.0, np.where(free, np.exp(s), MIN_AXIS_RATIO))


@dataclass(frozen=True, repr=False)
class HertzContact(TabularResult):
    """Hertz's contact ellipses (SI units), one row per pair of curvatures and load.

    Attributes
    ----------
    A, B : ndarray
        Relative curvatures (1/m) along the rolling direction ``x`` and across it ``y``.
    normal_load : ndarray
        Normal load (N).
    a, b : ndarray
        Semi-axes (m) along ``x`` and ``y``; NaN where ``valid`` is False.
    p0 : ndarray
        Maximum (central) pressure (Pa).
    approach : ndarray
        Approach of distant points of the two bodies (m).
    axis_ratio : ndarray
        ``a / b`` (1).
    valid : ndarray of bool
    reason : ndarray of str
        Why a row has no patch (a curvature that makes the gap concave).
    youngs_modulus : float
        Young's modulus of both bodies (Pa).
    poisson : float
        Poisson's ratio of both bodies (1).
    units : Mapping[str, str]
    """

    A: np.ndarray
    B: np.ndarray
    normal_load: np.ndarray
    a: np.ndarray
    b: np.ndarray
    p0: np.ndarray
    approach: np.ndarray
    axis_ratio: np.ndarray
    valid: np.ndarray
    reason: np.ndarray
    youngs_modulus: float = STEEL_YOUNGS_MODULUS
    poisson: float = STEEL_POISSON
    units: Mapping[str, str] = field(default_factory=dict)

    _columns: ClassVar[tuple[str, ...]] = ("A", "B", "normal_load", "a", "b", "p0", "approach",
                                           "axis_ratio", "valid", "reason")
    no_plot_reason: ClassVar[str | None] = (
        "a table of contact ellipses: plot a contact-patch table against lateral position "
        "(dfhunt.geometry.ContactPatches.plot)")

    @property
    def contact_modulus(self) -> float:
        """``E* = E / (2 (1 - nu^2))`` of two bodies of this material (Pa)."""
        return self.youngs_modulus / (2.0 * (1.0 - self.poisson ** 2))


#: Units of the columns of :class:`HertzContact`.
HERTZ_UNITS = {"A": "1/m", "B": "1/m", "normal_load": "N", "a": "m", "b": "m", "p0": "Pa",
               "approach": "m", "axis_ratio": "1", "valid": "", "reason": ""}


def _concave_reason(A, B):
    """Per row: '' or why the gap ``A x^2 + B y^2`` has no Hertz patch."""
    def say(c, name, where):
        return np.where(c <= 0, f"relative curvature {name} <= 0 ({where}): the gap is not convex "
                                "there (a conformal contact), which Hertz's theory does not cover", "")
    ra = say(A, "A", "rolling direction")
    rb = say(B, "B", "lateral direction")
    both = (ra != "") & (rb != "")
    return np.where(both, np.char.add(np.char.add(ra.astype(str), "; "), rb.astype(str)),
                    np.char.add(ra.astype(str), rb.astype(str)))


def hertz_contact(A, B, normal_load, youngs_modulus: float = STEEL_YOUNGS_MODULUS,
                  poisson: float = STEEL_POISSON) -> HertzContact:
    """Hertz's contact ellipse of two bodies of one material (vectorized; SI units).

    Parameters
    ----------
    A, B : array_like
        Relative curvatures (1/m) of the gap ``A x^2 + B y^2``, ``x`` the rolling direction;
        they broadcast against each other and ``normal_load``.
    normal_load : array_like
        Normal load (N), > 0.
    youngs_modulus : float, default 2.1e11
        Young's modulus (Pa) of both bodies.
    poisson : float, default 0.28
        Poisson's ratio (1) of both bodies, in [0, 0.5].

    Returns
    -------
    HertzContact
        Flat (1-D) columns; rows with ``A <= 0`` or ``B <= 0`` flagged, with NaN numbers.

    Raises
    ------
    ValueError
        A non-positive or non-finite load, a non-finite curvature, a modulus or Poisson's ratio
        out of range.

    Examples
    --------
    A steel ball on a steel plane, relative radius ``R = 1/(2A) = 10`` mm (``A = B = 50`` 1/m),
    under 100 N: Hertz's circle ``a^3 = 3 N R / (4 E*)``.

    >>> h = hertz_contact(50.0, 50.0, 100.0)
    >>> E_star = 2.1e11 / (2 * (1 - 0.28**2))
    >>> round(float(h.a[0]) / (3 * 100.0 * 0.01 / (4 * E_star)) ** (1 / 3), 12)
    1.0
    """
    E, nu = check_material(youngs_modulus, poisson)
    A_, B_, N = (np.ravel(v) for v in np.broadcast_arrays(*(np.asarray(x, dtype=float)
                                                            for x in (A, B, normal_load))))
    if not (np.all(np.isfinite(A_)) and np.all(np.isfinite(B_))):
        raise ValueError("the curvatures `A` and `B` must be finite (1/m); flag a missing curvature "
                         "before calling hertz_contact.")
    if N.size and not (np.all(np.isfinite(N)) and np.all(N > 0)):
        bad = N[~(np.isfinite(N) & (N > 0))][0]
        raise ValueError(f"`normal_load` must be finite and > 0 (N); got {bad!r}.")
    reason = _concave_reason(A_, B_)
    ok = reason == ""
    Ao, Bo = np.where(ok, A_, 1.0), np.where(ok, B_, 1.0)
    k = _axis_ratio(np.minimum(Ao, Bo) / np.maximum(Ao, Bo))
    from scipy.special import ellipe, ellipkm1

    m = 1.0 - k * k
    Kk, Ek = ellipkm1(k * k), ellipe(m)
    e_star = E / (2.0 * (1.0 - nu * nu))
    rho = 2.0 / (Ao + Bo)
    c = np.cbrt(3.0 * N * rho * Ek / (4.0 * math.pi * e_star * np.sqrt(k)))
    minor, major = c * np.sqrt(k), c / np.sqrt(k)
    a = np.where(Ao <= Bo, major, minor)  # the major axis lies along the smaller curvature
    b = np.where(Ao <= Bo, minor, major)
    p0 = 3.0 * N / (2.0 * math.pi * a * b)
    approach = 2.0 * k * c * c * Kk / (rho * Ek)
    nan = np.nan
    return HertzContact(
        A=A_, B=B_, normal_load=N, a=np.where(ok, a, nan), b=np.where(ok, b, nan),
        p0=np.where(ok, p0, nan), approach=np.where(ok, approach, nan),
        axis_ratio=np.where(ok, a / b, nan), valid=ok, reason=reason.astype(str),
        youngs_modulus=E, poisson=nu, units=dict(HERTZ_UNITS))


def hertz_coefficients(ratio):
    """The classic coefficients ``(m, n, r)`` of Hertz's tables for curvature ratios (any shape).

    ``ratio = A_min / A_max`` in (0, 1]; ``cos(theta) = (1 - ratio) / (1 + ratio)`` is the table's
    argument.  With ``X = (3 N / (4 E* (A + B)))^(1/3)`` (``1/E* = (1 - nu1^2)/E1 + (1 - nu2^2)/E2``),
    ``a_major = m X``, ``b_minor = n X`` and the approach ``delta = r X^2 (A + B)`` (Timoshenko &
    Goodier 1970, Section 140, whose ``3 pi P Delta / 4`` is ``3 N / (4 E*)``; Johnson 1985, 4.2):
    ``m = (2 E(e) / (pi k^2))^(1/3)``, ``n = k m``, ``r = 2 K(e) / (pi m)``.

    Examples
    --------
    >>> m, n, r = hertz_coefficients(1.0)
    >>> round(float(m), 12), round(float(n), 12), round(float(r), 12)
    (1.0, 1.0, 1.0)
    """
    from scipy.special import ellipe, ellipkm1

    ratio = np.asarray(ratio, dtype=float)
    if np.any(~(ratio > 0) | (ratio > 1)):
        raise ValueError("`ratio` must lie in (0, 1]: the smaller over the larger relative curvature.")
    k = _axis_ratio(ratio)
    mm = 1.0 - k * k
    m = np.cbrt(2.0 * ellipe(mm) / (math.pi * k * k))
    return m, k * m, 2.0 * ellipkm1(k * k) / (math.pi * m)
