"""Creep-force saturation: creep laws ``S(u)`` and the creep model (law, friction coefficient).

The report takes the creep forces linear in the creepages ("constant creep
coefficients, thus limiting creep forces below their limiting value of coulomb
friction", its closing recommendation).  With saturation, on each wheel

.. math::

    F = f\\,\\xi\\,\\varepsilon,\\qquad \\varepsilon = \\frac{S(u)}{u},\\qquad
    u = \\frac{\\sqrt{(f_T\\xi_x)^2 + (f_L\\xi_y)^2}}{\\mu N},\\qquad N = \\frac{W}{2},

where ``u`` is the linear (Kalker) creep force as a multiple of the Coulomb
limit ``mu N`` and ``S`` the *creep law*: the saturated force as a multiple of
``mu N``.  A creep law has ``S(0) = 0`` and unit slope ``S'(0) = 1`` (the creep
coefficients ``f_L``, ``f_T`` set the small-creepage slope); it approaches 1 for
full sliding.  The same factor ``epsilon`` acts on both creepages (they are
combined in ``u``), so the saturation is a *vector* nonlinearity of the two
creepages (:class:`dfhunt.engine.vector_maps.RadialMap`).

Built-in laws (entry-point group :data:`CREEP_LAW_GROUP`, like the blocks of
``dfhunt.nonlinearities``):

``linear``
    ``S(u) = u``: the report's model (no saturation; ``mu`` is not used).
``she``
    Shen, Hedrick & Elkins (1983), *A comparison of alternative creep force
    models for rail vehicle dynamic analysis*, Proc. 8th IAVSD Symposium:
    ``S(u) = u - u^2/3 + u^3/27`` for ``u < 3``, else 1 (Johnson & Vermeulen's
    cubic; ``S'(u) = (1 - u/3)^2``, so ``S`` and its first two derivatives are
    continuous at ``u = 3``, the third jumps).
``polach``
    Polach (1999), *A simple algorithm for the wheel-rail contact forces*,
    Vehicle System Dynamics 33 (suppl.) 728-739; with the reduction factors of
    Polach (2005), Wear 258, 992-1000:
    ``S(u) = 2/pi * (k_A e/(1 + (k_A e)^2) + arctan(k_S e))`` with the gradient
    of tangential stress ``e = pi u / (2 (k_A + k_S))`` (scaled so that
    ``S'(0) = 1``); ``k_A`` (adhesion area) and ``k_S`` (slip area) are the
    reduction factors, ``0 < k_S <= k_A <= 1``; ``k_A = k_S = 1`` (default) is
    the original method, ``S(u) = 2/pi (e/(1 + e^2) + arctan e)`` with
    ``e = pi u / 4``.  Constant friction coefficient (no falling friction), no
    spin.

Any user-supplied law joins through :func:`register_creep_law` (a session) or the
entry-point group (a package), its factory returning a :class:`CreepLaw`
(:class:`FunctionCreepLaw` wraps a plain callable or any static
:class:`~dfhunt.engine.block.Block` with unit slope).

The creep model of an analysis is a :class:`CreepModel` (a law and ``mu``), made
by :func:`creep_model` from ``None``/``"linear"``, ``"she:0.3"``, ``("polach",
0.15)``, a law object, ...; ``"she"`` without a value uses
:data:`DEFAULT_FRICTION_COEFFICIENT` and says so (:attr:`CreepModel.note`).

Examples
--------
>>> law = get_creep_law("she")
>>> law.force([0.0, 1.5, 3.0, 6.0]).round(12).tolist()
[0.0, 0.875, 1.0, 1.0]
>>> m = creep_model("she")
>>> m.mu, m.note
(0.3, 'creep law she, mu = 0.3 (default friction coefficient: none given)')
"""

from __future__ import annotations

import math
import numbers
from dataclasses import dataclass
from typing import Callable

import numpy as np

from ...results import input_repr
from ..._validation import check_positive
from ...engine._plugins import call_factory
from ...engine.block import Block
from ...engine.registry import PluginRegistry
from ._checks import check_creep_law

__all__ = [
    "CreepLaw", "LinearCreep", "ShenHedrickElkins", "Polach", "FunctionCreepLaw",
    "CreepModel", "creep_model", "LINEAR_CREEP",
    "CREEP_LAW_GROUP", "DEFAULT_FRICTION_COEFFICIENT", "FRICTION_COEFFICIENT_RANGE",
    "available_creep_laws", "get_creep_law", "register_creep_law", "unregister_creep_law",
    "refresh_creep_laws", "linear_creep", "shen_hedrick_elkins", "polach", "describe_creep",
    "check_creep_law"]

#: Entry-point group through which packages (dfhunt included) register creep-law factories.
CREEP_LAW_GROUP = "dfhunt.creep_laws"
#: Friction coefficient used when a saturating law is named without one (``--creep she``).
DEFAULT_FRICTION_COEFFICIENT = 0.3
#: Finite friction coefficients accepted (1).  Rail friction runs from about 0.05 (wet,
#: contaminated) to 0.5 (dry); beyond 1e12 the saturation ``1 - S(u)/u ~ u/3`` is below double
#: precision on every cycle the wheelset can run, and much further out the balance's squared
#: creep forces underflow (at 1e200 no cycle was found where linear creep has them): ``inf`` or
#: the ``linear`` law gives linear creep exactly.  Below 1e-4 the creep forces are nil for
#: every purpose and the saturated loop only grows stiff.
FRICTION_COEFFICIENT_RANGE = (1e-4, 1e12)
#: Largest admissible ``|S'(0) - 1|`` of a user-supplied law.
UNIT_SLOPE_TOL = 1e-6
#: Below this normalised force ``u`` the ratio ``S(u)/u`` is taken as the slope (1).
RATIO_FLOOR = 1e-300


# ---------------------------------------------------------------------------------------------
# the laws
# ---------------------------------------------------------------------------------------------
class CreepLaw(Block):
    """A creep law ``S(u)``: saturated creep force over ``mu N`` against linear force over ``mu N``.

    A static :class:`~dfhunt.engine.block.Block` (input and output dimensionless):
    the block's map is the odd extension ``sign(x) S(|x|)``, so every engine tool
    (describing function, breakpoints, plots) applies.  Subclasses implement
    ``_force(u)`` (``u >= 0``, vectorized) and may implement ``_slope(u)``
    (``S'(u)``) and ``_ratio(u)`` (``S(u)/u``, with the value 1 at ``u = 0``)
    in closed form; defaults are a 5-point difference and ``S(u)/u``.

    Contract: ``S(0) = 0``, ``S'(0) = 1`` and ``S`` bounded (the Coulomb limit),
    typically ``S -> 1`` for full sliding.  :attr:`saturates` is False only for
    the linear law.
    """

    saturates: bool = True

    # hooks ------------------------------------------------------------------------------------
    def _force(self, u):  # pragma: no cover - abstract
        raise NotImplementedError

    def _slope(self, u):
        h = 1e-4 * np.maximum(1.0, u)
        f = self._map
        return (8.0 * (f(u + h) - f(u - h)) - (f(u + 2 * h) - f(u - 2 * h))) / (12.0 * h)

    def _ratio(self, u):
        small = u <= RATIO_FLOOR
        with np.errstate(invalid="ignore", divide="ignore"):
            r = self._force(np.where(small, 1.0, u)) / np.where(small, 1.0, u)
        return np.where(small, 1.0, r)

    def _map(self, x):
        x = np.asarray(x, dtype=float)
        return np.sign(x) * self._force(np.abs(x))

    def _slope_at_origin(self):
        return 1.0

    # public -------------------------------------------------------------------------------------
    @staticmethod
    def _as_u(u):
        a = np.asarray(u, dtype=float)
        if a.size and not np.all(np.isfinite(a) | (a == np.inf)):
            raise ValueError(f"normalised creep force `u` must not be NaN; got {a[np.isnan(a)].ravel()[0]!r}.")
        if a.size and np.any(a < 0):
            raise ValueError(
                f"normalised creep force `u` must be >= 0 (a magnitude); got {a[a < 0].ravel()[0]!r}.")
        return a

    def force(self, u):
        """``S(u)`` (1) for normalised linear creep forces ``u >= 0`` (1), any shape."""
        return np.asarray(self._force(self._as_u(u)), dtype=float)

    def slope(self, u):
        """``S'(u)`` (1), any shape."""
        return np.asarray(self._slope(self._as_u(u)), dtype=float)

    def ratio(self, u):
        """Saturation factor ``epsilon = S(u)/u`` (1); 1 at ``u = 0``."""
        return np.asarray(self._ratio(self._as_u(u)), dtype=float)

    def ratio_and_slope(self, u: float):
        """``(S(u)/u, S'(u))`` at one scalar ``u >= 0`` (the time domain's inner loop)."""
        a = np.array([float(u)])
        return float(self._ratio(a)[0]), float(self._slope(a)[0])


class LinearCreep(CreepLaw):
    """``S(u) = u``: linear creep, the report's model (no Coulomb limit)."""

    name = "linear"
    saturates = False

    def _force(self, u):
        return np.asarray(u, dtype=float)

    def _slope(self, u):
        return np.ones(np.shape(u))

    def _ratio(self, u):
        return np.ones(np.shape(u))

    def ratio_and_slope(self, u):
        return 1.0, 1.0

    def _describing_function(self, A, omega):
        return np.ones(np.shape(A))


#: ``u`` at which the Shen-Hedrick-Elkins cubic reaches full sliding.
SHE_SLIDING = 3.0


class ShenHedrickElkins(CreepLaw):
    """Shen-Hedrick-Elkins: ``S(u) = u - u^2/3 + u^3/27`` for ``u < 3``, else 1 (module docstring)."""

    name = "she"

    def _force(self, u):
        u = np.asarray(u, dtype=float)
        return np.where(u < SHE_SLIDING, u - u * u / 3.0 + u**3 / 27.0, 1.0)

    def _slope(self, u):
        u = np.asarray(u, dtype=float)
        return np.where(u < SHE_SLIDING, (1.0 - u / 3.0) ** 2, 0.0)

    def _ratio(self, u):
        u = np.asarray(u, dtype=float)
        with np.errstate(divide="ignore"):
            return np.where(u < SHE_SLIDING, 1.0 - u / 3.0 + u * u / 27.0, 1.0 / u)

    def ratio_and_slope(self, u):
        u = float(u)
        if u < SHE_SLIDING:
            return 1.0 - u / 3.0 + u * u / 27.0, (1.0 - u / 3.0) ** 2
        return 1.0 / u, 0.0

    def _breakpoints(self):
        return (SHE_SLIDING,)

    def _describing_function(self, A, omega):
        # N(A) = (4 / (pi A)) int_0^{pi/2} S_odd(A sin t) sin t dt, the cubic integrated up to
        # t3 = arcsin(min(3/A, 1)) and the constant 1 beyond:
        #   int_0^t3 sin^2 = t3/2 - sin(2 t3)/4,   int_0^t3 sin^3 = 2/3 - cos t3 + cos^3 t3 / 3,
        #   int_0^t3 sin^4 = 3 t3/8 - sin(2 t3)/4 + sin(4 t3)/32,   int_t3^{pi/2} sin = cos t3.
        A = np.asarray(A, dtype=float)
        t3 = np.arcsin(np.minimum(SHE_SLIDING / A, 1.0))
        c = np.cos(t3)
        i2 = t3 / 2.0 - np.sin(2 * t3) / 4.0
        i3 = 2.0 / 3.0 - c + c**3 / 3.0
        i4 = 3.0 * t3 / 8.0 - np.sin(2 * t3) / 4.0 + np.sin(4 * t3) / 32.0
        total = A * i2 - A * A / 3.0 * i3 + A**3 / 27.0 * i4 + c
        return 4.0 / (np.pi * A) * total


class Polach(CreepLaw):
    """Polach's method: ``S(u) = 2/pi (k_A e/(1+(k_A e)^2) + arctan(k_S e))``, ``e = pi u/(2(k_A+k_S))``.

    Parameters
    ----------
    k_A : float, default 1
        Reduction factor in the area of adhesion (1), ``0 < k_A <= 1``.
    k_S : float, default 1
        Reduction factor in the area of slip (1), ``0 < k_S <= k_A``.
    """

    name = "polach"

    def __init__(self, k_A: float = 1.0, k_S: float = 1.0, *, name=None):
        super().__init__(name=name)
        self.k_A = check_positive(k_A, "k_A", "1")
        self.k_S = check_positive(k_S, "k_S", "1")
        if not self.k_S <= self.k_A <= 1.0:
            raise ValueError(
                f"Polach's reduction factors must satisfy 0 < k_S <= k_A <= 1; got k_A = {self.k_A:g}, "
                f"k_S = {self.k_S:g}. k_A = k_S = 1 is the original method without reduction.")
        self._c = math.pi / (2.0 * (self.k_A + self.k_S))

    def _force(self, u):
        e = self._c * np.asarray(u, dtype=float)
        a = self.k_A * e
        return (2.0 / np.pi) * (a / (1.0 + a * a) + np.arctan(self.k_S * e))

    def _slope(self, u):
        e = self._c * np.asarray(u, dtype=float)
        a2 = (self.k_A * e) ** 2
        s2 = (self.k_S * e) ** 2
        return (2.0 / np.pi) * self._c * (self.k_A * (1.0 - a2) / (1.0 + a2) ** 2 + self.k_S / (1.0 + s2))

    def _ratio(self, u):
        e = self._c * np.asarray(u, dtype=float)
        s = self.k_S * e
        with np.errstate(invalid="ignore", divide="ignore"):
            atan_ratio = np.where(s > 0, np.arctan(s) / np.where(s > 0, s, 1.0), 1.0)
        return (2.0 / np.pi) * self._c * (self.k_A / (1.0 + (self.k_A * e) ** 2) + self.k_S * atan_ratio)

    def ratio_and_slope(self, u):
        c, kA, kS = self._c, self.k_A, self.k_S
        e = c * float(u)
        a2, s = (kA * e) ** 2, kS * e
        atan_ratio = math.atan(s) / s if s > 0 else 1.0
        ratio = (2.0 / math.pi) * c * (kA / (1.0 + a2) + kS * atan_ratio)
        slope = (2.0 / math.pi) * c * (kA * (1.0 - a2) / (1.0 + a2) ** 2 + kS / (1.0 + s * s))
        return ratio, slope


class FunctionCreepLaw(CreepLaw):
    """A user-supplied creep law from a vectorized callable ``S(u)`` or a static Block.

    Parameters
    ----------
    func : callable or Block
        ``S(u)`` for ``u >= 0`` (vectorized); a static :class:`~dfhunt.engine.block.Block`
        (e.g. ``get_block("saturation", upper=1.0)``: Coulomb-limited linear creep) is
        used through its map.
    derivative : callable, optional
        ``S'(u)`` (vectorized); default: 5-point differences.
    breakpoints : sequence of float, optional
        ``u`` values where ``S`` is non-smooth (default: those of a Block, else none; the
        describing-function engine locates undeclared ones itself).
    name : str, optional

    Raises
    ------
    ValueError
        ``S(0) != 0`` or ``S'(0) != 1`` (to :data:`UNIT_SLOPE_TOL`): the creep coefficients
        set the small-creepage slope, so a creep law must start with unit slope.
    """

    def __init__(self, func, *, derivative=None, breakpoints=None, name=None):
        if isinstance(func, Block):
            if func.memory or func.frequency_dependent:
                raise ValueError(
                    f"block {func.name!r} has memory or depends on the input rate; a creep law must "
                    "be a static map S(u).")
            block = func
            func = block.__call__
            if breakpoints is None:
                breakpoints = tuple(block.breakpoints)
            name = name or block.name
        if not callable(func):
            raise ValueError(f"a creep law must be a callable S(u); got {type(func).__name__}.")
        super().__init__(name=name or getattr(func, "__name__", "creep law"))
        self.func = func
        self.derivative = derivative
        self._bp = tuple(float(b) for b in (breakpoints or ()))
        s0 = float(np.asarray(func(np.zeros(1)), dtype=float)[0])
        if s0 != 0.0:
            raise ValueError(f"creep law {self.name!r} has S(0) = {s0!r}; a creep law passes through 0.")
        slope = Block._slope_at_origin(self)
        if not abs(slope - 1.0) <= UNIT_SLOPE_TOL:
            raise ValueError(
                f"creep law {self.name!r} has slope S'(0) = {slope:.9g}; it must be 1 (the creep "
                "coefficients f_L, f_T set the slope at small creepage): divide S by its slope.")
        check_creep_law(self)

    def _force(self, u):
        return np.asarray(self.func(np.asarray(u, dtype=float)), dtype=float)

    def _map(self, x):
        x = np.asarray(x, dtype=float)
        return np.sign(x) * self._force(np.abs(x))

    def _slope(self, u):
        if self.derivative is not None:
            return np.asarray(self.derivative(np.asarray(u, dtype=float)), dtype=float)
        return super()._slope(u)

    def _breakpoints(self):
        return self._bp

    def parameters(self):
        return {"func": getattr(self.func, "__name__", type(self.func).__name__)}


def linear_creep() -> LinearCreep:
    """The linear creep law ``S(u) = u`` (the report's model)."""
    return LinearCreep()


def shen_hedrick_elkins() -> ShenHedrickElkins:
    """The Shen-Hedrick-Elkins creep law (module docstring)."""
    return ShenHedrickElkins()


def polach(k_A: float = 1.0, k_S: float = 1.0) -> Polach:
    """Polach's creep law with reduction factors ``k_A``, ``k_S`` (module docstring)."""
    return Polach(k_A, k_S)


# ---------------------------------------------------------------------------------------------
# the registry (dfhunt.engine.registry.PluginRegistry: entry points + session registrations)
# ---------------------------------------------------------------------------------------------
#: The creep-law registry: the one plugin registry helper of dfhunt (entry points + session).
CREEP_LAWS = PluginRegistry(CREEP_LAW_GROUP, "creep law", returns="CreepLaw",
                            register_with="dfhunt.wheelset.creep.register_creep_law", forbidden=":")


def available_creep_laws() -> list[str]:
    """Sorted names of every registered creep law (entry points and session registrations)."""
    return CREEP_LAWS.available()


def get_creep_law(name: str, **params) -> CreepLaw:
    """Build the creep law registered under ``name`` (e.g. ``get_creep_law("polach", k_S=0.4)``).

    Raises
    ------
    ValueError
        Unknown name (the message lists the registered ones); a law outside its contract
        (:func:`check_creep_law`); a plugin's factory that fails or returns no
        :class:`CreepLaw` (:class:`~dfhunt.engine.PluginError`, also a ``TypeError``).
    """
    law = call_factory(CREEP_LAWS.factory(name), name, "creep law", params, CreepLaw)
    check_creep_law(law)
    return law


def register_creep_law(name: str, factory: Callable, *, overwrite: bool = False) -> None:
    """Register ``factory`` (callable returning a :class:`CreepLaw`) under ``name`` for this session."""
    CREEP_LAWS.register(name, factory, overwrite=overwrite)


def unregister_creep_law(name: str) -> None:
    """Remove a creep law registered with :func:`register_creep_law`."""
    CREEP_LAWS.unregister(name)


def refresh_creep_laws() -> None:
    """Forget the cached entry-point discovery (after installing a plugin in a running session)."""
    PluginRegistry.refresh()


# ---------------------------------------------------------------------------------------------
# the creep model of an analysis
# ---------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class CreepModel:
    """A creep law with its friction coefficient: how creep forces saturate.

    Attributes
    ----------
    law : CreepLaw
    mu : float
        Friction coefficient (1), > 0 (``inf``: never saturates, linear creep exactly);
        NaN for the linear law, which does not use it.
    mu_defaulted : bool
        True when ``mu`` was not given and :data:`DEFAULT_FRICTION_COEFFICIENT` was used.
    normal_force : float or None (normal load per wheel, force, of ``mu N``; None: ``N = W/2``)
    """

    __repr__ = input_repr

    law: CreepLaw
    mu: float = math.nan
    mu_defaulted: bool = False
    normal_force: float | None = None

    @property
    def is_linear(self) -> bool:
        """True when the creep forces are linear (the linear law, or ``mu = inf``)."""
        return (not self.law.saturates) or self.mu == math.inf

    @property
    def name(self) -> str:
        return self.law.name

    def normal_load(self, params) -> float:
        """``N = W/2``, the normal load per wheel (force), or :attr:`normal_force` when given."""
        return 0.5 * float(params.W) if self.normal_force is None else float(self.normal_force)

    def coulomb_limit(self, params) -> float:
        """``mu N`` (force): the largest creep force of one wheel."""
        return self.mu * self.normal_load(params)

    @property
    def label(self) -> str:
        """``'linear'`` or ``'she:0.3'`` (the CLI spelling)."""
        return "linear" if not self.law.saturates else f"{self.law.name}:{self.mu:g}"

    @property
    def note(self) -> str:
        """One sentence for outputs: the law and ``mu`` (and whether ``mu`` was defaulted)."""
        if not self.law.saturates:
            return "linear creep (no Coulomb limit; the friction coefficient is not used)"
        tail = (" (default friction coefficient: none given)" if self.mu_defaulted else "") + (
            "" if self.normal_force is None else f"; mu N with the pair's N = {self.normal_force:.6g}")
        return f"creep law {self.law.name}, mu = {self.mu:g}{tail}"

    def to_dict(self) -> dict:
        """JSON-safe: ``{"law", "mu", "mu_defaulted", "parameters", "note"}``.

        ``mu`` (1) is a number, or ``None`` (JSON ``null``) where it is not finite, as
        :func:`dfhunt.results.to_jsonable` writes every non-finite float: for the linear law
        (which has no friction coefficient) and for a saturating law with ``mu = inf``
        (linear creep exactly).  ``law`` tells the two apart (a saturating law with
        ``mu: null`` means ``mu = inf``), and ``note`` says it in words.
        """
        from ...results import to_jsonable

        params = {k: v for k, v in self.law.parameters().items()}
        mu = to_jsonable(float(self.mu))
        return {"law": self.law.name, "mu": mu, "mu_defaulted": self.mu_defaulted,
                "parameters": to_jsonable(params), "note": self.note}


#: The report's model: linear creep.
LINEAR_CREEP = CreepModel(LinearCreep())


def creep_model(spec=None, mu: float | None = None) -> CreepModel:
    """The :class:`CreepModel` named by ``spec`` (what every ``creep=`` argument accepts).

    Parameters
    ----------
    spec : None, str, (str, float), CreepLaw, Block, callable or CreepModel
        ``None`` or ``"linear"``: linear creep (the report's model).  ``"LAW:MU"``
        (``"she:0.3"``, ``"polach:0.15"``), or ``"LAW"`` with ``mu`` below or the default
        :data:`DEFAULT_FRICTION_COEFFICIENT`; ``(LAW, MU)``; a :class:`CreepLaw`, a static
        Block or a callable ``S(u)`` (wrapped in :class:`FunctionCreepLaw`) with ``mu``.
    mu : float, optional
        Friction coefficient (1), > 0; ``inf`` gives linear creep exactly.

    Raises
    ------
    ValueError
        Unknown law, malformed ``"LAW:MU"``, ``mu`` not a positive number, or a friction
        coefficient given to a law that has none (``"linear:0.3"``, ``("linear", 0.3)``;
        ``mu = inf`` is accepted there, being linear creep too).
    """
    if isinstance(spec, CreepModel):
        if mu is not None:
            raise ValueError("pass `mu` either in the CreepModel or separately, not both.")
        return spec
    if spec is None:
        spec = "linear"
    if isinstance(spec, (tuple, list)):
        if len(spec) != 2:
            raise ValueError(f"`creep` as a pair must be (law, mu); got {spec!r}.")
        if mu is not None:
            raise ValueError("pass `mu` either in the (law, mu) pair or separately, not both.")
        spec, mu = spec
    if isinstance(spec, str):
        text = spec.strip()
        if ":" in text:
            if mu is not None:
                raise ValueError(f"`creep` {spec!r} already gives mu; do not pass `mu` as well.")
            name, _, value = text.partition(":")
            if ":" in value:
                raise ValueError(
                    f"creep model {spec!r}: 'LAW:MU' takes one friction coefficient; a law's own "
                    f"parameters go into the law, e.g. creep_model(Polach(k_A=0.5, k_S=0.2), "
                    f"mu=0.15) for Polach's reduction factors.")
            try:
                mu = float(value)
            except ValueError:
                raise ValueError(
                    f"creep model {spec!r}: {value!r} is not a friction coefficient; use LAW:MU, "
                    f"e.g. she:0.3 (laws: {', '.join(available_creep_laws())}).") from None
        else:
            name = text
        law = get_creep_law(name.strip())
    elif isinstance(spec, CreepLaw):
        law = spec
    elif isinstance(spec, Block) or callable(spec):
        law = FunctionCreepLaw(spec)
    else:
        raise ValueError(
            f"`creep` must be None, 'LAW:MU' (e.g. 'she:0.3'), (law, mu), a CreepLaw or a CreepModel; "
            f"got {type(spec).__name__}.")
    if not law.saturates:
        if mu is not None and not (isinstance(mu, numbers.Real) and mu == math.inf):
            shown = f"{mu:g}" if isinstance(mu, numbers.Real) else repr(mu)
            given, fix = ((f"creep model {spec!r}: ", f"use {law.name!r} alone, or a saturating law "
                           f"with mu, e.g. she:{shown}") if isinstance(spec, str) else
                          ("", f"drop mu, or use a saturating law with it, e.g. ('she', {shown})"))
            raise ValueError(
                f"{given}the {law.name!r} creep law has no friction coefficient (its forces never "
                f"saturate), so mu = {shown} would be ignored; {fix} (laws: "
                f"{', '.join(available_creep_laws())}).")
        return CreepModel(law)
    defaulted = mu is None
    value = DEFAULT_FRICTION_COEFFICIENT if defaulted else mu
    value = check_positive(value, "mu", "1", allow_inf=True)
    lo, hi = FRICTION_COEFFICIENT_RANGE
    if math.isfinite(value) and not lo <= value <= hi:
        raise ValueError(
            f"friction coefficient mu = {value:g} is outside its working range [{lo:g}, {hi:g}] "
            "(rail friction is about 0.05 wet to 0.5 dry); for linear creep use mu = inf or the "
            "'linear' law.")
    return CreepModel(law, value, defaulted)


def describe_creep(creep) -> dict:
    """``creep_model(creep).to_dict()``: what every result records of its creep model."""
    return creep_model(creep).to_dict()
