"""Plots of the report's critical-speed scheme (V_cr, alpha_e*, K_g*, K_a*, psi against Y1)."""

from __future__ import annotations

import numpy as np

from ._handle import PlotHandle, get_axes, one_or_many

__all__ = ["critical_speed_plot", "QUANTITY_LABELS"]

#: Curves with at most this many points are drawn with markers.
MARKER_LIMIT = 60

#: Axis labels of the columns of a CriticalSpeedCurve.
QUANTITY_LABELS = {
    "V_cr": "critical speed $V_{cr}$",
    "alpha_e": r"effective conicity $\alpha_e^*$",
    "K_g": r"gravitational stiffness DF $K_g^*$",
    "K_a": r"yaw gravitational stiffness DF $K_a^*$",
    "psi": r"yaw amplitude $\psi$",
    "frequency": r"hunting frequency $\omega$",
    "omega_k": r"kinematic frequency $\omega_k$",
    "F_g": "gravitational force $F_g$",
}


def critical_speed_plot(curves, quantity: str = "V_cr", ax=None, *, labels=None,
                        reference=None, reference_label: str = "report (printed)",
                        show_invalid: bool = True, **kwargs) -> PlotHandle:
    """Plot ``quantity`` against the limit-cycle amplitude ``Y1`` for one or more curves.

    Parameters
    ----------
    curves : CriticalSpeedCurve or sequence of them
    quantity : str, default 'V_cr'
        Any column of the curve (``V_cr``, ``alpha_e``, ``K_g``, ``K_a``, ``psi`` ...).
    ax : matplotlib Axes, optional
    labels : sequence of str, optional
        Legend labels (default: the curve's conicity variant).
    reference : (x, y) arrays, optional
        Points to overlay, e.g. the report's printed Appendix C table.
    show_invalid : bool, default True
        Mark rows flagged invalid (outside the profile's validity, negative
        squared frequency) with crosses at the bottom of the axes.

    Returns
    -------
    PlotHandle
    """
    curves = one_or_many(curves, "Y1", "curves", "CriticalSpeedCurve")
    if quantity not in curves[0].units:
        raise ValueError(
            f"unknown quantity {quantity!r}; available: {', '.join(k for k in curves[0].units if k not in ('valid', 'reason'))}"
        )
    fig, ax = get_axes(ax)
    lines = []
    for i, c in enumerate(curves):
        lab = labels[i] if labels is not None else f"{c.profile.name}, conicity DF: {c.conicity_df}"
        y = np.where(c.valid, getattr(c, quantity), np.nan)
        style = {"marker": "o", "ms": 3} if c.Y1.size <= MARKER_LIMIT else {}
        style.update(kwargs)
        (ln,) = ax.plot(c.Y1, y, label=lab, **style)
        lines.append([ln])
        if show_invalid and np.any(~c.valid):
            bad = c.Y1[~c.valid]
            mk = ax.plot(bad, np.zeros_like(bad), "x", color=ln.get_color(),
                         transform=ax.get_xaxis_transform(), clip_on=False,
                         label=f"invalid ({np.count_nonzero(~c.valid)} rows)")
            lines[-1] += mk
    if reference is not None:
        rx, ry = reference
        (ln,) = ax.plot(rx, ry, "k+", ms=8, label=reference_label)
        lines.append([ln])
    c0 = curves[0]
    ax.set_xlabel(f"amplitude $Y_1$ [{c0.units['Y1']}]")
    ax.set_ylabel(f"{QUANTITY_LABELS.get(quantity, quantity)} [{c0.units[quantity]}]")
    ax.grid(True, alpha=0.3)
    leg = ax.legend(fontsize="small")
    return PlotHandle(np.array(lines, dtype=object), np.array([[ax]]), fig, leg)
