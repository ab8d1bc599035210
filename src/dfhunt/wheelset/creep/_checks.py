"""The contract of a creep law checked where it is cheap: real, finite, non-negative, bounded."""

from __future__ import annotations

import numpy as np

__all__ = ["check_creep_law", "CHECK_U"]

#: Normalised creep forces ``u`` at which :func:`check_creep_law` samples a law.
CHECK_U = np.array([1e-3, 0.05, 0.2, 0.5, 1.0, 2.0, 3.0, 5.0, 10.0, 100.0, 1e4, 1e8])


def check_creep_law(law) -> None:
    """Refuse a creep law that breaks the contract where it can be checked cheaply.

    On a fixed sample of ``u`` from 1e-3 to 1e8: ``S(u)`` must be real and finite, ``>= 0``
    (the creep force opposes the creepage: a negative ``S`` would feed energy in), and, for a
    saturating law, ``<= 1`` (the Coulomb limit ``mu N``, up to 1e-9): an unbounded law is no
    saturation.  ``ValueError`` names the law, the ``u`` and the value.
    """
    raw = law._force(CHECK_U.copy())
    if np.iscomplexobj(raw):
        raise ValueError(f"creep law {law.name!r} returned complex values (dtype {np.asarray(raw).dtype}); "
                         "S(u) is real: return the real part explicitly if that is meant.")
    S = np.asarray(raw, dtype=float)
    if S.shape != CHECK_U.shape:
        raise ValueError(f"creep law {law.name!r} returned shape {S.shape} for {CHECK_U.shape}; S(u) "
                         "must be vectorized (same shape out).")
    for bad, why in ((~np.isfinite(S), "is not finite"),
                     (S < 0, "is negative: a creep force opposes the creepage, S(u) >= 0 for u >= 0"),
                     ((S > 1 + 1e-9) if law.saturates else np.zeros(S.shape, bool),
                      "exceeds 1, the Coulomb limit mu N: a saturating law is bounded by it")):
        if bad.any():
            i = int(np.flatnonzero(bad)[0])
            raise ValueError(f"creep law {law.name!r}: S({CHECK_U[i]:g}) = {S[i]!r} {why}.")
