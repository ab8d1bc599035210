"""Vehicle presets: the Cooperrider bogie (DYTSI parameter set) and the single wheelset.

``cooperrider-dytsi``
    The two-axle bogie of Cooperrider (1972) with the parameters of DTU's DYTSI code
    (``CooperriderOrthogonalModel``), reduced to one bogie under a fixed car body: 7
    coordinates (frame lateral, yaw and roll; two wheelsets lateral and yaw), SI units.
    Equations and parameter table: ``docs/vehicles.md``.
``cooperrider-dytsi-roll-locked``
    The same with the frame roll held (``phi_f = 0``): the 6-coordinate lateral/yaw bogie.

:func:`wheelset_vehicle` turns a :class:`dfhunt.wheelset.WheelsetParameters` into the
one-wheelset vehicle (primary suspension to ground).
"""

from __future__ import annotations

from types import MappingProxyType
from typing import Mapping

from .._validation import check_choice
from ..units import SI
from ._assembly import Vehicle
from ._parts import Body, LateralSpring, Preload, RollSpring, WheelsetPart, YawSpring

__all__ = ["COOPERRIDER_DYTSI", "VEHICLE_PRESETS", "get_vehicle", "available_vehicles",
           "cooperrider_bogie", "wheelset_vehicle"]

#: The DYTSI parameter set of the Cooperrider bogie (SI: m, kg, N, s): name -> value.
#: ``P0 = (m_car + 2 m_f) g / 8``, ``S0 = m_car g / 4``, ``W = 2 P0 + m_w g`` with
#: ``m_car = 44388 kg``, ``g = 9.81 m/s^2``; ``f11``, ``f22`` from DYTSI's S1002/UIC60 1:40
#: contact at ``y = 0`` (``docs/vehicles.md``).
COOPERRIDER_DYTSI = MappingProxyType({
    "m_f": 2918.9, "I_fz": 6780.0, "I_fx": 6780.0, "m_w": 1022.0, "I_wz": 678.0,
    "u2": 1.074, "h1": 0.0762, "s1": 0.62, "s2": 0.6584, "s3": 0.68, "b6": 1.5,
    "v1": 0.6488, "v2": 0.30,
    "k1": 1.823e6, "k2": 3.646e6, "k3": 3.646e6, "k4": 1.823e5, "D2": 2.92e4,
    "k5": 3.333e5, "D1": 2.0e4, "k6": 9.0335e5, "D6": 1.66669e5,
    "P0": 61589.38725, "S0": 108861.57, "W": 133204.5945,
    "r0": 0.4248829, "l": 0.756300642, "f11": 23490128.75, "f22": 20292512.35,
})

#: Unit (SI) of every parameter of :data:`COOPERRIDER_DYTSI`.
COOPERRIDER_UNITS = MappingProxyType({
    **{k: "kg" for k in ("m_f", "m_w")}, **{k: "kg m^2" for k in ("I_fz", "I_fx", "I_wz")},
    **{k: "m" for k in ("u2", "h1", "s1", "s2", "s3", "b6", "v1", "v2", "r0", "l")},
    **{k: "N/m" for k in ("k1", "k2", "k3", "k4", "k5", "k6")},
    **{k: "N s/m" for k in ("D1", "D2", "D6")},
    **{k: "N" for k in ("P0", "S0", "W", "f11", "f22")},
})


#: Parameters of the Cooperrider bogie that may be 0 (springs and dampers, heights, preloads);
#: every other one must be > 0.
COOPERRIDER_MAY_BE_ZERO = frozenset({"k1", "k2", "k3", "k4", "k5", "k6", "D1", "D2", "D6", "h1", "s2",
                                     "v1", "v2", "P0", "S0"})


def _check_parameter(name: str, value) -> None:
    """``ValueError`` naming the bogie parameter ``name`` when ``value`` is not a finite number
    of the right sign (its unit from :data:`COOPERRIDER_UNITS`)."""
    unit = COOPERRIDER_UNITS[name]
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"`{name}` must be a number ({unit}); got {value!r}.") from None
    low = name in COOPERRIDER_MAY_BE_ZERO
    if not (v == v and abs(v) != float("inf")) or (v < 0 if low else v <= 0):
        raise ValueError(f"`{name}` must be finite and {'>= 0' if low else '> 0'} ({unit}); got {v!r}.")


def cooperrider_bogie(parameters: Mapping = COOPERRIDER_DYTSI, *, roll_locked: bool = False,
                      name: str | None = None) -> Vehicle:
    """The Cooperrider bogie from its parameter table (``shared/vehicles`` equations).

    Parameters
    ----------
    parameters : Mapping, default :data:`COOPERRIDER_DYTSI`
        Every key of :data:`COOPERRIDER_DYTSI` (SI units, :data:`COOPERRIDER_UNITS`).
    roll_locked : bool, default False
        Hold the frame roll at 0 (the 6-coordinate bogie).
    name : str, optional
        Default ``'cooperrider-dytsi'`` (``'-roll-locked'`` appended when locked).

    Returns
    -------
    Vehicle
        Coordinates ``y_f, psi_f, (phi_f,) y_1, psi_1, y_2, psi_2``; wheelset 1 leads at
        ``x = +u2``.
    """
    p = dict(parameters)
    missing = [k for k in COOPERRIDER_DYTSI if k not in p]
    if missing:
        raise ValueError(f"the Cooperrider bogie needs the parameter {missing[0]!r} "
                         f"({COOPERRIDER_UNITS[missing[0]]}).")
    for k in COOPERRIDER_DYTSI:
        _check_parameter(k, p[k])
    frame = Body("f", p["m_f"], p["I_fz"], p["I_fx"], locked=("phi",) if roll_locked else ())
    wheelsets = tuple(
        WheelsetPart(str(i), p["m_w"], p["I_wz"], p["f11"], p["f22"], p["r0"], p["l"], p["W"], x=x)
        for i, x in ((1, p["u2"]), (2, -p["u2"])))
    elements = []
    for w in wheelsets:
        elements += [
            LateralSpring("f", w.name, p["k1"], at_a=(w.x, -p["h1"])),  # e_i = y_f + x psi_f + h1 phi_f - y_i
            YawSpring(w.name, "f", p["k2"], arm=p["s1"]),
            RollSpring("f", w.name, p["k3"], arm=p["s1"]),
        ]
    elements += [
        LateralSpring("f", None, p["k4"], p["D2"], at_a=(0.0, p["s2"])),
        RollSpring("f", None, p["k5"], p["D1"], arm=p["s3"]),
        YawSpring("f", None, p["k6"], p["D6"], arm=p["b6"]),
        Preload("f", p["P0"], p["v1"], count=4),
        Preload("f", -p["S0"], p["v1"] + p["v2"], count=2),
    ]
    label = name or ("cooperrider-dytsi-roll-locked" if roll_locked else "cooperrider-dytsi")

    def builder(changed):
        return cooperrider_bogie(changed, roll_locked=roll_locked, name=label)

    return Vehicle(label, (frame,), wheelsets, tuple(elements), units=SI,
                   parameters=MappingProxyType(p), builder=builder)


def wheelset_vehicle(params) -> Vehicle:
    """The single suspended wheelset of :class:`dfhunt.wheelset.WheelsetParameters` as a vehicle.

    One wheelset ``'1'`` with the lateral spring ``k_y`` and the yaw spring ``k_psi`` to
    ground (the report's Section 2 model); ``f11 = f_T``, ``f22 = f_L``, in the parameter
    set's own units.  Its state matrix is :meth:`dfhunt.wheelset.Wheelset.state_matrix`
    to rounding.
    """
    from ..wheelset.parameters import WheelsetParameters

    if not isinstance(params, WheelsetParameters) or params.is_family:
        raise TypeError("`params` must be one WheelsetParameters (not a family).")
    ws = WheelsetPart("1", params.m, params.C, params.f_T, params.f_L, params.r0, params.l,
                      params.W, k_track=params.k_track)
    fields = {k: getattr(params, k) for k in ("m", "C", "k_y", "k_psi", "f_L", "f_T", "r0", "l",
                                               "W", "k_track")}

    def builder(changed):
        return wheelset_vehicle(params.replace(**{k: v for k, v in changed.items()
                                                  if v != fields[k]}))

    return Vehicle(params.name or "wheelset", (), (ws,),
                   (LateralSpring("1", None, params.k_y, count=1),
                    YawSpring("1", None, params.k_psi, count=1)),
                   units=params.units, parameters=MappingProxyType(fields), builder=builder)


#: Registry of vehicle presets: name -> factory returning the :class:`Vehicle`.
VEHICLE_PRESETS = {
    "cooperrider-dytsi": lambda: cooperrider_bogie(),
    "cooperrider-dytsi-roll-locked": lambda: cooperrider_bogie(roll_locked=True),
}


def available_vehicles() -> list:
    """Names of the vehicle presets."""
    return sorted(VEHICLE_PRESETS)


def get_vehicle(name: str) -> Vehicle:
    """The vehicle preset ``name`` (a key of :data:`VEHICLE_PRESETS`).

    Examples
    --------
    >>> v = get_vehicle("cooperrider-dytsi")
    >>> v.coordinates
    ('y_f', 'psi_f', 'phi_f', 'y_1', 'psi_1', 'y_2', 'psi_2')
    >>> get_vehicle("cooperrider-dytsi-roll-locked").order
    12
    """
    return check_choice(name, VEHICLE_PRESETS, "vehicle")()
