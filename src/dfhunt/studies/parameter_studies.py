"""Parameter studies: the critical-speed curve and its peak against a wheelset parameter.

Half of the report's results (Section 6, Figures 6-4 to 6-7) are parameter
studies: one ``V_cr(Y1)`` curve per value of a parameter (``k_y``, ``k_psi``, the
creep coefficients, the mass) and the peak critical speed against the parameter.
:func:`parameter_study` runs one for any fields of a
:class:`~dfhunt.wheelset.parameters.WheelsetParameters`:

* ``vary={"k_y": [...]}`` — several fields of equal length are varied together
  (one curve per index, :meth:`~WheelsetParameters.sweep`); ``grid=True`` takes
  their product (:meth:`~WheelsetParameters.grid`);
* the closed form computes the whole family at once
  (:func:`~dfhunt.wheelset.family_diagrams.bifurcation_family`, no loop over
  the values); the harmonic-balance and Nyquist routes loop over the members;
* every member reports the four speeds a dynamicist reads off the bifurcation
  diagram: ``hopf_speed`` (the ``Y1 -> 0`` limit: the profile's linear critical
  speed), ``fold_speed`` / ``fold_amplitude`` (the peak of ``V_cr(Y1)``, the
  refined fold of the diagram: the highest speed with a limit cycle) and
  ``lowest_speed`` (the lowest speed with a limit cycle inside the profile's
  validity: above it a large enough disturbance hunts or reaches the flange).

:data:`REPORT_STUDIES` holds the report's studies with its ranges.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import ClassVar, Mapping

import numpy as np

from .._validation import check_choice, check_kwargs
from ..results import SpeedFields, TabularResult, describe_blocks, to_jsonable
from ..wheelset import (
    FAMILY_METHODS,
    SPEED_METHODS,
    WheelsetParameters,
    bifurcation_diagram,
    get_preset,
    get_profile,
)
from ..wheelset.creep import describe_creep
from ..wheelset.diagram import BALANCE_END_AT, ROW_KEYS, DiagramSpeeds
from ..wheelset.model import HuntingModel
from ..wheelset.parameters import GRAVITY_FT_S2
from .checks import hopf_check, linear_routes_check

__all__ = ["ParameterStudy", "parameter_study", "SpeedsOnlyFamily", "ReportStudy", "REPORT_STUDIES", "report_study",
           "ROW_KEYS", "diagram_row", "BALANCE_END_AT", "BALANCE_END_KEYS"]

#: The keys :func:`diagram_row` adds for a member whose balance ends inside the validity.
BALANCE_END_KEYS = ("balance_end_amplitude", "balance_end_speed", "balance_end_note")


def diagram_row(diagram) -> dict:
    """:data:`~dfhunt.wheelset.diagram.ROW_KEYS` of one bifurcation diagram, and where a harmonic
    balance ended early.

    The speeds are the diagram's :class:`~dfhunt.wheelset.diagram.DiagramSpeeds` (the one rule
    of what a fold speed and a lowest speed are, :func:`~dfhunt.wheelset.diagram.diagram_features`).
    With saturated creep the balance can find no cycle beyond some amplitude inside the
    profile's validity (docs/creep.md: a cycle of that amplitude exists at no speed); its
    last valid rows then climb steeply in speed (a large cycle bounded by the saturation,
    where the first harmonic is poor; the speed at the end depends on the amplitude grid).  That
    end is neither a fold nor the validity limit, so it is not taken as the highest or lowest
    speed, and the row records it as ``balance_end_amplitude`` (length),
    ``balance_end_speed`` (length/time) and ``balance_end_note`` (what it means).  When the
    stable branch rises to that end with no maximum on the way, the highest speed with a cycle
    is beyond what the balance found: ``fold_speed`` and ``fold_amplitude`` are NaN and
    ``fold_at`` is :data:`~dfhunt.wheelset.diagram.BALANCE_END_AT`.  The end is the diagram's
    :attr:`~dfhunt.wheelset.bifurcation.BifurcationDiagram.balance_end`.
    """
    row = diagram.speeds.row()
    end = getattr(diagram, "balance_end", None)  # None for linear creep and for families
    if end is None:
        return row
    L, T = diagram.params.units.length, diagram.params.units.time
    where = (f"the harmonic balance ends inside the validity at Y1 = {end['amplitude']:.4g} {L} "
             f"(V = {end['speed']:.1f} {L}/{T}, grid-dependent: where it stopped, not a speed)")
    if row["fold_at"] == BALANCE_END_AT:
        note = (f"no fold speed: the stable branch rises without a maximum up to where {where}; "
                "the highest speed with a cycle is not determined")
    else:
        note = f"{where}; cycles bounded by the saturation may remain above the fold speed"
    row.update({"balance_end_amplitude": end["amplitude"], "balance_end_speed": end["speed"],
                "balance_end_note": note})
    return row


@dataclass(frozen=True, repr=False)
class ParameterStudy(SpeedFields, TabularResult):
    """Result of :func:`parameter_study`: one bifurcation diagram per parameter value.

    Per-member arrays have the family's shape ``S`` (``(n,)`` for zipped values,
    ``(n1, n2, ...)`` for a grid); curves ``S + (amplitudes,)``.  The table
    (:meth:`columns`, :meth:`to_csv`) has one row per member: the varied values,
    then :data:`ROW_KEYS`.

    Attributes
    ----------
    params : WheelsetParameters
        The family studied (its array fields are the varied parameters).
    varied : tuple of str
        Names of the varied fields, in the order given.
    grid : bool
        Product of the values (True) or zipped values (False).
    amplitude : ndarray, shape (n,)
        Amplitude grid ``Y1`` (length), from 0.
    speed : ndarray, shape S + (n,), or None
        ``V_cr(Y1)`` of every member (length/time); NaN where invalid.  None for a closed-form
        study of more rows than :data:`~dfhunt.wheelset.quasilinear.MAX_DIAGRAM_POINTS`: it keeps
        every member's speeds (the table) but no curves (``diagrams`` is a
        :class:`SpeedsOnlyFamily`; :meth:`diagram` computes one).
    stable, valid : ndarray of bool, shape S + (n,), or None
    hopf_speed, fold_speed, fold_amplitude, lowest_speed, lowest_speed_amplitude : ndarray, shape S
        See the module docstring (length/time, length).
    hopf_kind, fold_at, lowest_speed_at : ndarray of str, shape S
    conicity_df, method : str
    profile, lateral_blocks
    diagrams : BifurcationFamily or tuple of BifurcationDiagram
        The full diagrams (closed form: one family object; other routes: one per member).
    units : Mapping[str, str]
    checks : Mapping[str, dict]
        What was cross-checked, every member (:func:`~dfhunt.studies.checks.hopf_check`): the
        largest relative spread of the linear routes and of the Hopf speeds from the eigenvalue
        route (1), with their tolerances.
    creep : CreepModel or None
        Creep law and friction coefficient (None: linear creep, the report's model);
        ``to_dict()["creep"]`` is :func:`~dfhunt.wheelset.creep.describe_creep` of it.
    assumptions : tuple of str
        What the caller assumed (``to_dict()["assumptions"]`` when any).
    converted : Mapping[str, dict]
        Units the caller converted (``to_dict()["converted"]`` when any).
    """

    params: WheelsetParameters = field(repr=False)
    varied: tuple
    grid: bool
    amplitude: np.ndarray = field(repr=False)
    speed: np.ndarray = field(repr=False)
    stable: np.ndarray = field(repr=False)
    valid: np.ndarray = field(repr=False)
    conicity_df: str
    method: str
    profile: object = field(repr=False)
    lateral_blocks: tuple = field(default=(), repr=False)
    diagrams: object = field(default=None, repr=False)
    units: Mapping[str, str] = field(default_factory=dict)
    checks: Mapping[str, dict] = field(default_factory=dict, repr=False)
    creep: object = field(default=None, repr=False)
    assumptions: tuple = field(default=(), repr=False)
    converted: Mapping[str, dict] = field(default_factory=dict, repr=False)

    @property
    def shape(self) -> tuple:
        """The family's shape."""
        return self.params.shape

    def __len__(self):
        return self.params.size

    def values(self, name: str) -> np.ndarray:
        """The values of varied field ``name`` on the family's shape (its unit: ``units[name]``)."""
        if name not in self.varied:
            raise ValueError(f"`{name}` is not varied in this study; varied: {', '.join(self.varied)}")
        return np.asarray(self.params.values_of(name))

    @property
    def rows(self) -> list[dict]:
        """One dict per member (C order): ``{"values": {name: value}, "hopf_speed": ..., ...}``;
        with saturated creep also ``balance_end_amplitude`` / ``balance_end_speed`` for a member
        whose harmonic balance ends inside the validity (:func:`diagram_row`)."""
        out = []
        saturated = self.creep is not None and not self.creep.is_linear
        for flat, idx in enumerate(np.ndindex(*self.shape)):
            row = {"values": {n: float(self.values(n)[idx]) for n in self.varied}}
            for k in ROW_KEYS:
                v = getattr(self, k)[idx]
                row[k] = str(v) if isinstance(v, np.str_) else to_jsonable(float(v))
            if saturated:
                full = diagram_row(self.diagram(flat))
                row.update({k: full[k] for k in BALANCE_END_KEYS if k in full})
            out.append(row)
        return out

    def columns(self) -> dict[str, np.ndarray]:
        """One row per member: the varied values, then :data:`ROW_KEYS`; with saturated creep
        also ``balance_end_amplitude`` (length) and ``balance_end_speed`` (length/time, where the
        computation stopped: not a speed), NaN for a member whose balance reaches the validity
        (:func:`diagram_row`)."""
        out = {n: np.ravel(self.values(n)) for n in self.varied}
        out.update({k: np.ravel(getattr(self, k)) for k in ROW_KEYS})
        if self.creep is not None and not self.creep.is_linear:
            ends = [getattr(self.diagram(i), "balance_end", None) for i in range(self.params.size)]
            for key, name in (("amplitude", "balance_end_amplitude"), ("speed", "balance_end_speed")):
                out[name] = np.array([math.nan if e is None else e[key] for e in ends], dtype=float)
        return out

    def curves_to_csv(self, path=None, *, overwrite: bool = False) -> str:
        """The family of ``V_cr(Y1)`` curves as CSV: one row per (member, amplitude), with the
        varied values, ``amplitude``, ``speed``, ``stable`` and ``valid``."""
        self._require_curves("curves_to_csv()")
        return _StudyCurves(self).to_csv(path, overwrite=overwrite)

    def _require_curves(self, what: str) -> None:
        if self.speed is None:
            from ..wheelset.quasilinear import MAX_DIAGRAM_POINTS

            raise ValueError(
                f"{what}: this study of {self.params.size:,} members x {self.amplitude.size:,} amplitudes "
                f"keeps its speeds only (more rows than the {MAX_DIAGRAM_POINTS:,} whose curves a study "
                "keeps); study.diagram(i) computes one member's curve, or give fewer values or a "
                "coarser amplitude grid (`amplitudes`).")

    def to_dict(self) -> dict:
        """``{"rows": [...], "units": {...}, "varied", "grid", "conicity_df", "method", ...}``."""
        return {
            "rows": self.rows, "units": dict(self.units), "varied": list(self.varied),
            "grid": self.grid, "shape": list(self.shape), "conicity_df": self.conicity_df,
            "method": self.method, "params": self.params.to_dict(),
            "profile": self.profile.to_dict() if hasattr(self.profile, "to_dict") else str(self.profile),
            "lateral_blocks": describe_blocks(self.lateral_blocks), "checks": to_jsonable(dict(self.checks)),
            "creep": describe_creep(self.creep),
            **({"assumptions": list(self.assumptions)} if self.assumptions else {}),
            **({"converted": dict(self.converted)} if self.converted else {}),
        }

    @property
    def speeds(self) -> DiagramSpeeds:
        """Every member's speeds as one :class:`~dfhunt.wheelset.diagram.DiagramSpeeds` of the
        family's shape (the record behind :data:`ROW_KEYS`)."""
        if isinstance(self.diagrams, tuple):
            return DiagramSpeeds.stack([m.speeds for m in self.diagrams], self.shape)
        return self.diagrams.speeds

    def diagram(self, index):
        """The :class:`~dfhunt.wheelset.bifurcation.BifurcationDiagram` of one member."""
        if isinstance(self.diagrams, tuple):
            flat = index if isinstance(index, (int, np.integer)) else int(
                np.ravel_multi_index(index, self.shape))
            return self.diagrams[flat]
        return self.diagrams.member(index)

    def plot(self, ax=None, **kwargs):
        """``V_cr`` against ``Y1``, one curve per value (the report's Figures 6-4 to 6-6);
        see :func:`dfhunt.plotting.studies.study_family_plot`."""
        from ..plotting.studies import study_family_plot

        self._require_curves("plot()")
        return study_family_plot(self, ax=ax, **kwargs)

    def plot_peaks(self, ax=None, **kwargs):
        """Peak critical speed (and the other speeds) against the parameter (Figure 6-7);
        see :func:`dfhunt.plotting.studies.study_peak_plot`."""
        from ..plotting.studies import study_peak_plot

        return study_peak_plot(self, ax=ax, **kwargs)


@dataclass(frozen=True, repr=False)
class _StudyCurves(TabularResult):
    """The curves of a looped study as a table (one row per member and amplitude)."""

    study: ParameterStudy

    def columns(self):
        s = self.study
        shape = s.speed.shape
        out = {n: np.broadcast_to(s.values(n)[..., None], shape).ravel() for n in s.varied}
        out["amplitude"] = np.broadcast_to(s.amplitude, shape).ravel()
        out["speed"] = np.ravel(s.speed)
        out["stable"] = np.ravel(s.stable)
        out["valid"] = np.ravel(s.valid)
        return out

    @property
    def units(self):
        return self.study.units


@dataclass(frozen=True, repr=False)
class SpeedsOnlyFamily:
    """The closed-form diagrams of a family too large to keep its curves (more rows than
    :data:`~dfhunt.wheelset.quasilinear.MAX_DIAGRAM_POINTS`): every member's speeds and folds,
    computed in chunks of :data:`SPEEDS_CHUNK_POINTS` rows whose curves are dropped;
    :meth:`member` computes one member's full diagram again (the same numbers: the family's
    ``member(i)`` is ``bifurcation_diagram(params[i])``, bit for bit).

    Attributes
    ----------
    amplitude : ndarray
        The amplitude grid (length).
    speeds : DiagramSpeeds
        Of the family's shape.
    folds : tuple of tuple of Fold
        Every member's folds (flat C order).
    model : HuntingModel
    method : str
    """

    amplitude: np.ndarray
    speeds: DiagramSpeeds
    folds: tuple
    model: HuntingModel
    method: str

    @classmethod
    def compute(cls, model: HuntingModel, method: str, amplitudes) -> "SpeedsOnlyFamily":
        from ..wheelset import quasilinear

        fam = model.params
        flat = fam.take(np.arange(fam.size))
        speeds, folds, amplitude = [], [], None
        n = model.member((0,) * len(fam.shape)).quasilinear().amplitude_grid(amplitudes).size
        size = min(SPEEDS_CHUNK_POINTS, quasilinear.MAX_DIAGRAM_POINTS)  # a family keeps that many
        for lo, hi in quasilinear.member_chunks(fam.size, n, size):
            part = model.replace(params=flat.take(np.arange(lo, hi)))
            d = FAMILY_METHODS[method](part, amplitudes=amplitudes)
            speeds.append(d.speeds)
            folds.extend(d.folds)
            amplitude = d.amplitude
            del d  # the chunk's curves
        joined = {k: np.concatenate([np.atleast_1d(getattr(x, k)) for x in speeds]).reshape(fam.shape)
                  for k in DiagramSpeeds.__dataclass_fields__}
        return cls(amplitude, DiagramSpeeds(**joined), tuple(folds), model, method)

    def member(self, index):
        """The full diagram of one member (computed now)."""
        idx = np.unravel_index(int(index), self.model.params.shape) if isinstance(
            index, (int, np.integer)) else index
        return FAMILY_METHODS[self.method](self.model.member(idx), amplitudes=self.amplitude).member(())


#: Rows (members x amplitudes) computed at once by :class:`SpeedsOnlyFamily` (about 20 MB).
SPEEDS_CHUNK_POINTS = 1_000_000


def _family(params: WheelsetParameters, vary, grid: bool) -> tuple[WheelsetParameters, tuple]:
    if vary is None or len(vary) == 0:
        if not params.is_family:
            raise ValueError(
                "nothing to vary: pass `vary={'k_y': [...]}` (several names are zipped, or their "
                "product with grid=True) or a parameter family (params.sweep(...))."
            )
        return params, params.varied
    vary = dict(vary)
    fam = params.grid(**vary) if grid else params.sweep(**vary)
    return fam, tuple(vary)


def parameter_study(params: WheelsetParameters, profile, vary: Mapping | None = None, *,
                    grid: bool = False, conicity_df="report", method: str | None = None,
                    amplitudes=None, lateral_blocks=(), creep=None, progress=None,
                    started=None, assumptions=(), converted=None, **kwargs) -> ParameterStudy:
    """The critical-speed curve and its speeds for every value of one or more parameters.

    Parameters
    ----------
    params : WheelsetParameters
        The base wheelset (or a family already, with ``vary=None``).
    profile : PolynomialProfile or any object of the profile protocol
        In the length unit of ``params``.
    vary : mapping name -> 1-D values, optional
        The fields to vary, in ``params``' units.  Several are zipped (equal lengths)
        unless ``grid``.
    grid : bool, default False
        Product of the values: one axis per name, in the order given.
    conicity_df : {'report', 'sidf'} or ConicityDF, default 'report'
        Effective-conicity describing function (errata item 5;
        :func:`~dfhunt.wheelset.report_df.get_conicity_df`).
    method : {'closed-form', 'harmonic-balance', 'nyquist'}, optional
        Route of the bifurcation diagrams: the closed form computes the family at
        once; the others loop over the members (their brackets come from the Hurwitz
        sign test, :func:`~dfhunt.wheelset.linear.hurwitz_stable`).  Default: the closed
        form with linear creep, the harmonic balance with saturated creep
        (:func:`~dfhunt.wheelset.creep._balance.creep_method`); the closed form and the
        Nyquist route refuse saturated creep with the reason.
    amplitudes : array_like, optional
        Amplitude grid from 0 (length); default 2001 points over the validity interval.
    lateral_blocks : sequence, default ()
        Extra lateral blocks, e.g. a flange (:func:`~dfhunt.wheelset.flange.flange_contact`).
    creep : CreepModel or spec, optional
        Creep-force saturation, e.g. ``"she:0.3"`` (:func:`dfhunt.wheelset.creep_model`);
        default linear creep.  With saturation every member is a harmonic-balance
        diagram (:func:`~dfhunt.wheelset.bifurcation.bifurcation_diagram` with ``creep=``,
        seconds each) and its speeds come from :func:`diagram_row`.
    progress : callable ``progress(done, total)``, optional
        Called after each member of a looped route (``done`` of ``total`` members).
    started : callable ``started(total)``, optional
        Called once before the first member of a looped route, after the checks (a refusal
        comes before it).
    assumptions : sequence of str, optional
        What the caller assumed (e.g. a pair's ``r0``, ``l``), kept on the result and in
        ``to_dict()`` when given.
    converted : Mapping[str, dict], optional
        Units the caller converted (``{name: {"from", "to", "factor"}}``), kept likewise.

    Returns
    -------
    ParameterStudy

    Raises
    ------
    ValueError
        Unknown names or route, values of unequal length (zipped), bad values.  Also members
        the study's own checks contradict (:mod:`dfhunt.studies.checks`): the three linear
        routes disagree on a member's critical speed, or its diagram's Hopf speed disagrees
        with them.  The whole study is refused, naming up to three such members by their
        values, rather than printing them as NaN with a reason: such a member has parameters
        many decades from the others (a typo or a range end beyond the model), every speed of
        its diagram is suspect, and a NaN in a table or a gap in the peak plot is easily read
        past; the fix is one rerun without those values.

    References
    ----------
    Garg, Section 6 and Figures 6-4 to 6-7.

    Examples
    --------
    >>> from dfhunt.wheelset import get_preset, get_profile
    >>> s = parameter_study(get_preset("garg-base"), get_profile("garg-conical-new"),
    ...                     {"k_psi": [5e4, 5e5]})
    >>> [(r["values"]["k_psi"], round(r["fold_speed"], 2)) for r in s.rows]
    [(50000.0, 173.84), (500000.0, 270.64)]
    """
    check_kwargs(kwargs, "parameter_study")
    if method is not None:
        check_choice(method, SPEED_METHODS, "method")
    fam, varied = _family(params, vary, grid)
    from ..wheelset.quasilinear import DEFAULT_AMPLITUDE_POINTS, MAX_DIAGRAM_POINTS, check_diagram_size

    points = DEFAULT_AMPLITUDE_POINTS if amplitudes is None else np.size(amplitudes)
    model = HuntingModel(fam, profile, lateral_blocks, creep, conicity_df)
    method, creep, blocks = model.diagram_method(method), model.creep, model.lateral_blocks
    closed = method in FAMILY_METHODS and creep.is_linear
    # bounded memory (issue 24.5): the curves a study keeps, refused before computing; a closed-form
    # study beyond them keeps its speeds only (SpeedsOnlyFamily), computed in chunks
    check_diagram_size(fam.size, points, curves=not closed)
    linear = linear_routes_check(model)  # refuses members the routes disagree on
    S = fam.shape
    if closed and fam.size * int(points) > MAX_DIAGRAM_POINTS:
        d = SpeedsOnlyFamily.compute(model, method, amplitudes)
        arrays = {k: getattr(d.speeds, k) for k in ROW_KEYS}
        amplitude, speed, stable, valid, diagrams = d.amplitude, None, None, None, d
    elif closed:
        d = FAMILY_METHODS[method](model, amplitudes=amplitudes)
        arrays = {k: getattr(d, k) for k in ROW_KEYS}
        amplitude, speed, stable, valid = d.amplitude, d.speed, d.stable, d.valid
        diagrams = d
    else:
        members = []
        total = fam.size
        if started is not None:
            started(total)
        for idx, _ in fam.members():  # a loop is acceptable off the closed form
            members.append(bifurcation_diagram(model.member(idx), method=method, amplitudes=amplitudes))
            if progress is not None:
                progress(len(members), total)
        col = lambda values, dtype=float: np.array(values, dtype=dtype).reshape(S)  # noqa: E731
        # every member's speeds record (with saturated creep a balance end is not a speed)
        rows = [m.speeds.row() for m in members]
        arrays = {k: col([r[k] for r in rows], str if k.endswith(("_kind", "_at")) else float)
                  for k in ROW_KEYS}
        amplitude = members[0].amplitude
        stack = lambda name: np.stack([getattr(m, name) for m in members]).reshape(S + amplitude.shape)  # noqa: E731
        speed, stable, valid = stack("speed"), stack("stable"), stack("valid")
        diagrams = tuple(members)
    L, T = fam.units.length, fam.units.time
    units = {"hopf_speed": f"{L}/{T}", "fold_speed": f"{L}/{T}", "fold_amplitude": L,
             "lowest_speed": f"{L}/{T}", "lowest_speed_amplitude": L, "amplitude": L,
             "speed": f"{L}/{T}", "hopf_kind": "", "fold_at": "", "lowest_speed_at": "",
             "stable": "", "valid": ""}
    units.update({n: fam.unit_of(n) for n in varied})
    if not creep.is_linear:  # the rows of a balance that ends inside the validity (diagram_row)
        units.update({"balance_end_amplitude": L, "balance_end_speed": f"{L}/{T}"})
    checks = hopf_check(linear, arrays["hopf_speed"], fam)
    return ParameterStudy(
        params=fam, varied=varied, grid=bool(grid), amplitude=amplitude, speed=speed,
        stable=stable, valid=valid, **arrays, conicity_df=conicity_df, method=method,
        profile=profile, lateral_blocks=blocks, diagrams=diagrams, units=units, checks=checks,
        creep=creep, assumptions=tuple(assumptions), converted=dict(converted or {}),
    )


# -- the report's studies ------------------------------------------------------------------------
@dataclass(frozen=True)
class ReportStudy:
    """One of the report's parameter studies (Section 6): what is varied, over which range.

    Attributes
    ----------
    name : str
    figure : str
        The report's figure.
    description : str
    base : Mapping[str, float]
        Changes to the ``garg-base`` preset held during the study (report units).
    vary : Mapping[str, tuple of float]
        The values (zipped), report units.
    statement : str
        What the report concludes from it (Section 6 / 7), verbatim in substance.
    """

    name: str
    figure: str
    description: str
    base: Mapping[str, float]
    vary: Mapping[str, tuple]
    statement: str

    def run(self, params: WheelsetParameters | None = None, profile=None, **kwargs) -> ParameterStudy:
        """:func:`parameter_study` of this study (default: ``garg-base`` on ``garg-conical-new``)."""
        p = (get_preset("garg-base") if params is None else params)
        if self.base:
            p = p.replace(**self.base)
        prof = get_profile("garg-conical-new") if profile is None else profile
        return parameter_study(p, prof, self.vary, **kwargs)


_MASSES = (45.0, 60.0, 75.0, 90.0, 105.0, 120.0, 135.0, 150.0, 180.0)
_CREEP = (1e5, 2e5, 4e5, 1e6, 2e6, 4e6)

#: The report's parameter studies (Section 6), with its ranges.  The values inside the
#: ranges are not printed in the report (its figures are lost to the OCR); the ends are.
REPORT_STUDIES: dict[str, ReportStudy] = {s.name: s for s in (
    ReportStudy("k_y", "6-4", "primary lateral stiffness k_y at k_psi = 1e5 lbf ft/rad",
                {"k_psi": 1e5}, {"k_y": (2e3, 5e3, 1e4, 2e4, 5e4, 1e5)},
                "a ten-fold increase in lateral stiffness more than doubled the peak critical speed"),
    ReportStudy("k_psi", "6-5", "primary yaw stiffness k_psi at k_y = 5e4 lbf/ft",
                {"k_y": 5e4}, {"k_psi": (5e4, 1e5, 2e5, 3e5, 5e5)},
                "for a ten-fold increase in yaw stiffness the critical speed increased more than "
                "fifty percent"),
    ReportStudy("creep", "6-6", "creep coefficients f_L = f_T at m = 90 slug",
                {"m": 90.0}, {"f_L": _CREEP, "f_T": _CREEP},
                "a slight increase in critical speed with a decrease in creep coefficient, only at "
                "small values of the creep coefficient"),
    ReportStudy("mass", "6-7", "wheelset mass m with the axle load W = 32.2 m, f_L = f_T = 4e5 lbf",
                {"f_L": 4e5, "f_T": 4e5},
                {"m": _MASSES, "W": tuple(GRAVITY_FT_S2 * m for m in _MASSES)},
                "the peak critical velocity increased as the wheelset mass decreased"),
    ReportStudy("axle-load", "6-1", "axle load alone: W = 32.2 m and 20,000 lbf more",
                {}, {"W": (GRAVITY_FT_S2 * 90.0, GRAVITY_FT_S2 * 90.0 + 20000.0)},
                "an increase in axle load raises the peak value of critical velocity"),
    ReportStudy("k_track", "-", "lateral track stiffness in series with the gravitational stiffness",
                {}, {"k_track": (1e5, 3e5, 1e6, 3e6, 1e7, math.inf)},
                "(not a study of the report: Appendix C fixes 1e6 lbf/ft)"),
)}


def report_study(name: str, params: WheelsetParameters | None = None, profile=None,
                 **kwargs) -> ParameterStudy:
    """Run the report's study ``name`` (a key of :data:`REPORT_STUDIES`)."""
    return check_choice(name, REPORT_STUDIES, "report study").run(params, profile, **kwargs)
