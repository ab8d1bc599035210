"""The resolved hunting model: vehicle, profile, lateral blocks, creep law and conicity DF, checked once.

Every analysis of hunting (:func:`~dfhunt.wheelset.bifurcation.bifurcation_diagram`,
:func:`~dfhunt.studies.assess`, the exact speeds and orbits, the time-domain
simulation, ...) needs the same five things: the vehicle (today the wheelset's
:class:`~dfhunt.wheelset.parameters.WheelsetParameters`, a single wheelset or a family),
the wheel-rail profile, the extra lateral blocks (e.g. a flange), the creep law
(:class:`~dfhunt.wheelset.creep.CreepModel`; linear creep is
:data:`~dfhunt.wheelset.creep.LINEAR_CREEP`, never ``None`` inside) and the conicity
describing function (:class:`~dfhunt.nonlinearities.profile_terms.ConicityDF`).
:class:`HuntingModel` holds them resolved and checked **once**, at construction (the
profile's length unit against the parameters', the creep spec, the conicity DF by name,
the blocks as a tuple; the parameters check their own units and scales when they are
built), and gives the derived views the analyses use:

* :meth:`HuntingModel.rigid_track` — the model with ``k_track = inf`` (the time-domain
  model has no series track spring), the same object when it already has one;
* :meth:`HuntingModel.quasilinear` — the quasi-linear system ``A(Y, V)``
  (:class:`~dfhunt.wheelset.quasilinear.QuasiLinearWheelset`);
* :meth:`HuntingModel.plant` — the linear plant (:class:`~dfhunt.wheelset.plant.Wheelset`);
* :meth:`HuntingModel.equations` — the nonlinear equations of motion
  (:class:`~dfhunt.wheelset.equations.WheelsetEquations`, with the creep law);
* :meth:`HuntingModel.diagram_method` — *the* place where "closed form with linear creep,
  harmonic balance with saturated creep" is decided.

It implements :class:`~dfhunt.wheelset.vehicle.VehicleModel` for one wheelset (order 4,
the report's closed characteristic quartic); a vehicle with several wheelsets is a second
implementation of that protocol.  The functions that took ``params, profile,
lateral_blocks=..., creep=...`` keep those signatures as conveniences that build the model
(:func:`as_hunting_model`) and accept a model in place of ``params``.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field

import numpy as np

from .creep import CreepModel, creep_model
from .creep._balance import creep_method
from .parameters import WheelsetParameters, check_params
from .plant import INPUT_NAMES, OUTPUT_NAMES, STATE_NAMES, Wheelset
from .report_df import DEFAULT_CONICITY_DF, get_conicity_df

__all__ = ["ModelParts", "HuntingModel", "as_hunting_model", "DIAGRAM_METHOD_LINEAR"]

#: Route of the bifurcation diagram with linear creep: the report's closed form.
DIAGRAM_METHOD_LINEAR = "closed-form"


class ModelParts:
    """Mixin of the results that carry their :class:`HuntingModel` as ``model``: its parts as
    read-only properties, so that a result never copies them."""

    @property
    def params(self) -> WheelsetParameters:
        """The wheelset's parameters (the model's)."""
        return self.model.params

    @property
    def profile(self):
        """The profile (the model's)."""
        return self.model.profile

    @property
    def lateral_blocks(self) -> tuple:
        """The extra lateral blocks (the model's)."""
        return self.model.lateral_blocks

    @property
    def creep(self) -> CreepModel:
        """The creep model (the model's; linear creep is a :class:`~dfhunt.wheelset.creep.CreepModel` too)."""
        return self.model.creep


@dataclass(frozen=True, repr=False, eq=False)
class HuntingModel:
    """The wheelset, its profile, lateral blocks, creep law and conicity DF, resolved once.

    Parameters
    ----------
    params : WheelsetParameters
        One wheelset or a parameter family (array fields), in its own units.
    profile : PolynomialProfile or any object of the profile protocol
        In the length unit of ``params`` (:mod:`dfhunt.wheelset.profile`).
    lateral_blocks : sequence, default ()
        Extra lateral-force blocks (force/length describing functions), e.g. a flange.
    creep : CreepModel or spec, optional
        Anything :func:`~dfhunt.wheelset.creep.creep_model` accepts; stored as a
        :class:`~dfhunt.wheelset.creep.CreepModel` (``None``: linear creep, the report's).
    conicity_df : str or ConicityDF, default 'report'
        Stored resolved (:func:`~dfhunt.wheelset.report_df.get_conicity_df`).

    Raises
    ------
    TypeError
        ``params`` not a parameter set, or ``profile`` not a profile.
    ValueError
        A profile in another length unit, an unknown conicity DF or creep law (the messages
        say how to fix them).

    Examples
    --------
    >>> from dfhunt.wheelset import get_preset, get_profile
    >>> m = HuntingModel(get_preset("garg-base"), get_profile("garg-conical-new"))
    >>> m.order, m.creep.is_linear, m.conicity_df.name, m.rigid_track().params.k_track
    (4, True, 'report', inf)
    """

    params: WheelsetParameters
    profile: object
    lateral_blocks: tuple = ()
    creep: CreepModel = None
    conicity_df: object = DEFAULT_CONICITY_DF
    _memo: dict = field(default_factory=dict, init=False, repr=False, compare=False)

    #: One wheelset: 4 states, the report's model (:class:`~dfhunt.wheelset.vehicle.VehicleModel`).
    order = len(STATE_NAMES)
    wheelsets = 1
    state_names = STATE_NAMES
    input_names = INPUT_NAMES
    output_names = OUTPUT_NAMES

    def __post_init__(self):
        check_params(self.params, type(self).__name__)
        if not hasattr(self.profile, "length_unit"):
            raise TypeError(f"{type(self).__name__}(): `profile` must be a wheel-rail profile (e.g. "
                            f"get_profile('garg-conical-new')); got {type(self.profile).__name__}.")
        L = self.params.units.length
        if self.profile.length_unit != L:
            raise ValueError(
                f"profile length unit {self.profile.length_unit!r} differs from the parameters' "
                f"{L!r}; convert with profile.to_length_unit({L!r})."
            )
        if not isinstance(self.creep, CreepModel):
            object.__setattr__(self, "creep", creep_model(self.creep))
        if isinstance(self.conicity_df, str):
            object.__setattr__(self, "conicity_df", get_conicity_df(self.conicity_df))
        object.__setattr__(self, "lateral_blocks", tuple(self.lateral_blocks))

    def __eq__(self, other):
        """The same parts: parameters, profile, lateral blocks, conicity DF and creep law (by its
        description: a linear creep model holds ``mu = nan``)."""
        if not isinstance(other, HuntingModel):
            return NotImplemented
        return (self is other) or (
            self.params == other.params and self.profile == other.profile
            and self.lateral_blocks == other.lateral_blocks and self.conicity_df is other.conicity_df
            and self.creep.to_dict() == other.creep.to_dict())

    __hash__ = object.__hash__

    def __repr__(self):
        name = getattr(self.profile, "name", "") or "custom profile"
        fam = f" (family {self.params.shape})" if self.params.is_family else ""
        return (f"HuntingModel({self.params.name or 'custom wheelset'}{fam} on {name}, "
                f"{len(self.lateral_blocks)} lateral block(s), creep {self.creep.label}, "
                f"conicity_df {self.conicity_df.name!r})")

    # -- what the model is ---------------------------------------------------------------
    @property
    def units(self):
        """The parameters' :class:`~dfhunt.units.UnitSystem` (every quantity of the model)."""
        return self.params.units

    @property
    def is_family(self) -> bool:
        """Whether the vehicle is a parameter family (array fields)."""
        return self.params.is_family

    @property
    def max_amplitude(self) -> float:
        """The profile's validity limit ``|y| <= max_amplitude`` (length; inf without one)."""
        return float(self.profile.max_amplitude)

    def require_validity(self, what: str) -> float:
        """The finite validity limit (length), or ``ValueError`` saying ``what`` needs it and how to fix it."""
        ymax = self.max_amplitude
        if not math.isfinite(ymax):
            raise ValueError(f"{what}; give the profile a validity (CLI: --max-amplitude).")
        return ymax

    def require_single(self, what: str) -> "HuntingModel":
        """``self`` for one wheelset; a family raises ``ValueError`` saying what to do."""
        self.params.require_single(what)
        return self

    # -- derived models ------------------------------------------------------------------
    def replace(self, **changes) -> "HuntingModel":
        """A copy with some of ``params``, ``profile``, ``lateral_blocks``, ``creep``, ``conicity_df``."""
        return dataclasses.replace(self, **changes)

    def with_conicity_df(self, conicity_df) -> "HuntingModel":
        """This model with another conicity describing function (``self`` when it is the same)."""
        df = get_conicity_df(conicity_df)
        return self if df is self.conicity_df else self.replace(conicity_df=df)

    def member(self, index) -> "HuntingModel":
        """The model of one member of a parameter family (``params[index]``)."""
        return self.replace(params=self.params[index])

    def cached(self, key, make):
        """``make()`` computed once per model and kept under ``key`` (a derived view, a check)."""
        if key not in self._memo:
            self._memo[key] = make()
        return self._memo[key]

    def rigid_track(self) -> "HuntingModel":
        """The model with ``k_track = inf`` (that of the time-domain equations); ``self`` when it has it."""
        if np.all(np.isinf(self.params.k_track)):
            return self
        return self.cached("rigid", lambda: self.replace(params=self.params.replace(k_track=math.inf)))

    def quasilinear(self):
        """The quasi-linear system ``A(Y, V)`` of one wheelset
        (:class:`~dfhunt.wheelset.quasilinear.QuasiLinearWheelset`)."""
        from .quasilinear import QuasiLinearWheelset

        return self.cached("quasilinear", lambda: QuasiLinearWheelset(
            self.params, self.profile, self.conicity_df, self.lateral_blocks))

    def plant(self) -> Wheelset:
        """The linear plant of one wheelset (:class:`~dfhunt.wheelset.plant.Wheelset`)."""
        return self.cached("plant", lambda: Wheelset(self.params))

    def equations(self):
        """The nonlinear equations of motion with this model's creep law
        (:class:`~dfhunt.wheelset.equations.WheelsetEquations`; ``k_track`` is not in them)."""
        from .equations import WheelsetEquations

        return self.cached("equations", lambda: WheelsetEquations(
            self.params, self.profile, self.lateral_blocks, self.creep))

    def diagram_method(self, method: str | None = None) -> str:
        """The route of ``V(Y)``: ``method``, or by default the closed form with linear creep and the
        harmonic balance with saturated creep
        (:func:`~dfhunt.wheelset.creep._balance.creep_method`, the one rule).

        Raises ``ValueError`` when ``method`` cannot include this model's creep saturation.
        """
        return creep_method(method, self.creep, DIAGRAM_METHOD_LINEAR)[0]

    # -- the vehicle protocol (one wheelset) -----------------------------------------------
    def state_matrix(self, speed, amplitude=0.0):
        """``A(Y, V)`` of the quasi-linear wheelset (:meth:`QuasiLinearWheelset.state_matrix`),
        shape ``broadcast(Y, V) + (4, 4)``; ``Y = 0`` is the profile-linearised model."""
        return self.quasilinear().state_matrix(amplitude, speed)

    def characteristic_polynomial(self, speed, amplitude=0.0):
        """``(1, a3, a2, a1, a0)`` of ``det(s I - A(Y, V))``: the report's closed quartic
        (:meth:`Wheelset.characteristic_coefficients`), broadcast over ``Y`` and ``V``."""
        q = self.quasilinear()
        a = self.plant().characteristic_coefficients(
            speed, q.conicity(amplitude), q.lateral_stiffness(amplitude), q.yaw_stiffness(amplitude))
        return (np.ones_like(a[0]),) + tuple(a)


def as_hunting_model(params, profile=None, *, lateral_blocks=(), creep=None, conicity_df=None,
                     what: str = "this function") -> HuntingModel:
    """The :class:`HuntingModel` of a call: ``params`` itself when it is one, else built.

    The analyses accept either ``(model)`` or the former ``(params, profile, lateral_blocks=,
    creep=)``; with a model the other arguments must be left out (they are in the model), except
    ``conicity_df``, which selects another describing function of the same model.

    Raises
    ------
    ValueError
        A model given together with a profile, lateral blocks or a creep law.
    """
    if isinstance(params, HuntingModel):
        extra = [n for n, v in (("profile", profile), ("creep", creep)) if v is not None]
        extra += ["lateral_blocks"] if tuple(lateral_blocks) else []
        if extra:
            raise ValueError(
                f"{what}: pass either a HuntingModel or params with {', '.join(extra)}, not both "
                f"(the model already holds them; build another with model.replace({extra[0]}=...)).")
        return params if conicity_df is None else params.with_conicity_df(conicity_df)
    if profile is None:
        raise TypeError(f"{what}: `profile` is required with a WheelsetParameters (or pass a HuntingModel).")
    return HuntingModel(params, profile, lateral_blocks, creep,
                        DEFAULT_CONICITY_DF if conicity_df is None else conicity_df)
