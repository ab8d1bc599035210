"""Wheelset parameter sets and the report's presets.

A :class:`WheelsetParameters` is a frozen dataclass of the suspended-wheelset
model of the report (Garg, Section 2), tagged with the unit system its numbers
are expressed in.  The presets are

``garg-base``
    Section 6 base case (m = 90 slug, C = 360 lbf ft s^2, k_y = 5e4 lbf/ft,
    k_psi = 1e5 lbf ft/rad, f_L = f_T = 4e5 lbf, r0 = 1.5 ft, l = 2.5 ft), axle
    load W = 32.2 m and, as in the Appendix C program, a lateral track stiffness
    of 1e6 lbf/ft in series with the gravitational stiffness (errata item 7).
``law-brand``
    Appendix B (Law & Brand comparison): r0 = 1.75 ft, k_y = 1e4 lbf/ft,
    k_psi = 105992 lbf ft/rad, f_L = f_T = 3e6 lbf, rigid track (errata item 12).

Parameter families
------------------
Any field may be an array: the parameter set is then a *family* of wheelsets
whose :attr:`~WheelsetParameters.shape` is the broadcast shape of its array
fields (numpy rules).  :meth:`~WheelsetParameters.sweep` builds one from a base
set (several fields varied together, element by element) and
:meth:`~WheelsetParameters.grid` their product (one axis per field).  The
closed-form analyses (:func:`~dfhunt.wheelset.closed_form.critical_speed_curve`,
:func:`~dfhunt.wheelset.linear.linear_stability`, the closed-form bifurcation
diagram) compute a whole family at once, with results of shape
``family.shape + amplitudes.shape``; ``family[i]`` is one member, identical to
``base.replace(name=value_i)``.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import ClassVar, Iterator, Mapping

import numpy as np

from ..results import input_repr
from .._validation import check_choice, check_positive
from ..units import SI, US_CUSTOMARY, UnitSystem, get_unit_system
from .scales import DERIVED_SCALES, SCALE_LIMITS, check_scales, feasible_range

__all__ = ["WheelsetParameters", "PRESETS", "get_preset", "available_presets", "GRAVITY_FT_S2",
           "DERIVED_SCALES", "SCALE_LIMITS", "check_params"]

#: Acceleration of gravity used by the report (ft/s^2): the axle load is W = 32.2 m.
GRAVITY_FT_S2 = 32.2

@dataclass(frozen=True)
class WheelsetParameters:
    """Parameters of the suspended wheelset (report Section 2).

    Every physical field may also be an array (a *family* of wheelsets, module
    docstring); the arrays broadcast against each other.

    Parameters
    ----------
    m : float or array_like
        Wheelset mass (slug | kg).
    C : float
        Yaw moment of inertia about the vertical centroidal axis (lbf ft s^2 | kg m^2).
    k_y : float
        Lateral primary suspension stiffness (lbf/ft | N/m).
    k_psi : float
        Yaw primary suspension stiffness (lbf ft/rad | N m/rad).
    f_L : float
        Lateral creep coefficient (lbf | N).
    f_T : float
        Longitudinal (tangential) creep coefficient (lbf | N).
    r0 : float
        Centred rolling radius (ft | m).
    l : float
        Half gauge, half the distance between the contact points (ft | m).
    W : float
        Axle load used by the gravitational stiffness terms (lbf | N).
    k_track : float, default inf
        Lateral track stiffness in series with the gravitational stiffness
        (lbf/ft | N/m); ``inf`` means a rigid track (Appendix C uses 1e6 lbf/ft).
    units : UnitSystem, default US_CUSTOMARY
        The unit system all values are expressed in.
    name : str, default ""
        Label used in plots and outputs.

    Raises
    ------
    ValueError
        If any value is not finite and positive (``k_track`` may be ``inf``), or
        array fields whose shapes do not broadcast.

    Examples
    --------
    >>> p = WheelsetParameters.from_preset("garg-base")
    >>> p.m, p.units.mass
    (90.0, 'slug')
    >>> p.replace(k_y=2e4).k_y
    20000.0
    >>> fam = p.sweep(k_psi=[5e4, 1e5, 5e5])
    >>> fam.shape, fam.varied, fam[2].k_psi
    ((3,), ('k_psi',), 500000.0)
    >>> p.grid(k_y=[2e3, 2e4], k_psi=[5e4, 1e5, 5e5]).shape
    (2, 3)
    """

    __repr__ = input_repr
    def _repr_units(self):
        return {name: self.unit_of(name) for name in self.DIMENSIONS}

    m: float
    C: float
    k_y: float
    k_psi: float
    f_L: float
    f_T: float
    r0: float
    l: float
    W: float
    k_track: float = math.inf
    units: UnitSystem = US_CUSTOMARY
    name: str = ""

    #: Dimension of every physical field, used for unit conversion and labels.
    DIMENSIONS: ClassVar[Mapping[str, Mapping[str, int]]] = {
        "m": {"mass": 1},
        "C": {"mass": 1, "length": 2},
        "k_y": {"force": 1, "length": -1},
        "k_psi": {"force": 1, "length": 1},
        "f_L": {"force": 1},
        "f_T": {"force": 1},
        "r0": {"length": 1},
        "l": {"length": 1},
        "W": {"force": 1},
        "k_track": {"force": 1, "length": -1},
    }
    #: Long description of every physical field.
    DESCRIPTIONS: ClassVar[Mapping[str, str]] = {
        "m": "wheelset mass",
        "C": "wheelset yaw moment of inertia",
        "k_y": "lateral primary suspension stiffness",
        "k_psi": "yaw primary suspension stiffness",
        "f_L": "lateral creep coefficient",
        "f_T": "longitudinal creep coefficient",
        "r0": "centred rolling radius",
        "l": "half gauge",
        "W": "axle load",
        "k_track": "lateral track stiffness in series with the gravitational stiffness",
    }

    def __post_init__(self):
        object.__setattr__(self, "units", get_unit_system(self.units))
        if not isinstance(self.name, str):
            raise ValueError(f"`name` must be a string (a label); got {self.name!r}.")
        shapes = {}
        for name in self.DIMENSIONS:
            unit = self.unit_of(name)
            raw = getattr(self, name)
            if np.ndim(raw) == 0:
                value = check_positive(raw, name, unit, allow_inf=(name == "k_track"))
            else:
                value = _positive_array(raw, name, unit, allow_inf=(name == "k_track"))
                shapes[name] = value.shape
            object.__setattr__(self, name, value)
        try:
            shape = np.broadcast_shapes(*shapes.values())
        except ValueError:
            listed = ", ".join(f"{k} {v}" for k, v in shapes.items())
            raise ValueError(
                f"the array parameters must broadcast against each other (numpy rules); got shapes "
                f"{listed}. Use sweep() for values varied together and grid() for their product."
            ) from None
        object.__setattr__(self, "_shape", tuple(shape))
        self.check_scales()

    # -- derived quantities: the range in which the routes compute (:mod:`.scales`) ----------
    def check_scales(self, *, speed=None, conicity=None, speed_name: str = "speed",
                     conicity_name: str = "conicity") -> None:
        """Check every derived quantity of :data:`~dfhunt.wheelset.scales.DERIVED_SCALES` against
        :data:`~dfhunt.wheelset.scales.SCALE_LIMITS` (and the ``speed`` and ``conicity`` when given);
        see :func:`dfhunt.wheelset.scales.check_scales`.

        Examples
        --------
        >>> p = get_preset("garg-base")
        >>> p.check_scales(speed=150.0, conicity=0.05)
        >>> p.replace(l=1e200)  # doctest: +ELLIPSIS
        Traceback (most recent call last):
        ...
        ValueError: `l` = 1e+200 ft is too large: ... l must lie in [3.00e-17, 3.00e+13] ft.
        """
        check_scales(self, speed=speed, conicity=conicity, speed_name=speed_name, conicity_name=conicity_name)

    def speed_range(self) -> tuple[float, float]:
        """``(lo, hi)`` speeds (length/time) at which every derived quantity is in range."""
        return feasible_range(self, "V")

    # -- equality (arrays compared by value) ---------------------------------
    def _key(self):
        out = [self.units.name, self.name]
        for name in self.DIMENSIONS:
            v = getattr(self, name)
            out.append((v.shape, tuple(v.ravel().tolist())) if isinstance(v, np.ndarray) else v)
        return tuple(out)

    def __eq__(self, other):
        if other.__class__ is not self.__class__:
            return NotImplemented
        return self._key() == other._key()

    def __hash__(self):
        return hash(self._key())

    # -- construction ------------------------------------------------------
    @classmethod
    def from_preset(cls, name: str) -> "WheelsetParameters":
        """The preset called ``name`` (see :data:`PRESETS`)."""
        return get_preset(name)

    def replace(self, **changes) -> "WheelsetParameters":
        """A copy with some fields replaced (validated again).

        Raises ``ValueError`` naming an unknown parameter.
        """
        for name in sorted(set(changes) - {f.name for f in dataclasses.fields(self)}):
            check_choice(name, self.DIMENSIONS, "wheelset parameter", exact=True)  # keyword names
        return dataclasses.replace(self, **changes)

    # -- families ----------------------------------------------------------
    @property
    def shape(self) -> tuple:
        """Broadcast shape of the array fields; ``()`` for a single wheelset."""
        return self._shape

    @property
    def size(self) -> int:
        """Number of wheelsets in the family (1 for a single one)."""
        return math.prod(self._shape)

    @property
    def is_family(self) -> bool:
        """True when at least one field is an array (of any shape, even ``(1,)``)."""
        return bool(self.varied)

    @property
    def varied(self) -> tuple[str, ...]:
        """Names of the array fields, in field order."""
        return tuple(n for n in self.DIMENSIONS if isinstance(getattr(self, n), np.ndarray))

    def values_of(self, name: str) -> np.ndarray:
        """Field ``name`` broadcast to :attr:`shape` (a read-only array, unit :meth:`unit_of`)."""
        self.unit_of(name)  # validates the name
        return np.broadcast_to(np.asarray(getattr(self, name), dtype=float), self._shape)

    def __getitem__(self, index) -> "WheelsetParameters":
        """The member at ``index`` of the family (an int, a tuple of ints, or ``()`` for a single set).

        It equals ``base.replace(**{name: value})`` with the member's values, name included.
        """
        if not self.is_family:
            if index == () or index == 0:
                return self
            raise IndexError(f"a single parameter set has no member {index!r}; only params[()].")
        idx = np.unravel_index(index, self._shape) if isinstance(index, (int, np.integer)) else index
        changes = {n: float(self.values_of(n)[idx]) for n in self.varied}
        return dataclasses.replace(self, **changes)

    def require_single(self, what: str) -> "WheelsetParameters":
        """``self`` if it is one wheelset; a family raises ``ValueError`` saying what to do.

        For the analyses that take one wheelset (limit cycles at a speed, exact orbits,
        the time domain): ``what`` names the caller in the message.
        """
        if self.is_family:
            raise ValueError(
                f"{what} takes one wheelset; these parameters are a family of {self.size} varying "
                f"{', '.join(self.varied)}. Pass one member (params[i]) or loop over "
                "params.members(); parameter studies: dfhunt.studies.parameter_study."
            )
        return self

    def members(self) -> Iterator[tuple[tuple, "WheelsetParameters"]]:
        """``(index, member)`` for every member, in C order (``index`` a tuple)."""
        for idx in np.ndindex(*self._shape):
            yield idx, self[idx]

    def expand_dims(self, ndim: int) -> "WheelsetParameters":
        """The family with ``ndim`` trailing axes of length 1 on every array field.

        Used to broadcast a family of shape ``S`` against an amplitude (or speed)
        array of ``ndim`` dimensions: results get the shape ``S + that shape``.
        """
        if ndim == 0 or not self.is_family:
            return self
        changes = {}
        # right-align every field to the family shape before adding the axes
        for n in self.varied:
            v = getattr(self, n)
            v = v.reshape((1,) * (len(self._shape) - v.ndim) + v.shape)
            changes[n] = v.reshape(v.shape + (1,) * ndim)
        return dataclasses.replace(self, **changes)

    def take(self, flat_index) -> "WheelsetParameters":
        """The members at the flat (C-order) indices ``flat_index``, as a 1-D family (or a single set)."""
        flat = np.asarray(flat_index, dtype=int)
        changes = {n: np.ascontiguousarray(self.values_of(n)).ravel()[flat] for n in self.varied}
        if flat.ndim == 0:
            changes = {n: float(v) for n, v in changes.items()}
        return dataclasses.replace(self, **changes)

    def _check_variations(self, values, how):
        if self.is_family:
            raise ValueError(
                f"{how}() starts from a single parameter set; this one already varies "
                f"{', '.join(self.varied)}. Apply {how}() to the base set with all the values."
            )
        if not values:
            raise ValueError(f"{how}() needs at least one NAME=values; available: {list(self.DIMENSIONS)}")
        for name in sorted(set(values) - set(self.DIMENSIONS)):
            check_choice(name, self.DIMENSIONS, "wheelset parameter", exact=True)  # keyword names
        out = {}
        for name, v in values.items():
            arr = np.asarray(v, dtype=float)
            if arr.ndim != 1 or arr.size == 0:
                raise ValueError(
                    f"`{name}` must be a non-empty 1-D sequence of values ({self.unit_of(name)}) for "
                    f"{how}(); got shape {arr.shape}."
                )
            out[name] = arr
        return out

    def sweep(self, **values) -> "WheelsetParameters":
        """A family varying several fields together: member ``i`` takes the ``i``-th value of each.

        Parameters
        ----------
        **values : 1-D array_like
            ``name=values`` in this set's units, all of the same length ``n``.

        Returns
        -------
        WheelsetParameters
            A family of shape ``(n,)``.

        Raises
        ------
        ValueError
            Unknown names, unequal lengths, bad values, or a base that is already a family.
        """
        arrays = self._check_variations(values, "sweep")
        lengths = {k: v.size for k, v in arrays.items()}
        if len(set(lengths.values())) > 1:
            raise ValueError(
                f"sweep() zips its values, so they must have equal lengths; got {lengths}. "
                "Use grid() for their product."
            )
        return dataclasses.replace(self, **arrays)

    def grid(self, **values) -> "WheelsetParameters":
        """A family over the product of the values: one axis per field, in argument order.

        Returns
        -------
        WheelsetParameters
            A family of shape ``(n_1, n_2, ...)``.
        """
        arrays = self._check_variations(values, "grid")
        k = len(arrays)
        changes = {}
        for axis, (name, arr) in enumerate(arrays.items()):
            shape = [1] * k
            shape[axis] = arr.size
            changes[name] = arr.reshape(shape)
        return dataclasses.replace(self, **changes)

    # -- units -------------------------------------------------------------
    def unit_of(self, name: str) -> str:
        """Unit string of field ``name`` in this parameter set's unit system."""
        unit = self.units.unit(check_choice(name, self.DIMENSIONS, "wheelset parameter"))
        if name == "k_psi":
            unit += "/rad"
        return unit

    def units_mapping(self) -> dict[str, str]:
        """Mapping parameter name -> unit string."""
        return {name: self.unit_of(name) for name in self.DIMENSIONS}

    def to_units(self, units: str | UnitSystem) -> "WheelsetParameters":
        """The same physical wheelset expressed in another unit system."""
        target = get_unit_system(units)
        values = {}
        for name, dim in self.DIMENSIONS.items():
            factor = self.units.factor_to_si(dim) / target.factor_to_si(dim)
            values[name] = getattr(self, name) * factor
        return dataclasses.replace(self, units=target, **values)

    def to_si(self) -> "WheelsetParameters":
        """The same wheelset in SI units (m, N, kg, s)."""
        return self.to_units(SI)

    def to_dict(self) -> dict:
        """JSON-safe dictionary of values, with a ``units`` mapping (inf as the string 'inf')."""
        out = {}
        for name in self.DIMENSIONS:
            v = getattr(self, name)
            if isinstance(v, np.ndarray):
                out[name] = np.where(np.isinf(v), "inf", v.astype(object)).tolist()
            else:
                out[name] = "inf" if math.isinf(v) else v
        if self.is_family:
            out["shape"] = list(self._shape)
        out["units"] = self.units_mapping()
        out["unit_system"] = self.units.name
        out["name"] = self.name
        return out

    # -- derived quantities --------------------------------------------------
    @property
    def length_unit(self) -> str:
        """Length unit of this parameter set."""
        return self.units.length


def _positive_array(value, name: str, unit: str, *, allow_inf: bool) -> np.ndarray:
    """A read-only float array of ``value`` after checking every entry is > 0 (and finite unless ``allow_inf``)."""
    u = f" ({unit})" if unit else ""
    try:
        arr = np.array(value, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"`{name}` must hold positive numbers{u}; got {value!r}.") from None
    if arr.size == 0:
        raise ValueError(f"`{name}` is an empty array{u}; give at least one value.")
    ok = (arr > 0) & (np.isfinite(arr) | (allow_inf & (arr == np.inf)))
    if not np.all(ok):
        bad = arr[~ok].ravel()[0]
        hint = " (only +inf is allowed, meaning rigid)" if allow_inf else ""
        raise ValueError(
            f"`{name}` must be finite and > 0{u}{hint}; got {float(bad)!r} in the array. Physical "
            "parameters are positive."
        )
    arr.flags.writeable = False
    return arr


def check_params(params, func: str) -> WheelsetParameters:
    """``params`` itself after checking it is a :class:`WheelsetParameters` (``TypeError`` otherwise)."""
    if not isinstance(params, WheelsetParameters):
        raise TypeError(f"{func}(): `params` must be a WheelsetParameters, e.g. get_preset('garg-base'); "
                        f"got {type(params).__name__}.")
    return params


def _garg_base() -> WheelsetParameters:
    m = 90.0
    return WheelsetParameters(
        m=m, C=360.0, k_y=5e4, k_psi=1e5, f_L=4e5, f_T=4e5, r0=1.5, l=2.5,
        W=GRAVITY_FT_S2 * m, k_track=1e6, units=US_CUSTOMARY, name="garg-base",
    )


def _law_brand() -> WheelsetParameters:
    m = 90.0
    return WheelsetParameters(
        m=m, C=360.0, k_y=1e4, k_psi=105992.0, f_L=3e6, f_T=3e6, r0=1.75, l=2.5,
        W=GRAVITY_FT_S2 * m, k_track=math.inf, units=US_CUSTOMARY, name="law-brand",
    )


#: Built-in parameter presets (report Section 6 and Appendix B).
PRESETS = {"garg-base": _garg_base(), "law-brand": _law_brand()}


def available_presets() -> list[str]:
    """Names of the built-in parameter presets."""
    return sorted(PRESETS)


def get_preset(name: str) -> WheelsetParameters:
    """Return the preset ``name``; unknown names raise ``ValueError`` listing the available ones."""
    return check_choice(name, PRESETS, "preset")
