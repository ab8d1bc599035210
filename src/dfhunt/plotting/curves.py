"""Plots of the report's critical-speed scheme (V_cr, alpha_e*, K_g*, K_a*, psi against Y1)."""

from __future__ import annotations

import numpy as np

from .._validation import check_choice
from .handle import PlotHandle, get_axes, one_or_many, wrap_title

__all__ = ["critical_speed_plot", "speed_at_amplitude_plot", "QUANTITY_LABELS",
           "CONICITY_INDEPENDENT", "CURVE_STYLES"]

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

#: Columns of a CriticalSpeedCurve that do not depend on the conicity describing function
#: (the gravitational terms and the extra lateral blocks): curves that differ only in it
#: coincide there, and the plot says so instead of hiding one line under the other.
CONICITY_INDEPENDENT = {
    "K_g": r"$K_g^*$", "K_a": r"$K_a^*$", "F_g": r"$F_g$", "K_f": r"$K_f^*$", "omega_g": r"$\omega_g$",
}

#: Line styles of successive curves, so that curves drawn on top of each other stay visible.
CURVE_STYLES = ("-", "--", "-.", ":")
#: A legend with a label longer than this (characters) goes below the axes, off the curves.
LEGEND_INSIDE_CHARS = 48


def _common_setting(results) -> str:
    settings = {r.setting for r in results}
    return settings.pop() if len(settings) == 1 else ""


def _same(a, b) -> bool:
    return a.shape == b.shape and bool(np.array_equal(a, b, equal_nan=True))


def critical_speed_plot(curves, quantity: str = "V_cr", ax=None, *, labels=None,
                        reference=None, reference_label: str = "report (printed)",
                        show_invalid: bool = True, levels=(), marks=(), title=None,
                        **kwargs) -> PlotHandle:
    """Plot ``quantity`` against the limit-cycle amplitude ``Y1`` for one or more curves.

    Successive curves get distinct line styles (:data:`CURVE_STYLES`).  Curves whose
    values coincide exactly are drawn once, labelled with all their conicity
    describing functions and, for a quantity of :data:`CONICITY_INDEPENDENT`, the
    reason (it does not depend on the conicity describing function).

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
    levels : sequence of (value, label), optional
        Horizontal reference lines (unit of ``quantity``) with their legend labels, e.g.
        the linear critical speed of a cone.
    marks : sequence of (Y1, value, label), optional
        Points to mark (open circles, labelled in the legend), e.g. the curve's limit at
        ``Y1 -> 0``.
    title : str, optional
        Default: the curves' common :attr:`~dfhunt.results.Result.setting` (preset,
        profile, flange).

    Returns
    -------
    PlotHandle
        ``axes`` shape ``(1, 1)``.
    """
    curves = one_or_many(curves, "Y1", "curves", "CriticalSpeedCurve")
    quantity = check_choice(quantity, {k: k for k in curves[0].units if k not in ("valid", "reason")}, "quantity")
    if labels is not None and len(labels) != len(curves):
        raise ValueError(f"`labels` has {len(labels)} entries for {len(curves)} curves.")
    fig, ax = get_axes(ax)
    drawn = []   # [(Y1, values, [indices of the curves drawn by this line])]
    for i, c in enumerate(curves):
        y = np.where(c.valid, getattr(c, quantity), np.nan)
        twin = next((d for d in drawn if _same(d[0], c.Y1) and _same(d[1], y)), None)
        if twin is not None:
            twin[2].append(i)
        else:
            drawn.append((c.Y1, y, [i]))
    common = _common_setting(curves)
    lines = []
    for k, (x, y, members) in enumerate(drawn):
        c = curves[members[0]]
        if labels is not None:
            lab = " = ".join(labels[i] for i in members)
        else:
            lab = ("" if common else f"{c.setting}, ") + "conicity DF: " + \
                " = ".join(curves[i].conicity_df for i in members)
        if len(members) > 1:
            why = (f": {CONICITY_INDEPENDENT[quantity]} does not depend on the conicity DF"
                   if quantity in CONICITY_INDEPENDENT else "")
            lab += f" (identical{why})"
        style = {"marker": "o", "ms": 3} if c.Y1.size <= MARKER_LIMIT else {}
        style["ls"] = CURVE_STYLES[k % len(CURVE_STYLES)]
        style.update(kwargs)
        (ln,) = ax.plot(x, y, label=lab, **style)
        lines.append(ln)
        if show_invalid and np.any(~c.valid):
            bad = c.Y1[~c.valid]
            lines += ax.plot(bad, np.zeros_like(bad), "x", color=ln.get_color(),
                             transform=ax.get_xaxis_transform(), clip_on=False,
                             label=f"invalid ({np.count_nonzero(~c.valid)} rows)")
    for n, (value, lab) in enumerate(levels):
        lines.append(ax.axhline(value, color="0.4", lw=1, ls=("--", ":", "-.")[n % 3], label=lab))
    for x, value, lab in marks:
        lines += ax.plot([x], [value], "o", color="k", mfc="white", ms=6, zorder=5, ls="none",
                         label=lab)
    if reference is not None:
        rx, ry = reference
        lines += ax.plot(rx, ry, "k+", ms=8, label=reference_label)
    c0 = curves[0]
    ax.set_xlabel(f"amplitude $Y_1$ [{c0.units['Y1']}]")
    ax.set_ylabel(f"{QUANTITY_LABELS.get(quantity, quantity)} [{c0.units[quantity]}]")
    ax.grid(True, alpha=0.3)
    text = common if title is None else title
    if text:
        ax.set_title(wrap_title(text), fontsize=10)
    longest = max((len(a.get_label()) for a in lines if not a.get_label().startswith("_")), default=0)
    if longest > LEGEND_INSIDE_CHARS:  # long explanations: below the axes, off the curves
        leg = ax.legend(fontsize="small", loc="upper left", bbox_to_anchor=(0.0, -0.14))
    else:
        leg = ax.legend(fontsize="small")
    return PlotHandle(lines, ax, fig, leg)


def speed_at_amplitude_plot(result, ax=None, *, label=None, **kwargs) -> PlotHandle:
    """The speed ``V(Y)`` at which a cycle of amplitude ``Y`` exists, against ``Y``.

    Parameters
    ----------
    result : CriticalSpeedAtAmplitude
        Its valid rows (flattened) are drawn in amplitude order.
    ax : matplotlib Axes, optional
    label : str, optional
        Legend label (default: the route and conicity describing function).
    **kwargs
        Passed to ``Axes.plot``.

    Returns
    -------
    PlotHandle
    """
    fig, ax = get_axes(ax)
    Y = np.ravel(result.amplitude)
    V = np.where(np.ravel(result.valid), np.ravel(result.speed), np.nan)
    order = np.argsort(Y, kind="stable")
    style = {"marker": "o", "ms": 3} if Y.size <= MARKER_LIMIT else {}
    style.update(kwargs)
    lab = label if label is not None else f"{result.method}, conicity DF: {result.conicity_df}"
    lines = ax.plot(Y[order], V[order], label=lab, **style)
    u = result.units
    ax.set_xlabel(f"amplitude Y [{u.get('amplitude', '')}]")
    ax.set_ylabel(f"speed V(Y) [{u.get('speed', '')}]")
    ax.grid(True, alpha=0.3)
    if result.setting:
        ax.set_title(wrap_title(result.setting), fontsize=10)
    leg = ax.legend(fontsize="small")
    return PlotHandle(lines, ax, fig, leg)
