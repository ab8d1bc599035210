"""Former home of the plot handle, kept for code written against it: import from :mod:`.handle`."""

from __future__ import annotations

from .handle import PlotHandle, get_axes, one_or_many

__all__ = ["PlotHandle", "get_axes", "one_or_many"]
