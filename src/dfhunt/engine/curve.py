"""The describing function of one block on an amplitude grid, as a result object."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import ClassVar, Mapping

import numpy as np

from .._validation import as_amplitudes, check_kwargs
from ..results import TabularResult
from .block import as_block

__all__ = ["DescribingFunctionCurve", "describing_function_curve"]


@dataclass(frozen=True, repr=False)
class DescribingFunctionCurve(TabularResult):
    """Result of :func:`describing_function_curve`: ``N(A)`` of one block on an amplitude grid.

    Attributes
    ----------
    amplitude : ndarray
        Input amplitudes ``A`` (block input unit), 1-D.
    N : ndarray of complex
        Describing function (output unit / input unit).
    omega : float or None
        Frequency (rad/s) for a frequency-dependent block, else None.
    block : str
        The block's name.
    kind : str
        Its ``describing_function_kind`` ('first-harmonic', 'cycle-mean', ...).
    method : str
        'auto', 'closed_form' or 'numeric'.
    units : Mapping[str, str]
        Unit of each column.
    """

    amplitude: np.ndarray
    N: np.ndarray
    omega: float | None
    block: str
    kind: str
    method: str
    units: Mapping[str, str] = field(default_factory=dict)

    _columns: ClassVar[tuple[str, ...]] = ("amplitude", "N")

    def plot(self, ax=None, **kwargs):
        """Plot Re N and Im N against A; see :func:`dfhunt.plotting.describing.describing_function_curve_plot`."""
        from ..plotting.describing import describing_function_curve_plot

        return describing_function_curve_plot(self, ax=ax, **kwargs)


def describing_function_curve(block_or_callable, amplitude, *, omega=None, method: str = "auto",
                              **kwargs) -> DescribingFunctionCurve:
    """``N(A)`` on an amplitude grid, as a result object (plot, JSON, CSV).

    Parameters
    ----------
    block_or_callable : Block or callable
        As for :func:`~dfhunt.engine.describing_function`.
    amplitude : array_like
        Amplitudes ``A >= 0`` (block input unit), flattened to 1-D.
    omega : float, optional
        Frequency (rad/s), for frequency-dependent blocks.
    method : {'auto', 'closed_form', 'numeric'}

    Examples
    --------
    >>> from dfhunt.nonlinearities import saturation
    >>> curve = describing_function_curve(saturation(1.0), [0.5, 2.0])
    >>> curve.N.real.round(6).tolist(), curve.units["N"]
    ([1.0, 0.608998], '1')
    """
    check_kwargs(kwargs, "describing_function_curve")
    block = as_block(block_or_callable)
    A = as_amplitudes(amplitude, "amplitude", block.units.get("input", "")).ravel()
    if omega is not None:
        omega = float(omega)
    N = block.describing_function(A, omega, method=method)
    u_in, u_out = block.units["input"], block.units["output"]
    if u_in == u_out:
        u_n = "1"
    elif u_in or u_out:
        u_n = f"{u_out or '1'}/{u_in or '1'}"
    else:
        u_n = ""
    return DescribingFunctionCurve(A, N, omega, block.name, block.describing_function_kind, method,
                                   {"amplitude": u_in, "N": u_n, "omega": "rad/s"})
