"""A parameter study of a vehicle: its describing-function diagram for every value of its parameters.

:func:`vehicle_parameter_study` varies any of a vehicle's named parameters (``u2``, ``k1``, ...:
:attr:`dfhunt.vehicle.Vehicle.parameters`, in the vehicle's units), zipped or as a grid, and
computes the harmonic-balance diagram of every member
(:func:`~dfhunt.vehicle.vehicle_bifurcation_diagram`, each vectorized over its amplitudes; the
members are a loop, each about a second).  Its rows are the varied values and the diagram's
speeds (:data:`~dfhunt.wheelset.diagram.ROW_KEYS`, the wheelset's one rule of what a fold speed
is), so that a vehicle's study reads like a wheelset's.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass, field
from typing import Mapping

import numpy as np

from ..results import SpeedFields, TabularResult, to_jsonable

__all__ = ["VehicleParameterStudy", "vehicle_parameter_study"]


@dataclass(frozen=True, repr=False)
class VehicleParameterStudy(SpeedFields, TabularResult):
    """Result of :func:`vehicle_parameter_study`: one diagram per set of parameter values.

    Attributes
    ----------
    vehicle : str
        The vehicle's name.
    varied : tuple of str
        The varied parameters, in the order given.
    grid : bool
        Product of the values (True) or zipped values (False).
    values : Mapping[str, ndarray]
        Every member's value of each varied parameter (the vehicle's units).
    hopf_speed, fold_speed, fold_amplitude, lowest_speed, lowest_speed_amplitude : ndarray
        Per member (length/time, length; amplitudes of the leading wheelset).
    hopf_kind, fold_at, lowest_speed_at : ndarray of str
    diagrams : tuple of VehicleBifurcationDiagram
    units : Mapping[str, str]
    """

    vehicle: str
    varied: tuple
    grid: bool
    values: Mapping = field(repr=False)
    diagrams: tuple = field(repr=False, compare=False)
    units: Mapping = field(default_factory=dict)

    def __len__(self):
        return len(self.diagrams)

    def columns(self) -> dict:
        """The varied values, then the diagram's speeds, one row per member."""
        out = {k: np.asarray(v) for k, v in self.values.items()}
        out.update({k: np.asarray(v) for k, v in self.speed_row().items()})
        return out

    def _metadata(self):
        return {"vehicle": self.vehicle, "varied": list(self.varied), "grid": self.grid,
                "modes_at": [to_jsonable({k: {q: list(v) for q, v in m.items()}
                                          for k, m in d.modes_at.items()}) for d in self.diagrams]}

    def plot(self, ax=None, **kwargs):
        """Hopf, fold and lowest speeds against the first varied parameter
        (:func:`dfhunt.plotting.vehicle.vehicle_study_plot`)."""
        from ..plotting.vehicle import vehicle_study_plot

        return vehicle_study_plot(self, ax=ax, **kwargs)


def _members(vehicle, vary: Mapping, grid: bool) -> tuple:
    """``(names, rows)``: the varied names and every member's values (zipped or the product)."""
    if not vary:
        raise ValueError("`vary` needs at least one parameter, e.g. {'u2': [1.0, 1.074, 1.2]}.")
    names = tuple(vary)
    unknown = [n for n in names if n not in vehicle.parameters]
    if unknown:
        raise ValueError(f"vehicle {vehicle.name!r} has no parameter {unknown[0]!r}; parameters: "
                         f"{', '.join(vehicle.parameters)}.")
    lists = [np.atleast_1d(np.asarray(vary[n], dtype=float)).ravel() for n in names]
    if grid:
        rows = list(itertools.product(*lists))
    else:
        if len({x.size for x in lists}) > 1:
            raise ValueError(f"zipped values need equal lengths; got "
                             f"{ {n: x.size for n, x in zip(names, lists)} } (or grid=True).")
        rows = list(zip(*lists))
    return names, rows


def vehicle_parameter_study(model, vary: Mapping, *, grid: bool = False, amplitudes=None,
                            progress=None) -> VehicleParameterStudy:
    """The describing-function diagram of a vehicle model for every value of its parameters.

    Parameters
    ----------
    model : VehicleHuntingModel
        The vehicle with its profiles and blocks (:func:`~dfhunt.vehicle.as_vehicle_model`).
    vary : Mapping[str, array_like]
        Parameter name -> values, in the vehicle's units (:attr:`Vehicle.parameters`).
    grid : bool, default False
        The product of the values instead of zipping them.
    amplitudes : array_like, optional
        Amplitude grid of the leading wheelset (default: the diagram's).
    progress : callable ``progress(done, total)``, optional

    Returns
    -------
    VehicleParameterStudy
    """
    from ..vehicle import VehicleHuntingModel, vehicle_bifurcation_diagram
    from ..wheelset.diagram import ROW_KEYS

    if not isinstance(model, VehicleHuntingModel):
        raise TypeError(f"`model` must be a VehicleHuntingModel; got {type(model).__name__}.")
    names, rows = _members(model.vehicle, vary, grid)
    diagrams = []
    for k, row in enumerate(rows):  # the members: each diagram is vectorized over its amplitudes
        diagrams.append(vehicle_bifurcation_diagram(model.replace(**dict(zip(names, row))),
                                                    amplitudes=amplitudes))
        if progress is not None:
            progress(k + 1, len(rows))
    speeds = [d.speeds.row() for d in diagrams]
    L, T = model.units.length, model.units.time
    from ..vehicle import COOPERRIDER_UNITS

    units = {n: COOPERRIDER_UNITS.get(n, "") for n in names}
    units.update({"hopf_speed": f"{L}/{T}", "fold_speed": f"{L}/{T}", "lowest_speed": f"{L}/{T}",
                  "fold_amplitude": L, "lowest_speed_amplitude": L})
    return VehicleParameterStudy(
        vehicle=model.vehicle.name, varied=names, grid=grid,
        values={n: np.array([r[i] for r in rows]) for i, n in enumerate(names)},
        **{k: np.array([s[k] for s in speeds]) for k in ROW_KEYS}, diagrams=tuple(diagrams), units=units)
