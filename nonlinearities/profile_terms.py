"""The wheelset's profile nonlinearities as blocks (report Sections 2 and 4).

Built from any object of the *profile protocol* (see the docstring of
:mod:`dfhunt.wheelset.profile`: ``name``, ``length_unit``, ``max_amplitude``,
the maps ``conicity_map``, ``gravitational_force``, ``yaw_gravitational_stiffness``
and, optionally, the describing functions ``conicity_df``,
``gravitational_stiffness_df``, ``yaw_gravitational_stiffness_df``).  Nothing
here imports :mod:`dfhunt.wheelset`: any duck-typed profile works, polynomial
or tabulated.  Each block's domain is ``|y| <= profile.max_amplitude`` (the fit's
validity, errata item 10); larger amplitudes are refused.

Three kinds of gain, documented on each block (``describing_function_kind``):

* :func:`conicity_block` — the map ``y -> Delta_r(y)/2`` (length), whose
  first-harmonic describing function is the **effective conicity**
  ``alpha_e*`` (``variant="sidf"``, the true SIDF: factors 3/4, 5/8, 35/64...).
  ``variant="report"`` reproduces the report's ``alpha_e*``, the *cycle mean
  of the secant conicity* ``Delta_r(y)/(2y)`` (factors 1/2, 3/8, 15/48, ...),
  which is **not** the first harmonic of ``Delta_r/2`` (errata item 5).
* :func:`gravitational_force_block` — ``y -> F_g(y)``; its describing function
  is the first-harmonic ``K_g*`` (errata item 4), optionally combined *after*
  the describing function with a series lateral track stiffness,
  ``K_g* k_t / (K_g* + k_t)``, as the Appendix C program does (errata item 7).
  With a finite ``k_track`` this is the report's approximation, not the first
  harmonic of ``__call__``'s (rigid-track) map.
* :func:`yaw_gravitational_stiffness_block` — ``y -> K_a(y)``, a gain that
  multiplies ``psi``; its "describing function" is the cycle mean ``K_a*``
  (errata item 6), not a first harmonic.
"""

from __future__ import annotations

import math

import numpy as np

from dfhunt._validation import check_finite, check_positive
from dfhunt.engine import Block, cycle_mean, first_harmonic

__all__ = [
    "CONICITY_VARIANTS",
    "ConicityBlock",
    "GravitationalForceBlock",
    "YawGravitationalStiffnessBlock",
    "conicity_block",
    "gravitational_force_block",
    "yaw_gravitational_stiffness_block",
]

#: Variants of the effective-conicity block: the true SIDF and the report's cycle mean.
CONICITY_VARIANTS = ("sidf", "report")

_PROTOCOL_MAPS = ("max_amplitude", "conicity_map", "gravitational_force", "yaw_gravitational_stiffness")


def _check_profile(profile, needed):
    missing = [m for m in needed if not hasattr(profile, m)]
    if missing:
        raise ValueError(
            f"`profile` lacks {', '.join(missing)} of the profile protocol (see "
            "dfhunt.wheelset.profile); pass a PolynomialProfile or a tabulated profile."
        )
    amax = float(profile.max_amplitude)
    if not amax > 0:
        raise ValueError(f"`profile.max_amplitude` must be > 0; got {amax!r}.")
    return amax


def _series(k, k_series):
    k = np.asarray(k, dtype=float)
    if math.isinf(k_series):
        return k
    return k * k_series / (k + k_series)


class _ProfileBlock(Block):
    def __init__(self, profile, needed, *, units, name):
        self._amax = _check_profile(profile, needed)
        self.profile = profile
        super().__init__(name=name, units=units)

    def _domain(self):
        return (-self._amax, self._amax)


class ConicityBlock(_ProfileBlock):
    """``y -> Delta_r(y)/2``; see :func:`conicity_block`."""

    def __init__(self, profile, variant="sidf"):
        if variant not in CONICITY_VARIANTS:
            raise ValueError(
                f"`variant` must be one of {CONICITY_VARIANTS}; got {variant!r}. 'sidf' is the true "
                "first-harmonic describing function of Delta_r/2, 'report' the report's cycle mean "
                "of the secant conicity (errata item 5)."
            )
        lu = getattr(profile, "length_unit", "")
        super().__init__(profile, ("max_amplitude", "conicity_map"), units={"input": lu, "output": lu},
                         name=f"conicity[{variant}]:{getattr(profile, 'name', '')}")
        self.variant = variant
        self.describing_function_kind = "first-harmonic" if variant == "sidf" else "cycle-mean"
        if hasattr(profile, "conicity_df"):
            self._describing_function = self._closed
        if variant == "report":
            self._numeric_describing_function = self._secant_mean

    def _map(self, y):
        return np.asarray(self.profile.conicity_map(y), dtype=float)

    def _closed(self, A, omega):
        return self.profile.conicity_df(A, self.variant)

    def _slope_at_origin(self):
        if hasattr(self.profile, "conicity_df"):
            return float(self.profile.conicity_df(0.0, "sidf"))
        return Block._slope_at_origin(self)

    def _secant(self, y):
        s0 = self._slope_at_origin()
        y = np.asarray(y, dtype=float)
        safe = np.where(y == 0, 1.0, y)
        return np.where(y == 0, s0, self._map(y) / safe)

    def _secant_mean(self, A, omega):
        return cycle_mean(self._secant, A, name=self.name)


class GravitationalForceBlock(_ProfileBlock):
    """``y -> F_g(y)``; see :func:`gravitational_force_block`."""

    def __init__(self, profile, W, l, k_track=math.inf, *, force_unit=""):
        lu = getattr(profile, "length_unit", "")
        super().__init__(profile, ("max_amplitude", "gravitational_force"),
                         units={"input": lu, "output": force_unit},
                         name=f"gravitational_force:{getattr(profile, 'name', '')}")
        self.W = check_positive(W, "W", "force")
        self.l = check_positive(l, "l", "length")
        self.k_track = check_positive(k_track, "k_track", "force/length", allow_inf=True)
        if not math.isinf(self.k_track):
            self.describing_function_kind = "first-harmonic-series"
        if hasattr(profile, "gravitational_stiffness_df"):
            self._describing_function = self._closed

    def _map(self, y):
        return np.asarray(self.profile.gravitational_force(y, self.W, self.l), dtype=float)

    def _closed(self, A, omega):
        return _series(self.profile.gravitational_stiffness_df(A, self.W, self.l), self.k_track)

    def _numeric_describing_function(self, A, omega):
        return _series(first_harmonic(self, A, None).real, self.k_track)

    def _slope_at_origin(self):
        if hasattr(self.profile, "gravitational_stiffness_df"):
            k0 = float(self.profile.gravitational_stiffness_df(0.0, self.W, self.l))
        else:
            k0 = Block._slope_at_origin(self)
        return float(_series(k0, self.k_track))


class YawGravitationalStiffnessBlock(_ProfileBlock):
    """``y -> K_a(y)``; see :func:`yaw_gravitational_stiffness_block`."""

    describing_function_kind = "cycle-mean"

    def __init__(self, profile, W, l, *, force_unit=""):
        lu = getattr(profile, "length_unit", "")
        out = f"{force_unit}*{lu}/rad" if force_unit else ""
        super().__init__(profile, ("max_amplitude", "yaw_gravitational_stiffness"),
                         units={"input": lu, "output": out},
                         name=f"yaw_gravitational_stiffness:{getattr(profile, 'name', '')}")
        self.W = check_positive(W, "W", "force")
        self.l = check_finite(l, "l", "length")
        if hasattr(profile, "yaw_gravitational_stiffness_df"):
            self._describing_function = self._closed

    def _map(self, y):
        return np.asarray(self.profile.yaw_gravitational_stiffness(y, self.W, self.l), dtype=float)

    def _closed(self, A, omega):
        return self.profile.yaw_gravitational_stiffness_df(A, self.W, self.l)

    def _numeric_describing_function(self, A, omega):
        return cycle_mean(self._map, A, name=self.name)

    def _slope_at_origin(self):
        return float(self._map(np.zeros(1))[0])


def conicity_block(profile, variant="sidf"):
    """Rolling-radius-difference block ``y -> Delta_r(y)/2`` whose describing function is ``alpha_e*``.

    Parameters
    ----------
    profile : profile protocol object
        E.g. :class:`dfhunt.wheelset.PolynomialProfile`.
    variant : {'sidf', 'report'}
        ``'sidf'`` (default): the true first-harmonic describing function;
        closed form ``profile.conicity_df(Y, 'sidf')`` when the profile has
        it, else the numeric engine.  ``'report'``: the report's ``alpha_e*``,
        ``profile.conicity_df(Y, 'report')`` — the cycle mean of the secant
        conicity ``Delta_r(y)/(2y)``, **not** the first harmonic (errata
        item 5); its numeric route is that cycle mean.

    Returns
    -------
    ConicityBlock
        Input lateral displacement ``y`` (profile length unit), output
        ``Delta_r/2`` (same unit); ``N`` is dimensionless.

    Examples
    --------
    >>> from dfhunt.wheelset import PolynomialProfile
    >>> p = PolynomialProfile((0.0, 0.05, 0.0, 2.0), validity=(-0.2, 0.2))
    >>> round(float(conicity_block(p).describing_function(0.1).real), 15)           # 0.05 + 3/4 * 2 * 0.01
    0.065
    >>> round(float(conicity_block(p, "report").describing_function(0.1).real), 15) # 0.05 + 1/2 * 2 * 0.01
    0.06
    """
    return ConicityBlock(profile, variant)


def gravitational_force_block(profile, W, l, k_track=math.inf, *, force_unit=""):
    """Lateral gravitational force block ``y -> F_g(y)``; describing function ``K_g*``.

    Parameters
    ----------
    profile : profile protocol object
    W : float
        Axle load (force; the report takes ``W = 32.2 m``, errata item 7).
    l : float
        Half gauge (length unit of the profile).
    k_track : float, default inf
        Lateral track stiffness in series, applied to the describing function
        as the Appendix C program does (errata item 7); inf: rigid track.
    force_unit : str, optional
        Unit label of ``W`` (e.g. 'lbf').

    Examples
    --------
    >>> from dfhunt.wheelset import PolynomialProfile
    >>> cone = PolynomialProfile.cone(0.05)
    >>> float(gravitational_force_block(cone, W=100.0, l=2.5).describing_function(0.05).real)
    4.0
    """
    return GravitationalForceBlock(profile, W, l, k_track, force_unit=force_unit)


def yaw_gravitational_stiffness_block(profile, W, l, *, force_unit=""):
    """Yaw gravitational stiffness ``y -> K_a(y)``, a gain multiplying ``psi``; "DF" = cycle mean ``K_a*``.

    The describing function returned is the cycle mean of ``K_a(Y sin theta)``
    (errata item 6), not a first harmonic (``describing_function_kind = 'cycle-mean'``).

    Examples
    --------
    >>> from dfhunt.wheelset import PolynomialProfile
    >>> cone = PolynomialProfile.cone(0.05)
    >>> float(yaw_gravitational_stiffness_block(cone, W=100.0, l=2.5).describing_function(0.1).real)
    12.5
    """
    return YawGravitationalStiffnessBlock(profile, W, l, force_unit=force_unit)
