"""The block contract: what a nonlinearity must provide to join dfhunt.

A *block* is a single-input single-output nonlinearity.  Every dfhunt block
subclasses :class:`Block`, itself a :class:`control.DescribingFunctionNonlinearity`,
so :func:`control.describing_function`, :func:`control.describing_function_response`
and :func:`control.describing_function_plot` accept it directly.  The base class is bound
when python-control is imported, not before (:mod:`dfhunt.engine._control_base`): dfhunt
does not import python-control to define or use a block.
"""

from __future__ import annotations

import inspect
import math
from types import MappingProxyType

import numpy as np

from .._validation import as_amplitudes
from ._control_base import DescribingFunctionBase, rebase_on_import
from ..results import to_jsonable
from .contracts import checked_hook, spot_check_closed_form
from .numeric import DF_METHODS, in_chunks, numeric_sidf
from .resolve import resolve_map

__all__ = ["Block", "FunctionBlock", "as_block"]


@rebase_on_import
class Block(DescribingFunctionBase):
    """Base class of every dfhunt nonlinearity; its docstring is the contract for block authors.

    Like :class:`scipy.integrate.OdeSolver`, a block implements a few *hooks*
    (names starting with ``_``); the *public* methods validate, broadcast and
    check, then call the hooks, so no subclass can skip the checks.  The hooks a
    kind of block requires are defined here to raise :class:`NotImplementedError`
    naming what to implement, so a subclass that forgets one fails with that
    message, not with an ``AttributeError``.

    Kinds of block (and their required hooks)
    -----------------------------------------
    static (``memory = False``, ``frequency_dependent = False``)
        A map ``y = f(x)``.  Implement ``_map(x)``: vectorized, any shape in,
        same shape out, no Python loop.  ``block(x)`` evaluates it.
    memory (``memory = True``), e.g. hysteresis, backlash
        The output depends on the input's history.  Implement
        ``_initial_state(x0) -> state`` and ``_step(x, state) -> (y, state)``:
        one time step, elementwise over a batch (``x`` and the state arrays have
        the batch's shape; a state is an ndarray or a tuple of ndarrays).  The
        step must depend on the *order* of the inputs only (rate-independent:
        stepping a monotone stretch of input in more, finer samples must give
        the same state, as for relays, play/stop and Preisach operators).
        ``block(x)`` / ``block.response(x)`` treat the **last axis of x as
        time** and return the output sampled at the same instants, starting
        from the initial state (or ``initial_state=``); no hidden state is kept
        between calls, so a scalar ``block(x)`` is a one-sample waveform.
        (python-control's numerical path, ``try_method=False``, calls blocks
        one scalar at a time and so does not apply to dfhunt memory blocks;
        their ``describing_function`` method, which python-control uses by
        default, does.)
    frequency-dependent (``frequency_dependent = True``)
        A map ``y = f(x, xdot)`` of the input and its rate (e.g. a damper
        with a relief valve).  Implement ``_map_rate(x, xdot)``; use
        ``block.response(x, xdot)``; ``describing_function`` needs ``omega``
        (``x = A sin(omega t)``, ``xdot = A omega cos(omega t)``).

    Optional hooks
    --------------
    ``_describing_function(amplitude, omega)``
        Closed-form ``N(A)``.  Receives a 1-D float array of amplitudes that are
        ``> 0`` and inside the domain (and ``omega``: a 1-D array of the same
        length, or None); returns real or complex values of the same shape.
        Leave it undefined (``None``) to use the numeric engine.  A closed form
        is checked against the numeric engine in the test-suite.
    ``_breakpoints()``
        Input values ``>= 0`` where ``f(x)`` or ``f(-x)`` is non-smooth (kinks,
        jumps).  The numeric engine locates non-smooth points by itself, but
        declared ones are exact and free.  Default: none.
    ``_cycle_breakpoints(amplitude, omega)``
        Memory and frequency-dependent blocks: angles ``theta`` in ``[0, 2 pi)``
        of ``x = A sin(theta)`` where the steady-state output is non-smooth
        (switching instants), shape ``amplitude.shape + (k,)``; NaN for
        "none at this amplitude".  With them the full-cycle quadrature is exact
        to rounding at no extra cost.  Without them the engine finds them by
        refining the non-smooth segments of the cycle (also to rounding; 0.3-1 s
        per 1000 amplitudes instead of 10-20 ms).  For a memory block this
        assumes rate independence: stepping a monotone stretch of input through
        more samples gives the same state.
    ``_domain()``
        ``(lo, hi)``: input values for which the map is defined (default the
        whole line).  Amplitude ``A`` is admissible when ``[-A, A]`` lies in it.
    ``_slope_at_origin()``
        ``lim_{A -> 0} N(A)`` (used for ``A = 0``).  Default for a static block:
        the derivative at 0 of the odd part of the map, computed numerically;
        memory blocks must provide it to allow ``A = 0``.  ``inf`` means that
        ``N`` is unbounded at small amplitude (an ideal relay) and ``A = 0`` is refused.
    ``_numeric_describing_function(amplitude, omega)``
        Only for blocks whose "describing function" is *not* the first
        harmonic (set :attr:`describing_function_kind` accordingly, e.g.
        ``"cycle-mean"`` for a gain such as the report's ``K_a*``): the
        numeric route that the closed form is checked against.  Same arguments
        as ``_describing_function``.  Default: the first-harmonic engine.
    ``_small_amplitude_limit(omega)``
        Frequency-dependent blocks: ``lim_{A -> 0} N(A, omega)`` for an array of
        frequencies (used for ``A = 0``; default: :attr:`slope_at_origin`).
    ``_gauss_nodes()``
        Gauss-Legendre nodes per theta-segment on the static path (default
        None: chosen from the map's resolved Chebyshev degree).

    Attributes
    ----------
    name : str
        Label used in messages and in the registry.
    memory : bool
        True if the output depends on the input's history.
    frequency_dependent : bool
        True for maps of ``(x, xdot)``.
    describing_function_kind : str
        ``"first-harmonic"`` (the SIDF; default) or a documented alternative
        (``"cycle-mean"``, ``"first-harmonic-series"``) for gains the report
        defines differently.

    Examples
    --------
    A cubic spring, written as a block, without closed form:

    >>> import numpy as np
    >>> class Cubic(Block):
    ...     name = "cubic"
    ...     def _map(self, x):
    ...         return x**3
    >>> N = Cubic().describing_function([0.0, 2.0])   # A = 0 gives the slope at the origin
    >>> (N.real.round(12) + 0.0).tolist()               # 3/4 A^2
    [0.0, 3.0]
    """

    name: str = "block"
    memory: bool = False
    frequency_dependent: bool = False
    _units = MappingProxyType({"input": "", "output": ""})
    _describing_function = None
    _numeric_describing_function = None
    describing_function_kind: str = "first-harmonic"

    def __init_subclass__(cls, **kwargs):
        # every hook a subclass defines is checked on the way out (user code included: a
        # complex map, a missing state), whichever engine route calls it
        super().__init_subclass__(**kwargs)
        for hook in ("_map", "_map_rate", "_step", "_initial_state"):
            f = cls.__dict__.get(hook)
            if callable(f) and not getattr(f, "__dfhunt_checked__", False):
                setattr(cls, hook, checked_hook(hook, f))

    def __init__(self, *, name: str | None = None, units=None):
        super().__init__()
        if name is not None:
            self.name = str(name)
        if units is not None:
            self._units = MappingProxyType(_check_units(units))

    def map_unchecked(self, x):
        """The static map ``y = f(x)`` without the finiteness and domain checks of ``__call__``.

        For inner loops (an integrator's stages) whose inputs are finite and inside
        :attr:`domain` by construction; a memory or frequency-dependent block has no static
        map and raises ``TypeError``.
        """
        if self.memory or self.frequency_dependent:
            raise TypeError(f"block {self.name!r} has no static map (memory or frequency-dependent): "
                            "call it with its waveform instead.")
        return self._map(np.asarray(x, dtype=float))

    # -- required hooks (one set per kind of block) ----------------------------------
    def _map(self, x):
        """Static blocks: the output ``y = f(x)``, vectorized (any shape in, same shape out)."""
        raise NotImplementedError(self._missing_hook(
            "_map(self, x)", "a static block (memory = False, frequency_dependent = False)",
            "returning y = f(x) with the shape of x (vectorized, no Python loop)"))

    def _map_rate(self, x, xdot):
        """Frequency-dependent blocks: the output ``y = f(x, xdot)``, vectorized."""
        raise NotImplementedError(self._missing_hook(
            "_map_rate(self, x, xdot)", "a frequency-dependent block (frequency_dependent = True)",
            "returning y = f(x, xdot) with the broadcast shape of x and xdot"))

    def _initial_state(self, x0):
        """Memory blocks: the state before the first sample ``x0`` (an ndarray or tuple of them)."""
        raise NotImplementedError(self._missing_hook(
            "_initial_state(self, x0)", "a block with memory (memory = True)",
            "returning the state before the first input sample x0 (an ndarray of x0's shape or a "
            "tuple of them), together with _step(self, x, state) -> (y, state)"))

    def _step(self, x, state):
        """Memory blocks: one time step ``(x, state) -> (y, state)``, elementwise over a batch."""
        raise NotImplementedError(self._missing_hook(
            "_step(self, x, state)", "a block with memory (memory = True)",
            "returning (y, new_state) for one time step, elementwise over the batch x, together "
            "with _initial_state(self, x0)"))

    def _missing_hook(self, hook, kind, what):
        return (
            f"block {self.name!r} ({type(self).__name__}) does not implement the hook {hook}: "
            f"{kind} must define it, {what}. Static blocks implement _map(x); blocks with memory "
            "set memory = True and implement _initial_state and _step; frequency-dependent blocks "
            "set frequency_dependent = True and implement _map_rate(x, xdot). The docstring of "
            "dfhunt.engine.Block is the full contract."
        )

    # -- hooks with defaults ------------------------------------------------------
    def _breakpoints(self):
        return ()

    def _cycle_breakpoints(self, amplitude, omega):
        return None

    def _domain(self):
        return (-math.inf, math.inf)

    def _gauss_nodes(self):
        return None

    def _small_amplitude_limit(self, omega):
        return np.full(np.shape(omega), self.slope_at_origin, dtype=complex)

    def _slope_at_origin(self):
        if self.memory or self.frequency_dependent:
            return math.nan
        lo, hi = self.domain
        bp = self.breakpoints
        xref = float(bp[bp > 0][0]) if np.any(bp > 0) else 1.0
        xref = min(xref, hi, -lo)
        if not xref > 0:
            return math.nan
        res = resolve_map(lambda x: 0.5 * (self._map(x) - self._map(-x)), 0.0, xref)
        return res.slope_at_lo()

    # -- public properties -----------------------------------------------------------
    @property
    def units(self) -> dict:
        """``{'input': ..., 'output': ...}`` unit strings ('' when the caller's units)."""
        return dict(self._units)

    @property
    def has_closed_form(self) -> bool:
        """True when the block provides a closed-form describing function."""
        return self._describing_function is not None

    @property
    def breakpoints(self) -> np.ndarray:
        """Sorted 1-D array of input values ``>= 0`` where the map is non-smooth (input unit)."""
        bp = np.unique(np.asarray(self._breakpoints(), dtype=float).ravel())
        if bp.size and (not np.all(np.isfinite(bp)) or bp[0] < 0):
            raise ValueError(
                f"block {self.name!r} declares breakpoints {bp.tolist()}; they must be finite and "
                ">= 0 (declare |x| of each non-smooth point)."
            )
        return bp

    @property
    def domain(self) -> tuple[float, float]:
        """``(lo, hi)``: input values for which the block is defined (input unit)."""
        lo, hi = (float(v) for v in self._domain())
        if not lo < hi:
            raise ValueError(f"block {self.name!r} declares an empty domain ({lo}, {hi}).")
        return lo, hi

    @property
    def slope_at_origin(self) -> float:
        """Small-amplitude limit of ``N(A)`` (output unit / input unit)."""
        return float(self._slope_at_origin())

    def in_domain(self, amplitude) -> np.ndarray:
        """Boolean mask: amplitude ``A`` is admissible when ``[-A, A]`` lies in :attr:`domain`."""
        A = np.asarray(amplitude, dtype=float)
        lo, hi = self.domain
        return (-A >= lo) & (A <= hi)

    def _isstatic(self):  # python-control's hook
        return not (self.memory or self.frequency_dependent)

    # -- evaluation --------------------------------------------------------------------
    def __call__(self, x):
        """Output for input ``x``: the static map, or a memory block's waveform response.

        Static blocks: any shape in, same shape out.  Memory blocks: the last
        axis of ``x`` is time (see the class docstring).  Frequency-dependent
        blocks need the rate: use :meth:`response`.
        """
        return self.response(x)

    def response(self, x, xdot=None, *, initial_state=None):
        """Output of the block for the input ``x`` (and its rate ``xdot``).

        Parameters
        ----------
        x : array_like
            Input (input unit).  For memory blocks the last axis is time.
        xdot : array_like, optional
            Input rate (input unit / s), same shape as ``x``; required by
            frequency-dependent blocks, ignored by the others.
        initial_state : optional
            Memory blocks: state before the first sample (default: the block's
            ``_initial_state(x[..., 0])``).

        Returns
        -------
        ndarray
            Output (output unit), shape of ``x``.

        Raises
        ------
        ValueError
            Input outside :attr:`domain`, non-finite input or output.
        """
        xa = np.asarray(x, dtype=float)
        self._check_input(xa)
        if self.frequency_dependent:
            if xdot is None:
                raise ValueError(
                    f"block {self.name!r} depends on the input rate; call response(x, xdot)."
                )
            va = np.asarray(xdot, dtype=float)
            xa, va = np.broadcast_arrays(xa, va)
            y = np.asarray(self._map_rate(xa, va), dtype=float)
        elif self.memory:
            y = self._waveform(xa, initial_state)
        else:
            y = np.asarray(self._map(xa), dtype=float)
        if y.shape != xa.shape:
            raise ValueError(
                f"block {self.name!r} returned shape {y.shape} for input shape {xa.shape}; block "
                "maps must be vectorized (any shape in, same shape out)."
            )
        if y.size and not np.all(np.isfinite(y)):
            bad = xa[~np.isfinite(y)].ravel()[0]
            raise ValueError(f"block {self.name!r} produced non-finite output at input x = {bad!r}.")
        return y if y.ndim else y[()]

    def _waveform(self, x, initial_state):
        if x.ndim == 0:
            x = x[None]
            squeeze = True
        else:
            squeeze = False
        state = self._initial_state(x[..., 0]) if initial_state is None else initial_state
        y = np.empty_like(x)
        for j in range(x.shape[-1]):  # time steps, each vectorized over the batch
            y[..., j], state = self._step(x[..., j], state)
        return y[0] if squeeze else y

    def _check_input(self, xa):
        if xa.size and not np.all(np.isfinite(xa)):
            raise ValueError(f"input of block {self.name!r} must be finite; got {xa[~np.isfinite(xa)].ravel()[0]!r}.")
        lo, hi = self.domain
        if xa.size and (xa.min() < lo or xa.max() > hi):
            bad = xa[(xa < lo) | (xa > hi)].ravel()[0]
            raise ValueError(
                f"input x = {bad!r} is outside the domain [{lo}, {hi}] of block {self.name!r}; "
                "the block refuses to extrapolate."
            )

    # -- describing function -------------------------------------------------------------------
    def describing_function(self, amplitude, omega=None, *, method: str = "auto"):
        """Sinusoidal-input describing function ``N(A)`` (output unit / input unit).

        Parameters
        ----------
        amplitude : array_like
            ``A >= 0`` (input unit), any shape.
        omega : array_like, optional
            Frequency (rad/s), broadcast against ``amplitude``; required for
            frequency-dependent blocks.
        method : {'auto', 'closed_form', 'numeric'}
            'auto': the closed form if the block has one, else the numeric
            engine; 'closed_form': insist on it; 'numeric': always integrate
            (see :mod:`dfhunt.engine.numeric`).

        Returns
        -------
        ndarray of complex
            Broadcast shape of ``amplitude`` (and ``omega``); 0-d for a scalar.

        Raises
        ------
        ValueError
            Negative/NaN/inf amplitude; amplitude outside the validity domain
            (the message names the block, the amplitude and the domain);
            non-finite block output; missing ``omega`` for a frequency-dependent
            block; ``A = 0`` where ``N`` is unbounded; an unknown ``method``.
        """
        if method not in DF_METHODS:
            raise ValueError(f"`method` must be one of {sorted(DF_METHODS)}; got {method!r}.")
        closed = DF_METHODS[method](self)
        if method == "closed_form" and closed is None:
            raise ValueError(
                f"block {self.name!r} has no closed-form describing function; use method='numeric'."
            )
        unit = self._units.get("input", "")
        A = as_amplitudes(amplitude, "amplitude", unit)
        if self.frequency_dependent:
            if omega is None:
                raise ValueError(
                    f"block {self.name!r} is frequency-dependent: pass `omega` (rad/s) to "
                    "describing_function."
                )
        if omega is not None:
            W = np.asarray(omega, dtype=float)
            if W.size and (not np.all(np.isfinite(W)) or np.any(W <= 0)):
                bad = W[~(np.isfinite(W) & (W > 0))].ravel()[0]
                raise ValueError(f"`omega` must be finite and > 0 (rad/s); got {bad!r}.")
            A, W = np.broadcast_arrays(A, W)
        else:
            W = None
        shape = A.shape
        a = A.ravel()
        ok = self.in_domain(a)
        if not ok.all():
            bad = a[~ok][0]
            lo, hi = self.domain
            amax = min(hi, -lo)
            u = f" {unit}" if unit else ""
            raise ValueError(
                f"amplitude {bad!r}{u} is outside the validity domain of block {self.name!r}: "
                f"the input sweeps [-A, A], which must lie in the domain [{lo}, {hi}]; use "
                f"amplitudes <= {amax!r}{u}."
            )
        out = np.empty(a.shape, dtype=complex)
        pos = a > 0
        if (~pos).any() and self.frequency_dependent:
            s0 = np.asarray(self._small_amplitude_limit(W.ravel()[~pos]), dtype=complex)
            if not np.all(np.isfinite(s0)):
                raise ValueError(
                    f"the describing function of block {self.name!r} has no declared "
                    "small-amplitude limit (hook _small_amplitude_limit); pass amplitudes > 0."
                )
            out[~pos] = s0
        elif (~pos).any():
            s0 = self.slope_at_origin
            if not math.isfinite(s0):
                why = ("is unbounded as A -> 0" if math.isinf(s0)
                       else "has no declared small-amplitude limit")
                raise ValueError(
                    f"the describing function of block {self.name!r} {why}; pass amplitudes > 0."
                )
            out[~pos] = s0
        if pos.any():
            ap = a[pos]
            wp = None if W is None else W.ravel()[pos]
            if closed is not None:  # elementwise: in chunks, so memory does not grow with len(A)
                val = in_chunks(lambda a, w: closed(a, w if self.frequency_dependent else None), ap, wp)
                if val.shape != ap.shape:
                    val = np.broadcast_to(val, ap.shape)
                spot_check_closed_form(self, ap, wp, val)
            else:
                val = numeric_sidf(self, ap, wp)
            if not np.all(np.isfinite(val)):
                i = np.nonzero(~np.isfinite(val))[0][0]
                raise ValueError(
                    f"block {self.name!r} gave a non-finite describing function at amplitude "
                    f"{ap[i]!r}; check the block or restrict the amplitudes."
                )
            out[pos] = val
        return out.reshape(shape)

    def parameters(self) -> dict:
        """The block's construction parameters, read back from its attributes.

        Every argument of the class's ``__init__`` (except ``units`` and ``name``)
        that the instance stores under the same name; used by :meth:`to_dict`, so
        a saved result records exactly which nonlinearity it was computed with.
        """
        out = {}
        for pname in list(inspect.signature(type(self).__init__).parameters)[1:]:
            if pname in ("units", "name") or not hasattr(self, pname):
                continue
            out[pname] = getattr(self, pname)
        return out

    def to_dict(self) -> dict:
        """JSON-safe description: ``block`` (name), ``class``, ``parameters``, ``units``."""
        params = {k: (repr(float(v)) if isinstance(v, float) and math.isinf(v) else v)
                  for k, v in self.parameters().items()}  # JSON has no inf: 'inf' as in parameter sets
        return {"block": self.name, "class": type(self).__name__,
                "parameters": to_jsonable(params), "units": dict(self.units)}

    def __repr__(self):
        return f"<{type(self).__name__} {self.name!r}>"


def _check_units(units) -> dict:
    try:
        d = dict(units)
    except (TypeError, ValueError):
        raise ValueError(f"`units` must be a mapping with 'input' and 'output'; got {units!r}.") from None
    extra = set(d) - {"input", "output"}
    if extra:
        raise ValueError(f"`units` accepts only 'input' and 'output'; got extra keys {sorted(extra)}.")
    return {"input": str(d.get("input", "")), "output": str(d.get("output", ""))}


class FunctionBlock(Block):
    """A static block made from a plain vectorized callable ``f(x)``.

    Parameters
    ----------
    func : callable
        Vectorized map (any shape in, same shape out).
    name : str, optional
        Label (default: the function's ``__name__``).
    breakpoints : sequence of float, default ()
        Input values ``>= 0`` where ``f(x)`` or ``f(-x)`` is non-smooth (optional;
        the engine also finds them).
    domain : (float, float), default (-inf, inf)
        Inputs for which ``f`` is defined.
    units : mapping, optional
        ``{'input': ..., 'output': ...}``.

    Examples
    --------
    >>> import numpy as np
    >>> sat = FunctionBlock(lambda x: np.clip(x, -1, 1), name="sat", breakpoints=[1.0])
    >>> round(float(sat.describing_function(2.0).real), 12)
    0.608997781044
    """

    def __init__(self, func, *, name=None, breakpoints=(), domain=(-math.inf, math.inf), units=None):
        if not callable(func):
            raise ValueError(f"`func` must be callable; got {type(func).__name__}.")
        super().__init__(name=name if name is not None else getattr(func, "__name__", "function"),
                         units=units)
        self._func = func
        self._bp = () if breakpoints is None else tuple(float(b) for b in np.ravel(breakpoints))
        try:
            lo, hi = (float(v) for v in domain)
        except (TypeError, ValueError):
            raise ValueError(f"`domain` must be a pair (lo, hi); got {domain!r}.") from None
        self._dom = (lo, hi)
        self.breakpoints  # validate now  # noqa: B018
        self.domain  # noqa: B018

    def _map(self, x):
        return self._func(x)

    def _breakpoints(self):
        return self._bp

    def _domain(self):
        return self._dom


def as_block(obj, breakpoints=None, name=None) -> Block:
    """``obj`` itself if it is a :class:`Block`, else a :class:`FunctionBlock` wrapping the callable.

    Parameters
    ----------
    obj : Block or callable
        A block, or a vectorized static map ``f(x)``.
    breakpoints : sequence of float, optional
        For a callable: input values ``>= 0`` where ``f`` is non-smooth.
    name : str, optional
        For a callable: the name used in messages (default its ``__name__``).

    Raises
    ------
    ValueError
        ``obj`` is neither; or ``breakpoints``/``name`` given with a Block (it declares its own).

    Examples
    --------
    >>> import numpy as np
    >>> as_block(np.tanh)
    <FunctionBlock 'tanh'>
    """
    if isinstance(obj, Block):
        if breakpoints is not None or name is not None:
            raise ValueError(
                "`breakpoints` and `name` describe a plain callable; a Block declares its own. "
                "Drop them or pass the block's map as a function."
            )
        return obj
    if not callable(obj):
        raise ValueError(
            f"`block_or_callable` must be a dfhunt Block or a vectorized callable; got {type(obj).__name__}."
        )
    return FunctionBlock(obj, breakpoints=() if breakpoints is None else breakpoints,
                         name=name if name is not None else getattr(obj, "__name__", "function"))
