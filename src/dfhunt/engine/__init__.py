"""Generic describing-function engine: knows nothing about railways."""
