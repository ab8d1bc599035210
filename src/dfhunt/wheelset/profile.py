"""Polynomial wheel profiles and the wheelset maps they generate.

The report (Section 4) describes a worn wheel by a polynomial

.. math:: g(v) = \\sum_{n=0}^{N} a_n v^n

of the lateral coordinate ``v`` (knife-edge rail, ``delta_0 = 0``), so that the
rolling radii of the right and left wheels at lateral displacement ``y`` are
``r1 = r0 + g(y) - g(0)`` and ``r2 = r0 + g(-y) - g(0)``.  From ``g`` follow the
three wheelset nonlinearities of Section 2:

* rolling-radius difference ``Delta_r(y) = r1 - r2 = g(y) - g(-y)``;
* gravitational force
  ``F_g(y) = W/(2l) (Delta_r + y Delta_r') + W/2 (r1' + r2')`` with
  ``r1' = g'(y)``, ``r2' = -g'(-y)`` (errata item 6);
* yaw gravitational stiffness ``K_a(y) = (W l / 2) (g'(y) + g'(-y))``, the
  coefficient of ``psi`` in the destabilising yaw moment ``M_N``.

The *profile protocol* — what every wheelset analysis asks of a profile, so that
tabulated or fitted real profiles (:mod:`dfhunt.geometry`) work everywhere a
polynomial does — is: ``name``, ``length_unit``, ``max_amplitude``,
``in_domain(y)``, the maps ``delta_r(y)``, ``conicity_map(y)``,
``gravitational_force(y, W, l)``, ``yaw_gravitational_stiffness(y, W, l)``, the
describing functions ``conicity_df(Y, conicity_df)`` (``conicity_df`` a registered
name or a :class:`~dfhunt.nonlinearities.profile_terms.ConicityDF`),
``gravitational_stiffness_df(Y, W, l)`` (rigid track),
``yaw_gravitational_stiffness_df(Y, W, l)``, and ``to_dict()``.

A profile carries the interval of ``v`` on which its fit is valid: the report's
18th-degree fit of the new conical wheel dives beyond the flange tip (errata
item 10), so amplitudes outside the interval must be refused or flagged.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.polynomial import polynomial as P

from ..results import input_repr
from .._validation import check_choice, check_finite, check_positive
from ..units import LENGTH_UNITS, length_factor
from . import report_df

__all__ = ["PolynomialProfile", "BUILTIN_PROFILES", "get_profile", "available_profiles",
           "GARG_CONICAL_NEW_COEFFICIENTS"]


@dataclass(frozen=True)
class PolynomialProfile:
    """A wheel profile ``g(v) = sum a_n v^n`` of any degree, with its validity interval.

    Parameters
    ----------
    coefficients : sequence of float
        ``a_0, a_1, ..., a_N`` in the profile's length unit (``a_n`` has unit
        length^(1-n)).
    validity : (float, float), default (-inf, inf)
        Interval of the profile coordinate ``v`` (length unit) on which the
        polynomial represents the wheel.  The wheelset samples ``g(y)`` and
        ``g(-y)``, so its admissible lateral amplitude is
        :attr:`max_amplitude` ``= min(hi, -lo)``.
    length_unit : {'ft', 'm', 'mm', 'in'}, default 'ft'
        Length unit of ``v`` and ``g``.
    name : str, default ''
        Label.

    Examples
    --------
    >>> cone = PolynomialProfile.cone(0.05)
    >>> float(cone.delta_r(0.01))
    0.001
    >>> p = get_profile("garg-conical-new")
    >>> p.degree, p.max_amplitude
    (18, 0.185)
    """

    __repr__ = input_repr
    def _repr_units(self):
        return {"validity": self.length_unit}

    coefficients: tuple
    validity: tuple = (-math.inf, math.inf)
    length_unit: str = "ft"
    name: str = ""

    def __post_init__(self):
        if isinstance(self.coefficients, (str, bytes)) or not hasattr(self.coefficients, "__iter__"):
            raise ValueError(f"`coefficients` must be a sequence of numbers a_0, a_1, ...; got "
                             f"{self.coefficients!r}.")
        coeffs = tuple(check_finite(c, f"coefficients[{i}]") for i, c in enumerate(self.coefficients))
        if not coeffs:
            raise ValueError("`coefficients` must hold at least a_0; got an empty sequence.")
        object.__setattr__(self, "coefficients", coeffs)
        try:
            lo, hi = (float(v) for v in self.validity)
        except (TypeError, ValueError):
            raise ValueError(
                f"`validity` must be a pair (lo, hi) of numbers; got {self.validity!r}."
            ) from None
        if math.isnan(lo) or math.isnan(hi) or not lo < 0 < hi:
            raise ValueError(
                f"`validity` must satisfy lo < 0 < hi (the centred position v = 0 lies inside); "
                f"got ({lo}, {hi})."
            )
        object.__setattr__(self, "validity", (lo, hi))
        if not isinstance(self.name, str):
            raise ValueError(f"`name` must be a string (a label); got {self.name!r}.")
        if not isinstance(self.length_unit, str) or self.length_unit not in LENGTH_UNITS:
            raise ValueError(
                f"`length_unit` must be one of {sorted(LENGTH_UNITS)}; got {self.length_unit!r}."
            )

    # -- construction ------------------------------------------------------
    @classmethod
    def cone(cls, conicity: float, *, max_amplitude: float = math.inf, length_unit: str = "ft",
             name: str | None = None) -> "PolynomialProfile":
        """A straight cone ``g(v) = conicity * v`` (dimensionless conicity, > 0)."""
        a = check_positive(conicity, "conicity")
        lim = check_positive(max_amplitude, "max_amplitude", length_unit, allow_inf=True)
        return cls((0.0, a), (-lim, lim), length_unit, name if name is not None else f"cone:{a:g}")

    # -- basic properties -----------------------------------------------------
    @property
    def degree(self) -> int:
        """Degree of the polynomial (highest non-zero coefficient)."""
        nz = [i for i, c in enumerate(self.coefficients) if c != 0.0]
        return nz[-1] if nz else 0

    @property
    def max_amplitude(self) -> float:
        """Largest lateral amplitude |y| for which both g(y) and g(-y) are valid (length unit)."""
        lo, hi = self.validity
        return min(hi, -lo)

    def in_domain(self, y) -> np.ndarray:
        """Boolean mask: ``|y| <= max_amplitude``."""
        return np.abs(np.asarray(y, dtype=float)) <= self.max_amplitude

    @property
    def odd_coefficients(self) -> np.ndarray:
        """Coefficients with the even ones zeroed: ``Delta_r / 2 = sum_odd a_n y^n``."""
        c = np.array(self.coefficients)
        c[0::2] = 0.0
        return c

    # -- the profile and its derivative -------------------------------------------
    def g(self, v):
        """Profile height ``g(v)`` (length unit)."""
        return P.polyval(np.asarray(v, dtype=float), self.coefficients)

    def dg(self, v):
        """Profile slope ``g'(v)`` (dimensionless)."""
        return P.polyval(np.asarray(v, dtype=float), P.polyder(self.coefficients))

    # -- wheelset maps ----------------------------------------------------------
    def delta_r(self, y):
        """Rolling-radius difference ``Delta_r(y) = g(y) - g(-y)`` (length unit)."""
        return 2.0 * P.polyval(np.asarray(y, dtype=float), self.odd_coefficients)

    def delta_r_slope(self, y):
        """``d Delta_r / dy = g'(y) + g'(-y)`` (dimensionless)."""
        y = np.asarray(y, dtype=float)
        return self.dg(y) + self.dg(-y)

    def conicity_map(self, y):
        """``Delta_r(y) / 2`` (length unit): the signal the conicity block outputs."""
        return 0.5 * self.delta_r(y)

    def gravitational_force(self, y, W: float, l: float):
        """Lateral gravitational force ``F_g(y)`` (force unit of ``W``).

        ``F_g = W/(2l) (Delta_r + y Delta_r') + W/2 (g'(y) - g'(-y))`` — report
        Section 2, equivalently ``W/l sum_k 2k (a_{2k-1} + a_{2k} l) y^{2k-1}``.
        """
        y = np.asarray(y, dtype=float)
        return (W / (2.0 * l)) * (self.delta_r(y) + y * self.delta_r_slope(y)) + 0.5 * W * (
            self.dg(y) - self.dg(-y)
        )

    def gravitational_force_coefficients(self, W: float, l: float) -> np.ndarray:
        """Monomial coefficients of ``F_g(y)`` (odd powers only)."""
        a = np.array(self.coefficients)
        N = len(a) - 1
        c = np.zeros(N + 2)
        for n in range(1, N + 1):
            if n % 2:  # odd: W/(2l) * 2 a_n (1 + n) y^n
                c[n] += (W / l) * (1 + n) * a[n]
            else:  # even: W/2 * 2 n a_n y^(n-1)
                c[n - 1] += W * n * a[n]
        return c

    def yaw_gravitational_stiffness(self, y, W: float, l: float):
        """``K_a(y) = (W l/2)(g'(y) + g'(-y))`` (force x length per rad), the coefficient of psi in M_N."""
        return 0.5 * W * l * self.delta_r_slope(y)

    # -- describing functions (profile protocol) ---------------------------------
    def conicity_df(self, amplitude, conicity_df=report_df.DEFAULT_CONICITY_DF):
        """Effective conicity describing function ``alpha_e*(Y)`` (1); see :mod:`.report_df`."""
        return report_df.polynomial_conicity_df(self, amplitude, conicity_df)

    def gravitational_stiffness_df(self, amplitude, W: float, l: float):
        """First-harmonic describing function ``K_g*(Y)`` of ``F_g`` (force/length), rigid track."""
        return report_df.gravitational_stiffness_df(self, amplitude, W, l)

    def yaw_gravitational_stiffness_df(self, amplitude, W: float, l: float):
        """Cycle mean ``K_a*(Y)`` of ``K_a(y)`` (force x length / rad)."""
        return report_df.yaw_gravitational_stiffness_df(self, amplitude, W, l)

    def to_length_unit(self, unit: str) -> "PolynomialProfile":
        """The same physical profile with ``v`` and ``g`` in another length unit."""
        s = length_factor(self.length_unit, unit)
        coeffs = tuple(c * s ** (1 - n) for n, c in enumerate(self.coefficients))
        lo, hi = self.validity
        return PolynomialProfile(coeffs, (lo * s, hi * s), unit, self.name)

    def to_dict(self) -> dict:
        """JSON-safe description."""
        lo, hi = self.validity
        return {
            "name": self.name,
            "coefficients": list(self.coefficients),
            "validity": [None if math.isinf(lo) else lo, None if math.isinf(hi) else hi],
            "length_unit": self.length_unit,
            "degree": self.degree,
        }


#: Appendix C coefficients A0..A18 of the new conical wheel (ft), with the
#: OCR'd A4 = 0.198724D+02 corrected to 0.190724D+02 (errata item 8).
GARG_CONICAL_NEW_COEFFICIENTS = (
    0.157856e-04, 0.515547e-01, -0.363341e-01, -0.496025e00,
    0.190724e02, -0.378107e03, -0.337622e04, 0.175136e06,
    -0.346927e05, -0.321234e08, 0.397835e08, 0.325194e10,
    0.985634e09, -0.159872e12, -0.248103e12, 0.367508e13,
    0.874195e13, -0.319845e14, -0.941451e14,
)

#: Validity of the Appendix C fit: up to the flange tip region, |y| <= 0.185 ft (errata item 10).
GARG_CONICAL_NEW_MAX_AMPLITUDE = 0.185

BUILTIN_PROFILES = {
    "garg-conical-new": PolynomialProfile(
        GARG_CONICAL_NEW_COEFFICIENTS,
        (-GARG_CONICAL_NEW_MAX_AMPLITUDE, GARG_CONICAL_NEW_MAX_AMPLITUDE),
        "ft",
        "garg-conical-new",
    ),
}


def available_profiles() -> list[str]:
    """Names of the built-in profiles."""
    return sorted(BUILTIN_PROFILES)


def get_profile(name: str) -> PolynomialProfile:
    """Built-in profile ``name``; an unknown name raises ``ValueError`` listing the available ones."""
    return check_choice(name, BUILTIN_PROFILES, "profile",
                        hint="(built-in profiles; cone:ALPHA, poly:a0,a1,..., files and wheel=W,rail=R "
                             "pairs: dfhunt.get_profile or dfhunt.geometry.profile_source)")
