"""Plotting: the only place that imports matplotlib (lazily, inside functions)."""
