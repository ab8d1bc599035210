"""The resolved hunting model of a vehicle: every wheelset with its own profile, blocks and DFs.

:class:`VehicleHuntingModel` is the vehicle counterpart of
:class:`~dfhunt.wheelset.model.HuntingModel` and implements
:class:`~dfhunt.wheelset.vehicle.VehicleModel`: the :class:`~dfhunt.vehicle.Vehicle`, one
profile per wheelset, each wheelset's extra lateral blocks (e.g. a flange deadband), the creep
law and the conicity describing function, checked **once** at construction.

At a vector of lateral amplitudes ``Y = (Y_1, ..., Y_n)`` (one per wheelset, on the last
axis) every wheelset's profile terms become gains at **its own** amplitude: the effective
conicity ``alpha_e*(Y_i)``, the lateral gravitational stiffness ``K_g*(Y_i)`` in series with
the wheelset's ``k_track`` plus its lateral blocks' describing functions, and the yaw
gravitational stiffness ``K_a*(Y_i)`` -- the formulas of
:class:`~dfhunt.wheelset.quasilinear.QuasiLinearWheelset`, so that the one-wheelset vehicle
(:func:`~dfhunt.vehicle.wheelset_vehicle`) gives the wheelset's quasi-linear system.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field

import numpy as np

from .._validation import as_amplitudes
from ._assembly import WHEELSET_INPUTS, Vehicle
from ._equations import profiles_per_wheelset

__all__ = ["VehicleHuntingModel", "as_vehicle_model"]


def _per_wheelset_blocks(blocks, n: int) -> tuple:
    """``()`` -> no block anywhere; a flat sequence of blocks -> every wheelset; else one each."""
    items = tuple(blocks)
    if not items:
        return ((),) * n
    if all(isinstance(b, (list, tuple)) for b in items):
        if len(items) != n:
            raise ValueError(f"`lateral_blocks` takes blocks for every wheelset, or one tuple of "
                             f"blocks per wheelset ({n}); got {len(items)} tuples.")
        out = tuple(tuple(b) for b in items)
    elif any(isinstance(b, (list, tuple)) for b in items):
        raise ValueError("`lateral_blocks`: give either blocks (every wheelset) or one tuple of "
                         "blocks per wheelset, not a mixture.")
    else:
        out = (items,) * n
    for group in out:
        for b in group:
            if not hasattr(b, "describing_function"):
                raise TypeError(f"`lateral_blocks`: a block needs a describing_function (e.g. "
                                f"flange_contact(...)); got {type(b).__name__}.")
    return out


@dataclass(frozen=True, repr=False, eq=False)
class VehicleHuntingModel:
    """A vehicle with each wheelset's profile, lateral blocks, the creep law and conicity DF.

    Parameters
    ----------
    vehicle : Vehicle
        The vehicle (:func:`~dfhunt.vehicle.get_vehicle`, :func:`~dfhunt.vehicle.wheelset_vehicle`).
    profiles : profile or sequence of profiles
        One profile for every wheelset, or one per wheelset (leading first), in the
        vehicle's length unit; stored as a tuple of one per wheelset.
    lateral_blocks : sequence, default ()
        Extra lateral-force blocks (force/length describing functions, e.g.
        :func:`~dfhunt.wheelset.flange.flange_contact`): a flat sequence applies to every
        wheelset, a sequence of tuples gives each wheelset its own; stored as one tuple per
        wheelset.
    creep : CreepModel or spec, optional
        The creep law of every wheelset (``"she:0.3"``, :func:`~dfhunt.wheelset.creep.creep_model`),
        each saturating at its own ``mu W/2`` and amplitude in the harmonic balance
        (:mod:`dfhunt.vehicle._saturation`); default linear creep (the report's).
    conicity_df : str or ConicityDF, default 'report'
        Stored resolved (:func:`~dfhunt.wheelset.report_df.get_conicity_df`).

    Raises
    ------
    TypeError, ValueError
        Not a vehicle, a profile in another length unit, the wrong number of profiles or
        blocks, an unknown creep law (the messages say how to fix them).

    Examples
    --------
    >>> from dfhunt.vehicle import get_vehicle
    >>> from dfhunt.wheelset.profile import PolynomialProfile
    >>> p = PolynomialProfile((0.0, 0.1, 0.0, 2000.0), (-0.012, 0.012), "m", "poly")
    >>> m = VehicleHuntingModel(get_vehicle("cooperrider-dytsi"), p)
    >>> m.order, m.wheelsets, m.state_matrix(50.0, [0.003, 0.002]).shape
    (14, 2, (14, 14))
    """

    vehicle: Vehicle
    profiles: tuple
    lateral_blocks: tuple = ()
    creep: object = None
    conicity_df: object = None
    _memo: dict = field(default_factory=dict, init=False, repr=False, compare=False)

    def __post_init__(self):
        from ..wheelset.creep import CreepModel, creep_model
        from ..wheelset.report_df import DEFAULT_CONICITY_DF, get_conicity_df

        if not isinstance(self.vehicle, Vehicle):
            raise TypeError(f"`vehicle` must be a Vehicle (dfhunt.vehicle.get_vehicle); got "
                            f"{type(self.vehicle).__name__}.")
        n = self.vehicle.n_wheelsets
        object.__setattr__(self, "profiles", profiles_per_wheelset(self.profiles, self.vehicle))
        object.__setattr__(self, "lateral_blocks", _per_wheelset_blocks(self.lateral_blocks, n))
        creep = self.creep if isinstance(self.creep, CreepModel) else creep_model(self.creep)
        object.__setattr__(self, "creep", creep)
        object.__setattr__(self, "conicity_df", get_conicity_df(
            DEFAULT_CONICITY_DF if self.conicity_df is None else self.conicity_df))

    def __repr__(self):
        names = sorted({getattr(p, "name", "") or "custom profile" for p in self.profiles})
        blocks = sum(len(b) for b in self.lateral_blocks)
        u = self.units
        return (f"VehicleHuntingModel({self.vehicle.name}, {self.wheelsets} wheelsets on "
                f"{', '.join(names)}, {blocks} lateral block(s), creep {self.creep.label}, "
                f"conicity_df {self.conicity_df.name!r}; {u.length}, {u.length}/{u.time})")

    # -- the vehicle protocol ------------------------------------------------------------
    @property
    def units(self):
        """The vehicle's :class:`~dfhunt.units.UnitSystem` (every quantity of the model)."""
        return self.vehicle.units

    @property
    def order(self) -> int:
        """Number of states."""
        return self.vehicle.order

    @property
    def wheelsets(self) -> int:
        """Number of wheelsets."""
        return self.vehicle.n_wheelsets

    @property
    def state_names(self) -> tuple:
        return self.vehicle.state_names

    @property
    def input_names(self) -> tuple:
        """The plant's inputs, every wheelset's :data:`~dfhunt.vehicle.WHEELSET_INPUTS` suffixed."""
        return tuple(f"{s}_{w.name}" for w in self.vehicle.wheelsets for s in WHEELSET_INPUTS)

    @property
    def output_names(self) -> tuple:
        """The plant's outputs: every coordinate (``y_f, ..., y_1, psi_1, ...``)."""
        return self.vehicle.coordinates

    @property
    def max_amplitude(self) -> float:
        """The smallest validity limit of the wheelsets' profiles (length; inf without one)."""
        return float(min(p.max_amplitude for p in self.profiles))

    @property
    def amplitude_scale(self) -> float:
        """A typical amplitude (length): the validity limit, or 1 % of ``r0`` without one."""
        y = self.max_amplitude
        return y if math.isfinite(y) else 0.01 * self.vehicle.wheelsets[0].r0

    def _amplitudes(self, amplitude) -> np.ndarray:
        Y = as_amplitudes(amplitude, "amplitude", self.units.length)
        if Y.ndim == 0:
            Y = Y[None]
        if Y.shape[-1] not in (1, self.wheelsets):
            raise ValueError(f"`amplitude` takes one value for every wheelset or one per wheelset "
                             f"on its last axis ({self.wheelsets}); got shape {Y.shape}.")
        return np.broadcast_to(Y, Y.shape[:-1] + (self.wheelsets,))

    def gains(self, amplitude):
        """Each wheelset's quasi-linear gains at its own amplitude (module docstring).

        Parameters
        ----------
        amplitude : array_like
            Lateral amplitudes (length) with the wheelsets on the last axis (a scalar or a
            last axis of length 1: the same for every wheelset).

        Returns
        -------
        conicity, lateral_stiffness, yaw_stiffness : ndarray, shape ``batch + (wheelsets,)``
            ``alpha_e*`` (1), ``K_g*`` in series with ``k_track`` plus the blocks' DFs
            (force/length) and ``K_a*`` (force length/rad).
        """
        Y = self._amplitudes(amplitude)
        out = np.empty((3,) + Y.shape)
        for i in range(self.wheelsets):  # a few wheelsets
            out[0, ..., i], out[1, ..., i], out[2, ..., i] = self.wheelset_gains(i, Y[..., i])
        return out[0], out[1], out[2]

    def wheelset_gains(self, index: int, amplitude):
        """The gains of wheelset ``index`` (0: the leading one) at its amplitudes (length, any
        shape, >= 0): ``alpha_e*``, ``K_g*`` (series ``k_track``, plus its blocks) and ``K_a*``."""
        from dfhunt.nonlinearities.profile_terms import effective_conicity

        from ..wheelset.report_df import series_stiffness

        w, prof = self.vehicle.wheelsets[index], self.profiles[index]
        y = np.asarray(amplitude, dtype=float)
        alpha = effective_conicity(prof, y, self.conicity_df)
        k = series_stiffness(prof.gravitational_stiffness_df(y, w.load, w.l), w.k_track)
        for blk in self.lateral_blocks[index]:
            k = k + np.real(np.asarray(blk.describing_function(y)))
        ka = np.asarray(prof.yaw_gravitational_stiffness_df(y, w.load, w.l), dtype=float)
        return alpha, k, ka

    def matrices(self, speed, amplitude=0.0):
        """``(M, C, K)`` of the quasi-linear vehicle (:meth:`Vehicle.matrices` at :meth:`gains`)."""
        return self.vehicle.matrices(speed, *self.gains(amplitude))

    def state_matrix(self, speed, amplitude=0.0):
        """``A(Y, V)``, shape ``broadcast(batch of Y, V) + (order, order)``; ``Y`` per wheelset on
        the last axis (``Y = 0``: the profile-linearised vehicle)."""
        return self.vehicle.state_matrix(speed, *self.gains(amplitude))

    def characteristic_polynomial(self, speed, amplitude=0.0):
        """Monic coefficients of ``det(s I - A(Y, V))``, highest power first, on the last axis
        (:meth:`Vehicle.characteristic_coefficients`, from determinants)."""
        return self.vehicle.characteristic_coefficients(speed, *self.gains(amplitude))

    def plant(self, speed: float):
        """The linear part at ``speed``, a named :class:`control.StateSpace` (:meth:`Vehicle.plant`)."""
        return self.vehicle.plant(speed)

    def equations(self):
        """The vehicle's nonlinear equations of motion with this model's profiles, blocks and creep
        (:class:`~dfhunt.vehicle.VehicleEquations`; ``k_track`` is not in them)."""
        from ._equations import VehicleEquations

        return self.cached("equations", lambda: VehicleEquations(
            self.vehicle, self.profiles, self.lateral_blocks, self.creep))

    # -- derived models ------------------------------------------------------------------
    def replace(self, **changes) -> "VehicleHuntingModel":
        """A copy with some model parts (``vehicle``, ``profiles``, ``lateral_blocks``, ``creep``,
        ``conicity_df``) and/or vehicle parameters (``k1=...``, :meth:`Vehicle.replace`) changed."""
        parts = {k: changes.pop(k) for k in list(changes)
                 if k in ("vehicle", "profiles", "lateral_blocks", "creep", "conicity_df")}
        vehicle = parts.pop("vehicle", self.vehicle)
        if changes:
            vehicle = vehicle.replace(**changes)
        return dataclasses.replace(self, vehicle=vehicle, **parts)

    def cached(self, key, make):
        """``make()`` computed once per model and kept under ``key``."""
        if key not in self._memo:
            self._memo[key] = make()
        return self._memo[key]

    def require_validity(self, what: str) -> float:
        """The finite validity limit (length), or ``ValueError`` saying ``what`` needs it."""
        ymax = self.max_amplitude
        if not math.isfinite(ymax):
            raise ValueError(f"{what}; give the profile a validity (CLI: --max-amplitude).")
        return ymax


def as_vehicle_model(vehicle, profile=None, *, lateral_blocks=(), creep=None,
                     conicity_df=None) -> VehicleHuntingModel:
    """The :class:`VehicleHuntingModel` of a call: ``vehicle`` itself when it is one, else built
    from the vehicle, its profile(s), lateral blocks and creep law.

    Raises
    ------
    ValueError
        A model given together with a profile, blocks or a creep law.
    TypeError
        A vehicle without ``profile``.
    """
    if isinstance(vehicle, VehicleHuntingModel):
        extra = [n for n, v in (("profile", profile), ("creep", creep)) if v is not None]
        extra += ["lateral_blocks"] if tuple(lateral_blocks) else []
        if extra:
            raise ValueError(f"pass either a VehicleHuntingModel or a vehicle with {', '.join(extra)}, "
                             f"not both (build another with model.replace(...)).")
        return vehicle if conicity_df is None else vehicle.replace(conicity_df=conicity_df)
    if profile is None:
        raise TypeError("`profile` is required with a Vehicle (one for every wheelset or one each).")
    return VehicleHuntingModel(vehicle, profile, lateral_blocks, creep, conicity_df)
