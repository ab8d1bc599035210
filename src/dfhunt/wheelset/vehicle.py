"""The vehicle protocol: what every hunting analysis asks of a rail vehicle model.

The analyses of the bifurcation diagram, the exact orbits and the assessment read a
vehicle only through this small protocol, so that a vehicle with several wheelsets (a
bogie, a car) is a second implementation of it, not a copy of the wheelset modules.
:class:`~dfhunt.wheelset.model.HuntingModel` is the one-wheelset implementation (the
report's 4-state model).

A vehicle model knows, for a lateral amplitude ``Y`` of its profile nonlinearities
(replaced by their describing functions; ``Y = 0``: the profile-linearised model):

* its **order** (number of states) and the names of its states, inputs and outputs, each
  named per wheelset (``"y"`` for one wheelset; ``"y[1]"``, ``"y[2]"`` ... for several);
* its **state matrix** ``A(Y, V)`` at a speed ``V`` (shape ``broadcast + (order, order)``);
* its **characteristic polynomial** ``det(s I - A)`` as monic coefficients of any order;
* its **equations of motion** (the nonlinear right-hand side ``rhs(t, x, V)`` with its
  Jacobian, for time-domain simulation and periodic orbits).

Units are those of the model's parameter set (``units``: length, time); speeds are
length/time, amplitudes length.
"""

from __future__ import annotations

from typing import Protocol, runtime_checkable

__all__ = ["VehicleModel"]


@runtime_checkable
class VehicleModel(Protocol):
    """What a hunting analysis needs of a vehicle (module docstring).

    Attributes
    ----------
    order : int
        Number of states of the (quasi-)linear system.
    state_names, input_names, output_names : tuple of str
        Named per wheelset (one wheelset: ``('y', 'y_dot', 'psi', 'psi_dot')``, ...).
    wheelsets : int
        Number of wheelsets.
    units : UnitSystem
        Length and time units of every quantity of the model.
    """

    order: int
    wheelsets: int
    state_names: tuple
    input_names: tuple
    output_names: tuple

    @property
    def units(self):  # pragma: no cover - protocol
        ...

    def state_matrix(self, speed, amplitude=0.0):  # pragma: no cover - protocol
        """``A(Y, V)`` (1/time and its powers), shape ``broadcast(Y, V) + (order, order)``."""
        ...

    def characteristic_polynomial(self, speed, amplitude=0.0):  # pragma: no cover - protocol
        """Monic coefficients of ``det(s I - A(Y, V))``, highest power first (``order + 1`` of them,
        the first 1), each broadcast over ``Y`` and ``V``."""
        ...

    def equations(self):  # pragma: no cover - protocol
        """The equations of motion: an object with ``rhs(t, x, speed)`` and ``jacobian(t, x, speed)``."""
        ...
