"""The curves of a Nyquist picture of a loop: ``G(j omega)``, the ``-1/N(A)`` locus, the cycles.

A describing-function limit cycle sits where the plant's frequency response
``G(j omega)`` meets the locus ``-1/N(A)``.  :func:`nyquist_loci` samples both —
``G`` at each cycle's amplitude when the plant depends on the amplitude, ``N`` at
each cycle's frequency when the block depends on the frequency — and returns them,
with the cycles, as a :class:`NyquistLoci` result: what
:func:`dfhunt.plotting.nyquist.nyquist_plot` draws (the plot computes nothing).
:func:`~dfhunt.engine.limit_cycles.find_limit_cycles` stores the loci of the
grids it searched in :attr:`LimitCycles.loci <dfhunt.engine.limit_cycles.LimitCycles>`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Mapping

import numpy as np

from ..results import Result, to_jsonable
from .evaluator import DescribingFunctionEvaluator
from .plant import ParametricPlant

__all__ = ["NyquistLoci", "nyquist_loci"]


@dataclass(frozen=True, repr=False)
class NyquistLoci(Result):
    """``G(j omega)`` curves, ``-1/N`` loci and the limit cycles of one loop (result of :func:`nyquist_loci`).

    Attributes
    ----------
    omega : ndarray, shape (n_omega,)
        Frequencies of the ``G`` curves (rad/time of ``G``).
    plant_amplitude : ndarray, shape (k,)
        Amplitude at which each ``G`` curve is evaluated (block input unit); NaN for a
        plant that does not depend on the amplitude (then ``k = 1``).
    G : ndarray of complex, shape (k, n_omega)
        ``G(j omega; plant_amplitude[i])`` (plant output/input).
    amplitude : ndarray, shape (n_A,)
        Amplitudes of the loci (block input unit).
    locus_frequency : ndarray, shape (m,)
        Frequency at which each locus is evaluated (rad/time); NaN for a block that
        does not depend on the frequency (then ``m = 1``).
    N : ndarray of complex, shape (m, n_A)
        ``N(amplitude, locus_frequency[i])`` (block output/input); NaN outside the
        block's domain.
    cycle_amplitude, cycle_frequency : ndarray, shape (c,)
        The limit cycles (block input unit, rad/time).
    cycle_stable : ndarray of bool, shape (c,)
    cycle_response : ndarray of complex, shape (c,)
        ``G`` at each cycle (at its amplitude for an amplitude-dependent plant): the
        intersection point of the picture.
    units : Mapping[str, str]
    """

    omega: np.ndarray
    plant_amplitude: np.ndarray
    G: np.ndarray
    amplitude: np.ndarray
    locus_frequency: np.ndarray
    N: np.ndarray
    cycle_amplitude: np.ndarray
    cycle_frequency: np.ndarray
    cycle_stable: np.ndarray
    cycle_response: np.ndarray
    units: Mapping[str, str] = field(default_factory=dict)

    @property
    def parametric(self) -> bool:
        """The plant depends on the amplitude (one ``G`` curve per cycle)."""
        return bool(np.any(np.isfinite(self.plant_amplitude)))

    @property
    def frequency_dependent(self) -> bool:
        """The block depends on the frequency (one locus per cycle)."""
        return bool(np.any(np.isfinite(self.locus_frequency)))

    @property
    def minus_inverse_N(self) -> np.ndarray:
        """``-1/N`` of every locus, shape ``(m, n_A)``; NaN where ``N`` is 0 or not finite."""
        N = np.asarray(self.N, dtype=complex)
        ok = np.isfinite(N) & (N != 0)
        return np.where(ok, -1.0 / np.where(ok, N, 1.0), np.nan + 0j)

    def columns(self) -> dict:
        """A long table: one row per sample of every curve.

        ``curve`` is ``'G'`` or ``'-1/N'``, ``index`` the curve's number, ``parameter`` the
        fixed amplitude of a ``G`` curve or the fixed frequency of a locus (NaN when
        it does not apply), ``argument`` the frequency along ``G`` or the amplitude
        along a locus, ``value`` the complex point.
        """
        k, nw = self.G.shape
        m, na = self.N.shape
        return {
            "curve": np.array(["G"] * (k * nw) + ["-1/N"] * (m * na)),
            "index": np.concatenate([np.repeat(np.arange(k), nw), np.repeat(np.arange(m), na)]),
            "parameter": np.concatenate([np.repeat(self.plant_amplitude, nw),
                                         np.repeat(self.locus_frequency, na)]),
            "argument": np.concatenate([np.tile(self.omega, k), np.tile(self.amplitude, m)]),
            "value": np.concatenate([self.G.ravel(), self.minus_inverse_N.ravel()]),
        }

    def column_units(self) -> dict:
        u = self.units
        return {"curve": "", "index": "", "parameter": "amplitude (G) / rad/time (-1/N)",
                "argument": "rad/time (G) / amplitude (-1/N)", "value": "1"} | \
            {k: v for k, v in u.items() if k in ("curve", "index")}

    def to_dict(self) -> dict:
        """JSON-safe: every array (complex as ``{"real", "imag"}``) and ``units``."""
        names = ("omega", "plant_amplitude", "G", "amplitude", "locus_frequency", "N",
                 "cycle_amplitude", "cycle_frequency", "cycle_stable", "cycle_response")
        out = {k: to_jsonable(getattr(self, k)) for k in names}
        out["units"] = dict(self.units)
        return out

    def _repr_table(self):
        return None

    def _repr_fields(self):
        return [("G_curves", self.G.shape[0]), ("omega_points", self.omega.size),
                ("loci", self.N.shape[0]), ("amplitudes", self.amplitude.size),
                ("cycles", self.cycle_amplitude.size)]

    def plot(self, ax=None, **kwargs):
        """The Nyquist picture; see :func:`dfhunt.plotting.nyquist.nyquist_plot`."""
        from ..plotting.nyquist import nyquist_plot

        return nyquist_plot(self, ax=ax, **kwargs)


def nyquist_loci(plant, block, amplitudes, omega, *, cycle_amplitude=(), cycle_frequency=(),
                 cycle_stable=(), units=None) -> NyquistLoci:
    """Sample the curves of the Nyquist picture of the loop ``plant`` / ``block`` (vectorized).

    Parameters
    ----------
    plant : ParametricPlant or python-control LTI
    block : anything :class:`~dfhunt.engine.evaluator.DescribingFunctionEvaluator` accepts
    amplitudes : array_like
        Amplitudes of the ``-1/N`` locus (block input unit).
    omega : array_like
        Frequencies of the ``G`` curves (rad/time, > 0).
    cycle_amplitude, cycle_frequency, cycle_stable : array_like, optional
        The limit cycles to mark.  ``G`` is drawn at each cycle's amplitude for a plant
        that depends on the amplitude (at the middle amplitude without cycles) and the
        locus at each cycle's frequency for a frequency-dependent block (at the
        geometric mean frequency without cycles).
    units : mapping, optional

    Returns
    -------
    NyquistLoci

    Examples
    --------
    >>> import control, numpy as np
    >>> from dfhunt.nonlinearities import saturation
    >>> loci = nyquist_loci(control.tf(8, [1, 2, 2, 1]), saturation(1.0), [0.5, 2.0], [1.0, 2.0])
    >>> loci.G.shape, loci.minus_inverse_N.real.round(6).tolist()  # -1/N: -1 below the limit
    ((1, 2), [[-1.0, -1.642042]])
    """
    plant = plant if isinstance(plant, ParametricPlant) else ParametricPlant.from_lti(plant)
    df = DescribingFunctionEvaluator(block)
    A = np.asarray(amplitudes, dtype=float).ravel()
    w = np.asarray(omega, dtype=float).ravel()
    if A.size == 0 or w.size == 0:
        raise ValueError("`amplitudes` and `omega` must not be empty.")
    cA = np.asarray(cycle_amplitude, dtype=float).ravel()
    cw = np.asarray(cycle_frequency, dtype=float).ravel()
    cs = np.asarray(cycle_stable, dtype=bool).ravel()
    if not cA.size == cw.size == cs.size:
        raise ValueError(
            f"`cycle_amplitude`, `cycle_frequency` and `cycle_stable` must have one entry per "
            f"cycle; got {cA.size}, {cw.size} and {cs.size}."
        )
    num, _ = plant.polynomials(A[:1])
    if num.ndim > 1:  # amplitude-dependent plant: one curve per cycle
        pa = cA if cA.size else A[[A.size // 2]]
        G = plant.frequency_response(pa[:, None], w[None, :])
    else:
        pa = np.array([np.nan])
        G = plant.frequency_response(A[0], w)[None, :]
    if df.frequency_dependent:
        lw = cw if cw.size else np.array([np.sqrt(w[0] * w[-1])])
        N = df.evaluate(A[None, :], lw[:, None])
    else:
        lw = np.array([np.nan])
        N = np.asarray(df.evaluate(A), dtype=complex).reshape(1, -1)
    response = plant.frequency_response(cA, cw) if cA.size else np.zeros(0, dtype=complex)
    return NyquistLoci(
        omega=w, plant_amplitude=pa, G=np.asarray(G, dtype=complex), amplitude=A,
        locus_frequency=lw, N=np.asarray(N, dtype=complex), cycle_amplitude=cA,
        cycle_frequency=cw, cycle_stable=cs, cycle_response=np.asarray(response, dtype=complex),
        units=dict(units or {}),
    )
