"""One row of a fleet: the stability assessment of one wheel profile against the rail.

The row is the describing-function part of the stability assessment
(:func:`dfhunt.studies.assess`, the one assessment of dfhunt) of the wheel-rail pair, as one
pure function of the profile's path and the settings (:func:`assess_profile`), so that a
fleet gives the same rows however it runs:

1. read the wheel profile (:func:`~dfhunt.geometry.read_profile`, ``kind='wheel'``);
2. the wheel-rail pair on the rail (:func:`~dfhunt.geometry.pair_source`, the one pair path of
   dfhunt: rigid contact with the contact set-up of the settings, default the EN 15302
   reference set-up, on :data:`CONTACT_Y_MM`, the grid of every ``--profile wheel=W,rail=R``),
   its contact table a profile of the wheelset model (:class:`~dfhunt.geometry.TabulatedProfile`,
   gravitational terms from the contact angles) in the preset's length unit;
3. ``r0`` and ``l`` of the contact set-up (the wheel radius on the measuring circle and half
   the distance between the measuring circles) unless ``overrides`` name them
   (:meth:`~dfhunt.geometry.ProfileSource.vehicle`, then the overrides);
4. :func:`~dfhunt.studies.assess` with the chosen conicity describing function:
   ``conicity_3mm`` (EN 15302 at 3 mm), ``hopf_speed`` and ``hopf_kind`` (the linear critical
   speed of the profile with its zero-amplitude gravitational stiffnesses, and whether the
   Hopf bifurcation is super- or subcritical), ``fold_speed``, ``fold_amplitude`` and
   ``fold_at`` (the highest speed with a limit cycle, and where: a fold, the Hopf point or the
   validity limit), ``lowest_speed``, ``lowest_speed_amplitude`` and ``lowest_speed_at`` (the
   nonlinear critical speed: the lowest speed with a limit cycle inside the validity),
   ``max_amplitude`` (the validity of the contact table).

A value that does not exist for a profile (no Hopf point, conicity undefined at 3 mm) is NaN
in an ``ok`` row and ``reason`` says why; a centred effective conicity beyond a wheel's
physical range (a contact jump near ``y = 0`` of a worn wheel) is flagged there too
(:data:`IMPLAUSIBLE_CONICITY`), its speeds kept.  :func:`assess_profile` never raises: an unreadable
file, a rail file among the wheels, a contact or an analysis that fails give a ``failed`` row
with the error in ``reason``.
"""
from __future__ import annotations

import contextlib
import math
import warnings
from dataclasses import dataclass

import numpy as np

from ...results import input_repr
from ..._validation import check_choice
from ...geometry.sources import PAIR_Y_GRID_MM

__all__ = ["FleetSettings", "fleet_settings", "assess_profile", "blank_row", "failed_row", "COLUMNS",
           "STRING_COLUMNS", "CONTACT_Y_MM", "IMPLAUSIBLE_CONICITY", "implausible_conicity_note"]

#: Lateral displacements of the contact computation (mm): ``(start, stop, step)``, stop
#: included — the grid of a wheel-rail pair in ``dfhunt assess``, so both give the same answer.
CONTACT_Y_MM = PAIR_Y_GRID_MM
#: Columns of a row, in order.
COLUMNS = ("profile", "status", "reason", "conicity_3mm", "hopf_speed", "hopf_kind",
           "fold_speed", "fold_amplitude", "fold_at", "lowest_speed", "lowest_speed_amplitude",
           "lowest_speed_at", "max_amplitude", "f11", "f22", "a", "b", "normal_load")
#: The columns of the pair's contact at y = 0 (per wheel; dfhunt.geometry.pair_creep_coefficients).
PATCH_FIELDS = ("f11", "f22", "a", "b", "normal_load")
#: The columns holding text (the others are float64).
STRING_COLUMNS = ("profile", "status", "reason", "hopf_kind", "fold_at", "lowest_speed_at")


@dataclass(frozen=True)
class FleetSettings:
    """Everything besides the wheel profile that a row depends on.

    Attributes
    ----------
    rail : str
        The rail as given (built-in name or file path), for the record.
    params : WheelsetParameters
        The vehicle (suspension, creep, axle load); ``r0`` and ``l`` are replaced by the
        contact set-up's unless ``overrides`` name them.
    overrides : tuple of (name, value)
        Parameter overrides in the preset's units, applied last (sorted by name).
    conicity_df : str
        Effective-conicity describing function (``'report'`` or ``'sidf'``).
    amplitudes : int, tuple of float or None
        Amplitude grid of the bifurcation diagram: ``None`` the diagram's default, an ``int``
        that many points over each profile's validity interval, a tuple a fixed grid in the
        preset's length unit starting at 0.
    setup : ContactSetup
        Contact set-up (mm).
    creep_coefficients : {'pair', 'preset'}, default 'pair'
        ``'pair'``: each wheel's own Kalker coefficients at ``y = 0`` replace ``f_L``, ``f_T``
        (:func:`dfhunt.geometry.with_pair_creep_coefficients`; unless ``overrides`` name them; a
        wheel whose centred contact has no Hertz patch gives a ``failed`` row); ``'preset'``:
        the parameters' (the columns ``f11`` ... ``normal_load`` are filled either way).
    """

    __repr__ = input_repr

    rail: str
    params: object
    overrides: tuple = ()
    conicity_df: str = "sidf"
    amplitudes: object = None
    setup: object = None
    creep_coefficients: str = "pair"

    def model(self):
        """The :class:`WheelsetParameters` a profile is assessed with: ``r0`` and ``l`` of the
        contact set-up (:func:`~dfhunt.studies.params_for_contact`), then the overrides."""
        from ..assessment import params_for_contact

        return params_for_contact(self.params, self.setup).replace(**dict(self.overrides))

    def amplitude_grid(self, profile):
        """The amplitude grid (preset length unit) for a tabulated ``profile``, or None."""
        a = self.amplitudes
        if a is None:
            return None
        if isinstance(a, int):
            return np.linspace(0.0, profile.max_amplitude, a)
        return np.asarray(a, dtype=float)

    def to_dict(self) -> dict:
        """JSON-safe record of the settings (what the journal and the results file carry)."""
        m = self.model()
        vehicle = not hasattr(self.params, "to_dict")  # a Vehicle: its name and parameter table
        return {
            "rail": self.rail,
            "params": ({"vehicle": self.params.name, **dict(self.params.parameters)} if vehicle
                       else self.params.to_dict()),
            "overrides": {k: v for k, v in self.overrides}, "conicity_df": self.conicity_df,
            "amplitudes": (self.amplitudes if not isinstance(self.amplitudes, tuple)
                           else list(self.amplitudes)),
            "setup": self.setup.to_dict(), "contact_y_mm": list(CONTACT_Y_MM),
            "r0_used": m.parameters["r0"] if vehicle else m.r0,
            "l_used": m.parameters["l"] if vehicle else m.l, "creep_coefficients": self.creep_coefficients,
            "method": ("dfhunt.vehicle.vehicle_bifurcation_diagram (harmonic balance, every wheelset on "
                       "the contact table)" if vehicle else
                       "dfhunt.studies.assess (describing function, closed form) on the contact table"),
        }

    def units(self) -> dict:
        """Units of the result columns."""
        L, T = self.params.units.length, self.params.units.time
        speed = f"{L}/{T}"
        return {"profile": "", "status": "", "reason": "", "conicity_3mm": "1",
                "hopf_speed": speed, "hopf_kind": "", "fold_speed": speed, "fold_amplitude": L,
                "fold_at": "", "lowest_speed": speed, "lowest_speed_amplitude": L, "lowest_speed_at": "",
                "max_amplitude": L, "f11": "N", "f22": "N", "a": "mm", "b": "mm", "normal_load": "N"}


def fleet_settings(rail, params="garg-base", overrides=None, conicity_df: str = "sidf",
                   amplitudes=None, setup=None, creep_coefficients: str = "pair") -> FleetSettings:
    """Validated :class:`FleetSettings` (the arguments as in :func:`~dfhunt.studies.assess_fleet`).

    Raises
    ------
    ValueError
        An unknown preset, parameter name or conicity describing function, a bad value, an
        amplitude grid that does not start at 0, a set-up that is not a ``ContactSetup``.
    """
    from ...geometry.contact import EN15302_SETUP, ContactSetup
    from ...wheelset.parameters import WheelsetParameters, get_preset
    from ...wheelset.report_df import CONICITY_DFS

    from ...vehicle import VEHICLE_PRESETS, Vehicle, get_vehicle

    if isinstance(params, str):
        params = get_vehicle(params) if params in VEHICLE_PRESETS else get_preset(params)
    if not isinstance(params, (WheelsetParameters, Vehicle)):
        raise ValueError(f"`params` must be a preset name, WheelsetParameters or a Vehicle; got "
                         f"{type(params).__name__}.")
    ov = dict(overrides or {})
    names = params.parameters if isinstance(params, Vehicle) else WheelsetParameters.DIMENSIONS
    unknown = [k for k in ov if k not in names]
    if unknown:
        raise ValueError(f"`overrides`: unknown parameter(s) {unknown}; available: {', '.join(names)}.")
    params.replace(**ov)  # validates the values
    check_choice(conicity_df, CONICITY_DFS, "conicity_df")
    from ...geometry import CREEP_COEFFICIENT_SOURCES

    check_choice(creep_coefficients, CREEP_COEFFICIENT_SOURCES, "creep_coefficients")
    setup = EN15302_SETUP if setup is None else setup
    if not isinstance(setup, ContactSetup):
        raise ValueError(f"`setup` must be a ContactSetup; got {type(setup).__name__}.")
    L = params.units.length
    if amplitudes is not None:
        if isinstance(amplitudes, (int, np.integer)) and not isinstance(amplitudes, bool):
            amplitudes = int(amplitudes)
            if amplitudes < 3:
                raise ValueError(f"`amplitudes` as a count must be >= 3 points; got {amplitudes}.")
        else:
            a = np.unique(np.asarray(amplitudes, dtype=float).ravel())
            if a.size < 3 or a[0] != 0.0 or not np.all(np.isfinite(a)):
                raise ValueError(
                    f"`amplitudes` must be a point count or a finite grid ({L}) of at least 3 "
                    f"amplitudes starting at 0 (the Hopf point); got {amplitudes!r}.")
            amplitudes = tuple(float(v) for v in a)
    return FleetSettings(str(rail), params, tuple(sorted((k, float(v)) for k, v in ov.items())),
                         conicity_df, amplitudes, setup, creep_coefficients)


def blank_row(path) -> dict:
    """A row of :data:`COLUMNS` for ``path``: status ``ok``, every value NaN or empty."""
    row = {c: math.nan for c in COLUMNS}
    row.update(profile=str(path), status="ok", reason="", hopf_kind="", fold_at="",
               lowest_speed_at="")
    return row


def failed_row(path, exc: BaseException) -> dict:
    """The ``failed`` row of ``path``, ``reason`` the error in the user's words (:func:`failure_reason`)."""
    row = blank_row(path)
    row.update(status="failed", reason=failure_reason(exc))
    return row


def failure_reason(exc: BaseException) -> str:
    """Why a profile failed, in the user's words: the message of an error that is the input's
    (``ValueError``, ``OSError`` — the system's text and the file, without its class name), what a
    killed worker or a lack of memory means, and only for anything else (a dfhunt bug) the
    error's class beside ``internal error``."""
    msg = " ".join(str(exc).split())
    name = type(exc).__name__
    if name == "KilledWorker":  # distributed's: every worker that ran the task died
        return ("every worker process that ran this profile died (killed, or out of memory); "
                "resume to compute it again")
    if isinstance(exc, MemoryError):
        return "out of memory while assessing this profile"
    if isinstance(exc, OSError) and exc.strerror:
        where = f"cannot read {exc.filename!r}: " if exc.filename else ""
        return f"{where}{exc.strerror}"
    if isinstance(exc, (ValueError, OSError)) and msg:
        return msg
    return f"internal error ({name}{': ' + msg if msg else ''}); please report it with the file"


def no_hopf_note(reason: str, profile, conicity_df: str, conicity_3mm) -> str:
    """Why a row has no Hopf point, naming the conicity that decides it: the Hopf point is
    the centred effective conicity (the DF at Y = 0, ``Delta_r'(0)/2``), not the EN 15302
    equivalent conicity at 3 mm beside it in the row."""
    centred = float(profile.conicity_df(np.zeros(1), conicity_df)[0])
    text = (f"no Hopf point: {reason or 'the zero-amplitude row is invalid'} (the centred "
            f"effective conicity, Delta_r'(0)/2 = {centred:.3g}, decides the Hopf point")
    if conicity_3mm is not None and math.isfinite(conicity_3mm):
        text += (f"; conicity_3mm {conicity_3mm:.3f} is EN 15302's at 3 mm amplitude, where "
                 "Delta_r differs from its slope at the centre")
    return text + ")"


#: The start of a row's ``reason`` note for a centred conicity beyond a wheel's physical range.
IMPLAUSIBLE_CONICITY = "implausible centred conicity"


def implausible_conicity_note(profile, conicity_df: str) -> str | None:
    """The row's note when the profile's centred effective conicity (``Delta_r'(0)/2``, which
    sets the Hopf speed) exceeds a wheel's physical range
    (:data:`~dfhunt.wheelset.plausibility.PHYSICAL_LIMITS`), else None.  A worn wheel whose
    contact point jumps near ``y = 0`` gives such a slope in its contact table: a property of
    the measured profile, flagged in the row rather than warned of by the worker."""
    from ...wheelset.plausibility import PHYSICAL_LIMITS

    centred = float(profile.conicity_df(np.zeros(1), conicity_df)[0])
    limit = PHYSICAL_LIMITS["conicity"]
    if not centred > limit:
        return None
    return (f"{IMPLAUSIBLE_CONICITY} Delta_r'(0)/2 = {centred:.3g} > {limit:g} (beyond a 45-degree "
            "slope: the contact point jumps near y = 0 in the pair's table); the Hopf speed is the "
            "model's arithmetic on that slope, not a prediction")


@contextlib.contextmanager
def conicity_flagged_not_warned():
    """Inside: the :class:`~dfhunt.wheelset.plausibility.ImplausibleValueWarning` of a centred
    conicity is not shown (the row flags it instead, :func:`implausible_conicity_note`); every
    other warning is shown as usual.  A single ``dfhunt assess`` of the same pair still warns:
    there, the warning is the flag."""
    from ...wheelset.plausibility import ImplausibleValueWarning

    try:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            yield
    finally:  # also when the body raises: its warnings are not lost with it
        for w in caught:
            if not (issubclass(w.category, ImplausibleValueWarning) and w.message.quantity == "conicity"):
                warnings.warn_explicit(w.message, w.category, w.filename, w.lineno, source=w.source)


def assess_profile(path, rail, settings: FleetSettings) -> dict:
    """One row of the fleet: the assessment of the wheel profile at ``path`` (module docstring).

    Parameters
    ----------
    path : str
        The wheel profile file (recorded as given in ``profile``).
    rail : ProfileData
        The rail profile.
    settings : FleetSettings

    Returns
    -------
    dict
        The row (:data:`COLUMNS`).  Any error (unreadable file, a contact or analysis that
        fails) gives ``status='failed'`` with the error in ``reason``; it never raises.
    """
    from ...geometry import pair_source, read_profile
    from ..assessment import assess

    row = blank_row(path)
    notes = []
    try:
        wheel = read_profile(path, kind="wheel")
        source = pair_source(wheel, rail, setup=settings.setup, length_unit=settings.params.units.length)
        if hasattr(settings.params, "wheelsets"):  # a vehicle: every wheelset on this wheel
            return _vehicle_row(row, source, settings)
        source = _with_pair_creep(source, settings, row)
        params = source.vehicle(settings.params)[0].replace(**dict(settings.overrides))
        profile = source.profile
        with conicity_flagged_not_warned():
            a = assess(params, profile, conicity_df=settings.conicity_df,
                       amplitudes=settings.amplitude_grid(profile))
        r = a.describing_function[settings.conicity_df]
        conicity = a.geometry["equivalent_conicity_3mm"]
        if conicity is None:
            notes.append(f"conicity_3mm: {a.geometry.get('equivalent_conicity_note', '')}")
        else:
            row["conicity_3mm"] = conicity
        row["max_amplitude"] = a.geometry["max_amplitude"]
        flag = implausible_conicity_note(profile, settings.conicity_df)
        if flag:
            notes.append(flag)
        for key in ("hopf_speed", "hopf_kind", "fold_speed", "fold_amplitude", "fold_at",
                    "lowest_speed", "lowest_speed_amplitude", "lowest_speed_at"):
            row[key] = r[key]
        if not math.isfinite(r["hopf_speed"]):
            d = a.diagrams[settings.conicity_df]
            notes.append(no_hopf_note(d.reason[0], profile, settings.conicity_df, conicity))
        if not math.isfinite(r["lowest_speed"]):
            notes.append("no limit cycle inside the validity interval")
        row["reason"] = "; ".join(notes)
    except Exception as exc:  # noqa: BLE001 - a batch goes on: the row records the failure
        row = failed_row(path, exc)
    return row




def _with_pair_creep(source, settings: FleetSettings, row: dict):
    """The pair's source, implying its own creep coefficients under ``creep_coefficients='pair'``
    (``overrides`` still win); fills the row's :data:`PATCH_FIELDS` either way."""
    from ...geometry import pair_creep_coefficients, with_pair_creep_coefficients

    params = settings.params.replace(**dict(settings.overrides))  # the axle load W of the row
    pc = pair_creep_coefficients(source.contact, float(params.W) * params.units.factor_to_si({"force": 1}))
    row.update({k: getattr(pc, k) for k in PATCH_FIELDS})
    if settings.creep_coefficients == "preset":
        return source
    # raises without a Hertz patch at y = 0; the coefficients of the row, not computed twice
    return with_pair_creep_coefficients(source, params, coefficients=pc)[0]


def _vehicle_row(row: dict, source, settings: FleetSettings) -> dict:
    """The row of a vehicle (``settings.params`` a :class:`~dfhunt.vehicle.Vehicle`): every
    wheelset on the pair's contact table, ``r0`` and ``l`` of its set-up (unless overridden), the
    pair's creep coefficients with ``creep_coefficients='pair'``; the speeds of the vehicle's
    harmonic-balance diagram (:func:`~dfhunt.vehicle.vehicle_bifurcation_diagram`).  No Hopf
    point (centred conicity <= 0): NaN speeds in an ``ok`` row, as a wheelset's."""
    from types import SimpleNamespace

    from ...geometry import pair_creep_coefficients
    from ...vehicle import VehicleHuntingModel, vehicle_bifurcation_diagram
    from ..assessment import equivalent_conicity_3mm

    vehicle, ov = settings.params, dict(settings.overrides)
    newton = vehicle.units.factor_to_si({"force": 1})
    pc = pair_creep_coefficients(source.contact, float(vehicle.replace(**ov).parameters["W"]) * newton)
    row.update({k: getattr(pc, k) for k in PATCH_FIELDS})
    implied = {k: getattr(source, k) for k in ("r0", "l") if getattr(source, k) is not None}
    if settings.creep_coefficients == "pair":
        if not pc.valid:  # a failed row, as a wheelset's without a Hertz patch at y = 0
            raise ValueError(f"the pair has no creep coefficients of its own ({pc.reason}); use "
                             "creep_coefficients='preset'")
        implied.update(f11=pc.f11 / newton, f22=pc.f22 / newton)
    model = VehicleHuntingModel(vehicle.replace(**{**implied, **ov}), source.profile,
                                conicity_df=settings.conicity_df)
    lead = model.vehicle.wheelsets[0]  # EN 15302 with the leading wheelset's r0 and l
    conicity, why = equivalent_conicity_3mm(source.profile, SimpleNamespace(
        r0=lead.r0, l=lead.l, units=model.vehicle.units))
    notes = [] if conicity is not None else [f"conicity_3mm: {why}"]
    flag = implausible_conicity_note(source.profile, settings.conicity_df)
    if flag:
        notes.append(flag)
    row["conicity_3mm"] = conicity if conicity is not None else math.nan
    row["max_amplitude"] = float(source.profile.max_amplitude)
    if not np.all(model.gains(0.0)[0] > 0):
        row.update(hopf_kind="none", fold_at="none", lowest_speed_at="none")
        row["reason"] = "; ".join(notes + [no_hopf_note("", source.profile, settings.conicity_df,
                                                        conicity)])
        return row
    with conicity_flagged_not_warned():
        d = vehicle_bifurcation_diagram(model, amplitudes=settings.amplitude_grid(source.profile))
    row.update(d.speeds.row())
    if not math.isfinite(row["lowest_speed"]):
        notes.append("no limit cycle inside the validity interval")
    if d.speeds.fold_at == "balance end":
        notes.append("the continuation in the leading wheelset's amplitude ends inside the validity")
    row["reason"] = "; ".join(notes)
    return row
