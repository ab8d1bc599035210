"""Flag the folds (and the Hopf speed) of a bifurcation diagram that its tabulated profile does not resolve.

The criterion is :mod:`dfhunt.geometry.fold_resolution`; this module recomputes
the diagram on finer tables of the same pair and sets each fold's ``resolved``
and ``resolution``.  The regimes are then rebuilt from the resolved folds only
(:func:`~dfhunt.wheelset.verdict.regime_ranges`: a range whose regime on the table changes at an
unresolved fold is ``'unresolved'``), and the verdict of a tabulated speed inside such a range
whose regime differs on a finer table says that it rests on folds the table does not resolve.
"""

from __future__ import annotations

import dataclasses

from ..geometry.fold_resolution import classify_folds, classify_hopf, table_grid_step
from .verdict import regime_ranges

__all__ = ["check_fold_resolution"]


def check_fold_resolution(diagram, finer_profiles):
    """The diagram with each fold flagged resolved or not by the table's grid.

    Parameters
    ----------
    diagram : BifurcationDiagram
        Computed on a tabulated profile (:class:`~dfhunt.geometry.TabulatedProfile`).
    finer_profiles : sequence of TabulatedProfile
        The same wheel-rail pair tabulated on finer grids, e.g. the rigid contact
        recomputed with steps ``h/2`` and ``h/4``
        (:data:`~dfhunt.geometry.fold_resolution.REFINEMENTS`), in the diagram's length unit.
        Interpolating the base table more finely is no test: it is the same function.

    Returns
    -------
    BifurcationDiagram
        A copy whose Hopf speed is flagged (``hopf_resolved``, ``hopf_resolution`` and, when it
        moves but converges, ``hopf_speed_refined``), whose ``folds`` carry ``resolved`` and ``resolution`` (the reason, with the
        fold's speed and amplitude on every table), whose ``regimes`` are built from the
        resolved folds only and whose ``speed_table`` rows inside an ``'unresolved'`` range
        have ``"resolved"``: True where every finer table gives the same regime at that
        speed, else False and a verdict that says so.
    """
    from .bifurcation import bifurcation_diagram

    profiles = [diagram.profile, *finer_profiles]
    units = {getattr(p, "length_unit", None) for p in profiles}
    if len(units) != 1:
        raise ValueError(f"`finer_profiles` must be in the diagram profile's length unit "
                         f"({diagram.profile.length_unit}); got units {sorted(map(str, units))}.")
    steps = [table_grid_step(p) for p in profiles]
    levels = [[(f.amplitude, f.speed, f.kind) for f in diagram.folds]]
    hopf = [diagram.hopf_speed]
    speeds = [row["speed"] for row in diagram.speed_table] or None
    finer_regimes = []  # per finer table, the regime at each tabulated speed
    for p in finer_profiles:
        d = bifurcation_diagram(diagram.params, p, conicity_df=diagram.conicity_df,
                                method=diagram.method, amplitudes=diagram.amplitude,
                                lateral_blocks=diagram.lateral_blocks, creep=diagram.creep,
                                speeds=speeds)
        levels.append([(f.amplitude, f.speed, f.kind) for f in d.folds])
        hopf.append(d.hopf_speed)
        finer_regimes.append([row["regime"] for row in d.speed_table])
    flags = classify_folds(levels, steps, hopf_speed=diagram.hopf_speed,
                           length_unit=diagram.units.get("amplitude", ""),
                           speed_unit=diagram.units.get("speed", ""))
    folds = tuple(dataclasses.replace(f, resolved=ok, resolution=why)
                  for f, (ok, why) in zip(diagram.folds, flags))
    ok, why, refined = classify_hopf(hopf, steps, speed_unit=diagram.units.get("speed", ""),
                                     length_unit=diagram.units.get("amplitude", ""))
    checked = dataclasses.replace(diagram, folds=folds, hopf_resolved=ok, hopf_resolution=why,
                                  hopf_speed_refined=refined)
    regimes = regime_ranges(checked)
    return dataclasses.replace(checked, regimes=regimes,
                               speed_table=_flag_rows(checked.speed_table, regimes, checked.units,
                                                      finer_regimes))


def _flag_rows(rows, regimes, units, finer_regimes) -> tuple:
    """The speed table's rows, with whether each verdict is resolved by the table.

    A row outside every ``'unresolved'`` range is left as it is; inside one it is resolved
    (``"resolved": True``) when every finer table gives the same regime at its speed, else
    flagged (``"resolved": False``) in words.
    """
    u = units.get("speed", "")
    out = []
    for k, row in enumerate(rows):  # bookkeeping over the requested speeds
        rng = next((r for r in regimes if r["regime"] == "unresolved"
                    and r["from"] <= row["speed"] <= r["to"]), None)
        if rng is None:
            out.append(row)
            continue
        others = [reg[k] for reg in finer_regimes]
        if all(o == row["regime"] for o in others):
            out.append({**row, "resolved": True})
            continue
        out.append({**row, "resolved": False, "verdict": (
            f"{row['verdict']} Not resolved by the contact table: the finer tables give "
            f"{', '.join(others)} here; between {rng['from']:.2f} and {rng['to']:.2f} {u} the "
            "regime changes at folds the grid does not resolve (the folds' resolution says why).")})
    return tuple(out)
