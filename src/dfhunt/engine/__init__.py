"""Generic describing-function engine: knows nothing about railways.

One module per concept (each imports only those listed before it):

* :mod:`.errors` — :class:`BlockEvaluationError`;
* :mod:`.rules` — Gauss-Legendre, Chebyshev and Legendre rules (cached);
* :mod:`.resolve` — a map resolved once in ``x``: its kinks and jumps located;
* :mod:`.quadrature` — the static SIDF and :func:`cycle_mean` on the resolved pieces;
* :mod:`.cycles` — memory blocks on their steady-state cycle, frequency-dependent blocks;
* :mod:`.numeric` — the method registry :data:`DF_METHODS` and the numeric route by kind of block;
* :mod:`.block` — the :class:`Block` contract every nonlinearity implements;
* :mod:`.dual_input` — the bias-plus-sinusoid describing function;
* :mod:`.curve` — ``N(A)`` on an amplitude grid as a result object;
* :mod:`.describing` — the facade :func:`describing_function` (block, callable or python-control);
* :mod:`.registry` — blocks registered through the ``dfhunt.nonlinearities`` entry points;
* :mod:`.plant` — :class:`ParametricPlant`, a SISO plant that may depend on the amplitude;
* :mod:`.evaluator` — :class:`DescribingFunctionEvaluator`, ``N(A, omega)`` of any block, vectorized;
* :mod:`.loci` — :class:`NyquistLoci`, the sampled ``G(j omega)`` and ``-1/N`` curves of a loop;
* :mod:`.limit_cycles` — :func:`find_limit_cycles`, intersections of ``G(j omega)`` with ``-1/N``;
* :mod:`.periodic` — periodic orbits: shooting, Floquet multipliers, continuation (a sub-package);
* :mod:`.vector_maps` — static vector maps ``phi: R^k -> R^k`` and their first harmonics;
* :mod:`.balance_results` — :class:`BalanceSolution`, :class:`BalanceCycles`, the vector balance's results;
* :mod:`.vector_balance` — first-harmonic balance of loops ``x' = A x + B phi(C x)``.

Code outside the engine imports from here (``from dfhunt.engine import ...``).
"""

from .block import Block, FunctionBlock, as_block
from .curve import DescribingFunctionCurve, describing_function_curve
from .describing import describing_function
from .dual_input import dual_input_describing_function
from .errors import BlockEvaluationError
from .evaluator import DescribingFunctionEvaluator
from .limit_cycles import LimitCycle, LimitCycles, find_limit_cycles
from .loci import NyquistLoci, nyquist_loci
from .numeric import DF_METHODS, first_harmonic, numeric_sidf
from .periodic import (
    OrbitBranch,
    PeriodicOrbit,
    continue_periodic_orbits,
    floquet_multipliers,
    monodromy_matrix,
    shoot_periodic_orbit,
    shoot_with_free_parameter,
)
from .plant import ParametricPlant
from .quadrature import cycle_mean
from .registry import (
    available_blocks,
    get_block,
    get_block_factory,
    refresh_blocks,
    register_block,
    unregister_block,
)
from .resolve import ResolvedMap, resolve_map
from .balance_results import BalanceCycles, BalanceSolution
from .vector_balance import (
    VectorLoop,
    balance_at_amplitudes,
    balance_at_parameter,
    perturbed_balance,
)
from .vector_maps import DiagonalMap, FunctionMap, RadialMap, VectorMap

__all__ = [
    "Block",
    "FunctionBlock",
    "as_block",
    "BlockEvaluationError",
    "describing_function",
    "describing_function_curve",
    "DescribingFunctionCurve",
    "cycle_mean",
    "dual_input_describing_function",
    "DF_METHODS",
    "first_harmonic",
    "numeric_sidf",
    "resolve_map",
    "ResolvedMap",
    "available_blocks",
    "get_block",
    "get_block_factory",
    "register_block",
    "unregister_block",
    "refresh_blocks",
    "ParametricPlant",
    "DescribingFunctionEvaluator",
    "LimitCycle",
    "LimitCycles",
    "find_limit_cycles",
    "NyquistLoci",
    "nyquist_loci",
    "PeriodicOrbit",
    "OrbitBranch",
    "shoot_periodic_orbit",
    "shoot_with_free_parameter",
    "continue_periodic_orbits",
    "monodromy_matrix",
    "floquet_multipliers",
    "VectorMap",
    "RadialMap",
    "DiagonalMap",
    "FunctionMap",
    "VectorLoop",
    "BalanceSolution",
    "BalanceCycles",
    "balance_at_amplitudes",
    "balance_at_parameter",
    "perturbed_balance",
]
