"""Profile fitting: the report's FITIT step, done in a numerically stable basis.

The report (Section 4, Appendix C) fitted 16th-21st degree monomials to wheel
profiles by least squares.  In the monomial basis the normal equations of
such a fit are hopelessly ill-conditioned; here the fit is made in a
Chebyshev or Legendre basis on the data's interval mapped to ``[-1, 1]`` (QR
least squares on the Vandermonde-like matrix), every candidate degree is
reported with its residuals and the condition number of its design matrix,
and the conversion to monomial coefficients — for
:class:`~dfhunt.wheelset.profile.PolynomialProfile` and the report's closed
forms — is made only on request, reporting what it costs
(:attr:`ProfileFit.monomial_error`).

Degree selection: with ``tolerance`` the smallest degree whose largest
residual is within it; otherwise the degree minimising the generalised
cross-validation score ``GCV = n RSS / (n - p)^2`` (``p = degree + 1``).

A smooth piecewise alternative is :func:`fit_profile_spline`, a cubic smoothing
spline (scipy ``make_smoothing_spline``; smoothing chosen by GCV unless given).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import ClassVar, Mapping

import numpy as np
from numpy.polynomial import chebyshev as C
from numpy.polynomial import legendre as L
from numpy.polynomial import polynomial as P

from .._validation import check_kwargs, check_positive
from ..results import Result, TabularResult

__all__ = ["fit_profile", "ProfileFit", "fit_profile_spline", "SplineFit", "FIT_BASES"]

#: Stable polynomial bases: name -> (vander, evaluate, derivative, numpy class).
FIT_BASES = {
    "chebyshev": (C.chebvander, C.chebval, C.chebder, C.Chebyshev),
    "legendre": (L.legvander, L.legval, L.legder, L.Legendre),
}
#: Largest degree tried by automatic selection.
MAX_AUTO_DEGREE = 30
#: Spacing (mm) of the samples of a smoothing-spline fit in its table and its plot.
SPLINE_TABLE_STEP = 0.1


def _points(profile, z):
    if z is None:
        if not hasattr(profile, "graph"):
            raise ValueError("pass a ProfileData, or arrays `y` and `z` (mm).")
        y, z = profile.graph()
        return np.asarray(y, float), np.asarray(z, float), getattr(profile, "name", "")
    y = np.asarray(profile, dtype=float).ravel()
    z = np.asarray(z, dtype=float).ravel()
    if y.shape != z.shape:
        raise ValueError(f"`y` and `z` must have the same length; got {y.size} and {z.size}.")
    if not (np.all(np.isfinite(y)) and np.all(np.isfinite(z))):
        raise ValueError("`y` and `z` must be finite.")
    return y, z, ""


def _resample(fit, kind: str, step: float, name: str):
    from .profiles import ProfileData

    st = check_positive(step, "step", "mm")
    a, b = fit.domain
    n = max(int(math.floor((b - a) / st)), 3)
    y = np.linspace(a, b, n + 1)
    return ProfileData(y, fit(y), kind, name or fit.name,
                       notes=(f"resampled from a {type(fit).__name__} every {(b - a) / n:g} mm",))


@dataclass(frozen=True, repr=False)
class ProfileFit(TabularResult):
    """A least-squares polynomial fit of a profile, with the table of candidate degrees.

    Attributes
    ----------
    degree : int
        Selected degree.
    coefficients : ndarray
        Coefficients in ``basis`` on ``domain`` mapped to ``[-1, 1]`` (mm).
    basis : str
        ``'chebyshev'`` or ``'legendre'``.
    domain : (float, float)
        Fitted interval of ``y`` (mm).
    rms, max_abs : float
        Residuals of the selected fit (mm).
    condition : float
        2-norm condition number of its design matrix.
    degrees, rms_by_degree, max_by_degree, condition_by_degree, gcv_by_degree : ndarray
        The candidate table (columns of :meth:`to_csv`).
    selection : str
        How the degree was chosen.
    name : str
    units : Mapping[str, str]
    """

    degree: int
    coefficients: np.ndarray
    basis: str
    domain: tuple
    rms: float
    max_abs: float
    condition: float
    degrees: np.ndarray
    rms_by_degree: np.ndarray
    max_by_degree: np.ndarray
    condition_by_degree: np.ndarray
    gcv_by_degree: np.ndarray
    selection: str
    name: str = ""
    units: Mapping[str, str] = field(default_factory=dict)

    _columns: ClassVar[tuple[str, ...]] = (
        "degrees", "rms_by_degree", "max_by_degree", "condition_by_degree", "gcv_by_degree",
    )

    def _metadata(self):
        return {"degree": self.degree, "basis": self.basis, "domain": list(self.domain),
                "rms": self.rms, "max_abs": self.max_abs, "condition": self.condition,
                "selection": self.selection, "name": self.name,
                "coefficients": self.coefficients.tolist()}

    def _x(self, y):
        a, b = self.domain
        return (2.0 * np.asarray(y, dtype=float) - (a + b)) / (b - a)

    def __call__(self, y):
        """Fitted height ``z(y)`` (mm)."""
        return FIT_BASES[self.basis][1](self._x(y), self.coefficients)

    def slope(self, y):
        """Fitted slope ``dz/dy`` (dimensionless)."""
        a, b = self.domain
        d = FIT_BASES[self.basis][2](self.coefficients)
        return FIT_BASES[self.basis][1](self._x(y), d) * (2.0 / (b - a))

    def monomial_coefficients(self) -> np.ndarray:
        """Coefficients ``c_n`` of ``z(y) = sum c_n y^n`` (y in mm; ``c_n`` in mm^(1-n)).

        The conversion is exact in exact arithmetic but loses digits at high
        degree; :attr:`monomial_error` says how many.
        """
        cls = FIT_BASES[self.basis][3]
        return cls(self.coefficients, domain=list(self.domain)).convert(kind=P.Polynomial).coef

    @property
    def monomial_error(self) -> float:
        """Largest difference (mm) on the domain between the monomial and the stable-basis evaluation."""
        y = np.linspace(self.domain[0], self.domain[1], 2001)
        return float(np.max(np.abs(P.polyval(y, self.monomial_coefficients()) - self(y))))

    def to_polynomial_profile(self, length_unit: str = "ft", *, name: str | None = None):
        """The fitted *wheel* as the report's knife-edge profile ``g(v)``.

        In the dfhunt frame the rolling radius is ``R = r0 - z(y_w)`` and a knife
        edge at the measuring circle touches ``y_w = -v``, so
        ``g(v) = -z(-v)`` (shifted so that ``g(0) = 0``).  Validity: the fitted
        interval, mirrored.  Returned in ``length_unit`` (the report: ft).
        """
        from ..wheelset.profile import PolynomialProfile

        c = self.monomial_coefficients()
        n = np.arange(c.size)
        g = -((-1.0) ** n) * c
        g[0] = 0.0
        a, b = self.domain
        prof = PolynomialProfile(tuple(g), (-b, -a), "mm", name if name is not None else self.name)
        return prof.to_length_unit(length_unit) if length_unit != "mm" else prof

    def to_profile_data(self, kind: str = "wheel", *, step: float = 0.1, name: str = ""):
        """The fitted curve resampled every ``step`` mm as :class:`ProfileData` (e.g. a smoothed
        wheel for :func:`~dfhunt.geometry.contact_geometry`)."""
        return _resample(self, kind, step, name)

    def plot(self, ax=None, **kwargs):
        """Residual/conditioning plot; see :func:`dfhunt.plotting.geometry.fit_plot`."""
        from ..plotting.geometry import fit_plot

        return fit_plot(self, ax=ax, **kwargs)


def fit_profile(profile, z=None, *, degree="auto", basis: str = "chebyshev", domain=None,
                tolerance: float | None = None, max_degree: int = MAX_AUTO_DEGREE,
                **kwargs) -> ProfileFit:
    """Least-squares polynomial fit of profile points in a stable basis.

    Parameters
    ----------
    profile : ProfileData or array_like
        A profile (its graph is fitted) or the ``y`` values (mm) with ``z``.
    z : array_like, optional
        Heights (mm) when ``profile`` is ``y``.
    degree : int, sequence of int, or 'auto'
        A degree, candidate degrees, or ``'auto'`` (``1 .. max_degree``).
    basis : {'chebyshev', 'legendre'}
    domain : (float, float), optional
        Interval of ``y`` to fit (mm); default the data's.
    tolerance : float, optional
        Pick the smallest candidate degree whose largest residual (mm) is within it.

    Returns
    -------
    ProfileFit

    Examples
    --------
    >>> y = np.linspace(-30, 30, 301)
    >>> f = fit_profile(y, 0.002 * y**3 - 0.05 * y, degree=range(1, 8), tolerance=1e-9)
    >>> f.degree, [round(float(c), 9) + 0.0 for c in f.monomial_coefficients()[:4]]
    (3, [0.0, -0.05, 0.0, 0.002])
    """
    check_kwargs(kwargs, "fit_profile")
    if basis not in FIT_BASES:
        raise ValueError(f"`basis` must be one of {sorted(FIT_BASES)}; got {basis!r}.")
    y, zz, name = _points(profile, z)
    if domain is not None:
        a, b = (float(v) for v in domain)
        if not a < b:
            raise ValueError(f"`domain` must be (lo, hi) with lo < hi; got {domain!r}.")
        m = (y >= a) & (y <= b)
        y, zz = y[m], zz[m]
    else:
        a, b = float(y.min()), float(y.max())
    if degree == "auto":
        degs = list(range(1, int(max_degree) + 1))
    elif isinstance(degree, (int, np.integer)):
        degs = [int(degree)]
    else:
        try:
            degs = sorted({int(d) for d in degree})
        except TypeError:
            raise ValueError(f"`degree` must be an int, a sequence of ints or 'auto'; got {degree!r}.") from None
    if not degs or min(degs) < 0:
        raise ValueError(f"degrees must be >= 0; got {degs}.")
    n = y.size
    if max(degs) + 1 >= n:
        raise ValueError(f"degree {max(degs)} needs more than {max(degs) + 1} points; the data have {n}.")
    vander = FIT_BASES[basis][0]
    x = (2.0 * y - (a + b)) / (b - a)
    rows = []
    for d in degs:
        V = vander(x, d)
        coef, *_ = np.linalg.lstsq(V, zz, rcond=None)
        r = zz - V @ coef
        rss = float(r @ r)
        sv = np.linalg.svd(V, compute_uv=False)
        rows.append((d, coef, math.sqrt(rss / n), float(np.max(np.abs(r))), float(sv[0] / sv[-1]),
                     n * rss / (n - d - 1) ** 2))
    if tolerance is not None:
        tol = check_positive(tolerance, "tolerance", "mm")
        ok = [row for row in rows if row[3] <= tol]
        if not ok:
            best = min(rows, key=lambda r: r[3])
            raise ValueError(
                f"no candidate degree fits within tolerance {tol:g} mm (best: degree {best[0]} with "
                f"max residual {best[3]:.3g} mm); raise `max_degree`, narrow `domain`, or use "
                "fit_profile_spline()."
            )
        chosen = ok[0]
        how = f"smallest degree with max residual <= {tol:g} mm"
    else:
        chosen = min(rows, key=lambda r: r[5])
        how = "minimum generalised cross-validation (GCV)" if len(rows) > 1 else "given degree"
    d, coef, rms, mx, cond, _ = chosen
    return ProfileFit(
        degree=d, coefficients=coef, basis=basis, domain=(a, b), rms=rms, max_abs=mx,
        condition=cond, degrees=np.array([r[0] for r in rows]),
        rms_by_degree=np.array([r[2] for r in rows]), max_by_degree=np.array([r[3] for r in rows]),
        condition_by_degree=np.array([r[4] for r in rows]),
        gcv_by_degree=np.array([r[5] for r in rows]), selection=how, name=name,
        units={"degrees": "", "rms_by_degree": "mm", "max_by_degree": "mm",
               "condition_by_degree": "1", "gcv_by_degree": "mm^2"},
    )


@dataclass(frozen=True, repr=False)
class SplineFit(Result):
    """A cubic smoothing-spline fit of a profile (the piecewise alternative).

    Attributes
    ----------
    spline : scipy BSpline
    lam : float or None
        Smoothing parameter (None: chosen by GCV).
    domain : (float, float)
        Fitted interval (mm).
    rms, max_abs : float
        Residuals (mm).
    name : str
    """

    _field_units: ClassVar[dict] = {"domain": "mm", "rms": "mm", "max_abs": "mm"}

    spline: object = field(repr=False)
    lam: float | None
    domain: tuple
    rms: float
    max_abs: float
    name: str = ""

    def __call__(self, y):
        """Fitted height (mm)."""
        return self.spline(np.asarray(y, dtype=float))

    def slope(self, y):
        """Fitted slope (dimensionless)."""
        return self.spline.derivative()(np.asarray(y, dtype=float))

    def to_profile_data(self, kind: str = "wheel", *, step: float = 0.1, name: str = ""):
        """The fitted curve resampled every ``step`` mm as :class:`ProfileData` (e.g. a smoothed
        wheel for :func:`~dfhunt.geometry.contact_geometry`)."""
        return _resample(self, kind, step, name)

    def columns(self) -> dict:
        """The fitted curve sampled every :data:`SPLINE_TABLE_STEP` mm over its domain:
        ``y``, ``z`` (mm) and ``slope`` (1)."""
        a, b = self.domain
        n = max(int(round((b - a) / SPLINE_TABLE_STEP)), 1)
        y = np.linspace(a, b, n + 1)
        return {"y": y, "z": np.asarray(self(y), dtype=float),
                "slope": np.asarray(self.slope(y), dtype=float)}

    def column_units(self) -> dict:
        return {"y": "mm", "z": "mm", "slope": "1"}

    def plot(self, ax=None, **kwargs):
        """The fitted curve (resampled, :meth:`to_profile_data`); see
        :func:`dfhunt.plotting.geometry.profile_plot`."""
        from ..plotting.geometry import profile_plot

        kwargs.setdefault("labels", [f"smoothing spline{' ' + self.name if self.name else ''}"])
        return profile_plot(self.to_profile_data(step=SPLINE_TABLE_STEP, name=self.name), ax=ax,
                            **kwargs)

    def to_dict(self) -> dict:
        """JSON-safe summary."""
        return {"kind": "smoothing-spline", "lam": self.lam, "domain": list(self.domain),
                "rms": self.rms, "max_abs": self.max_abs, "name": self.name,
                "units": {"rms": "mm", "max_abs": "mm", "domain": "mm"}}


def fit_profile_spline(profile, z=None, *, lam: float | None = None, domain=None, **kwargs) -> SplineFit:
    """Cubic smoothing spline through profile points (scipy ``make_smoothing_spline``).

    ``lam`` is the smoothing parameter (larger = smoother); ``None`` chooses it by GCV.

    Examples
    --------
    >>> y = np.linspace(-30, 30, 121)
    >>> s = fit_profile_spline(y, 0.01 * y**2, lam=1e-6)
    >>> s.max_abs < 1e-3
    True
    """
    from scipy.interpolate import make_smoothing_spline

    check_kwargs(kwargs, "fit_profile_spline")
    y, zz, name = _points(profile, z)
    if domain is not None:
        a, b = (float(v) for v in domain)
        m = (y >= a) & (y <= b)
        y, zz = y[m], zz[m]
    if lam is not None:
        lam = check_positive(lam, "lam")
    spl = make_smoothing_spline(y, zz, lam=lam)
    r = zz - spl(y)
    return SplineFit(spl, lam, (float(y.min()), float(y.max())), float(np.sqrt(np.mean(r**2))),
                     float(np.max(np.abs(r))), name)
