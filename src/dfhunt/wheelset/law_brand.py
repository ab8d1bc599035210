"""The Law & Brand flange-contact study (report Appendix B, errata item 12).

Law & Brand studied a wheelset on cubic profiles ``g(v) = a1 v + a3 v^3`` with a
flange modelled as a deadband spring.  The report's Appendix B program
reproduces their tread-only cases (``a1 = 0.05``, four curvatures ``a3``);
this module adds the flange (:func:`dfhunt.wheelset.flange.flange_contact`)
and assembles, from the public routes only, what a dynamicist asks of it:

* the ``V_cr - Y1`` curves of the closed form
  (:func:`~dfhunt.wheelset.closed_form.critical_speed_curve`, column ``K_f``);
* the bifurcation diagrams
  (:func:`~dfhunt.wheelset.hunting.bifurcation_diagram`) and on them the two
  speeds that matter: where the stable **flange-contact branch appears**
  (:attr:`FlangeStudy.contact_speed`, at the clearance) and where it is
  **lost** (:attr:`FlangeStudy.climb_speed`, the fold at its maximum speed, or
  the profile's validity limit if the branch reaches it first).  Above the loss
  speed — or, below it, from a disturbance beyond the unstable flange cycle —
  the amplitude grows until ``|y|`` leaves the profile: *flange climb*;
* the describing-function error along the flange branch, against exact
  periodic orbits with Floquet multipliers
  (:func:`flange_branch_accuracy`, built on
  :func:`~dfhunt.wheelset.orbits.describing_function_accuracy`).

Assumption of the study
-----------------------
The cubic is a mathematical profile: it has no flange tip.  "Flange climb" is
therefore *defined* as the lateral displacement leaving the profile's validity
interval, taken as ``|y| <= 0.3 ft`` (:data:`LAW_BRAND_MAX_AMPLITUDE`, ten
times the clearance, where the flange force ``k_f (|y| - delta)`` is already
54 000 lbf, about 19 times the axle load ``W = 2898 lbf``).  All routes
(closed form, harmonic balance, time domain, exact orbits) refuse or stop at
that limit.  The speeds at which the flange branch is lost at a fold do not
depend on this choice as long as the fold lies inside the interval.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Callable, ClassVar, Mapping

import numpy as np

from .._validation import check_finite, check_kwargs, check_positive
from ..results import TabularResult, to_jsonable
from .closed_form import CriticalSpeedCurve, critical_speed_curve
from .flange import flange_contact
from .hunting import BifurcationDiagram, bifurcation_diagram
from .parameters import WheelsetParameters, get_preset
from .profile import PolynomialProfile
from .report_df import CONICITY_DF_VARIANTS

__all__ = [
    "LAW_BRAND_A1", "LAW_BRAND_A3", "LAW_BRAND_MAX_AMPLITUDE", "LAW_BRAND_CLEARANCE",
    "LAW_BRAND_FLANGE_STIFFNESS", "law_brand_profile", "FlangeCase", "FlangeStudy",
    "flange_study", "flange_branch_speeds", "flange_branch_accuracy", "FlangeBranchComparison",
    "compare_flange_branch", "exact_flange_branch",
]

#: Linear coefficient (conicity) of the Law & Brand cubics, ``a1`` (1); report Appendix B.
LAW_BRAND_A1 = 0.05
#: The four cubic coefficients ``a3`` of Appendix B (ft^-2): Law & Brand's nondimensional
#: curvature 0, 3.96, 7.92, 15.84 times ``1/l^2`` (errata item 12).
LAW_BRAND_A3 = (0.0, 0.6336, 1.2672, 2.5344)
#: Validity interval of the cubic, ``|y| <= 0.3 ft``: an assumption of the study, the
#: amplitude beyond which the motion counts as flange climb (module docstring).
LAW_BRAND_MAX_AMPLITUDE = 0.3
#: Flange clearance ``delta`` of the study (ft).
LAW_BRAND_CLEARANCE = 0.03
#: Flange/rail lateral stiffness ``k_f`` of the study (lbf/ft).
LAW_BRAND_FLANGE_STIFFNESS = 2e5

#: Fraction of the contact-to-loss speed interval kept clear of its ends by
#: :func:`flange_branch_speeds` (the exact orbits are ill-conditioned at the folds).
BRANCH_SPEED_MARGIN = 0.1
#: A describing-function cycle is paired with an exact orbit of the same stability when their
#: amplitudes differ by less than this fraction of the exact amplitude.
PAIRING_RTOL = 0.5


def law_brand_profile(a3: float, *, a1: float = LAW_BRAND_A1,
                      max_amplitude: float = LAW_BRAND_MAX_AMPLITUDE) -> PolynomialProfile:
    """The Law & Brand cubic ``g(v) = a1 v + a3 v^3`` (ft), valid for ``|v| <= max_amplitude``.

    Parameters
    ----------
    a3 : float
        Cubic coefficient (ft^-2), >= 0; Appendix B uses :data:`LAW_BRAND_A3`.
    a1 : float, default 0.05
        Conicity of the centred wheelset (1), > 0.
    max_amplitude : float, default 0.3
        Half-width of the validity interval (ft), > 0: the study's definition of
        flange climb (an assumption, see the module docstring).

    Returns
    -------
    PolynomialProfile
        Named ``'law-brand-cubic:<a3>'``; the same profile as the CLI's
        ``--profile poly:0,0.05,0,<a3> --max-amplitude 0.3``.

    Examples
    --------
    >>> p = law_brand_profile(2.5344)
    >>> p.coefficients, p.max_amplitude
    ((0.0, 0.05, 0.0, 2.5344), 0.3)
    >>> round(float(p.delta_r(0.1)), 6)
    0.015069
    """
    a3 = check_finite(a3, "a3", "ft^-2")
    if a3 < 0:
        raise ValueError(f"`a3` must be >= 0 (ft^-2); got {a3:g}. Appendix B uses {LAW_BRAND_A3}.")
    a1 = check_positive(a1, "a1")
    lim = check_positive(max_amplitude, "max_amplitude", "ft")
    return PolynomialProfile((0.0, a1, 0.0, a3), (-lim, lim), "ft", f"law-brand-cubic:{a3:g}")


@dataclass(frozen=True)
class FlangeCase:
    """One case of the study: a cubic, with or without the flange, one conicity variant.

    Attributes
    ----------
    a3 : float
        Cubic coefficient (ft^-2).
    flange : bool
        Whether the flange deadband spring acts.
    conicity_df : str
        ``'report'`` or ``'sidf'`` (errata item 5).
    profile : PolynomialProfile
    curve : CriticalSpeedCurve
        The closed form's ``V_cr(Y1)`` (ft/s against ft), column ``K_f`` the flange DF.
    diagram : BifurcationDiagram
        Cycles' amplitude against speed, stability labels, Hopf point and folds.
    contact_speed, contact_amplitude : float
        Lowest speed (ft/s) of the stable flange-contact branch and its amplitude (ft):
        where that branch appears (a fold just above the clearance, or the clearance
        itself on a cone).  NaN without the flange or without such a branch.
    climb_speed, climb_amplitude : float
        Highest speed (ft/s) of the stable flange-contact branch and its amplitude (ft):
        where it is lost.  NaN without the branch.
    climb_at : str
        ``'fold'`` (the branch meets the unstable one at a maximum of ``V(Y)``),
        ``'validity limit'`` (the branch reaches the profile's limit first) or ``'none'``.
    """

    a3: float
    flange: bool
    conicity_df: str
    profile: PolynomialProfile = field(repr=False)
    curve: CriticalSpeedCurve = field(repr=False)
    diagram: BifurcationDiagram = field(repr=False)
    contact_speed: float
    contact_amplitude: float
    climb_speed: float
    climb_amplitude: float
    climb_at: str

    def to_dict(self) -> dict:
        """JSON-safe summary (no curve or diagram; use their own ``to_dict``)."""
        d = self.diagram
        return {
            "a3": self.a3, "flange": self.flange, "conicity_df": self.conicity_df,
            "hopf_speed": to_jsonable(d.hopf_speed), "hopf_kind": d.hopf_kind,
            "folds": [f.to_dict() for f in d.folds],
            "lowest_speed": to_jsonable(d.lowest_speed), "lowest_speed_at": d.lowest_speed_at,
            "contact_speed": to_jsonable(self.contact_speed),
            "contact_amplitude": to_jsonable(self.contact_amplitude),
            "climb_speed": to_jsonable(self.climb_speed),
            "climb_amplitude": to_jsonable(self.climb_amplitude), "climb_at": self.climb_at,
        }


def _flange_branch(diagram: BifurcationDiagram, clearance: float, curve_at_clearance: float):
    """``(contact_speed, contact_amplitude, climb_speed, climb_amplitude, climb_at)``.

    The flange-contact branch is the first stable branch of ``diagram`` reaching beyond
    the clearance; its ends are refined by the diagram's folds when a fold sits there.
    """
    nan = (math.nan, math.nan, math.nan, math.nan, "none")
    Y = diagram.amplitude
    step = float(np.max(np.diff(Y))) if Y.size > 1 else 0.0
    for Yb, Vb, stable in diagram.branches:
        if not stable or Yb[-1] <= clearance:
            continue
        lo_end, hi_end = float(Yb[0]), float(Yb[-1])
        mins = [f for f in diagram.folds if f.kind == "minimum" and abs(f.amplitude - lo_end) <= 2 * step]
        maxs = [f for f in diagram.folds if f.kind == "maximum" and abs(f.amplitude - hi_end) <= 2 * step]
        if mins:
            cv, cy = mins[0].speed, mins[0].amplitude
        elif lo_end <= clearance + step:
            # no fold: V(Y) is flat below the clearance (a cone), the branch starts at delta
            cv, cy = curve_at_clearance, clearance
        else:
            cv, cy = float(Vb[0]), lo_end
        if maxs:
            return cv, cy, maxs[-1].speed, maxs[-1].amplitude, "fold"
        return cv, cy, float(Vb[-1]), hi_end, "validity limit"
    return nan


@dataclass(frozen=True)
class FlangeStudy(TabularResult):
    """Result of :func:`flange_study`: one row per (a3, flange, conicity variant).

    Attributes
    ----------
    a3 : ndarray
        Cubic coefficient (ft^-2).
    flange : ndarray of bool
    conicity_df : ndarray of str
    hopf_speed : ndarray
        Linear critical speed (ft/s): the Hopf point at zero amplitude.
    hopf_kind : ndarray of str
        ``'subcritical'`` or ``'supercritical'``.
    lowest_speed : ndarray
        Lowest speed with a limit cycle inside the validity interval (ft/s).
    contact_speed, contact_amplitude, climb_speed, climb_amplitude, climb_at : ndarray
        See :class:`FlangeCase`.
    cases : tuple of FlangeCase
        The curves and diagrams behind the rows, in row order.
    clearance : float
        Flange clearance ``delta`` (ft).
    stiffness, series_stiffness : float
        ``k_f`` and the series track stiffness (lbf/ft; ``inf``: rigid).
    max_amplitude : float
        Validity limit of the profiles (ft): the study's flange-climb threshold.
    method : str
        Route of the bifurcation diagrams.
    params : WheelsetParameters
    lateral_blocks : tuple
        The flange block (for the exact orbits and simulations of the same study).
    units : Mapping[str, str]
    """

    a3: np.ndarray
    flange: np.ndarray
    conicity_df: np.ndarray
    hopf_speed: np.ndarray
    hopf_kind: np.ndarray
    lowest_speed: np.ndarray
    contact_speed: np.ndarray
    contact_amplitude: np.ndarray
    climb_speed: np.ndarray
    climb_amplitude: np.ndarray
    climb_at: np.ndarray
    cases: tuple = field(repr=False)
    clearance: float = LAW_BRAND_CLEARANCE
    stiffness: float = LAW_BRAND_FLANGE_STIFFNESS
    series_stiffness: float = math.inf
    max_amplitude: float = LAW_BRAND_MAX_AMPLITUDE
    method: str = "closed-form"
    params: WheelsetParameters = field(default=None, repr=False)
    lateral_blocks: tuple = field(default=(), repr=False)
    units: Mapping[str, str] = field(default_factory=dict)

    _columns: ClassVar[tuple[str, ...]] = (
        "a3", "flange", "conicity_df", "hopf_speed", "hopf_kind", "lowest_speed",
        "contact_speed", "contact_amplitude", "climb_speed", "climb_amplitude", "climb_at",
    )

    def _metadata(self):
        return {
            "clearance": self.clearance, "stiffness": self.stiffness,
            "series_stiffness": "inf" if math.isinf(self.series_stiffness) else self.series_stiffness,
            "max_amplitude": self.max_amplitude, "method": self.method,
            "params": self.params.to_dict(), "cases": [c.to_dict() for c in self.cases],
        }

    @property
    def a3_values(self) -> tuple:
        """The distinct cubic coefficients, in study order (ft^-2)."""
        return tuple(dict.fromkeys(float(a) for a in self.a3))

    @property
    def variants(self) -> tuple:
        """The conicity variants of the study."""
        return tuple(dict.fromkeys(str(v) for v in self.conicity_df))

    def case(self, a3: float, *, flange: bool = True, conicity_df: str = "sidf") -> FlangeCase:
        """The :class:`FlangeCase` of one row; ``ValueError`` listing the cases if absent."""
        for c in self.cases:
            if math.isclose(c.a3, a3, rel_tol=1e-12, abs_tol=1e-15) and c.flange == bool(flange) \
                    and c.conicity_df == conicity_df:
                return c
        raise ValueError(
            f"no case a3={a3:g}, flange={flange}, conicity_df={conicity_df!r} in this study; "
            f"a3 in {self.a3_values}, conicity_df in {self.variants}."
        )

    def plot(self, kind: str = "bifurcation", ax=None, **kwargs):
        """One panel per ``a3``; see :func:`dfhunt.plotting.flange.flange_study_plot`."""
        from ..plotting.flange import flange_study_plot

        return flange_study_plot(self, kind=kind, ax=ax, **kwargs)


def flange_study(params: WheelsetParameters | None = None, a3_values=LAW_BRAND_A3, *,
                 clearance: float = LAW_BRAND_CLEARANCE,
                 stiffness: float = LAW_BRAND_FLANGE_STIFFNESS,
                 series_stiffness: float = math.inf, a1: float = LAW_BRAND_A1,
                 max_amplitude: float = LAW_BRAND_MAX_AMPLITUDE,
                 variants=CONICITY_DF_VARIANTS, method: str = "closed-form", amplitudes=None,
                 **kwargs) -> FlangeStudy:
    """The Law & Brand cubics with and without the flange: curves, diagrams, contact and climb.

    Every case is computed by the public routes: the closed form
    (:func:`~dfhunt.wheelset.closed_form.critical_speed_curve`) for the ``V_cr - Y1``
    curve and :func:`~dfhunt.wheelset.hunting.bifurcation_diagram` (route ``method``)
    for the branches, the Hopf point and the folds.

    Parameters
    ----------
    params : WheelsetParameters, optional
        Default the ``law-brand`` preset (Appendix B); must use feet (the cubic is in ft).
    a3_values : sequence of float, default :data:`LAW_BRAND_A3`
        Cubic coefficients (ft^-2).
    clearance : float, default 0.03
        Flange clearance ``delta`` (ft).
    stiffness : float, default 2e5
        Flange/rail lateral stiffness ``k_f`` (lbf/ft).
    series_stiffness : float, default inf
        Lateral track stiffness in series with the flange (lbf/ft).
    a1 : float, default 0.05
        Conicity of the cubics (1).
    max_amplitude : float, default 0.3
        Validity limit of the cubics (ft): the flange-climb threshold (an assumption).
    variants : sequence of {'report', 'sidf'}
        Effective-conicity describing functions (errata item 5).
    method : {'closed-form', 'harmonic-balance', 'nyquist'}, default 'closed-form'
        Route of the bifurcation diagrams (all agree to rounding).
    amplitudes : array_like, optional
        Amplitude grid (ft) starting at 0; default the diagram's default over
        ``[0, max_amplitude]``.

    Returns
    -------
    FlangeStudy
        Rows ordered by ``a3``, then without/with flange, then variant.

    Raises
    ------
    ValueError
        Bad flange values, ``a3``, variants or a parameter set not in feet.

    References
    ----------
    Garg, Appendix B (Law & Brand comparison); errata item 12.

    Examples
    --------
    >>> s = flange_study(a3_values=[2.5344], variants=["sidf"])
    >>> c = s.case(2.5344)
    >>> round(c.contact_amplitude, 3), c.climb_at, round(c.climb_speed, 1)
    (0.03, 'fold', 256.0)
    """
    check_kwargs(kwargs, "flange_study")
    p = get_preset("law-brand") if params is None else params
    if p.units.length != "ft":
        raise ValueError(
            f"`params` must be in feet (the Law & Brand cubics are in ft); got {p.units.length!r}. "
            "Convert with params.to_units('us')."
        )
    variants = tuple(variants)
    for v in variants:
        if v not in CONICITY_DF_VARIANTS:
            raise ValueError(f"`variants` entries must be in {CONICITY_DF_VARIANTS}; got {v!r}.")
    if not variants:
        raise ValueError(f"`variants` is empty; pass some of {CONICITY_DF_VARIANTS}.")
    a3s = [float(a) for a in np.atleast_1d(np.asarray(a3_values, dtype=float))]
    if not a3s:
        raise ValueError(f"`a3_values` is empty; Appendix B uses {LAW_BRAND_A3}.")
    fl = flange_contact(clearance, stiffness, series_stiffness, params=p)
    delta = fl.clearance
    cases = []
    for a3 in a3s:  # a handful of profiles
        prof = law_brand_profile(a3, a1=a1, max_amplitude=max_amplitude)
        if not delta < prof.max_amplitude:
            raise ValueError(
                f"`clearance` {delta:g} ft must be below `max_amplitude` {prof.max_amplitude:g} ft, "
                "or the flange never touches inside the profile."
            )
        grid = amplitudes
        for blocks in ((), (fl,)):
            for v in variants:
                kw = {} if grid is None else {"amplitudes": grid}
                d = bifurcation_diagram(p, prof, conicity_df=v, method=method,
                                        lateral_blocks=blocks, **kw)
                curve = critical_speed_curve(p, prof, d.amplitude, conicity_df=v,
                                             lateral_blocks=blocks)
                if blocks:
                    at_delta = float(critical_speed_curve(p, prof, [delta], conicity_df=v,
                                                          lateral_blocks=blocks).V_cr[0])
                    br = _flange_branch(d, delta, at_delta)
                else:
                    br = (math.nan, math.nan, math.nan, math.nan, "none")
                cases.append(FlangeCase(a3=a3, flange=bool(blocks), conicity_df=v, profile=prof,
                                        curve=curve, diagram=d, contact_speed=br[0],
                                        contact_amplitude=br[1], climb_speed=br[2],
                                        climb_amplitude=br[3], climb_at=br[4]))
    col = lambda f, dtype=float: np.array([f(c) for c in cases], dtype=dtype)  # noqa: E731
    S = f"{p.units.length}/{p.units.time}"
    units = {"a3": "ft^-2", "flange": "", "conicity_df": "", "hopf_speed": S, "hopf_kind": "",
             "lowest_speed": S, "contact_speed": S, "contact_amplitude": "ft", "climb_speed": S,
             "climb_amplitude": "ft", "climb_at": "", "clearance": "ft",
             "stiffness": p.unit_of("k_y"), "series_stiffness": p.unit_of("k_y"),
             "max_amplitude": "ft"}
    return FlangeStudy(
        a3=col(lambda c: c.a3), flange=col(lambda c: c.flange, bool),
        conicity_df=col(lambda c: c.conicity_df, str),
        hopf_speed=col(lambda c: c.diagram.hopf_speed), hopf_kind=col(lambda c: c.diagram.hopf_kind, str),
        lowest_speed=col(lambda c: c.diagram.lowest_speed),
        contact_speed=col(lambda c: c.contact_speed), contact_amplitude=col(lambda c: c.contact_amplitude),
        climb_speed=col(lambda c: c.climb_speed), climb_amplitude=col(lambda c: c.climb_amplitude),
        climb_at=col(lambda c: c.climb_at, str), cases=tuple(cases), clearance=delta,
        stiffness=fl.stiffness, series_stiffness=fl.series_stiffness,
        max_amplitude=float(max_amplitude), method=method, params=p, lateral_blocks=(fl,),
        units=units,
    )


def flange_branch_speeds(case: FlangeCase, count: int = 4, *,
                         margin: float = BRANCH_SPEED_MARGIN) -> np.ndarray:
    """``count`` speeds (ft/s) spread over the stable flange branch of ``case``.

    Evenly spaced over ``[contact + margin*span, climb - margin*span]`` with
    ``span = climb_speed - contact_speed``: away from the folds, where the exact
    orbits are ill-conditioned.

    Raises
    ------
    ValueError
        If ``case`` has no flange-contact branch.
    """
    n = int(count)
    if n < 1:
        raise ValueError(f"`count` must be >= 1; got {count!r}.")
    if not (math.isfinite(case.contact_speed) and math.isfinite(case.climb_speed)):
        raise ValueError(
            f"case a3={case.a3:g} (flange={case.flange}, {case.conicity_df}) has no stable "
            "flange-contact branch; pick a case with the flange."
        )
    m = check_finite(margin, "margin")
    if not 0 <= m < 0.5:
        raise ValueError(f"`margin` must be in [0, 0.5); got {margin!r}.")
    lo, hi = case.contact_speed, case.climb_speed
    span = hi - lo
    return np.linspace(lo + m * span, hi - m * span, n)


def flange_branch_accuracy(study: FlangeStudy, a3: float, speeds=None, *, count: int = 4,
                           rtol: float = 1e-8, atol: float = 1e-10,
                           progress: Callable | None = None, **kwargs):
    """Describing-function error along the flange branch, against exact periodic orbits.

    A thin wrapper of :func:`~dfhunt.wheelset.orbits.describing_function_accuracy`
    with the study's cubic and flange block: at every speed the exact orbits
    (shooting, Floquet multipliers) are compared with the describing-function
    cycles of both conicity variants (amplitude and frequency).

    Parameters
    ----------
    study : FlangeStudy
    a3 : float
        Cubic of the study (ft^-2).
    speeds : array_like, optional
        Speeds (ft/s); default :func:`flange_branch_speeds` of the SIDF case (``count``).
    rtol, atol : float
        Shooting tolerances (default 1e-8 / 1e-10: amplitudes to ~1e-8, far below
        the describing function's errors, at half the cost of the engine's defaults).
    progress : callable, optional
        As in :func:`~dfhunt.wheelset.orbits.describing_function_accuracy`.

    Returns
    -------
    DFAccuracyTable
    """
    from .orbits import describing_function_accuracy

    check_kwargs(kwargs, "flange_branch_accuracy")
    variant = "sidf" if "sidf" in study.variants else study.variants[0]
    case = study.case(a3, flange=True, conicity_df=variant)
    if speeds is None:
        speeds = flange_branch_speeds(case, count)
    return describing_function_accuracy(study.params, case.profile, speeds,
                                        variants=study.variants, lateral_blocks=study.lateral_blocks,
                                        progress=progress, rtol=rtol, atol=atol)


@dataclass(frozen=True)
class FlangeBranchComparison(TabularResult):
    """Exact orbits along a branch against the describing-function cycles at the same speeds.

    One row per exact orbit (result of :func:`compare_flange_branch`), in branch order.

    Attributes
    ----------
    speed, amplitude, frequency : ndarray
        Exact orbit: speed (ft/s), ``max |y|`` (ft), ``2 pi / T`` (rad/s).
    stable : ndarray of bool
        Floquet stability of the exact orbit.
    max_nontrivial_modulus : ndarray
        Largest non-trivial Floquet multiplier modulus (1).
    predicted_amplitude, predicted_frequency : Mapping[str, ndarray]
        Per conicity variant: the describing-function cycle at the same speed and of the same
        stability nearest in amplitude (ft, rad/s); NaN where the variant predicts none
        within :data:`PAIRING_RTOL` (see ``reason``).
    amplitude_error, frequency_error : Mapping[str, ndarray]
        ``(predicted - exact) / exact`` (1).
    reason : ndarray of str
        Why a prediction is missing ('' if every variant has one).
    variants : tuple of str
    a3, clearance : float
        The cubic (ft^-2) and the flange clearance (ft).
    stop_reasons : tuple of str
        Why the exact continuation ended at either end.
    units : Mapping[str, str]
    """

    speed: np.ndarray
    amplitude: np.ndarray
    frequency: np.ndarray
    stable: np.ndarray
    max_nontrivial_modulus: np.ndarray
    predicted_amplitude: Mapping[str, np.ndarray]
    predicted_frequency: Mapping[str, np.ndarray]
    amplitude_error: Mapping[str, np.ndarray]
    frequency_error: Mapping[str, np.ndarray]
    reason: np.ndarray
    variants: tuple
    a3: float
    clearance: float
    stop_reasons: tuple = ()
    units: Mapping[str, str] = field(default_factory=dict)

    def columns(self) -> dict:
        cols = {"speed": self.speed, "amplitude": self.amplitude, "frequency": self.frequency,
                "stable": self.stable, "max_nontrivial_modulus": self.max_nontrivial_modulus}
        for v in self.variants:
            cols[f"amplitude_{v}"] = self.predicted_amplitude[v]
            cols[f"frequency_{v}"] = self.predicted_frequency[v]
            cols[f"amplitude_error_{v}"] = self.amplitude_error[v]
            cols[f"frequency_error_{v}"] = self.frequency_error[v]
        cols["reason"] = self.reason
        return cols

    def _metadata(self):
        return {"a3": self.a3, "clearance": self.clearance, "variants": list(self.variants),
                "stop_reasons": list(self.stop_reasons), "summary": to_jsonable(self.summary()),
                "exact_loss": to_jsonable(self.exact_loss())}

    def summary(self) -> dict:
        """Per variant and stability, over the rows beyond the clearance: RMS and max
        ``|relative error|`` of amplitude and frequency, rows compared and rows missed."""
        out = {}
        on_flange = self.amplitude > self.clearance
        for v in self.variants:
            out[v] = {}
            for flag, kind in ((True, "stable"), (False, "unstable")):
                m = on_flange & (self.stable == flag)
                ea, ef = self.amplitude_error[v][m], self.frequency_error[v][m]
                ok = np.isfinite(ea)
                stat = lambda e, f: float(f(np.abs(e[ok]))) if ok.any() else math.nan  # noqa: E731
                out[v][kind] = {
                    "rms_amplitude_error": float(np.sqrt(np.mean(ea[ok] ** 2))) if ok.any() else math.nan,
                    "max_amplitude_error": stat(ea, np.max),
                    "rms_frequency_error": float(np.sqrt(np.mean(ef[ok] ** 2))) if ok.any() else math.nan,
                    "max_frequency_error": stat(ef, np.max),
                    "compared": int(ok.sum()), "missed": int((~ok).sum()),
                }
        return out

    def exact_loss(self) -> tuple:
        """``(speed, amplitude, where)`` of the fastest exact orbit beyond the clearance.

        ``where`` is ``'fold'`` when the fastest orbit is interior to the branch (then
        refined by the parabola ``V(Y)`` through it and its two neighbours: an estimate
        whose error is set by the continuation's step) and ``'end of branch'`` otherwise
        (e.g. the cone, whose branch reaches the validity limit first).  For the fold to
        the integration tolerance use :func:`dfhunt.wheelset.orbits.fold_orbit` on the
        branch (the parabola agrees with it to 0.02 % on the study's cubics).
        """
        m = np.nonzero(self.amplitude > self.clearance)[0]
        if m.size == 0:
            return (math.nan, math.nan, "none")
        i = int(m[np.argmax(self.speed[m])])
        if i in (0, self.speed.size - 1) or i - 1 not in m or i + 1 not in m:
            return (float(self.speed[i]), float(self.amplitude[i]), "end of branch")
        c = np.polyfit(self.amplitude[i - 1:i + 2], self.speed[i - 1:i + 2], 2)
        if not c[0] < 0:
            return (float(self.speed[i]), float(self.amplitude[i]), "fold")
        y = -c[1] / (2 * c[0])
        return (float(np.polyval(c, y)), float(y), "fold")

    def plot(self, ax=None, **kwargs):
        """Errors against speed; see :func:`dfhunt.plotting.flange.flange_accuracy_plot`."""
        from ..plotting.flange import flange_accuracy_plot

        return flange_accuracy_plot({self.a3: self}, ax=ax, **kwargs)


def compare_flange_branch(study: FlangeStudy, a3: float, branch, **kwargs) -> FlangeBranchComparison:
    """Pair every exact orbit of ``branch`` with the describing-function cycles at its speed.

    The cycles of every variant at all the branch's speeds come from one call of
    :func:`~dfhunt.wheelset.hunting.bifurcation_diagram` with ``speeds=`` (refined at once
    on the closed form); each exact orbit is paired with the cycle of the same stability
    nearest in amplitude (within :data:`PAIRING_RTOL`).

    Parameters
    ----------
    study : FlangeStudy
    a3 : float
        Cubic of the study (ft^-2) the branch belongs to.
    branch : SpeedBranch or sequence of WheelsetOrbit
        Exact orbits, e.g. from :func:`exact_flange_branch` or
        :func:`~dfhunt.wheelset.orbits.orbit_branch` with the study's flange.

    Returns
    -------
    FlangeBranchComparison
    """
    check_kwargs(kwargs, "compare_flange_branch")
    orbits = tuple(getattr(branch, "orbits", branch))
    if not orbits:
        raise ValueError("`branch` holds no orbit; pass a SpeedBranch or a list of WheelsetOrbit.")
    case = study.case(a3, flange=True, conicity_df=study.variants[0])
    V = np.array([o.speed for o in orbits], dtype=float)
    Y = np.array([o.amplitude for o in orbits], dtype=float)
    W = np.array([o.frequency for o in orbits], dtype=float)
    st = np.array([o.stable for o in orbits], dtype=bool)
    mu = np.array([o.max_nontrivial_modulus for o in orbits], dtype=float)
    pa, pf, reasons = {}, {}, [[] for _ in orbits]
    for v in study.variants:  # two variants
        table = bifurcation_diagram(study.params, case.profile, conicity_df=v, method=study.method,
                                    lateral_blocks=study.lateral_blocks, speeds=V).speed_table
        a = np.full(V.shape, np.nan)
        w = np.full(V.shape, np.nan)
        for i, row in enumerate(table):  # bookkeeping over the few cycles of each row
            amp, fr, sb = (np.asarray(row[k], dtype=float) for k in ("amplitude", "frequency", "stable"))
            err = np.where(sb.astype(bool) == st[i], np.abs(amp - Y[i]), np.inf)
            if err.size and np.min(err) < PAIRING_RTOL * Y[i]:
                k = int(np.argmin(err))
                a[i], w[i] = amp[k], fr[k]
            else:
                reasons[i].append(f"no {v} cycle of this stability")
        pa[v], pf[v] = a, w
    L, S = "ft", f"{study.params.units.length}/{study.params.units.time}"
    F = f"rad/{study.params.units.time}"
    units = {"speed": S, "amplitude": L, "frequency": F, "stable": "", "max_nontrivial_modulus": "1",
             "reason": ""}
    for v in study.variants:
        units.update({f"amplitude_{v}": L, f"frequency_{v}": F, f"amplitude_error_{v}": "1",
                      f"frequency_error_{v}": "1"})
    return FlangeBranchComparison(
        speed=V, amplitude=Y, frequency=W, stable=st, max_nontrivial_modulus=mu,
        predicted_amplitude=pa, predicted_frequency=pf,
        amplitude_error={v: (pa[v] - Y) / Y for v in study.variants},
        frequency_error={v: (pf[v] - W) / W for v in study.variants},
        reason=np.array(["; ".join(r) for r in reasons], dtype=str), variants=study.variants,
        a3=float(a3), clearance=study.clearance,
        stop_reasons=tuple(getattr(branch, "stop_reasons", ())), units=units,
    )


def exact_flange_branch(study: FlangeStudy, a3: float, *, start_speed: float = 200.0,
                        speed_range=None, rtol: float = 1e-8, atol: float = 1e-10, **kwargs):
    """The exact orbit family through the stable flange cycle at ``start_speed``.

    Shoots the stable flange-contact orbit from the SIDF (or first variant's) cycle at
    ``start_speed`` and continues it in speed with
    :func:`~dfhunt.wheelset.orbits.orbit_branch` both ways: down to the contact fold and the
    tread branch, up through the loss fold and back along the unstable flange branch to the
    validity limit.  Expensive: 1-2 s per orbit, 35-65 orbits per cubic of the study.

    Parameters
    ----------
    study : FlangeStudy
    a3 : float
        Cubic of the study (ft^-2).
    start_speed : float, default 200
        Speed (ft/s) on the stable flange branch.
    speed_range : (float, float), optional
        Default ``(0.8 contact_speed, 1.2 climb_speed)`` of the case.
    rtol, atol : float
        Shooting tolerances.
    **kwargs
        Passed to :func:`~dfhunt.wheelset.orbits.orbit_branch` (``step``, ``max_points``,
        ``progress``, ...).

    Returns
    -------
    SpeedBranch
    """
    from .hunting import hunting_limit_cycles
    from .orbits import orbit_branch, periodic_orbit

    variant = "sidf" if "sidf" in study.variants else study.variants[0]
    case = study.case(a3, flange=True, conicity_df=variant)
    V0 = check_positive(start_speed, "start_speed", "ft/s")
    cyc = [c for c in hunting_limit_cycles(study.params, case.profile, V0, conicity_df=variant,
                                           lateral_blocks=study.lateral_blocks)
           if c.stable and c.amplitude > study.clearance]
    if not cyc:
        raise ValueError(
            f"no stable flange-contact cycle at start_speed={V0:g} ft/s for a3={a3:g}; choose a "
            f"speed between {case.contact_speed:.5g} and {case.climb_speed:.5g} ft/s."
        )
    first = periodic_orbit(study.params, case.profile, V0, guess=cyc[0],
                           lateral_blocks=study.lateral_blocks, rtol=rtol, atol=atol)
    if speed_range is None:
        speed_range = (0.8 * case.contact_speed, 1.2 * case.climb_speed)
    return orbit_branch(study.params, case.profile, speed_range, start=first,
                        lateral_blocks=study.lateral_blocks, rtol=rtol, atol=atol, **kwargs)
