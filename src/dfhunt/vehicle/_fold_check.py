"""A vehicle's diagram on a contact table, with its folds (and Hopf speed) flagged resolved or not.

The criterion is the wheelset's (:mod:`dfhunt.geometry.fold_resolution`): the diagram is
recomputed with every wheelset on finer tables of the same wheel-rail pair (the rigid contact on
grids 2x and 4x finer, not the base table interpolated: that is the same function), each fold
followed through the tables by its amplitude ``Y_1`` and speed, and flagged ``resolved`` with the
reason (:func:`~dfhunt.geometry.fold_resolution.classify_folds`); the Hopf speed likewise
(:func:`~dfhunt.geometry.fold_resolution.classify_hopf`).  As for the wheelset
(:func:`dfhunt.wheelset.fold_check.check_fold_resolution`) nothing is dropped: the speeds stay,
flagged.
"""

from __future__ import annotations

import dataclasses

__all__ = ["vehicle_fold_check"]


def _tables(model, finer):
    """Per finer level, the profiles of every wheelset (one table for all, or one each)."""
    n = model.wheelsets
    out = []
    for level in finer:
        items = tuple(level) if isinstance(level, (list, tuple)) else (level,) * n
        if len(items) != n:
            raise ValueError(f"`finer_profiles`: each level takes one table for every wheelset or one "
                             f"per wheelset ({n}); got {len(items)}.")
        out.append(items)
    return out


def vehicle_fold_check(diagram, finer_profiles, *, amplitudes=None):
    """The vehicle diagram with each fold flagged resolved or not by its contact table's grid.

    Parameters
    ----------
    diagram : VehicleBifurcationDiagram
        Computed with every wheelset on a tabulated profile
        (:class:`~dfhunt.geometry.TabulatedProfile`).
    finer_profiles : sequence
        The same pair(s) tabulated on finer grids, coarsest first (e.g. the rigid contact
        recomputed with steps ``h/2`` and ``h/4``,
        :data:`~dfhunt.geometry.fold_resolution.REFINEMENTS`), in the vehicle's length unit: each
        item one table for every wheelset or a tuple of one per wheelset.
    amplitudes : array_like, optional
        The grid of ``Y_1`` the diagram was computed on (length); default the default grid.

    Returns
    -------
    VehicleBifurcationDiagram
        A copy whose ``folds`` carry ``resolved`` and ``resolution`` and whose ``hopf_resolved``,
        ``hopf_resolution`` and ``hopf_speed_refined`` are set.

    Raises
    ------
    TypeError
        A wheelset's profile is not tabulated (its folds do not depend on a table's grid).
    ValueError
        Fewer than two finer levels, or tables in another length unit.
    """
    from ..geometry.fold_resolution import classify_folds, classify_hopf, table_grid_step
    from ._diagram import vehicle_bifurcation_diagram

    model = diagram.model
    levels_p = [tuple(model.profiles)] + _tables(model, finer_profiles)
    L = model.units.length
    bad = {getattr(p, "length_unit", None) for lv in levels_p for p in lv} - {L}
    if bad:
        raise ValueError(f"`finer_profiles` must be in the vehicle's length unit ({L}); got {sorted(map(str, bad))}.")
    steps = [max(table_grid_step(p) for p in lv) for lv in levels_p]
    levels = [[(f.amplitude, f.speed, f.kind) for f in diagram.folds]]
    hopf = [diagram.hopf_speed]
    for lv in levels_p[1:]:
        d = vehicle_bifurcation_diagram(model.replace(profiles=lv), amplitudes=amplitudes, method=diagram.method)
        levels.append([(f.amplitude, f.speed, f.kind) for f in d.folds])
        hopf.append(d.hopf_speed)
    S = diagram.units.get("speed", "")
    flags = classify_folds(levels, steps, hopf_speed=diagram.hopf_speed, length_unit=L, speed_unit=S)
    folds = tuple(dataclasses.replace(f, resolved=ok, resolution=why)
                  for f, (ok, why) in zip(diagram.folds, flags))
    ok, why, refined = classify_hopf(hopf, steps, speed_unit=S, length_unit=L)
    return dataclasses.replace(diagram, folds=folds, hopf_resolved=ok, hopf_resolution=why,
                               hopf_speed_refined=refined)
