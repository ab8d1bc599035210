"""The wheelset's profile nonlinearities as blocks (report Sections 2 and 4), and the
registry of effective-conicity describing functions.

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
  describing function is the **effective conicity** ``alpha_e*``, chosen by
  ``conicity_df=`` among the :data:`CONICITY_DFS` (or a user's
  :class:`ConicityDF`): ``"sidf"`` is the true first harmonic (factors 3/4, 5/8,
  35/64...); ``"report"`` (the default) reproduces the report's ``alpha_e*``, the
  *cycle mean of the secant conicity* ``Delta_r(y)/(2y)`` (factors 1/2, 3/8,
  15/48, ...), which is **not** the first harmonic of ``Delta_r/2`` (errata item 5).
* :func:`gravitational_force_block` — ``y -> F_g(y)``; its describing function
  is the first-harmonic ``K_g*`` (errata item 4), optionally combined *after*
  the describing function with a series lateral track stiffness,
  ``K_g* k_t / (K_g* + k_t)``, as the Appendix C program does (errata item 7).
  With a finite ``k_track`` this is the report's approximation, not the first
  harmonic of ``__call__``'s (rigid-track) map.
* :func:`yaw_gravitational_stiffness_block` — ``y -> K_a(y)``, a gain that
  multiplies ``psi``; its "describing function" is the cycle mean ``K_a*``
  (errata item 6), not a first harmonic.

Conicity describing functions
-----------------------------
A :class:`ConicityDF` is one rule ``alpha_e*(Y)`` for the conicity term: exact
factors on a polynomial profile's coefficients (:meth:`ConicityDF.factor`), a
quadrature of the map ``Delta_r/2`` for any other profile
(:meth:`ConicityDF.from_map`).  :func:`get_conicity_df` turns a registered name
or a user's object into one; :func:`effective_conicity` evaluates it on any
profile.  Every function of dfhunt that needs the choice takes it as
``conicity_df=`` with the default :data:`DEFAULT_CONICITY_DF`.
"""

from __future__ import annotations

import math
from fractions import Fraction
from functools import lru_cache

import numpy as np

from dfhunt._validation import as_amplitudes, check_choice, check_finite, check_kwargs, check_positive
from dfhunt.engine import Block, cycle_mean, describing_function, first_harmonic

__all__ = [
    "ConicityDF",
    "SecantCycleMeanConicityDF",
    "FirstHarmonicConicityDF",
    "CONICITY_DFS",
    "DEFAULT_CONICITY_DF",
    "get_conicity_df",
    "effective_conicity",
    "sine_power_mean",
    "sidf_power_factor",
    "ConicityBlock",
    "GravitationalForceBlock",
    "YawGravitationalStiffnessBlock",
    "conicity_block",
    "gravitational_force_block",
    "yaw_gravitational_stiffness_block",
]


# -- exact factors ---------------------------------------------------------------------------
@lru_cache(maxsize=None)
def sine_power_mean(j: int) -> Fraction:
    """Cycle mean of ``sin(theta)^j`` as an exact fraction: ``C(j, j/2) 2^-j`` (even ``j``), 0 (odd).

    >>> [str(sine_power_mean(j)) for j in range(0, 7)]
    ['1', '0', '1/2', '0', '3/8', '0', '5/16']
    """
    if j < 0:
        raise ValueError(f"`j` must be >= 0; got {j}")
    if j % 2:
        return Fraction(0)
    return Fraction(math.comb(j, j // 2), 2**j)


def sidf_power_factor(n: int) -> Fraction:
    """First-harmonic describing-function factor of ``x^n``: ``N(A) = factor * A^(n-1)``.

    Zero for even ``n`` (an even map has no fundamental).

    >>> [str(sidf_power_factor(n)) for n in (1, 3, 5, 7)]
    ['1', '3/4', '5/8', '35/64']
    """
    if n < 1:
        raise ValueError(f"`n` must be >= 1; got {n}")
    return 2 * sine_power_mean(n + 1)


def _poly_in_y2(weights, Y):
    """Evaluate ``sum_k w_k Y^(2k)`` by Horner's rule in ``Y^2`` (vectorized)."""
    Y2 = np.square(Y)
    acc = np.zeros_like(Y2)
    for w in reversed(weights):
        acc = acc * Y2 + w
    return acc


# -- the conicity describing functions -------------------------------------------------------
class ConicityDF:
    """An effective-conicity describing function ``alpha_e*(Y)`` of ``y -> Delta_r(y)/2``.

    The contract (also what a user's own object must provide to be accepted by
    :func:`get_conicity_df` and hence by every ``conicity_df=`` argument):

    ``name`` : str
        Short identifier, recorded in results (``result.conicity_df``).
    ``description`` : str
        One line: what the gain is.
    ``describing_function_kind`` : str
        ``"first-harmonic"`` (the true SIDF of ``Delta_r/2``, which the conicity block's
        own engine computes) or another documented kind (``"cycle-mean"``).
    ``from_coefficients(coefficients, amplitude)``
        ``alpha_e*(Y)`` of a polynomial profile ``g(v) = sum a_n v^n`` (dimensionless,
        the shape of ``amplitude``).  Here: from :meth:`factor`.
    ``from_map(conicity_map, amplitude, slope_at_origin)``
        ``alpha_e*(Y)`` of any profile from its vectorized map ``Delta_r(y)/2``, by
        quadrature; ``slope_at_origin`` is ``Delta_r'(0)/2``, the value at ``Y = 0``.

    A subclass provides :meth:`factor` and :meth:`from_map`; the two registered
    instances are in :data:`CONICITY_DFS`.
    """

    name: str = ""
    description: str = ""
    describing_function_kind: str = "first-harmonic"

    def factor(self, n: int) -> Fraction:
        """Factor multiplying ``a_n Y^(n-1)`` in ``alpha_e*`` for odd ``n >= 1`` (1)."""
        raise NotImplementedError

    def factors(self, degree: int) -> list[Fraction]:
        """Factors multiplying ``a_n Y^(n-1)`` for ``n = 0..degree`` (0 for even ``n``)."""
        return [Fraction(0)] + [self.factor(n) if n % 2 else Fraction(0) for n in range(1, degree + 1)]

    def from_coefficients(self, coefficients, amplitude) -> np.ndarray:
        """``alpha_e*(Y) = sum_odd n factor(n) a_n Y^(n-1)`` (1), any shape of ``amplitude``."""
        a = tuple(coefficients)
        Y = np.asarray(amplitude, dtype=float)
        return _poly_in_y2([a[n] * float(self.factor(n)) for n in range(1, len(a), 2)], Y)

    def from_map(self, conicity_map, amplitude, slope_at_origin: float) -> np.ndarray:
        """``alpha_e*(Y)`` (1) of the vectorized map ``Delta_r(y)/2`` by quadrature."""
        raise NotImplementedError

    def to_dict(self) -> dict:
        """JSON-safe: ``name``, ``description``, ``describing_function_kind``."""
        return {"name": self.name, "description": self.description,
                "describing_function_kind": self.describing_function_kind}

    def __repr__(self):
        return f"<{type(self).__name__} {self.name!r}: {self.description}>"


class SecantCycleMeanConicityDF(ConicityDF):
    """The report's ``alpha_e*``: the cycle mean of the secant conicity ``Delta_r(y)/(2y)``.

    Factors ``M_{n-1} = <sin^(n-1)>`` = 1, 1/2, 3/8, 15/48, ... (errata item 5): what
    the report prints and its Appendix C program computes; *not* a first harmonic.

    >>> [str(f) for f in CONICITY_DFS["report"].factors(5)]
    ['0', '1', '0', '1/2', '0', '3/8']
    """

    name = "report"
    description = "the report's cycle mean of the secant conicity Delta_r(y)/(2y) (errata item 5)"
    describing_function_kind = "cycle-mean"

    def factor(self, n: int) -> Fraction:
        return sine_power_mean(n - 1)

    def from_map(self, conicity_map, amplitude, slope_at_origin: float) -> np.ndarray:
        s0 = float(slope_at_origin)

        def secant(y):
            y = np.asarray(y, dtype=float)
            return np.where(y == 0, s0, np.asarray(conicity_map(y), dtype=float) / np.where(y == 0, 1.0, y))

        return cycle_mean(secant, amplitude, name="secant conicity")


class FirstHarmonicConicityDF(ConicityDF):
    """The true sinusoidal-input describing function (first harmonic) of ``Delta_r/2``.

    Factors ``2 M_{n+1}`` = 1, 3/4, 5/8, 35/64, ... (errata item 5); predicts the exact
    orbits of the nonlinear equations about 15 times better in amplitude than the
    report's variant (``docs/ground_truth.md``).

    >>> [str(f) for f in CONICITY_DFS["sidf"].factors(5)]
    ['0', '1', '0', '3/4', '0', '5/8']
    """

    name = "sidf"
    description = "the first-harmonic (sinusoidal-input) describing function of Delta_r/2"
    describing_function_kind = "first-harmonic"

    def factor(self, n: int) -> Fraction:
        return sidf_power_factor(n)

    def from_map(self, conicity_map, amplitude, slope_at_origin: float) -> np.ndarray:
        Y = np.asarray(amplitude, dtype=float)
        out = np.asarray(describing_function(conicity_map, Y, name="conicity map").real, dtype=float)
        return np.where(Y == 0, float(slope_at_origin), out)


#: The registered conicity describing functions, by name.
CONICITY_DFS: dict[str, ConicityDF] = {
    df.name: df for df in (SecantCycleMeanConicityDF(), FirstHarmonicConicityDF())
}
#: The default of every ``conicity_df=`` argument (and of the CLI's ``--conicity-df``):
#: the report's variant, so that the report is reproduced unless asked otherwise.
DEFAULT_CONICITY_DF = "report"

#: Step of the central difference giving ``Delta_r'(0)/2`` of a profile without closed
#: forms, as a fraction of its validity limit (only the value at ``Y = 0`` depends on it).
CENTRED_SLOPE_REL_STEP = 1e-6

_CONICITY_DF_PROTOCOL = ("name", "description", "describing_function_kind", "from_coefficients",
                         "from_map")


def get_conicity_df(conicity_df=DEFAULT_CONICITY_DF) -> ConicityDF:
    """The conicity describing function named ``conicity_df``, or ``conicity_df`` itself.

    Parameters
    ----------
    conicity_df : str or ConicityDF-like
        A key of :data:`CONICITY_DFS` (``'report'``, ``'sidf'``) or an object of the
        :class:`ConicityDF` contract (a subclass instance, or any object with its
        attributes and methods).

    Raises
    ------
    ValueError
        An unknown name (the message lists the registered ones).
    TypeError
        An object lacking part of the contract (the message names what is missing).

    Examples
    --------
    >>> get_conicity_df("sidf").factor(3)
    Fraction(3, 4)
    >>> get_conicity_df("kb")
    Traceback (most recent call last):
    ...
    ValueError: unknown conicity_df 'kb'; available: report, sidf ...
    """
    if isinstance(conicity_df, str):
        return check_choice(
            conicity_df, CONICITY_DFS, "conicity_df",
            hint="('report' reproduces the report's cycle-mean factors, 'sidf' is the true "
                 "first-harmonic describing function of Delta_r/2; errata item 5), or pass a "
                 "ConicityDF object.")
    missing = [a for a in _CONICITY_DF_PROTOCOL if not hasattr(conicity_df, a)]
    if missing:
        raise TypeError(
            f"`conicity_df` must be one of {', '.join(CONICITY_DFS)} or an object of the ConicityDF "
            f"contract (dfhunt.nonlinearities.profile_terms.ConicityDF); got a "
            f"{type(conicity_df).__name__} lacking {', '.join(missing)}."
        )
    return conicity_df


def _is_registered(df) -> bool:
    return CONICITY_DFS.get(df.name) is df


def effective_conicity(profile, amplitude, conicity_df=DEFAULT_CONICITY_DF) -> np.ndarray:
    """``alpha_e*(Y)`` of any profile for one conicity describing function (1).

    * A profile with polynomial ``coefficients``: the exact factor rule
      (:meth:`ConicityDF.from_coefficients`).
    * Otherwise, a registered describing function is evaluated by the profile's own
      ``conicity_df(Y, name)`` when it has one (e.g. a tabulated profile's
      breakpoint-exact quadrature); anything else by :meth:`ConicityDF.from_map` on
      ``profile.conicity_map``.

    Parameters
    ----------
    profile : profile protocol object
    amplitude : array_like
        Lateral amplitude ``Y >= 0`` (profile length unit), any shape.
    conicity_df : str or ConicityDF, default :data:`DEFAULT_CONICITY_DF`

    Returns
    -------
    ndarray
        The shape of ``amplitude``.  No validity check; callers flag amplitudes
        beyond ``profile.max_amplitude``.

    Examples
    --------
    >>> class Cubic:                      # a duck-typed polynomial profile
    ...     coefficients = (0.0, 0.05, 0.0, 2.0)
    >>> report = effective_conicity(Cubic(), 0.1)          # 0.05 + 1/2 * 2 * 0.1^2
    >>> sidf = effective_conicity(Cubic(), 0.1, "sidf")    # 0.05 + 3/4 * 2 * 0.1^2
    >>> round(float(report), 15), round(float(sidf), 15)
    (0.06, 0.065)
    """
    df = get_conicity_df(conicity_df)
    Y = as_amplitudes(amplitude, "amplitude", getattr(profile, "length_unit", ""))
    coefficients = getattr(profile, "coefficients", None)
    if coefficients is not None:
        return np.asarray(df.from_coefficients(coefficients, Y), dtype=float)
    own = getattr(profile, "conicity_df", None)
    if callable(own) and _is_registered(df):
        return np.asarray(own(Y, df.name), dtype=float)
    return np.asarray(df.from_map(profile.conicity_map, Y, _centred_slope(profile)), dtype=float)


def _centred_slope(profile) -> float:
    """``Delta_r'(0)/2`` of a profile without closed forms: a central difference of its map."""
    amax = float(profile.max_amplitude)
    h = CENTRED_SLOPE_REL_STEP * (amax if math.isfinite(amax) else 1.0)
    m = np.asarray(profile.conicity_map(np.array([-h, h])), dtype=float)
    return float((m[1] - m[0]) / (2.0 * h))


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

    def __init__(self, profile, conicity_df=DEFAULT_CONICITY_DF, **kwargs):
        _refuse_variant(kwargs, "ConicityBlock")
        df = get_conicity_df(conicity_df)
        lu = getattr(profile, "length_unit", "")
        super().__init__(profile, ("max_amplitude", "conicity_map"), units={"input": lu, "output": lu},
                         name=f"conicity[{df.name}]:{getattr(profile, 'name', '')}")
        self.conicity_df = df
        self.describing_function_kind = df.describing_function_kind
        if hasattr(profile, "coefficients") or hasattr(profile, "conicity_df"):
            self._describing_function = self._closed
        if df.describing_function_kind != FirstHarmonicConicityDF.describing_function_kind:
            # the block's own engine computes the first harmonic of its map; any other
            # kind is the describing function's own quadrature of that map
            self._numeric_describing_function = self._quadrature

    def _map(self, y):
        return np.asarray(self.profile.conicity_map(y), dtype=float)

    def _closed(self, A, omega):
        return effective_conicity(self.profile, A, self.conicity_df)

    def _slope_at_origin(self):
        if hasattr(self.profile, "coefficients") or hasattr(self.profile, "conicity_df"):
            return float(effective_conicity(self.profile, 0.0, CONICITY_DFS["sidf"]))
        return Block._slope_at_origin(self)

    def _quadrature(self, A, omega):
        return self.conicity_df.from_map(self._map, A, self._slope_at_origin())


def _refuse_variant(kwargs, func):
    """``variant=`` was renamed ``conicity_df=``: say so instead of accepting a silent alias."""
    if "variant" in kwargs:
        raise TypeError(
            f"{func}() no longer takes `variant=`; it was renamed `conicity_df=` (one of "
            f"{', '.join(CONICITY_DFS)} or a ConicityDF), as everywhere else in dfhunt."
        )
    check_kwargs(kwargs, func)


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


def conicity_block(profile, conicity_df=DEFAULT_CONICITY_DF, **kwargs):
    """Rolling-radius-difference block ``y -> Delta_r(y)/2`` whose describing function is ``alpha_e*``.

    Parameters
    ----------
    profile : profile protocol object
        E.g. :class:`dfhunt.wheelset.PolynomialProfile`.
    conicity_df : str or ConicityDF, default :data:`DEFAULT_CONICITY_DF` (``'report'``)
        Which effective conicity (:func:`get_conicity_df`).  ``'report'``: the report's
        ``alpha_e*``, the cycle mean of the secant conicity ``Delta_r(y)/(2y)``, **not**
        the first harmonic (errata item 5); its numeric route is that cycle mean.
        ``'sidf'``: the true first-harmonic describing function, whose numeric route
        is the engine's.  Closed form (:func:`effective_conicity`) when the profile
        has polynomial coefficients or its own ``conicity_df``.

    Returns
    -------
    ConicityBlock
        Input lateral displacement ``y`` (profile length unit), output
        ``Delta_r/2`` (same unit); ``N`` is dimensionless.

    Raises
    ------
    TypeError
        ``variant=`` (renamed ``conicity_df=``) or another unknown keyword.

    Examples
    --------
    >>> from dfhunt.wheelset import PolynomialProfile
    >>> p = PolynomialProfile((0.0, 0.05, 0.0, 2.0), validity=(-0.2, 0.2))
    >>> round(float(conicity_block(p, "sidf").describing_function(0.1).real), 15)   # 0.05 + 3/4 * 2 * 0.01
    0.065
    >>> round(float(conicity_block(p).describing_function(0.1).real), 15)   # report: 0.05 + 1/2 * 2 * 0.01
    0.06
    """
    _refuse_variant(kwargs, "conicity_block")
    return ConicityBlock(profile, conicity_df)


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
