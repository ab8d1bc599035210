"""Plots of wheel-rail geometry: profiles, contact tables (Delta_r, angles), equivalent conicity, fits."""

from __future__ import annotations

import numpy as np

from .._validation import check_choice
from .handle import PlotHandle, get_axes, one_or_many

__all__ = ["profile_plot", "contact_plot", "conicity_plot", "fit_plot", "CONTACT_LABELS",
           "patch_plot", "PATCH_LABELS"]

#: Axis labels of the columns of a ContactGeometry.
CONTACT_LABELS = {
    "delta_r": r"rolling-radius difference $\Delta r$",
    "r_right": "right rolling radius", "r_left": "left rolling radius",
    "contact_angle_right": "right contact angle", "contact_angle_left": "left contact angle",
    "y_wheel_right": "right contact point on wheel", "y_wheel_left": "left contact point on wheel",
    "y_rail_right": "right contact point on rail", "y_rail_left": "left contact point on rail",
    "roll": "wheelset roll",
}


#: Axis labels of the per-side quantities of a ContactPatches table.
PATCH_LABELS = {
    "normal_load": "normal load N", "A": "relative curvature A (rolling)",
    "B": "relative curvature B (lateral)", "a": "semi-axis a (rolling direction)",
    "b": "semi-axis b (lateral)", "p0": "maximum pressure p0", "approach": "approach",
    "f11": "creep coefficient f11 (longitudinal)", "f22": "creep coefficient f22 (lateral)",
    "f23": "creep coefficient f23 (lateral-spin)",
}


def patch_plot(patches, quantity: str = "a", ax=None, *, labels=None, **kwargs) -> PlotHandle:
    """Plot a per-side quantity of one or more :class:`~dfhunt.geometry.ContactPatches` against
    ``y``: right wheel solid, left dashed; rows without a Hertz patch are gaps."""
    patches = one_or_many(patches, "patch_valid", "patches")
    labels = _labels(labels, kwargs, len(patches))
    quantity = check_choice(quantity, {k: k for k in PATCH_LABELS}, "quantity")
    fig, ax = get_axes(ax)
    lines = []
    for i, p in enumerate(patches):
        lab = labels[i] if labels is not None else f"table {i + 1}"
        kwi = dict(kwargs)
        if np.size(p.y) < 2:  # a line through one point draws nothing: mark it
            kwi.setdefault("marker", "o")
        vr, vl = p.values[f"{quantity}_right"], p.values[f"{quantity}_left"]
        right = ax.plot(p.y, vr, label=_drawn_label(vr, f"{lab} (right)"), **kwi)
        kw = {**kwi, "color": right[0].get_color(), "ls": "--"}
        if "marker" in kw and np.size(p.y) < 2:
            kw["mfc"] = "none"
        lines += [right, ax.plot(p.y, vl, label=_drawn_label(vl, f"{lab} (left)"), **kw)]
        if not (np.isfinite(np.asarray(vr, float)).any() or np.isfinite(np.asarray(vl, float)).any()):
            lines.append(ax.text(0.02, 0.95 - 0.06 * i, f"{lab}: no finite {quantity} (nothing to draw)",
                                 transform=ax.transAxes, fontsize="small", va="top"))
    ax.set_xlabel("lateral displacement y [mm]")
    ax.set_ylabel(f"{PATCH_LABELS[quantity]} [{patches[0].units.get(quantity + '_right', '')}]")
    ax.grid(True, alpha=0.3)
    legend = ax.legend() if any(ln.get_label()[:1] != "_" for ln in ax.lines) else None
    return PlotHandle(lines, ax, fig, legend)


def _drawn_label(values, label: str) -> str:
    """``label``, or ``'_nolegend_'`` when ``values`` has no finite entry (nothing is drawn)."""
    return label if np.isfinite(np.asarray(values, dtype=float)).any() else "_nolegend_"


def _labels(labels, kwargs, n):
    """``labels`` or a single matplotlib ``label=`` (one curve) — never both."""
    if "label" in kwargs:
        if labels is not None:
            raise ValueError("give `labels` (one per curve) or `label`, not both.")
        labels = [kwargs.pop("label")] * n
    if labels is not None and len(labels) != n:
        raise ValueError(f"`labels` needs one entry per curve ({n}); got {len(labels)}.")
    return labels


def profile_plot(profiles, ax=None, *, labels=None, **kwargs) -> PlotHandle:
    """Draw one or more :class:`~dfhunt.geometry.profiles.ProfileData` (z against y, mm)."""
    profiles = one_or_many(profiles, "graph", "profiles")
    labels = _labels(labels, kwargs, len(profiles))
    fig, ax = get_axes(ax)
    lines = []
    for i, p in enumerate(profiles):
        lab = labels[i] if labels is not None else (p.name or p.kind)
        lines.append(ax.plot(p.y, p.z, label=lab, **kwargs))
    ax.set_xlabel("lateral coordinate y [mm] (negative: towards track centre)")
    ax.set_ylabel("height z [mm]")
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(True, alpha=0.3)
    leg = ax.legend()
    return PlotHandle(lines, ax, fig, leg)


def contact_plot(contacts, quantity: str = "delta_r", ax=None, *, labels=None, reference=None,
                 reference_label: str = "reference", mark_jumps: bool = True, **kwargs) -> PlotHandle:
    """Plot a column of one or more :class:`~dfhunt.geometry.contact.ContactGeometry` against ``y``.

    ``reference`` : optional ``(y, values)`` drawn as points (e.g. the EN 15302 reference Delta_r).
    Contact-point jumps are marked with vertical dotted lines when ``mark_jumps``.
    """
    contacts = one_or_many(contacts, "delta_r_table", "contacts")
    labels = _labels(labels, kwargs, len(contacts))
    quantity = check_choice(quantity, {k: k for k in CONTACT_LABELS}, "quantity")
    fig, ax = get_axes(ax)
    lines = []
    for i, c in enumerate(contacts):
        lab = labels[i] if labels is not None else f"{c.wheel_right} on {c.rail_right}"
        v = np.where(c.valid, getattr(c, quantity), np.nan)
        lines.append(ax.plot(c.y, v, label=lab, **kwargs))
        if mark_jumps:
            right = [j for j in c.jumps if j["side"] == "right"]
            for k, j in enumerate(right):  # one legend entry says what the dotted lines are
                ax.axvline(0.5 * (j["y_from"] + j["y_to"]), ls=":", lw=0.8,
                           color=lines[-1][0].get_color(),
                           label=f"{lab}: contact-point jumps (right wheel)" if k == 0 else None)
    if reference is not None:
        lines.append(ax.plot(reference[0], reference[1], ".", ms=3, color="k", label=reference_label))
    unit = contacts[0].units.get(quantity, "")
    ax.set_xlabel("lateral displacement y [mm]")
    ax.set_ylabel(f"{CONTACT_LABELS[quantity]} [{unit}]")
    ax.grid(True, alpha=0.3)
    leg = ax.legend()
    return PlotHandle(lines, ax, fig, leg)


def conicity_plot(results, ax=None, *, labels=None, reference=None,
                  reference_label: str = "EN 15302 reference", tolerance_band: bool = True,
                  **kwargs) -> PlotHandle:
    """Plot ``tan gamma_e`` against amplitude for one or more :class:`EquivalentConicity`.

    ``reference`` : optional ``(amplitude, tan_gamma_e)``; with ``tolerance_band`` the EN 15302
    acceptance band ``+-min(0.05, 0.5 ref)`` is shaded around it.
    """
    from ..geometry.conicity import en15302_tolerance

    results = one_or_many(results, "conicity", "results")
    labels = _labels(labels, kwargs, len(results))
    fig, ax = get_axes(ax)
    lines = []
    for i, r in enumerate(results):
        lab = labels[i] if labels is not None else f"{r.method} ({r.table.name})"
        lines.append(ax.plot(r.amplitude, np.where(r.valid, r.conicity, np.nan), label=lab, **kwargs))
    if reference is not None:
        a, ref = (np.asarray(v, dtype=float) for v in reference)
        if tolerance_band:
            tol = en15302_tolerance(ref)
            ax.fill_between(a, ref - tol, ref + tol, color="0.85", label="EN 15302 tolerance")
        lines.append(ax.plot(a, ref, "k.", ms=3, label=reference_label))
    ax.set_xlabel("amplitude [mm]")
    ax.set_ylabel(r"equivalent conicity $\tan\gamma_e$")
    ax.grid(True, alpha=0.3)
    leg = ax.legend()
    return PlotHandle(lines, ax, fig, leg)


def fit_plot(fit, ax=None, **kwargs) -> PlotHandle:
    """Residuals (rms, max) and design-matrix condition number against degree of a :class:`ProfileFit`."""
    fig, ax = get_axes(ax)
    l1 = ax.semilogy(fit.degrees, fit.rms_by_degree, "o-", label="rms residual [mm]", **kwargs)
    l2 = ax.semilogy(fit.degrees, fit.max_by_degree, "s-", label="max residual [mm]", **kwargs)
    ax2 = ax.twinx()
    l3 = ax2.semilogy(fit.degrees, fit.condition_by_degree, "k:", label="condition number")
    ax.axvline(fit.degree, color="0.5", lw=0.8)
    ax.set_xlabel(f"degree ({fit.basis} basis)")
    ax.set_ylabel("residual [mm]")
    ax2.set_ylabel("condition number")
    ax.grid(True, alpha=0.3)
    leg = ax.legend(handles=[l1[0], l2[0], l3[0]])
    return PlotHandle([l1, l2, l3], [[ax, ax2]], fig, leg)
