"""Text renderings of study results: what the command line prints, in one place.

The results compute; this module only writes their numbers as text (no numerics).  The
``summary()`` / ``summary_text()`` methods of the results delegate here:

* :func:`report_text` — :class:`~dfhunt.studies.reproduction.ReportReproduction`
  (``dfhunt report``);
* :func:`diagram_text` — one bifurcation diagram (``dfhunt bifurcation``);
* :func:`profile_validity_note` — the sentence every command prints about a profile's validity.
"""

from __future__ import annotations

import numpy as np

__all__ = ["report_text", "diagram_text", "profile_validity_note"]


def _kmh(v, units) -> str:
    """``' (X km/h)'`` for a speed ``v`` in ``units``' speed unit (``''`` when not finite)."""
    if v is None or not np.isfinite(v):
        return ""
    return f" ({v * _kmh_factor(units):.1f} km/h)"


def profile_validity_note(profile, how: str = "use --max-amplitude") -> str:
    """A sentence stating the profile's validity interval (or that it has none, and ``how`` to give one)."""
    if np.isinf(profile.max_amplitude):
        return (f"profile {profile.name}: no validity interval given; the caller is responsible for "
                f"the amplitudes ({how})")
    return f"profile {profile.name}: valid for |y| <= {profile.max_amplitude:g} {profile.length_unit}"


def _kmh_factor(units) -> float:
    """km/h per unit of ``units``' speed unit (1 m/s = 3.6 km/h)."""
    return units.factor_to_si({"length": 1, "time": -1}) * 3.6


def _linear_lines(r) -> list[str]:
    """The Section 3 cone lines and the Hopf line of :func:`report_text`."""
    p, alpha = r.params, r.conicity
    L, T = p.units.length, p.units.time
    lin0, cone = r.linear["eigenvalues"], r.cone_with_gravity
    out = [f"Linear analysis, cone conicity {alpha:g} — report Section 3 model (no gravitational "
           "stiffness, K_g = K_a = 0):"]
    if lin0.stable_at_all_speeds:
        out.append("  stable at every speed")
    else:
        out += [f"  critical speed        {lin0.critical_speed:10.3f} {L}/{T}{_kmh(lin0.critical_speed, p.units)}",
                f"  oscillation frequency {lin0.oscillation_frequency:10.3f} rad/{T}   (imaginary eigenvalue)",
                f"  kinematic frequency   {lin0.kinematic_frequency:10.3f} rad/{T}   (V_cr / beta)",
                f"  eigenvalues, Routh-Hurwitz and the closed form agree to {r.linear_spread:.1e} (relative)"]
    if not cone.stable_at_all_speeds:
        out.append(
            f"  the same cone with its own gravitational stiffnesses (K_g = 2 W alpha / l = "
            f"{2 * p.W * alpha / p.l:.2f} {p.unit_of('k_y')}"
            + ("" if np.isinf(p.k_track) else
               f" in series with k_track = {p.k_track:g} {p.unit_of('k_track')}")
            + f", K_a = W l alpha = {p.W * p.l * alpha:.2f} {p.unit_of('k_psi')}; "
            f"`linear --profile cone:{alpha:g}`): {cone.critical_speed:.3f} {L}/{T}"
            f"{_kmh(cone.critical_speed, p.units)}, "
            f"omega_k = {cone.kinematic_frequency:.3f} rad/{T}"
            + (" — the report's text value \"184.26 ft/sec\" is this model, not a misprint"
               if p.name == "garg-base" and alpha == 0.05 else ""))
    if r.hopf.valid[0]:
        out.append(f"  the profile itself at vanishing amplitude (Hopf point, with its gravitational stiffness "
                   f"and series track): {r.hopf.V_cr[0]:.3f} {L}/{T}{_kmh(r.hopf.V_cr[0], p.units)} at "
                   f"{r.hopf.frequency[0]:.3f} rad/{T}")
    return out


def _curve_lines(r) -> list[str]:
    """The ``V_cr(Y1)`` table of :func:`report_text`: each DF's peak and lowest speed on the
    table's rows and, when rows are invalid, on the figures' grid; each invalid row's reason once."""
    L, T = r.params.units.length, r.params.units.time
    amps = next(iter(r.curves.values())).Y1
    out = [f"Describing-function critical speed V_cr(Y1), {amps.size} amplitudes "
           f"{amps.min():g} .. {amps.max():g} {L}:",
           f"  {'conicity DF':<12} {'peak V_cr':>26} {'at Y1':>8} {'lowest V_cr':>26} {'at Y1':>8}  invalid rows"]
    U = r.params.units
    invalid, figure_rows = {}, False
    for (v, c), fc in zip(r.curves.items(), r.fine_curves):
        for name, cc in ((v, c), ("  fig. grid", fc)):
            if cc is fc and not (np.count_nonzero(c.valid) < c.valid.size and np.any(cc.valid)):
                continue  # the figures' grid is shown when rows of the table are invalid
            try:
                (yp, vp), (ym, vm) = cc.peak, cc.minimum
                peak, low = f"{vp:10.3f} {L}/{T}{_kmh(vp, U)}", f"{vm:10.3f} {L}/{T}{_kmh(vm, U)}"
            except ValueError:
                yp = ym = float("nan")
                peak = low = "—"
            out.append(f"  {name:<12} {peak:>26} {yp:8.4g} {low:>26} {ym:8.4g}  "
                       f"{np.count_nonzero(~cc.valid)} of {cc.valid.size}")
            figure_rows = figure_rows or cc is fc
        for y, why in zip(c.Y1[~c.valid], c.reason[~c.valid]):
            invalid.setdefault(str(why), {}).setdefault(v, []).append(f"{y:g}")
    if figure_rows:
        out.append(f"  fig. grid: the DF above on the figures' {fc.Y1.size} amplitudes inside the validity")
    for why, by_df in invalid.items():  # each reason once, with the DFs and rows it applies to
        rows = {", ".join(ys) for ys in by_df.values()}
        if len(rows) == 1:
            dfs = "every conicity DF" if len(by_df) == len(r.curves) else ", ".join(by_df)
            out.append(f"      invalid ({dfs}), Y1 = {next(iter(rows))} {L}: {why}")
        else:
            out += [f"      invalid ({v}), Y1 = {', '.join(ys)} {L}: {why}" for v, ys in by_df.items()]
    return out


def report_text(r, assumptions=(), how_to_limit: str = "use --max-amplitude") -> str:
    """What ``dfhunt report`` prints about a :class:`~dfhunt.studies.reproduction.ReportReproduction`.

    ``assumptions``: sentences printed after the heading (``assumes: ...``), e.g. the ``r0``
    and ``l`` a wheel-rail pair implies; ``how_to_limit``: how the caller gives a profile a
    validity interval (the CLI's option by default).
    """
    p = r.params
    L, T = p.units.length, p.units.time
    lines = [f"dfhunt report — wheelset {p.name or 'custom'} ({p.units.name}: "
             f"{L}, {p.units.force}, {p.units.mass}, {T}); {profile_validity_note(r.profile, how_to_limit)}"]
    lines += [f"assumes: {s}" for s in assumptions]
    for blk in r.lateral_blocks:
        lines.append(f"flange contact: clearance {blk.clearance:g} {L}, stiffness {blk.stiffness:g} "
                     f"{p.unit_of('k_y')}, series track stiffness {blk.series_stiffness:g} {p.unit_of('k_y')}")
    lines += [""] + _linear_lines(r) + [""] + _curve_lines(r)
    c = r.appendix_c
    if c is not None and c["rows"]:
        lines += ["", f"Against the report's Appendix C output (conicity DF 'report', A4 corrected per errata 8): "
                      f"max |dV_cr|/V_cr = {c['max_rel']:.1e} over {c['rows']} printed rows with Y1 <= "
                      f"{c['up_to']:g} {L}"]
    return "\n".join(lines)


def diagram_text(d, params, creep_note: str) -> str:
    """What ``dfhunt bifurcation`` prints about one :class:`~dfhunt.wheelset.BifurcationDiagram`:
    its Hopf point, folds, lowest speed, where the balance ended, regimes and speed table."""
    out = []
    L, T = params.units.length, params.units.time
    U = params.units
    folds = ", ".join(f"{f.kind} {f.speed:.4f} {L}/{T}{_kmh(f.speed, U)} at Y = {f.amplitude:.5g} {L}"
                      for f in d.folds if getattr(f, "resolved", None) is not False)
    unresolved = [f for f in d.folds if getattr(f, "resolved", None) is False]
    if unresolved:
        folds = (folds or "none resolved") + (
            f" (and {len(unresolved)} not resolved by the contact table, at "
            f"{', '.join(f'{f.speed:.2f}' for f in unresolved)} {L}/{T}: summary.json says why)")
    out.append(f"{d.conicity_df}: Hopf {d.hopf_speed:.4f} {L}/{T}{_kmh(d.hopf_speed, U)} ({d.hopf_kind}"
               + (f"; not resolved by the contact table: {d.hopf_resolution}" if d.hopf_resolved is False else "")
               + "); "
               f"folds: {folds or 'none'}; lowest speed with a limit cycle {d.lowest_speed:.4f} {L}/{T}"
               f"{_kmh(d.lowest_speed, U)} "
               f"({d.lowest_speed_at}, Y = {d.lowest_speed_amplitude:.5g} {L}); {creep_note}")
    end = d.balance_end
    if end is not None:
        out.append(f"  note: the harmonic balance ends inside the validity at Y = {end['amplitude']:.5g} "
                   f"{L} (V = {end['speed']:.2f} {L}/{T}, grid-dependent: where the computation "
                   f"stopped, not a speed of the wheelset): {end['reason']}; the ranges beyond "
                   "it are undetermined")
    for r in d.regimes:
        to = f"{r['to']:.4f}" if r["to"] != float("inf") else "inf"
        centre = "stable" if r["centre_stable"] else "unstable"
        kmh = (f" ({r['from'] * _kmh_factor(U):.1f} .. "
               f"{'inf' if to == 'inf' else format(r['to'] * _kmh_factor(U), '.1f')} km/h)")
        table = "; ".join(f"{q['regime']} {q['from']:.2f} .. {q['to']:.2f}" for q in r.get("on_table", ()))
        out.append(f"  {r['from']:.4f} .. {to} {L}/{T}{kmh}: {r['regime']} (centre {centre}): "
                   f"{r['description']}" + (f" (on the table: {table} {L}/{T})" if table else ""))
    for row in d.speed_table:
        out.append(f"  V = {row['speed']:g} {L}/{T}{_kmh(row['speed'], U)}: {row['verdict']}")
    return "\n".join(out)
