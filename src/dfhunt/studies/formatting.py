"""Text renderings of study results: what the command line prints, in one place.

The results compute; this module only writes their numbers as text (no numerics).  The
``summary()`` / ``summary_text()`` methods of the results delegate here:

* :func:`report_text` — :class:`~dfhunt.studies.reproduction.ReportReproduction`
  (``dfhunt report``);
* :func:`diagram_text` — one bifurcation diagram, and :func:`bifurcation_text` — a
  :class:`~dfhunt.studies.BifurcationAnalysis` (``dfhunt bifurcation``);
* :func:`orbit_text` — an :class:`~dfhunt.studies.OrbitAnalysis` (``dfhunt orbit``);
* :func:`study_text` — a :class:`~dfhunt.studies.ParameterStudy` (``dfhunt study``);
* :func:`with_creep_line` — a CSV with its saturated creep law under the units line;
* :func:`table_text` — columns as an aligned text table with a units row;
* :func:`assessment_text` — :class:`~dfhunt.studies.StabilityAssessment` (``dfhunt assess``);
* :func:`fleet_text` — :class:`~dfhunt.studies.FleetResult` (``dfhunt fleet``);
* :func:`profile_validity_note` — the sentence every command prints about a profile's validity;
* :func:`units_note` — the sentence stating the units a caller gave and how they were converted.
"""

from __future__ import annotations

import math
from typing import Mapping

import numpy as np

from ..units import LENGTH_UNITS, length_factor
from ..wheelset.diagram import BALANCE_END_AT

__all__ = ["report_text", "diagram_text", "bifurcation_text", "orbit_text", "study_text", "with_creep_line",
           "table_text",
           "profile_validity_note", "units_note",
           "assessment_text", "fleet_text", "KIND_MEANINGS", "UNRESOLVED_MARK",
           "vehicle_analysis_text", "vehicle_exact_text", "vehicle_cycles_text", "vehicle_orbits_text",
           "vehicle_study_text"]

_TO_MM = {u: length_factor(u, "mm") for u in LENGTH_UNITS}
#: km/h per unit of speed, for the summary (1 m/s = 3.6 km/h).
_KMH = {f"{u}/s": length_factor(u, "m") * 3.6 for u in ("ft", "m")}
#: What the kind of the Hopf bifurcation means for the running.
KIND_MEANINGS = {
    "supercritical": "supercritical: small stable hunting cycles grow out of it",
    "subcritical": "subcritical: unstable cycles exist below it, hunting jumps in at a finite amplitude",
    "disputed": "the conicity describing functions disagree on its kind (see each one's hopf_kind)",
    "undetermined": "its kind is undetermined: no cycle was found at the first amplitude above 0, so "
                    "the slope of V(Y) there is unknown",
}


#: The mark of a speed at a fold the contact table does not resolve (summary table).
UNRESOLVED_MARK = "*"
_FLAG_WORDS = {False: "", True: f" ({UNRESOLVED_MARK} a fold the contact table does not resolve)"}


def _flagged(text: str, row: dict, key: str) -> str:
    """A cell of the summary table, marked when its speed is at a fold the table does not resolve."""
    base = "fold_speed" if key.startswith("fold_") else "lowest_speed"
    return text + UNRESOLVED_MARK if row.get(f"{base}_resolved") is False else text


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


def bifurcation_text(a) -> str:
    """What ``dfhunt bifurcation`` prints about a :class:`~dfhunt.studies.BifurcationAnalysis`:
    its assumptions, the units converted, then :func:`diagram_text` of every diagram."""
    lines = [f"assumes: {sentence}" for sentence in a.assumptions]
    if a.converted:
        lines.append(units_note(a.converted))
    lines += [diagram_text(d, a.params, a.creep.note) for d in a.diagrams]
    return "\n".join(lines)


def orbit_text(a) -> str:
    """What ``dfhunt orbit`` prints about an :class:`~dfhunt.studies.OrbitAnalysis`: a heading
    with the note, the orbits' table (the speed in km/h too), the verdict at each speed (or
    along the branch), the guesses that failed and why a branch ended."""
    L, T = a.params.units.length, a.params.units.time
    source = ("both describing functions" if a.conicity_df == "both"
              else f"the '{a.conicity_df}' describing function")
    out = [f"# {len(a.orbits)} periodic orbit(s); {a.note}; started from {source}\n"]
    if a.orbits:
        cols = {k: [getattr(o, k) for o in a.orbits] for k in a.columns()}
        units = dict(a.orbits[0].units)
        kmh = _kmh_factor(a.params.units)  # the speed in km/h too (the text table only)
        cols = {"speed": cols["speed"], "speed_km_h": [v * kmh for v in cols["speed"]],
                **{k: v for k, v in cols.items() if k != "speed"}}
        units["speed_km_h"] = "km/h"
        out.append(table_text(cols, units))
    for v in a.verdicts:
        centre = "stable" if v["centre_stable"] else "unstable"
        vc = v["centre_critical_speed"]
        crit = (f"linear critical speed {vc:.3f} {L}/{T}" if vc == vc
                else "no linear critical speed: centred conicity <= 0")
        si = a.params.units.factor_to_si({"length": 1, "time": -1})
        speed = f"{v['speed']:g} {a.params.units.unit({'length': 1, 'time': -1})} ({v['speed'] * si * 3.6:.1f} km/h)"
        out.append(f"# V = {speed}: centred wheelset linearly {centre} ({crit}, "
                   f"rigid track); verdict: {v['verdict']}\n")
    if a.branch_verdict is not None:
        out.append(f"# {a.branch_verdict['verdict']}\n")
    out += [f"# not converged: {f}\n" for f in a.failures]
    if a.branch is not None:
        out += [f"# continuation ended: {r}\n" for r in a.branch.stop_reasons]
    return "".join(out)


#: Columns of the ``dfhunt study`` text table (after the varied values).
STUDY_TABLE_KEYS = ("hopf_speed", "fold_speed", "fold_amplitude", "lowest_speed", "lowest_speed_at")


def study_text(study) -> str:
    """What ``dfhunt study`` prints about a :class:`~dfhunt.studies.ParameterStudy`: a heading,
    its assumptions, the table (the speeds also in km/h; with saturated creep where the fold
    speed is) and each member's balance-end note."""
    from .parameter_studies import ROW_KEYS

    params, creep = study.params, study.creep
    saturates = creep is not None and creep.law.saturates
    L, T = params.units.length, params.units.time
    out = [f"# {len(study)} wheelset(s) of {params.name or 'custom'} on {getattr(study.profile, 'name', '')}, "
           f"{study.conicity_df} conicity DF, {study.method}" + (f", {creep.note}" if saturates else "")
           + f"; speeds in {L}/{T}, amplitudes in {L}\n"]
    out += [f"# {sentence}\n" for sentence in study.assumptions]
    cols = {n: np.ravel(study.values(n)) for n in study.varied}
    # with saturated creep, where the fold speed is (or why there is none: 'balance end')
    keys = STUDY_TABLE_KEYS if not saturates else STUDY_TABLE_KEYS[:3] + ("fold_at",) + STUDY_TABLE_KEYS[3:]
    cols.update({k: np.ravel(getattr(study, k)) for k in keys})
    units = {k: study.units.get(k, "") for k in list(cols) + list(ROW_KEYS)}
    kmh = _kmh_factor(params.units)  # the speeds in km/h too, after the columns (the text table only)
    for k in ("hopf_speed", "fold_speed", "lowest_speed"):
        cols[f"{k}_km_h"], units[f"{k}_km_h"] = np.asarray(cols[k], dtype=float) * kmh, "km/h"
    out.append(table_text(cols, units))
    for row in study.rows:  # a harmonic balance that stopped short of the validity says so
        if "balance_end_amplitude" in row:
            values = ", ".join(f"{n}={v:g}" for n, v in row["values"].items())
            out.append(f"# {values}: {row['balance_end_note']}\n")
    return "".join(out)


def with_creep_line(text: str, note: str) -> str:
    """A result's CSV ``text`` with ``# creep: <note>`` (a saturated creep law's
    :attr:`~dfhunt.wheelset.creep.CreepModel.note`) after its ``# units:`` line."""
    cut = text.index("\n") + 1
    return text[:cut] + f"# creep: {note}\n" + text[cut:]


def table_text(columns: Mapping, units: Mapping, *, floatfmt: str = "{:.6g}") -> str:
    """Columns as an aligned text table: names, a ``[unit]`` row, then the rows (booleans as
    yes/no, floats with ``floatfmt``); every line ends with a newline."""
    names = list(columns)
    rows = []
    n = len(next(iter(columns.values()))) if columns else 0
    for i in range(n):
        row = []
        for k in names:
            v = columns[k][i]
            if isinstance(v, (bool, np.bool_)):
                row.append("yes" if v else "no")
            elif isinstance(v, (float, np.floating)):
                row.append(floatfmt.format(float(v)))
            else:
                row.append(str(v))
        rows.append(row)
    head = [names, [f"[{units.get(k, '')}]" if units.get(k) else "" for k in names]]
    widths = [max(len(r[j]) for r in head + rows) for j in range(len(names))]
    return "".join("  ".join(c.rjust(w) for c, w in zip(r, widths)).rstrip() + "\n" for r in head + rows)


def units_note(record: Mapping) -> str:
    """One ``units:`` sentence stating every conversion of ``record`` (``''`` for none): option
    or argument name -> ``{"from": unit, "to": unit, "factor": float}``."""
    if not record:
        return ""
    return "units: " + ", ".join(f"{opt} given in {c['from']}, converted to {c['to']} (x {c['factor']:.6g})"
                                 for opt, c in record.items())


def assessment_text(a, width: int = 100) -> str:
    """A :class:`~dfhunt.studies.StabilityAssessment` on one screen (``dfhunt assess``; plain
    text, lines of at most ``width`` characters)."""
    import textwrap

    u, L, T = a.units["speed"], a.units["amplitude"], a.units["time"]
    cols = [(f"{v} DF", r) for v, r in a.describing_function.items()]
    if a.exact is not None:
        cols.append(("exact orbits", a.exact))
    name = getattr(a.profile, "name", "") or "custom profile"
    wrap = lambda text, indent="  ", more="    ": textwrap.fill(  # noqa: E731
        text, width, initial_indent=indent, subsequent_indent=more)
    out = [f"Stability assessment: {a.params.name or 'custom wheelset'} on {name} "
           f"(profile valid for |y| <= {a.geometry['max_amplitude']:g} {L})", ""]
    if not a.creep.is_linear:
        out[1:1] = [wrap(f"{a.creep.note}: describing functions by the harmonic balance", "", "  ")]
    kmh = _KMH.get(u)
    in_kmh = lambda v: f" ({v * kmh:.1f} km/h)" if kmh and math.isfinite(v) else ""  # noqa: E731
    if a.hopf_note:
        out.append(wrap(f"linear critical speed (Hopf, Y1 -> 0): none ({a.hopf_note}); "
                        f"{a.centre_words()}", "", "  "))
    else:
        out.append(f"linear critical speed (Hopf, Y1 -> 0): {a.hopf_speed:.3f} {u}"
                   f"{in_kmh(a.hopf_speed)} at {a.hopf_frequency:.3f} rad/{T}, {a.hopf_kind}")
        if a.hopf_resolution:
            out.append(wrap(f"{UNRESOLVED_MARK} the Hopf speed is not resolved by the contact table: "
                            f"{a.hopf_resolution}", "", "  "))
        kind = KIND_MEANINGS.get(a.hopf_kind, "")
        first = next(iter(a.describing_function.values()))
        if a.hopf_kind == "supercritical" and first["fold_at"] == "fold":
            kind += (f"; they stay stable up to the fold at Y1 = {first['fold_amplitude']:.4g} {L}"
                     f" ({first['fold_amplitude'] * _TO_MM.get(L, math.nan):.2f} mm)"
                     + _FLAG_WORDS[first.get("fold_speed_resolved", True) is False])
        out.append(wrap("above it the centred running is unstable; " + kind))
    out.append("")
    w = 16
    out.append(" " * 22 + "".join(f"{h:>{w}}" for h, _ in cols))
    num = lambda x, d: "-" if x is None or not math.isfinite(x) else f"{x:.{d}f}"  # noqa: E731
    mm = _TO_MM.get(L)
    rows = [(f"fold speed [{u}]", "fold_speed", lambda x: num(x, 3))]
    rows += [("  [km/h]", "fold_speed", lambda x: num(x * kmh, 1))] if kmh else []
    rows += [(f"  at Y1 [{L}]", "fold_amplitude", lambda x: num(x, 4))]
    rows += [("  at Y1 [mm]", "fold_amplitude", lambda x: num(x * mm, 2))] if mm and mm != 1 else []
    rows += [("  where", "fold_at", str), (f"lowest speed [{u}]", "lowest_speed", lambda x: num(x, 2))]
    rows += [("  [km/h]", "lowest_speed", lambda x: num(x * kmh, 1))] if kmh else []
    rows += [(f"  at Y1 [{L}]", "lowest_speed_amplitude", lambda x: num(x, 4))]
    rows += [("  at Y1 [mm]", "lowest_speed_amplitude", lambda x: num(x * mm, 2))] if mm and mm != 1 else []
    rows += [("  where", "lowest_speed_at", str)]
    for label, key, fmt in rows:
        out.append(f"{label:<22}" + "".join(f"{_flagged(fmt(r[key]), r, key):>{w}}" for _, r in cols))
    out += [wrap(t, "", "  ") for t in _fold_lines(a)]
    for v, r in a.describing_function.items():
        if "balance_end_amplitude" in r:
            above = ("with no maximum before it there is no fold speed ('-'): stable cycles "
                     "exist from the Hopf point up to that end and beyond it is not known"
                     if r["fold_at"] == BALANCE_END_AT else
                     "above the fold speed such a cycle may remain short of the flange")
            out.append(wrap(
                f"{v} DF: its branch ends inside the validity at Y1 = {r['balance_end_amplitude']:.4g} "
                f"{L}, V = {r['balance_end_speed']:.1f} {u} (the harmonic balance finds no larger "
                "cycle): a large cycle bounded by the creep saturation, where the first harmonic is "
                f"poor (docs/creep.md); that end is not taken as a speed, and {above}", "", "  "))
    if a.exact is not None:
        out.append("")
        pct = lambda x, d: f"{x:+.{d}%}" if math.isfinite(x) else "-"  # noqa: E731  (no fold: '-')
        for v, e in a.exact["describing_function_error"].items():
            out.append(f"{v} DF against the exact orbits: fold speed {pct(e['fold_speed'], 3)}, "
                       f"fold amplitude {pct(e['fold_amplitude'], 1)}, lowest speed "
                       f"{pct(e['lowest_speed'], 1)}")
        out.append(wrap(a.exact["note"], "", "  "))
    out.append("")
    meaning = a.meaning
    out.append(wrap(f"fold speed: {meaning['fold_speed']}", "", "  "))
    out.append(wrap(f"lowest speed: {meaning['lowest_speed']}", "", "  "))
    g = a.geometry
    if g.get("equivalent_conicity_3mm") is not None:
        out.append(f"EN 15302 equivalent conicity at 3 mm: {g['equivalent_conicity_3mm']:.4f}")
    out.append("assumes:")
    out += [wrap(t, "  - ") for t in a.assumptions]
    return "\n".join(out)


def _fold_lines(a) -> list:
    """What the fold flags of the table mean, or how to check them (none off a table)."""
    if not a.fold_check:
        return []
    bad = [(v, k, r) for v, r in a.describing_function.items()
           for k in ("fold_speed", "lowest_speed") if r.get(f"{k}_resolved") is False]
    if not bad:
        return [f"folds: {a.fold_check}"]
    u = a.units["speed"]
    out = [f"{UNRESOLVED_MARK}: at a fold that the contact table does not resolve, an artefact of "
           f"its grid, not a finding ({a.fold_check})"]
    for v, k, r in bad:
        out.append(f"{v} DF {k.replace('_', ' ')} {r[k]:.2f} {u}: {r['fold_resolution'][k]}")
    return out


def fleet_text(result, worst: int = 10) -> str:
    """A :class:`~dfhunt.studies.FleetResult` as a few lines of text (``dfhunt fleet``): its
    :meth:`~dfhunt.studies.FleetResult.summary`, the worst rows, the first failure."""
    s = result.summary(worst)
    u = result.units.get("lowest_speed", "")
    lines = [f"{s['profiles']} profiles: {s['ok']} ok, {s['failed']} failed"]
    if s["retried"]:
        lines.append(f"retried {s['retried']} failed row(s) of the earlier run: "
                     f"{s['recovered']} now ok, {s['retried'] - s['recovered']} failed again")
    if s["kept_failed"]:
        lines.append(f"kept {s['kept_failed']} failed row(s) of the earlier run without retrying "
                     "them (--keep-failed; resume without it to compute them again)")
    kmh = _speed_to_kmh(u)
    for name, unit, fmt in (("conicity_3mm", "", "{:.3f}"), ("lowest_speed", u, "{:.1f}")):
        d = s[name]
        label = f"{name}" + (f" [{unit}]" if unit else "")
        if d["count"] == 0:
            lines.append(f"{label}: no values")
            continue
        lines.append(f"{label}: " + "  ".join(f"{k} {fmt.format(d[k])}" for k in
                                              ("min", "p05", "median", "p95", "max"))
                     + f"  (n = {d['count']})")
        if name == "lowest_speed" and kmh:
            lines.append("lowest_speed [km/h]: " + "  ".join(f"{k} {d[k] * kmh:.1f}" for k in
                                                             ("min", "p05", "median", "p95", "max")))
    if s["worst"]:
        lines.append(f"the {len(s['worst'])} lowest lowest_speed (lowest speed with a limit "
                     "cycle inside the validity; conicity_3mm is EN 15302's at 3 mm):")
        for r in s["worst"]:
            v = r["lowest_speed"]
            lines.append(f"  {v:10.2f} {u}" + (f" ({v * kmh:6.1f} km/h)" if kmh else "")
                         + f"  conicity_3mm {r['conicity_3mm']:.3f}  {r['profile']}")
    failed = [r for r in result.rows() if r["status"] != "ok"]
    if failed:
        lines.append(f"failed ({len(failed)}), first: {failed[0]['profile']}: {failed[0]['reason']}")
    if result.skipped:
        lines.append(f"skipped {len(result.skipped)} file(s) of the wheel directories: "
                     + "; ".join(result.skipped[:3])
                     + (f"; and {len(result.skipped) - 3} more" if len(result.skipped) > 3 else ""))
    return "\n".join(lines)


def _speed_to_kmh(unit: str) -> float:
    """Factor from the speed ``unit`` of a table (``'ft/s'``) to km/h; 0 when it is not a speed."""
    from ..units import SI, quantity_factor

    try:
        return quantity_factor(unit, {"length": 1, "time": -1}, SI) * 3.6
    except ValueError:
        return 0.0


# -- a vehicle preset's describing-function commands (dfhunt.studies.vehicle_analyses) ----------

def _vehicle_speed_line(name, v, at, model, hopf_speed=None) -> str:
    """One speed of a vehicle diagram: the value, in km/h, and where it sits."""
    u = f"{model.units.length}/{model.units.time}"
    if at == "hopf" and hopf_speed is not None and v == v and v != hopf_speed:
        at = "other Hopf point, where the branch returns to zero amplitude"
    if v != v:
        return f"  {name:<14} none ({at}: the harmonic balance ends inside the validity before a " \
               "maximum; the branch was followed through its turning points in the leading wheelset's " \
               "amplitude)"
    return f"  {name:<14} {v:.3f} {u} ({v * _kmh_factor(model.units):.2f} km/h, at the {at})"


def _vehicle_modes(mode: dict, model) -> str:
    """The lateral amplitudes of every wheelset and the frame (``y_*``), in the vehicle's unit."""
    L = model.units.length
    return ", ".join(f"{q} {a:.4g} {L if q.startswith('y_') else 'rad'}" for q, (a, _) in mode.items()
                     if q.startswith("y_"))


def _vehicle_unresolved(a, d, key) -> str:
    """`` -- NOT resolved by the contact table: why`` for a speed at a fold the table does not resolve."""
    p = a.point(d.conicity_df, key)
    if p["resolved"] is False:
        return f" -- NOT resolved by the contact table: {p['resolution']}"
    if p["at"] == "hopf" and d.hopf_resolved is False:  # it is the Hopf speed, flagged above
        return " -- NOT resolved by the contact table (it is the Hopf speed)"
    return ""


def vehicle_analysis_text(a) -> str:
    """What ``dfhunt assess`` / ``bifurcation`` print about a
    :class:`~dfhunt.studies.vehicle_analyses.VehicleAnalysis`: the vehicle and model, the
    assumptions, then per conicity DF the Hopf, fold and lowest speeds with the amplitudes there
    (the exact speeds are :func:`vehicle_exact_text`)."""
    model = a.model
    u = f"{model.units.length}/{model.units.time}"
    v = model.vehicle
    shown = a.diagrams[0].model if len(a.diagrams) == 1 else model
    lines = [f"vehicle: {v.name} ({v.units.name} units, {v.order} states, {v.n_wheelsets} wheelsets), "
             f"{repr(shown)}"]
    lines += [f"assumes: {s}" for s in a.assumptions]
    kmh = _kmh_factor(model.units)
    for d in a.diagrams:
        sp = d.speeds
        lines.append(f"{d.conicity_df} conicity DF (harmonic balance, each wheelset at its own amplitude):")
        lines.append(f"  Hopf speed     {d.hopf_speed:.3f} {u} ({d.hopf_speed * kmh:.2f} km/h), "
                     f"{d.hopf_kind}, {d.hopf_frequency:.4g} rad/{model.units.time}"
                     + (f" -- NOT resolved by the contact table: {d.hopf_resolution}"
                        if d.hopf_resolved is False else ""))
        for name, key, (speed, at) in (("fold speed", "fold", (sp.fold_speed, sp.fold_at)),
                                       ("lowest speed", "lowest", (sp.lowest_speed, sp.lowest_speed_at))):
            lines.append(_vehicle_speed_line(name, speed, at, model, d.hopf_speed)
                         + _vehicle_unresolved(a, d, key))
            if key in d.modes_at:
                lines.append(f"    amplitudes there: {_vehicle_modes(d.modes_at[key], model)}")
    return "\n".join(lines)


def vehicle_exact_text(a) -> str:
    """The exact speeds of a :class:`~dfhunt.studies.vehicle_analyses.VehicleAnalysis` (rigid
    track): Hopf speed and kind, fold and lowest speeds with the leading wheelset's amplitude."""
    exact, L = a.exact, a.model.units.length
    u = f"{L}/{a.model.units.time}"
    return "\n".join([
        "exact periodic orbits (rigid track, no describing function):",
        f"  Hopf speed     {exact.hopf_speed:.3f} {u}, {exact.hopf_kind}",
        f"  fold speed     {exact.fold_speed:.3f} {u} (at the {exact.fold_at}, y_1 "
        f"{exact.fold_amplitude:.4g} {L})",
        f"  lowest speed   {exact.lowest_speed:.3f} {u} (at the {exact.lowest_speed_at}, y_1 "
        f"{exact.lowest_speed_amplitude:.4g} {L})"])


def vehicle_cycles_text(r) -> str:
    """What ``dfhunt limit-cycles`` prints about a
    :class:`~dfhunt.studies.vehicle_analyses.VehicleLimitCycles`: a heading, the centre's linear
    stability, the assumptions and one line per cycle."""
    model, d = r.model, r.diagram
    L, T = model.units.length, model.units.time
    centre = "stable" if r.centre_stable else "unstable"
    lines = [f"# {len(r.cycles)} limit cycle(s) of {model.vehicle.name} at V = {r.speed:g} {L}/{T} "
             f"({r.speed * _kmh_factor(model.units):.1f} km/h), harmonic balance, {d.conicity_df} conicity DF",
             f"# centred vehicle: linearly {centre} (linear critical speed = Hopf speed "
             f"{d.hopf_speed:.3f} {L}/{T}, the profile linearised at y = 0 on every wheelset)"]
    lines += [f"# {s}" for s in r.assumptions]
    lines += [f"Y_1 = {c['amplitude']:.6g} {L}, {c['frequency']:.5g} rad/{T}, "
              f"{'stable' if c['stable'] else 'unstable'}; {_vehicle_modes(c['mode'], model)}"
              for c in r.cycles]
    return "".join(line + "\n" for line in lines)


def vehicle_orbits_text(r) -> str:
    """What ``dfhunt orbit`` prints about a
    :class:`~dfhunt.studies.vehicle_analyses.VehicleOrbitAnalysis`: a heading, the assumptions,
    one line per orbit (its Floquet stability and every lateral amplitude, mm on an SI vehicle)
    and why each other guess found no orbit."""
    model = r.model
    L, T = model.units.length, model.units.time
    lines = [f"# {len(r.orbits)} exact orbit(s) of {model.vehicle.name} at V = {r.speed:g} {L}/{T} "
             f"({r.speed * _kmh_factor(model.units):.1f} km/h), shot from the {r.guesses_from} "
             "describing-function cycles (rigid track)"]
    lines += [f"# {s}" for s in r.assumptions]
    if not r.orbits and not r.failures:
        lines.append("# the describing function predicts no cycle at this speed: no guess to shoot from")
    for o in r.orbits:
        amps = ", ".join(f"{q} {1e3 * a:.4g} mm" if L == "m" else f"{q} {a:.4g} {L}"
                         for q, a in o.amplitudes.items() if q.startswith("y_"))
        lines.append(f"{'stable' if o.stable else 'unstable'} orbit, {o.frequency:.5g} rad/{T} "
                     f"(max |mu| {o.max_multiplier:.4g}, trivial multiplier error "
                     f"{o.trivial_multiplier_error:.1e}): {amps}")
    lines += [f"# no orbit: {f}" for f in r.failures]
    return "".join(line + "\n" for line in lines)


def vehicle_study_text(study, model, assumptions=()) -> str:
    """What ``dfhunt study`` prints about a :class:`~dfhunt.studies.VehicleParameterStudy` of
    ``model``: a heading with the units, the assumptions and the table (:func:`table_text`)."""
    u = f"{model.units.length}/{model.units.time}"
    lines = [f"# {len(study)} diagram(s) of {model.vehicle.name} on {model.profiles[0].name}, "
             f"{model.conicity_df.name} conicity DF, harmonic balance; speeds in {u}, amplitudes "
             f"(leading wheelset) in {model.units.length}"]
    lines += [f"# {s}" for s in assumptions]
    return "".join(line + "\n" for line in lines) + table_text(study.columns(), study.units)
