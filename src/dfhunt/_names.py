"""Matching a user's name against the names on offer: case, and near misses.

No numpy here: the command line checks names with it before importing anything heavy.
"""

from __future__ import annotations

import difflib

__all__ = ["match_name", "did_you_mean"]


def match_name(name, choices):
    """The one of ``choices`` equal to ``name`` up to case, or None (none, or ambiguous).

    >>> match_name("S1002", ["s1002", "uic60"])
    's1002'
    >>> match_name("x", ["s1002"]) is None
    True
    """
    if not isinstance(name, str):
        return None
    if name in choices:
        return name
    same = [k for k in choices if isinstance(k, str) and k.casefold() == name.casefold()]
    return same[0] if len(same) == 1 else None


def did_you_mean(name, choices) -> str:
    """``" (did you mean 'x'?)"`` for the closest of ``choices`` to ``name``, or ``''``.

    Case, ``_`` and ``-`` are ignored in the comparison (``garg_base`` -> ``garg-base``).

    >>> did_you_mean("garg_base", ["garg-base", "law-brand"])
    " (did you mean 'garg-base'?)"
    >>> did_you_mean("xyz", ["garg-base"])
    ''
    """
    if not isinstance(name, str):
        return ""
    keys = [k for k in choices if isinstance(k, str)]

    def norm(s):
        return s.casefold().replace("_", "-")

    by_norm = {norm(k): k for k in keys}
    close = [norm(name)] if norm(name) in by_norm else difflib.get_close_matches(
        norm(name), list(by_norm), n=1, cutoff=0.75)
    return f" (did you mean {by_norm[close[0]]!r}?)" if close else ""

