"""The Law & Brand flange-contact study (report Appendix B, errata item 12).

Law & Brand studied a wheelset on cubic profiles ``g(v) = a1 v + a3 v^3`` with a
flange modelled as a deadband spring.  The report's Appendix B program
reproduces their tread-only cases (``a1 = 0.05``, four curvatures ``a3``);
this module (a case study of :mod:`dfhunt.studies`, built on the public routes
of :mod:`dfhunt.wheelset` only) adds the flange
(:func:`dfhunt.wheelset.flange.flange_contact`) and assembles what a dynamicist
asks of it:

* the ``V_cr - Y1`` curves of the closed form
  (:func:`~dfhunt.wheelset.closed_form.critical_speed_curve`, column ``K_f``);
* the bifurcation diagrams
  (:func:`~dfhunt.wheelset.bifurcation.bifurcation_diagram`) and on them the two
  speeds that matter: where the stable **flange-contact branch appears**
  (:attr:`FlangeStudy.contact_speed`, at the clearance) and where it is
  **lost** (:attr:`FlangeStudy.climb_speed`, the fold at its maximum speed, or
  the profile's validity limit if the branch reaches it first).  Above the loss
  speed — or, below it, from a disturbance beyond the unstable flange cycle —
  the amplitude grows until ``|y|`` leaves the profile: *flange climb*;
* the describing-function error along the flange branch, against exact
  periodic orbits with Floquet multipliers
  (:mod:`dfhunt.studies.law_brand_orbits`: :func:`~dfhunt.studies.law_brand_orbits.flange_branch_accuracy`,
  built on :func:`~dfhunt.wheelset.df_accuracy.describing_function_accuracy`, and the
  whole exact branch, :func:`~dfhunt.studies.law_brand_orbits.exact_flange_branch`).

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
from ..results import RecordResult, TabularResult, to_jsonable
from ..wheelset.bifurcation import BifurcationDiagram, bifurcation_diagram
from ..wheelset.closed_form import CriticalSpeedCurve, critical_speed_curve
from ..wheelset.df_accuracy import conicity_dfs
from ..wheelset.flange import flange_contact
from ..wheelset.parameters import WheelsetParameters, get_preset
from ..wheelset.profile import PolynomialProfile
from ..wheelset.report_df import CONICITY_DF_VARIANTS, DEFAULT_CONICITY_DF, get_conicity_df

__all__ = [
    "LAW_BRAND_A1", "LAW_BRAND_A3", "LAW_BRAND_MAX_AMPLITUDE", "LAW_BRAND_CLEARANCE",
    "LAW_BRAND_FLANGE_STIFFNESS", "law_brand_profile", "FlangeCase", "FlangeStudy",
    "flange_study", "flange_branch_speeds", "BRANCH_SPEED_MARGIN", "BRANCH_ACCURACY_SPEEDS",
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
#: Default number of speeds along the flange branch (:func:`flange_branch_speeds`) at which
#: the describing functions are checked against exact orbits.
BRANCH_ACCURACY_SPEEDS = 4
#: Two cubic coefficients ``a3`` (ft^-2) name the same case of a study when they agree to this.
A3_MATCH_RTOL = 1e-12
#: ... or differ by less than this (ft^-2), for ``a3 = 0``.
A3_MATCH_ATOL = 1e-15
#: A fold ends a branch when it lies within this many grid steps of the branch's end.
FOLD_MATCH_GRID_STEPS = 2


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


@dataclass(frozen=True, repr=False)
class FlangeCase(RecordResult):
    """One case of the study: a cubic, with or without the flange, one conicity variant.

    A record: its table (``to_csv``, ``to_pandas``) is one row of the scalar fields;
    :meth:`plot` draws its bifurcation diagram.

    Attributes
    ----------
    a3 : float
        Cubic coefficient (ft^-2).
    flange : bool
        Whether the flange deadband spring acts.
    conicity_df : str
        Name of the conicity describing function (errata item 5).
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

    no_plot_reason = None

    @property
    def setting(self) -> str:
        """The study's preset, this case's cubic and, with ``flange``, the flange (one line)."""
        return self.diagram.setting

    def _repr_units(self):
        u = self.diagram.units
        speed, amplitude = u.get("speed", ""), u.get("amplitude", "")
        return {"a3": f"{amplitude}^-2", "contact_speed": speed, "climb_speed": speed,
                "contact_amplitude": amplitude, "climb_amplitude": amplitude}

    def plot(self, ax=None, **kwargs):
        """The case's bifurcation diagram; see :func:`dfhunt.plotting.bifurcation.bifurcation_plot`."""
        return self.diagram.plot(ax=ax, **kwargs)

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
        near = FOLD_MATCH_GRID_STEPS * step
        mins = [f for f in diagram.folds if f.kind == "minimum" and abs(f.amplitude - lo_end) <= near]
        maxs = [f for f in diagram.folds if f.kind == "maximum" and abs(f.amplitude - hi_end) <= near]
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


@dataclass(frozen=True, repr=False)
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

    def case(self, a3: float, *, flange: bool = True, conicity_df=DEFAULT_CONICITY_DF) -> FlangeCase:
        """The :class:`FlangeCase` of one row; ``ValueError`` listing the cases if absent.

        ``conicity_df``: a name or a ConicityDF, default ``'report'`` as everywhere.
        """
        name = get_conicity_df(conicity_df).name
        for c in self.cases:
            if math.isclose(c.a3, a3, rel_tol=A3_MATCH_RTOL, abs_tol=A3_MATCH_ATOL) \
                    and c.flange == bool(flange) and c.conicity_df == name:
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
    curve and :func:`~dfhunt.wheelset.bifurcation.bifurcation_diagram` (route ``method``)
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
    variants : sequence of str or ConicityDF, default all registered
        Effective-conicity describing functions (errata item 5; names or objects,
        :func:`~dfhunt.wheelset.report_df.get_conicity_df`).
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
    >>> c = s.case(2.5344, conicity_df="sidf")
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
    variants = conicity_dfs(variants)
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
                cases.append(FlangeCase(a3=a3, flange=bool(blocks), conicity_df=v.name, profile=prof,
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


def flange_branch_speeds(case: FlangeCase, count: int = BRANCH_ACCURACY_SPEEDS, *,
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
