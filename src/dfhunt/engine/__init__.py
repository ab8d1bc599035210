"""Generic describing-function engine: knows nothing about railways.

* :mod:`.block` — the :class:`Block` contract every nonlinearity implements;
* :mod:`.describing` — sinusoidal-input and dual-input describing functions;
* :mod:`.registry` — blocks registered through the ``dfhunt.nonlinearities`` entry points.
"""

from .block import Block, FunctionBlock
from .describing import (
    BlockEvaluationError,
    DescribingFunctionCurve,
    cycle_mean,
    describing_function,
    describing_function_curve,
    dual_input_describing_function,
)
from .registry import available_blocks, get_block, get_block_factory, register_block, unregister_block

__all__ = [
    "Block",
    "FunctionBlock",
    "BlockEvaluationError",
    "describing_function",
    "describing_function_curve",
    "DescribingFunctionCurve",
    "cycle_mean",
    "dual_input_describing_function",
    "available_blocks",
    "get_block",
    "get_block_factory",
    "register_block",
    "unregister_block",
]
