"""The results of the vector harmonic balance (:mod:`dfhunt.engine.vector_balance`).

:class:`BalanceSolution` holds one row per amplitude (the balance at given amplitudes, or the
perturbed balance at a parameter); :class:`BalanceCycles` every limit cycle at one parameter.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import ClassVar, Mapping

import numpy as np

from ..results import TabularResult, to_jsonable

__all__ = ["BalanceSolution", "BalanceCycles"]


@dataclass(frozen=True, repr=False)
class BalanceSolution(TabularResult):
    """First-harmonic balance of a :class:`~dfhunt.engine.vector_balance.VectorLoop`, one row per amplitude.

    Attributes
    ----------
    amplitude : ndarray
        ``Y`` (unit of state :attr:`~dfhunt.engine.vector_balance.VectorLoop.amplitude_index`).
    parameter : ndarray
        ``p`` of each row (NaN where not valid).
    frequency : ndarray
        ``omega`` (rad per time unit of ``A``).
    growth_rate : ndarray
        ``sigma``: 0 on a limit cycle; the perturbed balance's growth rate otherwise (1/time).
    growth_slope : ndarray
        ``d sigma/dY`` at fixed ``p`` (1/(time amplitude)): < 0 stable (module docstring).
    parameter_slope : ndarray
        ``dp/dY`` along the balance at ``sigma = 0`` (parameter unit per amplitude unit), from
        the converged Jacobian by the implicit function theorem; NaN where not valid and in a
        perturbed balance (fixed ``p``).
    stable : ndarray of bool
    valid : ndarray of bool
    reason : ndarray of str
        Why a row is not valid ('' if it is).
    residual : ndarray
        Relative residual of the balance (1).
    states : ndarray of complex, shape (N, n)
        Phasors ``X`` (``x = Re(X e^{j omega t})``), ``X_i = Y``.
    map_input : ndarray of complex, shape (N, k)
        ``V = C X``.
    units : Mapping[str, str]
    """

    amplitude: np.ndarray
    parameter: np.ndarray
    frequency: np.ndarray
    growth_rate: np.ndarray
    growth_slope: np.ndarray
    parameter_slope: np.ndarray
    stable: np.ndarray
    valid: np.ndarray
    reason: np.ndarray
    residual: np.ndarray
    states: np.ndarray = field(repr=False)
    map_input: np.ndarray = field(repr=False)
    units: Mapping[str, str] = field(default_factory=dict)

    no_plot_reason: ClassVar[str] = (
        "a balance is the raw per-amplitude solution; the results built on it plot it "
        "(e.g. a BifurcationDiagram with creep saturation)")
    _columns: ClassVar[tuple[str, ...]] = ("amplitude", "parameter", "frequency", "growth_rate",
                                           "growth_slope", "parameter_slope", "stable", "valid", "reason",
                                           "residual")

    def _metadata(self):
        return {"states": to_jsonable(self.states), "map_input": to_jsonable(self.map_input)}


@dataclass(frozen=True)
class BalanceCycles:
    """Every limit cycle at one parameter (result of :func:`~dfhunt.engine.vector_balance.balance_at_parameter`).

    Attributes
    ----------
    cycles : tuple of dict
        ``amplitude``, ``frequency``, ``stable``, ``growth_slope``, ``residual``,
        ``states`` (complex phasors ``X``), ``map_input`` (``V = C X``), by amplitude.
    parameter : float
    growth : BalanceSolution
        The perturbed balance on the amplitude grid (``growth_rate`` is ``sigma(Y)``).
    """

    cycles: tuple
    parameter: float
    growth: BalanceSolution = field(repr=False)

    def __len__(self):
        return len(self.cycles)
