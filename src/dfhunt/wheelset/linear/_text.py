"""The sentence naming a linear-stability model and its stiffnesses (``model_description``)."""

from __future__ import annotations

import numpy as np

__all__ = ["describe_linear_model"]


def _span(x, spec=".6g") -> str:
    """A value, or a family's values as their range."""
    lo, hi = float(np.min(x)), float(np.max(x))
    return f"{lo:{spec}}" if lo == hi else f"{lo:{spec}} .. {hi:{spec}}"


def describe_linear_model(r) -> str:
    """One sentence naming the model of :class:`~dfhunt.wheelset.linear.LinearStability` ``r``
    and its stiffnesses.  On a linearised profile with a finite ``k_track`` both K_g are
    named: the profile's own (``2 W alpha / l`` on a cone, the README's 115.92 lbf/ft) and
    the series value the model uses, ``1/K_s = 1/K_g + 1/k_track``."""
    u, g = r.units, _span
    uk = u.get("lateral_stiffness", "")
    kg, ka = (f"K_{s} = {g(getattr(r, n))} {u.get(n, '')}" for s, n in
              (("g", "lateral_stiffness"), ("a", "yaw_stiffness")))
    if r.k_track is None or np.all(np.isinf(r.k_track)):
        own, track = kg, "rigid track"
    else:  # the profile's own K_g from the series value
        ks, kt = np.asarray(r.lateral_stiffness, float), np.asarray(r.k_track, float)
        with np.errstate(divide="ignore", invalid="ignore"):
            k_own = np.where(ks == 0.0, 0.0, ks * kt / (kt - ks))
        # 1/K_g = 1/K_s - 1/k_track loses every digit when the track dominates (K_s ~ k_track)
        lost = ~np.isfinite(k_own) | (np.abs(kt - ks) <= 1e-6 * np.abs(kt))
        if np.any(lost):
            own = f"K_g = {g(r.lateral_stiffness)} {uk}"
            track = (f"in series with k_track = {g(r.k_track, 'g')} {uk}, which dominates it: the "
                     "profile's own K_g is not recoverable from the series value")
        else:
            own = f"K_g = {g(k_own)} {uk}"
            track = (f"the profile's; {g(r.lateral_stiffness)} {uk} in series with "
                     f"k_track = {g(r.k_track, 'g')} {uk}")
    what = {
        "section-3-cone": f"report Section 3 cone, conicity {g(r.conicity, 'g')}, no gravitational "
                          "stiffness (K_g = K_a = 0)",
        "profile-linearised": f"profile {r.profile} linearised at y = 0: conicity "
                              f"{g(r.conicity)}, {own} ({track}), {ka}",
        "quasi-linear": f"cone of conicity {g(r.conicity, 'g')} with {kg} and {ka}",
    }
    return what[r.model]
