"""Periodic orbits of autonomous ODEs: shooting, monodromy, Floquet multipliers, continuation.

Generic machinery, knowing nothing about railways.  For an autonomous system
``x' = f(x, *args)`` a periodic orbit of unknown period ``T`` is a zero of

.. math::

    F(x_0, T) = \\begin{pmatrix} \\varphi_T(x_0) - x_0 \\\\ f_j(x_0) \\end{pmatrix},

where ``phi_T`` is the flow and the *phase condition* ``f_j(x_0) = 0`` puts
``t = 0`` at an extremum of the state component ``j`` (``phase_index``).
Newton's method needs the Jacobian ``[[M - I, f(phi_T(x0))], [grad f_j(x0), 0]]``
whose block ``M = d phi_T / d x_0`` — the *monodromy matrix* at the orbit — is
integrated together with the orbit from the variational equations
``Phi' = J(x) Phi, Phi(0) = I`` (single shooting).

The eigenvalues of ``M`` are the Floquet multipliers.  One of them is exactly 1
(the direction along the orbit); its computed distance from 1,
:attr:`PeriodicOrbit.trivial_multiplier_error`, measures the accuracy of the
monodromy matrix.  The orbit is (orbitally, asymptotically) stable when every
other multiplier lies inside the unit circle.  Families of orbits are followed
in a parameter by the methods of :data:`CONTINUATION_METHODS` (natural and
pseudo-arclength).

One module per concept:

* :mod:`.orbit` — the results :class:`PeriodicOrbit` and :class:`OrbitBranch`;
* :mod:`.flow` — the flow, variational equations, :func:`monodromy_matrix`, :func:`floquet_multipliers`;
* :mod:`.phase` — the phase conditions (:data:`PHASE_CONDITIONS`);
* :mod:`.shooting` — :func:`shoot_periodic_orbit` and :func:`shoot_with_free_parameter` (damped Newton);
* :mod:`.minimal` — the minimal period: a k-fold traversal Newton converged to is detected
  (:func:`traversal_count`) and re-shot with the period ``T/k`` (``period_reduced_from``);
* :mod:`.continuation` — :func:`continue_periodic_orbits`: one driver, two predictor-corrector steps.

References
----------
Seydel, *Practical Bifurcation and Stability Analysis*, Springer, 3rd ed. 2010,
ch. 7 (periodic orbits, shooting, Floquet multipliers) and ch. 4 (continuation).
"""

from .continuation import (
    ARCLENGTH_MAX_ITERATIONS,
    CONTINUATION_METHODS,
    DEFAULT_CONTINUATION_STEP,
    DEFAULT_MAX_POINTS,
    DEFAULT_MAX_STEP_FACTOR,
    DEFAULT_MIN_STEP_FRACTION,
    FAST_CONVERGENCE_ITERATIONS,
    PARAMETER_END_RTOL,
    STEP_GROWTH,
    STEP_SHRINK,
    continue_periodic_orbits,
)
from .flow import (
    DEFAULT_ATOL,
    DEFAULT_METHOD,
    DEFAULT_RTOL,
    FD_VARIATIONAL_TOL,
    VECTOR_FIELD_FD_REL_STEP,
    floquet_multipliers,
    monodromy_matrix,
)
from .minimal import (
    MAX_TRAVERSALS,
    RETURN_SCALE_FLOOR,
    RETURN_TOL,
    RETURN_TOL_FACTOR,
    MinimalPeriodError,
    reduce_to_minimal_period,
    return_tolerance,
    traversal_count,
)
from .orbit import ORBIT_SAMPLES, ORBIT_UNITS, OrbitBranch, PeriodicOrbit
from .phase import PHASE_CONDITIONS
from .shooting import (
    BACKTRACK_GROWTH,
    BACKTRACK_MAX_HALVINGS,
    COLLAPSE_FRACTION,
    NEWTON_MAX_ITERATIONS,
    NEWTON_XTOL_FACTOR,
    shoot_periodic_orbit,
    shoot_with_free_parameter,
)

__all__ = [
    "PeriodicOrbit",
    "OrbitBranch",
    "shoot_periodic_orbit",
    "monodromy_matrix",
    "floquet_multipliers",
    "continue_periodic_orbits",
    "shoot_with_free_parameter",
    "traversal_count",
    "reduce_to_minimal_period",
    "return_tolerance",
    "MinimalPeriodError",
    "MAX_TRAVERSALS",
    "RETURN_TOL",
    "RETURN_TOL_FACTOR",
    "RETURN_SCALE_FLOOR",
    "CONTINUATION_METHODS",
    "PHASE_CONDITIONS",
    "DEFAULT_RTOL",
    "DEFAULT_ATOL",
    "DEFAULT_METHOD",
    "DEFAULT_CONTINUATION_STEP",
    "DEFAULT_MAX_POINTS",
    "DEFAULT_MIN_STEP_FRACTION",
    "DEFAULT_MAX_STEP_FACTOR",
    "NEWTON_XTOL_FACTOR",
    "NEWTON_MAX_ITERATIONS",
    "VECTOR_FIELD_FD_REL_STEP",
    "FD_VARIATIONAL_TOL",
    "ORBIT_SAMPLES",
    "ORBIT_UNITS",
    "PARAMETER_END_RTOL",
    "BACKTRACK_GROWTH",
    "BACKTRACK_MAX_HALVINGS",
    "COLLAPSE_FRACTION",
    "STEP_SHRINK",
    "STEP_GROWTH",
    "FAST_CONVERGENCE_ITERATIONS",
    "ARCLENGTH_MAX_ITERATIONS",
]
