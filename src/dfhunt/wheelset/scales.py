"""The range in which the wheelset's routes compute: its derived quantities, checked in log space.

Every route (eigenvalues, Routh-Hurwitz, the closed form, harmonic balance, Nyquist, the
time domain) computes with the same few products of powers of the parameters: the
entries of the state matrix (report Section 3) and the report's frequency parameters,
listed in :data:`DERIVED_SCALES`.  The Routh-Hurwitz determinant multiplies up to four
of them, so each must stay within :data:`SCALE_LIMITS` for no route to overflow or
underflow.  :func:`check_scales` evaluates them as sums of logarithms (the check itself
never overflows) and, when one is out of range, names the parameter most likely at fault
and the exact range of that parameter that works with the others held fixed
(:func:`feasible_range` gives the working range of the speed or the conicity).
"""

from __future__ import annotations

import math
from typing import Mapping

import numpy as np

from ..units import US_CUSTOMARY
from .plausibility import warn_if_implausible

__all__ = ["DERIVED_SCALES", "SCALE_LIMITS", "check_scales", "feasible_range"]

#: The derived quantities every route computes from the parameters, as monomials (name ->
#: (exponents, meaning)).  ``V`` is the speed and ``alpha`` the conicity: a quantity with
#: one of them is checked when that value is known (:meth:`WheelsetParameters.check_scales`).
#: They are the entries of the state matrix (report Section 3) and the report's frequency
#: parameters; the routes multiply up to four of them (the Routh-Hurwitz determinant).
DERIVED_SCALES: Mapping[str, tuple] = {
    "k_y/m": ({"k_y": 1, "m": -1}, "lateral suspension frequency squared"),
    "k_psi/C": ({"k_psi": 1, "C": -1}, "yaw suspension frequency squared"),
    "f_L/m": ({"f_L": 1, "m": -1}, "lateral creep force per mass"),
    "f_T l^2/C": ({"f_T": 1, "l": 2, "C": -1}, "yaw creep moment per inertia"),
    "f_T l/(r0 C)": ({"f_T": 1, "l": 1, "r0": -1, "C": -1}, "creep coupling of lateral and yaw motion"),
    "r0 l": ({"r0": 1, "l": 1}, "kinematic wavelength parameter squared times the conicity"),
    "W/(m l)": ({"W": 1, "m": -1, "l": -1}, "gravitational stiffness per mass"),
    "W l/C": ({"W": 1, "l": 1, "C": -1}, "yaw gravitational stiffness per inertia"),
    "k_track/m": ({"k_track": 1, "m": -1}, "track stiffness per mass"),
    "f_L/(m V)": ({"f_L": 1, "m": -1, "V": -1}, "lateral creep damping rate"),
    "f_T l^2/(C V)": ({"f_T": 1, "l": 2, "C": -1, "V": -1}, "yaw creep damping rate"),
    "f_T l alpha/(r0 C)": ({"f_T": 1, "l": 1, "alpha": 1, "r0": -1, "C": -1},
                           "creep coupling frequency squared"),
    "r0 l/alpha": ({"r0": 1, "l": 1, "alpha": -1}, "kinematic wavelength parameter squared"),
}
#: Every derived quantity of :data:`DERIVED_SCALES` must lie in this range (its own units): a
#: product of four stays a finite, normal float (1e-120 .. 1e120), so no route overflows or
#: underflows.  Real wheelsets sit near 1e0 .. 1e4 in either unit system.
SCALE_LIMITS = (1e-30, 1e30)
#: Names of the variables of :data:`DERIVED_SCALES` that are not fields (speed, conicity).
_VARIABLES = {"V": ("speed", "length/time"), "alpha": ("conicity", "1")}




def _log_values(params, extra: Mapping[str, float]) -> dict:
    """Logarithms of the fields (arrays for a family; an infinite ``k_track`` left out) and of ``extra``."""
    logs = {}
    for n in params.DIMENSIONS:
        v = np.asarray(getattr(params, n), dtype=float)
        if v.ndim == 0:
            if math.isfinite(v):
                logs[n] = math.log(float(v))
        else:  # a family: infinite members (a rigid track) are not checked
            with np.errstate(divide="ignore"):
                logs[n] = np.where(np.isfinite(v), np.log(v), np.nan)
    logs.update({k: math.log(v) for k, v in extra.items()})
    return logs

def _unit_of_variable(params, var: str) -> str:
    if var == "V":
        return f"{params.units.length}/{params.units.time}"
    return "1" if var == "alpha" else params.unit_of(var)

def _feasible(var: str, logs: dict) -> tuple:
    """``(lo, hi)`` (logs) of ``var`` keeping every derived quantity in :data:`SCALE_LIMITS`, others fixed
    (for a family: for every member)."""
    llo, lhi = (math.log(v) for v in SCALE_LIMITS)
    lo, hi = -math.inf, math.inf
    for exps, _ in DERIVED_SCALES.values():
        if var not in exps or not all(k in logs for k in exps if k != var):
            continue
        e = exps[var]
        rest = sum(p * logs[k] for k, p in exps.items() if k != var)
        a, b = (llo - rest) / e, (lhi - rest) / e
        with np.errstate(invalid="ignore"):
            lo_k, hi_k = np.fmin(a, b), np.fmax(a, b)
        if np.ndim(lo_k) and np.all(np.isnan(lo_k)):
            continue
        lo = max(lo, float(np.nanmax(lo_k)))
        hi = min(hi, float(np.nanmin(hi_k)))
    return lo, hi

def check_scales(params, *, speed=None, conicity=None, speed_name: str = "speed",
                 conicity_name: str = "conicity") -> None:
    """Check that every derived quantity of :data:`DERIVED_SCALES` is in :data:`SCALE_LIMITS`.

    The quantities are products of powers of the parameters (and of the speed
    and conicity when given): they are evaluated as sums of logarithms, so the
    check itself never overflows, and the range that works for a parameter
    follows exactly (the others held fixed).  A family is checked member by
    member; the message names the worst member's values.

    Parameters
    ----------
    speed : float or array_like, optional
        Speeds (length/time) the model will be evaluated at; their extremes are checked.
    conicity : float or array_like, optional
        Conicities (1).

    Raises
    ------
    ValueError
        Naming the quantity, its value, the parameter most likely at fault and
        the range of that parameter that works with the others as given.

    Examples
    --------
    >>> from dfhunt.wheelset.parameters import get_preset
    >>> p = get_preset("garg-base")
    >>> check_scales(p, speed=150.0, conicity=0.05)
    >>> p.replace(l=1e200)  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    ValueError: `l` = 1e+200 ft is too large: ... l must lie in [3.00e-17, 3.00e+13] ft.
    """
    extra = {}
    for var, value, label in (("V", speed, speed_name), ("alpha", conicity, conicity_name)):
        if value is None:
            continue
        arr = np.asarray(value, dtype=float).ravel()
        if arr.size == 0:
            continue
        if not (np.all(np.isfinite(arr)) and np.all(arr > 0)):
            raise ValueError(f"`{label}` must be finite and > 0 ({_unit_of_variable(params, var)}); "
                             f"got {arr[~(np.isfinite(arr) & (arr > 0))][0]!r}.")
        extra[var] = (float(arr.min()), float(arr.max()))  # each quantity is monotonic in it
    llo, lhi = (math.log(v) for v in SCALE_LIMITS)
    cases = [{}]
    for var, (vmin, vmax) in extra.items():
        cases = [dict(c, **{var: v}) for c in cases for v in (vmin, vmax)]
    labels = {"V": speed_name, "alpha": conicity_name}
    for case in cases:
        logs = _log_values(params, case)
        for qname, (exps, meaning) in DERIVED_SCALES.items():
            if not all(k in logs for k in exps):
                continue
            lq = sum(p * logs[k] for k, p in exps.items())
            if np.ndim(lq) == 0:
                if llo <= lq <= lhi:
                    continue
                _refuse(params, qname, meaning, float(lq), exps, logs, labels)
            # > 0 where out of range (NaN: not checked), on the family's full shape: a quantity of
            # the fields of one grid axis broadcasts against the others' (one value per member)
            full = np.broadcast_shapes(np.shape(lq), params.shape)
            excess = np.broadcast_to(np.fmax(lq - lhi, llo - lq), full)
            if not np.any(excess > 0):
                continue
            worst = np.unravel_index(int(np.nanargmax(excess)), full)
            member = {k: (float(np.broadcast_to(v, full)[worst]) if np.ndim(v) else v) for k, v in logs.items()}
            count = int(np.sum(excess > 0))
            lq = np.broadcast_to(lq, full)
            _refuse(params, qname, meaning, float(lq[worst]), exps, member, labels, count)
    warn_if_implausible(params, speed=speed, conicity=conicity, speed_name=speed_name,
                        conicity_name=conicity_name)

def _refuse(params, qname, meaning, lq, exps, logs, labels, count=0):
    """The error for a derived quantity out of range: its value and the culprit's working range."""
    ref = _reference_logs(params)
    # the culprit: the variable of the quantity furthest (in decades) from a typical wheelset
    culprit = max(exps, key=lambda k: abs(logs[k] - ref[k]) / max(abs(exps[k]), 1))
    lo, hi = _feasible(culprit, {k: v for k, v in logs.items()})
    unit = _unit_of_variable(params, culprit)
    unit = "" if unit == "1" else f" {unit}"
    label = labels.get(culprit, culprit)
    value = math.exp(logs[culprit])
    big = lq > 0
    limit = SCALE_LIMITS[1] if big else SCALE_LIMITS[0]
    if lo <= hi:
        how = (f"with the other parameters as given, {label} must lie in "
               f"[{_exp10(lo)}, {_exp10(hi)}]{unit}.")
    else:
        how = "no value of it works with the other parameters as given: check them too."
    member = ""
    if params.is_family:  # name the worst member by its varied values that enter the quantity
        named = ", ".join(f"{k} = {math.exp(logs[k]):g}" for k in exps if k in params.varied)
        member = (f" (in the family's worst member, {named}; {count} of {params.size} members "
                  "out of range: drop them from the family)")
    raise ValueError(
        f"`{label}` = {value:g}{unit}{member} is too {'large' if big == (exps[culprit] > 0) else 'small'}: "
        f"it makes {qname} ({meaning}) {_exp10(lq)}, {'above' if big else 'below'} the {limit:g} that "
        f"dfhunt's routes compute with (SCALE_LIMITS); {how}")


def _exp10(log_value: float) -> str:
    """``exp(log_value)`` printed as ``m.me+XX`` even far beyond the float range."""
    d = log_value / math.log(10.0)
    e = math.floor(d)
    m = 10 ** (d - e)
    if m >= 9.995:
        m, e = 1.0, e + 1
    return f"{m:.2f}e{e:+03d}"


#: garg-base in its own units (US customary): the typical wheelset against which a culprit is named.
_REFERENCE_US = {"m": 90.0, "C": 360.0, "k_y": 5e4, "k_psi": 1e5, "f_L": 4e5, "f_T": 4e5, "r0": 1.5,
                 "l": 2.5, "W": 2898.0, "k_track": 1e6, "V": 150.0, "alpha": 0.05}


def _reference_logs(params) -> dict:
    """Logarithms of the typical wheelset of :data:`_REFERENCE_US` in the units of ``params``."""
    units = params.units
    dims = dict(params.DIMENSIONS, V={"length": 1, "time": -1}, alpha={})
    out = {}
    for k, v in _REFERENCE_US.items():
        f = US_CUSTOMARY.factor_to_si(dims[k]) / units.factor_to_si(dims[k]) if dims[k] else 1.0
        out[k] = math.log(v * f)
    return out


def feasible_range(params, var: str) -> tuple[float, float]:
    """``(lo, hi)`` of the speed (``var = "V"``, length/time) or the conicity (``"alpha"``, 1) keeping
    every derived quantity of ``params`` (every member of a family) in :data:`SCALE_LIMITS`.

    Examples
    --------
    >>> from dfhunt.wheelset.parameters import get_preset
    >>> lo, hi = feasible_range(get_preset("garg-base"), "V")
    >>> f"{lo:.3g} {hi:.3g}"   # f_T l^2/(C V) >= 1e-30 and f_L/(m V) <= 1e30, in ft/s
    '6.94e-27 4.44e+33'
    """
    lo, hi = _feasible(var, _log_values(params, {}))
    return math.exp(lo), math.exp(hi)
