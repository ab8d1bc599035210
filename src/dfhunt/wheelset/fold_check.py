"""Flag the folds of a bifurcation diagram that its tabulated profile does not resolve.

The criterion is :mod:`dfhunt.geometry.fold_resolution`; this module recomputes
the diagram on finer tables of the same pair and sets each fold's ``resolved``
and ``resolution``.
"""

from __future__ import annotations

import dataclasses

from ..geometry.fold_resolution import classify_folds, table_grid_step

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
        A copy whose ``folds`` carry ``resolved`` and ``resolution`` (the reason, with the
        fold's speed and amplitude on every table).
    """
    from .bifurcation import bifurcation_diagram

    profiles = [diagram.profile, *finer_profiles]
    units = {getattr(p, "length_unit", None) for p in profiles}
    if len(units) != 1:
        raise ValueError(f"`finer_profiles` must be in the diagram profile's length unit "
                         f"({diagram.profile.length_unit}); got units {sorted(map(str, units))}.")
    steps = [table_grid_step(p) for p in profiles]
    levels = [[(f.amplitude, f.speed, f.kind) for f in diagram.folds]]
    for p in finer_profiles:
        d = bifurcation_diagram(diagram.params, p, conicity_df=diagram.conicity_df,
                                method=diagram.method, amplitudes=diagram.amplitude,
                                lateral_blocks=diagram.lateral_blocks, creep=diagram.creep)
        levels.append([(f.amplitude, f.speed, f.kind) for f in d.folds])
    flags = classify_folds(levels, steps, hopf_speed=diagram.hopf_speed,
                           length_unit=diagram.units.get("amplitude", ""),
                           speed_unit=diagram.units.get("speed", ""))
    folds = tuple(dataclasses.replace(f, resolved=ok, resolution=why)
                  for f, (ok, why) in zip(diagram.folds, flags))
    return dataclasses.replace(diagram, folds=folds)
