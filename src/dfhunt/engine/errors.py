"""Errors raised by the describing-function engine."""

from __future__ import annotations

__all__ = ["BlockEvaluationError"]


class BlockEvaluationError(ValueError):
    """A block produced non-finite output; the message names the block and the amplitude."""
