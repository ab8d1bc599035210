"""The stability assessment of a wheelset on a profile: a few numbers with their meaning.

:func:`assess` answers what a rail engineer reports about hunting for any
profile (the report's polynomials, cones, a tabulated ``Delta_r`` or a real
wheel-rail pair from :mod:`dfhunt.geometry`):

``hopf_speed``
    The **linear critical speed of the profile itself**: the ``Y1 -> 0`` limit of
    the critical-speed curve, with the profile's zero-amplitude gravitational
    stiffnesses (and the series track stiffness).  Above it the centred running is
    unstable.  ``hopf_kind`` says whether the Hopf bifurcation there is
    *supercritical* (small stable hunting cycles grow out of it: hunting sets in
    gently) or *subcritical* (unstable cycles below it: hunting jumps in).
``fold_speed`` (per conicity describing function)
    The **highest speed with a limit cycle** inside the profile's validity (the
    fold of the bifurcation diagram, the peak of ``V_cr(Y1)``): above it every
    motion grows to the flange.  Where a saturated-creep harmonic balance ends inside the
    validity it is the highest speed with a cycle the balance found (NaN when its branch rises
    to the end with no maximum), and cycles may remain above it (:data:`BALANCE_END_FOLD_MEANING`).
``lowest_speed`` (per conicity describing function)
    The **nonlinear critical speed**: the lowest speed with a limit cycle inside
    the validity.  Below it every motion decays; above it a large enough
    disturbance leads to hunting or flange contact.

With ``exact=True`` the same speeds come from exact periodic orbits of the
nonlinear equations (:func:`~dfhunt.studies.exact.exact_speeds`) with each
describing function's error on them (both on the rigid track of the time-domain
model).  For real geometry the assessment adds the EN 15302 equivalent conicity
at 3 mm and states the rolling radius, half gauge and suspension it assumed.

With creep saturation (``creep="she:0.3"``, :mod:`dfhunt.wheelset.creep`) the diagrams
come from the vector harmonic balance of the saturated model (the closed form assumes
linear creep) and the exact orbits from the saturated equations; the Hopf speed does not
move (``S'(0) = 1``).  The result records the creep model (:attr:`StabilityAssessment.creep`).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import Mapping

import numpy as np

from .._validation import check_kwargs
from ..results import Result, describe_blocks, to_jsonable
from ..units import LENGTH_UNITS, length_factor
from ..wheelset import WheelsetParameters
from ..wheelset.bifurcation import model_diagram
from ..wheelset.model import HuntingModel, ModelParts, as_hunting_model
from ..wheelset.creep import describe_creep
from .checks import hopf_check, linear_routes_check
from .formatting import KIND_MEANINGS, UNRESOLVED_MARK  # noqa: F401  (their home is the text)
from .parameter_studies import ROW_KEYS, diagram_row

__all__ = ["StabilityAssessment", "assess", "EQUIVALENT_CONICITY_AMPLITUDE_MM", "params_for_contact",
           "BALANCE_END_FOLD_MEANING", "equivalent_conicity_3mm"]

#: Amplitude of the reported EN 15302 equivalent conicity (mm).
EQUIVALENT_CONICITY_AMPLITUDE_MM = 3.0
_TO_MM = {u: length_factor(u, "mm") for u in LENGTH_UNITS}
#: What each speed means (printed by :meth:`StabilityAssessment.summary`, stored in the JSON).
MEANINGS = {
    "hopf_speed": "linear critical speed of the profile (Y1 -> 0, its zero-amplitude gravitational "
                  "stiffnesses): above it the centred running is unstable",
    "fold_speed": "highest speed with a limit cycle inside the profile's validity: above it every "
                  "motion grows to the flange",
    "lowest_speed": "nonlinear critical speed, the lowest speed with a limit cycle inside the validity: "
                    "above it a large enough disturbance leads to hunting or flange contact",
}
#: What the fold speed means where a saturated-creep harmonic balance ends inside the validity
#: (:attr:`~dfhunt.wheelset.bifurcation.BifurcationDiagram.balance_end`): the balance cannot
#: say that every motion grows to the flange above it.
BALANCE_END_FOLD_MEANING = (
    "highest speed with a limit cycle found by the harmonic balance (the maximum of its branch; "
    "'-' where the branch rises with no maximum to where the balance ends): the balance ends "
    "inside the profile's validity, so above it cycles may remain beyond that end (large cycles "
    "bounded by the creep saturation, to be checked with exact orbits: docs/creep.md)")


@dataclass(frozen=True, repr=False)
class StabilityAssessment(ModelParts, Result):
    """Result of :func:`assess`.

    Attributes
    ----------
    hopf_speed, hopf_frequency : float
        Linear critical speed of the profile itself (length/time) and the hunting
        frequency there (rad/time).
    hopf_kind : str
        ``'supercritical'`` / ``'subcritical'`` — from the exact orbits when computed,
        else the describing functions' verdict when they agree (``'disputed'`` if not).
    describing_function : Mapping[str, dict]
        Per conicity describing function, the keys of
        :data:`~dfhunt.studies.parameter_studies.ROW_KEYS` (length/time, length).
    exact : dict or None
        The same keys from exact orbits (``k_track = inf``), with
        ``"describing_function_error"``: per variant the relative error of its
        ``fold_speed``, ``fold_amplitude`` and ``lowest_speed`` (rigid track both).
    geometry : dict
        ``r0`` and ``l`` used (length and mm), the profile's validity, and the EN 15302
        equivalent conicity at 3 mm when the profile's ``Delta_r`` reaches it.
    assumptions : tuple of str
        What the answer assumes, in words.
    diagrams : Mapping[str, BifurcationDiagram]
        The diagrams (params' ``k_track``): closed form with linear creep, harmonic
        balance with saturated creep (:func:`~dfhunt.wheelset.bifurcation.model_diagram`).
    model : HuntingModel
        What was assessed (:class:`~dfhunt.wheelset.model.HuntingModel`); ``params``,
        ``profile``, ``lateral_blocks`` and ``creep`` are its fields (properties).
    exact_result : ExactSpeeds or None
        With the branch and the fold orbit.
    units : Mapping[str, str]
    checks : Mapping[str, dict]
        What was cross-checked before the numbers were reported
        (:func:`~dfhunt.studies.checks.hopf_check`): the linear routes' relative spread and the
        Hopf speed's relative difference from the eigenvalue route (1), with their tolerances.
    creep : CreepModel
        Creep law and friction coefficient of the model (linear creep: the report's model);
        ``to_dict()["creep"]`` is :func:`~dfhunt.wheelset.creep.describe_creep` of it.
    fold_check : str
        On a tabulated profile, whether its folds were checked against finer tables
        (``finer_profiles``, :func:`~dfhunt.wheelset.fold_check.check_fold_resolution`) and,
        if not, how to check them; then each row of :attr:`describing_function` has
        ``fold_speed_resolved`` and ``lowest_speed_resolved`` (True / False where that speed is
        at a fold, None otherwise or when unchecked) and ``fold_resolution`` (the reasons).
        ``''`` for a profile that is no table.
    """

    hopf_speed: float
    hopf_frequency: float
    hopf_kind: str
    describing_function: Mapping[str, dict] = field(repr=False)
    exact: dict | None = field(repr=False)
    geometry: Mapping[str, object] = field(repr=False)
    assumptions: tuple = field(repr=False)
    diagrams: Mapping[str, object] = field(repr=False)
    model: HuntingModel = field(repr=False)
    exact_result: object = field(default=None, repr=False)
    units: Mapping[str, str] = field(default_factory=dict)
    checks: Mapping[str, dict] = field(default_factory=dict, repr=False)
    fold_check: str = field(default="", repr=False)

    def columns(self) -> dict:
        """The table: one row per source (each conicity DF, then the exact orbits), the keys of
        :data:`~dfhunt.studies.parameter_studies.ROW_KEYS`."""
        rows = [(f"{v} DF", r) for v, r in self.describing_function.items()]
        if self.exact is not None:
            rows.append(("exact orbits", self.exact))
        out = {"source": np.array([name for name, _ in rows])}
        for k in ROW_KEYS:
            values = [r[k] for _, r in rows]
            out[k] = np.array(values, dtype=object if isinstance(values[0], str) else float)
        return out

    @property
    def speeds(self) -> dict:
        """Per conicity describing function, the :class:`~dfhunt.wheelset.diagram.DiagramSpeeds`
        of its diagram (the record behind :attr:`describing_function`'s rows)."""
        return {v: d.speeds for v, d in self.diagrams.items()}

    @property
    def balance_ends(self) -> bool:
        """Whether the harmonic balance of some describing function ends inside the validity."""
        return any("balance_end_amplitude" in r for r in self.describing_function.values())

    @property
    def meaning(self) -> dict:
        """What each speed means: :data:`MEANINGS`, with :data:`BALANCE_END_FOLD_MEANING` for
        the fold speed when a saturated balance ends inside the validity."""
        if not self.balance_ends:
            return dict(MEANINGS)
        return {**MEANINGS, "fold_speed": BALANCE_END_FOLD_MEANING}

    @property
    def hopf_note(self) -> str:
        """Why there is no linear critical speed, no Hopf point (``''`` when there is one)."""
        if math.isfinite(self.hopf_speed):
            return ""
        skipped = dict(self.checks.get("linear_routes", {})).get("skipped")
        return skipped or "the diagram has no cycle at zero amplitude"

    def to_dict(self) -> dict:
        """JSON-safe: ``hopf_speed``, ``hopf_kind``, ``describing_function``, ``exact``, ``geometry``,
        ``assumptions``, ``meaning``, ``units``, ``checks`` (and ``hopf_note`` when there is no
        linear critical speed: why)."""
        extra = {"hopf_note": self.hopf_note} if self.hopf_note else {}
        if self.hopf_resolution:
            extra.update(hopf_resolution=self.hopf_resolution, hopf_speed_refined=self.hopf_speed_refined)
        return to_jsonable({
            "hopf_speed": self.hopf_speed, "hopf_frequency": self.hopf_frequency, **extra,
            "hopf_kind": self.hopf_kind, "describing_function": dict(self.describing_function),
            "exact": self.exact, "geometry": dict(self.geometry),
            "assumptions": list(self.assumptions), "meaning": self.meaning,
            "params": self.params.to_dict(),
            "profile": self.profile.to_dict() if hasattr(self.profile, "to_dict") else str(self.profile),
            "lateral_blocks": describe_blocks(self.lateral_blocks), "units": dict(self.units),
            "checks": dict(self.checks), "creep": describe_creep(self.creep),
            **({"fold_check": self.fold_check} if self.fold_check else {}),
        })

    @property
    def hopf_resolution(self) -> str:
        """Why the contact table does not resolve the Hopf speed (it moves on finer tables:
        :func:`~dfhunt.geometry.fold_resolution.classify_hopf`), ``''`` when it does or was not
        checked (:attr:`fold_check`)."""
        d = next(iter(self.diagrams.values()), None) if self.diagrams else None
        return d.hopf_resolution if d is not None and d.hopf_resolved is False else ""

    @property
    def hopf_speed_refined(self) -> float:
        """The Hopf speed the finer tables converge to (length/time) when :attr:`hopf_resolution`
        says it moves but converges; NaN otherwise."""
        d = next(iter(self.diagrams.values()), None) if self.diagrams else None
        return float(d.hopf_speed_refined) if d is not None and d.hopf_resolved is False else math.nan

    def summary(self, width: int = 100) -> str:
        """The assessment on one screen (plain text, lines of at most ``width`` characters;
        :func:`dfhunt.studies.formatting.assessment_text`)."""
        from .formatting import assessment_text

        return assessment_text(self, width)

    def centre_words(self) -> str:
        """The centred running's linear stability, which then does not depend on the speed
        (said where there is no linear critical speed)."""
        from ..wheelset.verdict import centre_stability

        c = centre_stability(self.params, self.profile, 1.0, lateral_blocks=self.lateral_blocks)
        state = "stable" if bool(c.stable[()]) else "unstable"
        return f"the centred running's linear stability does not depend on the speed: {state} at every speed"

    def plot(self, ax=None, **kwargs):
        """The bifurcation diagrams with every reported speed marked and labelled;
        see :func:`dfhunt.plotting.studies.assessment_plot`."""
        from ..plotting.studies import assessment_plot

        return assessment_plot(self, ax=ax, **kwargs)


def params_for_contact(params: WheelsetParameters, setup) -> WheelsetParameters:
    """``params`` with ``r0`` and ``l`` of a contact set-up (:class:`~dfhunt.geometry.ContactSetup`).

    ``r0`` is the mean wheel radius on the measuring circles and ``l`` half the
    distance between the measuring circles (EN 15302's ``r0`` and ``e``), converted
    to the parameters' length unit.
    """
    from ..geometry.sources import setup_radius_and_gauge

    r0, l = setup_radius_and_gauge(setup, params.units.length)
    return params.replace(r0=r0, l=l)


def equivalent_conicity_3mm(profile, params):
    """EN 15302 equivalent conicity at 3 mm of the profile's ``Delta_r``, or None with a reason.

    ``params`` needs ``r0``, ``l`` and ``units`` (a ``WheelsetParameters``; the fleet gives a
    vehicle's leading wheelset).  Returns ``(conicity or None, reason)``.
    """
    from ..geometry.conicity import DeltaRTable, equivalent_conicity

    unit = profile.length_unit
    if unit not in _TO_MM:
        return None, f"length unit {unit!r} unknown"
    f = _TO_MM[unit]
    a = EQUIVALENT_CONICITY_AMPLITUDE_MM / f
    ymax = float(profile.max_amplitude)
    if hasattr(profile, "delta_r_table"):
        table = profile.delta_r_table()
    else:
        if not math.isfinite(ymax):
            ymax = 10.0 * a
        y = np.linspace(-ymax, ymax, 801)
        table = DeltaRTable(y, np.asarray(profile.delta_r(y), dtype=float), unit,
                            getattr(profile, "name", ""))
    table = table.to_length_unit("mm") if table.length_unit != "mm" else table
    r = equivalent_conicity(table, [EQUIVALENT_CONICITY_AMPLITUDE_MM], "en15302",
                            r0=params.r0 * _TO_MM[params.units.length],
                            e=params.l * _TO_MM[params.units.length])
    if not bool(r.valid[0]):
        return None, str(r.reason[0]) if hasattr(r, "reason") else "out of range"
    return float(r.conicity[0]), ""


def assess(params, profile=None, *, conicity_df=("report", "sidf"),
           exact: bool = False, amplitudes=None, lateral_blocks=(), assumptions=(),
           progress=None, creep=None, progress_df=None, finer_profiles=None, started=None,
           **kwargs) -> StabilityAssessment:
    """The stability assessment of a wheelset on a profile (module docstring).

    Parameters
    ----------
    params : HuntingModel or WheelsetParameters
        The model of a single wheelset (:class:`~dfhunt.wheelset.model.HuntingModel`), or its
        parameters, which build it with ``profile``, ``lateral_blocks`` and ``creep``; its
        ``r0`` and ``l`` are those of the profile's wheelset (see :func:`params_for_contact`
        for a contact computation).
    profile : PolynomialProfile or any object of the profile protocol
        In the length unit of ``params``, with a finite validity interval (not with a model).
    conicity_df : str, ConicityDF or a sequence of them, default ('report', 'sidf')
        The conicity describing functions reported
        (:func:`~dfhunt.wheelset.report_df.get_conicity_df`).
    exact : bool, default False
        Also compute the speeds from exact periodic orbits (tens of seconds).
    amplitudes : array_like, optional
        Amplitude grid of the diagrams, from 0 (length).
    lateral_blocks : sequence, default ()
        Extra lateral blocks, e.g. a flange.
    assumptions : sequence of str, default ()
        Further assumptions to state (e.g. where the geometry came from).
    progress : callable ``progress(count, orbit)``, optional
        Progress of the exact branch.
    creep : CreepModel or spec, optional
        Creep-force saturation, e.g. ``"she:0.3"`` (:func:`dfhunt.wheelset.creep_model`);
        default linear creep (the report's model, the closed form).  With saturation the
        diagrams come from the harmonic balance
        (:func:`~dfhunt.wheelset.bifurcation.bifurcation_diagram` with ``creep=``, seconds
        per conicity describing function) and the exact orbits from the saturated equations.
    progress_df : callable ``progress_df(name, seconds)``, optional
        Progress of the diagrams: called with ``seconds=None`` as the diagram of conicity
        describing function ``name`` starts and with its wall-clock seconds when it is done
        (``name`` ends in ``" (rigid track)"`` for the diagrams ``exact`` compares with).
    finer_profiles : sequence of TabulatedProfile, optional
        With a tabulated ``profile``: the same pair tabulated on finer grids (e.g. the rigid
        contact recomputed on ``h/2`` and ``h/4``), which test which folds the table resolves
        (:func:`~dfhunt.wheelset.fold_check.check_fold_resolution`, about twice the time of
        the diagrams); without them a table's folds are reported unchecked, with how to
        check them (:attr:`StabilityAssessment.fold_check`).
    started : callable ``started()``, optional
        Called once after the checks (the validity, the linear routes), before the first
        diagram: a refusal comes before it (the CLI announces the long computations there).

    Returns
    -------
    StabilityAssessment

    Examples
    --------
    >>> from dfhunt.wheelset import get_preset, get_profile
    >>> a = assess(get_preset("garg-base"), get_profile("garg-conical-new"))
    >>> round(a.hopf_speed, 3), a.hopf_kind
    (181.124, 'supercritical')
    >>> [round(a.describing_function[v]["fold_speed"], 3) for v in ("report", "sidf")]
    [184.094, 185.144]
    >>> [round(a.describing_function[v]["lowest_speed"], 2) for v in ("report", "sidf")]
    [103.27, 86.84]
    """
    check_kwargs(kwargs, "assess")
    model = as_hunting_model(params, profile, lateral_blocks=lateral_blocks, creep=creep, what="assess")
    params, profile, blocks, creep = model.params, model.profile, model.lateral_blocks, model.creep
    if params.is_family:
        raise ValueError(
            f"assess() takes one wheelset; this parameter set is a family varying "
            f"{', '.join(params.varied)}. Use dfhunt.studies.parameter_study for families, or "
            "assess(params[i], ...)."
        )
    many = isinstance(conicity_df, (list, tuple))
    dfs = [model.with_conicity_df(v).conicity_df for v in (conicity_df if many else (conicity_df,))]
    if not dfs:
        raise ValueError("`conicity_df` is empty; name at least one conicity describing function.")
    variants = tuple(d.name for d in dfs)
    ymax = model.require_validity("the assessment needs the profile's validity interval (the lowest "
                                  "speed is defined inside it)")
    linear = linear_routes_check(model)  # refuses ill-conditioned parameters (once per model)
    if started is not None:
        started()

    def diagram(m, d, what=""):  # model_diagram, announced to progress_df before and after
        if progress_df is not None:
            progress_df(d.name + what, None)
        start = time.perf_counter()
        out = model_diagram(m.with_conicity_df(d), amplitudes)
        if progress_df is not None:
            progress_df(d.name + what, time.perf_counter() - start)
        return out

    diagrams = {d.name: diagram(model, d) for d in dfs}
    diagrams, fold_check = _checked_folds(diagrams, profile, finer_profiles)
    rows = {v: _flag_row(diagram_row(d), d, fold_check) for v, d in diagrams.items()}
    first = diagrams[variants[0]]
    every = [hopf_check(linear, d.hopf_speed, params) for d in diagrams.values()]  # one per variant
    checks = max(every, key=lambda c: c["hopf_against_linear"]["relative_difference"])
    kinds = {r["hopf_kind"] for r in rows.values()}
    hopf_kind = kinds.pop() if len(kinds) == 1 else "disputed"
    exact_result = exact_row = None
    if exact:
        exact_result, exact_row = _exact_row(model, dfs, diagrams, diagram, progress, amplitudes)
        if exact_result.hopf_kind != "undetermined":
            hopf_kind = exact_result.hopf_kind
    return StabilityAssessment(
        hopf_speed=float(first.hopf_speed), hopf_frequency=float(first.hopf_frequency),
        hopf_kind=hopf_kind, describing_function=rows, exact=exact_row,
        geometry=_geometry_record(params, profile, ymax),
        assumptions=_assumptions(params, profile, ymax, creep, assumptions), diagrams=diagrams,
        model=model, exact_result=exact_result, units=_assessment_units(params.units, creep),
        checks=checks, fold_check=fold_check,
    )


def _exact_row(model, dfs, diagrams, diagram, progress, amplitudes):
    """``(ExactSpeeds, row)``: the speeds from exact orbits (rigid track) and each conicity
    describing function's relative error against them, on the rigid track too."""
    from .exact import exact_speeds

    rigid = model.rigid_track()
    # the describing functions on the rigid track of the exact orbits (the same diagrams
    # when the model already has k_track = inf)
    rigid_diagrams = {d.name: diagrams[d.name] if rigid is model
                      else diagram(rigid, d, " (rigid track)") for d in dfs}
    guide = rigid_diagrams.get("sidf") if not model.creep.is_linear and amplitudes is None else None
    exact_result = exact_speeds(model, progress=progress, diagram=guide)
    exact_row = {k: getattr(exact_result, k) for k in ROW_KEYS}
    errors = {}
    for d in dfs:
        r = diagram_row(rigid_diagrams[d.name])
        errors[d.name] = {k: r[k] / exact_row[k] - 1.0 for k in ("fold_speed", "fold_amplitude",
                                                           "lowest_speed")}
    exact_row["describing_function_error"] = errors
    exact_row["orbits"] = exact_result.orbits
    exact_row["note"] = exact_result.note
    return exact_result, exact_row


def _geometry_record(params, profile, ymax) -> dict:
    """``r0``, ``l``, the validity (length and mm) and the EN 15302 conicity at 3 mm (or why not)."""
    L = params.units.length
    f_mm = _TO_MM.get(L)
    geometry = {"r0": params.r0, "l": params.l, "max_amplitude": ymax, "length_unit": L}
    if f_mm is not None:
        geometry.update({"r0_mm": params.r0 * f_mm, "l_mm": params.l * f_mm,
                         "max_amplitude_mm": ymax * f_mm})
    eq, why = equivalent_conicity_3mm(profile, params)
    geometry["equivalent_conicity_3mm"] = eq
    if eq is None:
        geometry["equivalent_conicity_note"] = why
    return geometry


def _assumptions(params, profile, ymax, creep, assumptions) -> tuple:
    """What the assessment assumes, in words: the vehicle, ``r0`` and ``l``, the validity, the
    profile's notes, the creep law, then the caller's ``assumptions``."""
    L = params.units.length
    f_mm = _TO_MM.get(L)
    said = [
        f"suspension, mass, inertia and creep of {params.name or 'the given parameters'!s}: "
        f"m = {params.m:g} {params.unit_of('m')}, C = {params.C:g} {params.unit_of('C')}, "
        f"k_y = {params.k_y:g} {params.unit_of('k_y')}, k_psi = {params.k_psi:g} "
        f"{params.unit_of('k_psi')}, f_L = {params.f_L:g}, f_T = {params.f_T:g} {params.unit_of('f_L')}, "
        f"axle load W = {params.W:g} {params.unit_of('W')}, k_track = {params.k_track:g} "
        f"{params.unit_of('k_track')}",
        f"centred rolling radius r0 = {params.r0:.6g} {L}"
        + (f" ({params.r0 * f_mm:.1f} mm)" if f_mm else "")
        + f", half gauge (half the distance between the contact points) l = {params.l:.6g} {L}"
        + (f" ({params.l * f_mm:.1f} mm)" if f_mm else ""),
        f"the profile is valid for |y| <= {ymax:g} {L}: cycles beyond it count as flange climb",
    ]
    note = getattr(profile, "gravity_note", None)
    if note:
        said.append(f"gravitational terms: {note}")
    said += [f"profile: {n}" for n in getattr(profile, "notes", ())]
    if not creep.is_linear:
        said.append(f"{creep.note}: the diagrams come from the vector harmonic balance of the "
                    "saturated creep forces (the closed form assumes constant creep coefficients)")
    return tuple(said + [str(a) for a in assumptions])


def _assessment_units(units, creep) -> dict:
    """The unit of every quantity of the assessment (``units``: the parameters' system)."""
    L, T = units.length, units.time
    out = {"speed": f"{L}/{T}", "amplitude": L, "time": T, "hopf_speed": f"{L}/{T}",
           "hopf_frequency": f"rad/{T}", "fold_speed": f"{L}/{T}", "fold_amplitude": L,
           "lowest_speed": f"{L}/{T}", "lowest_speed_amplitude": L, "r0": L, "l": L,
           "max_amplitude": L, "equivalent_conicity_3mm": "1", "describing_function_error": "1"}
    if not creep.is_linear:  # the rows of a balance that ends inside the validity (diagram_row)
        out.update({"balance_end_amplitude": L, "balance_end_speed": f"{L}/{T}"})
    return out


#: How to check a table's folds when the assessment did not (:attr:`StabilityAssessment.fold_check`).
FOLDS_UNCHECKED = ("not checked against finer tables, so a fold speed or lowest speed at a fold may "
                   "be an artefact of the table's grid; on a wheel-rail pair dfhunt assess --check-folds "
                   "or dfhunt bifurcation --profile wheel=...,rail=... checks them (in Python: "
                   "assess(..., finer_profiles=...))")


def _checked_folds(diagrams, profile, finer_profiles):
    """``(diagrams, fold_check)``: the diagrams with their folds checked on ``finer_profiles``."""
    if getattr(profile, "y_grid", None) is None:
        if finer_profiles is not None:
            raise ValueError("`finer_profiles` tests the folds of a tabulated profile (one with a "
                             f"`y_grid`); {type(profile).__name__} has none: drop `finer_profiles`.")
        return diagrams, ""
    if finer_profiles is None:
        return diagrams, FOLDS_UNCHECKED
    from ..geometry.fold_resolution import table_grid_step
    from ..wheelset.fold_check import check_fold_resolution

    finer = tuple(finer_profiles)
    checked = {v: check_fold_resolution(d, finer) for v, d in diagrams.items()}  # folds and Hopf point
    steps = ", ".join(f"{table_grid_step(p):.3g}" for p in (profile, *finer))
    return checked, (f"checked: each fold followed through the tables of grid steps {steps} "
                     f"{profile.length_unit} (docs/geometry.md)")


def _flag_row(row: dict, diagram, fold_check: str) -> dict:
    """The row with whether its fold and lowest speeds are at folds the table resolves."""
    if not fold_check:
        return row
    flags, why = {}, {}
    for key, at in (("fold_speed", "fold_at"), ("lowest_speed", "lowest_speed_at")):
        fold = None
        if row[at] == "fold":
            amp = row["fold_amplitude" if key == "fold_speed" else "lowest_speed_amplitude"]
            fold = min(diagram.folds, key=lambda f: (abs(f.speed - row[key]), abs(f.amplitude - amp)))
        flags[f"{key}_resolved"] = None if fold is None else fold.resolved
        if fold is not None and fold.resolution:
            why[key] = fold.resolution
    return {**row, **flags, "fold_resolution": why}
