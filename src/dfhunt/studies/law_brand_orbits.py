"""The Law & Brand study against exact periodic orbits (report Appendix B, errata item 12).

The describing-function analysis of the study (:mod:`dfhunt.studies.law_brand`)
checked against the ground truth of the nonlinear equations:

* :func:`flange_branch_accuracy` — the describing-function error at a few speeds
  of the stable flange-contact branch
  (:func:`~dfhunt.wheelset.df_accuracy.describing_function_accuracy` with the
  study's cubic and flange);
* :func:`exact_flange_branch` — the whole exact orbit family through the flange
  branch, by continuation in speed (expensive);
* :func:`compare_flange_branch` — every exact orbit of such a branch paired with
  the describing-function cycles at its speed (:class:`FlangeBranchComparison`,
  a :class:`~dfhunt.wheelset.df_accuracy.DFComparison`), with the exact loss
  speed of the branch.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Callable, ClassVar, Mapping

import numpy as np

from .._validation import check_kwargs, check_positive
from ..results import to_jsonable
from ..wheelset.bifurcation import bifurcation_diagram
from ..wheelset.df_accuracy import DFComparison, describing_function_accuracy, pair_prediction
from ..wheelset.hunting import hunting_limit_cycles
from ..wheelset.speed_branch import orbit_branch
from ..wheelset.orbits import periodic_orbit
from .law_brand import BRANCH_ACCURACY_SPEEDS, FlangeStudy, flange_branch_speeds

__all__ = ["flange_branch_accuracy", "FlangeBranchComparison", "compare_flange_branch",
           "exact_flange_branch", "STUDY_ORBIT_RTOL", "STUDY_ORBIT_ATOL"]

#: Shooting tolerances of the study's exact orbits: amplitudes to ~1e-8, far below the
#: describing function's errors, at half the cost of the engine's defaults.
STUDY_ORBIT_RTOL = 1e-8
STUDY_ORBIT_ATOL = 1e-10
#: Default starting speed (ft/s) of :func:`exact_flange_branch`, on the stable flange branch
#: of every cubic of the study.
EXACT_BRANCH_START_SPEED = 200.0
#: Default speed range of :func:`exact_flange_branch`, as factors of the case's contact and
#: climb speeds.
EXACT_BRANCH_SPEED_FACTORS = (0.8, 1.2)
#: The describing function whose cases start the exact computations (the best predictor).
REFERENCE_VARIANT = "sidf"


def _reference_variant(study: FlangeStudy) -> str:
    return REFERENCE_VARIANT if REFERENCE_VARIANT in study.variants else study.variants[0]


def flange_branch_accuracy(study: FlangeStudy, a3: float, speeds=None, *,
                           count: int = BRANCH_ACCURACY_SPEEDS,
                           rtol: float = STUDY_ORBIT_RTOL, atol: float = STUDY_ORBIT_ATOL,
                           progress: Callable | None = None, **kwargs):
    """Describing-function error along the flange branch, against exact periodic orbits.

    A thin wrapper of :func:`~dfhunt.wheelset.df_accuracy.describing_function_accuracy`
    with the study's cubic and flange block: at every speed the exact orbits
    (shooting, Floquet multipliers) are compared with the describing-function
    cycles of both conicity variants (amplitude and frequency).

    Parameters
    ----------
    study : FlangeStudy
    a3 : float
        Cubic of the study (ft^-2).
    speeds : array_like, optional
        Speeds (ft/s); default :func:`flange_branch_speeds` of the SIDF case (``count``).
    rtol, atol : float
        Shooting tolerances (default 1e-8 / 1e-10: amplitudes to ~1e-8, far below
        the describing function's errors, at half the cost of the engine's defaults).
    progress : callable, optional
        As in :func:`~dfhunt.wheelset.df_accuracy.describing_function_accuracy`.

    Returns
    -------
    DFAccuracyTable
    """
    check_kwargs(kwargs, "flange_branch_accuracy")
    case = study.case(a3, flange=True, conicity_df=_reference_variant(study))
    if speeds is None:
        speeds = flange_branch_speeds(case, count)
    return describing_function_accuracy(study.params, case.profile, speeds,
                                        variants=study.variants, lateral_blocks=study.lateral_blocks,
                                        progress=progress, rtol=rtol, atol=atol)


@dataclass(frozen=True, repr=False)
class FlangeBranchComparison(DFComparison):
    """Exact orbits along a branch against the describing-function cycles at the same speeds.

    A :class:`~dfhunt.wheelset.df_accuracy.DFComparison`, one row per exact orbit (result
    of :func:`compare_flange_branch`), in branch order.

    Attributes
    ----------
    speed, amplitude, frequency, stable, predicted_amplitude, predicted_frequency,
    amplitude_error, frequency_error, reason, variants
        See :class:`~dfhunt.wheelset.df_accuracy.DFComparison` (ft, ft/s, rad/s).
    max_nontrivial_modulus : ndarray
        Largest non-trivial Floquet multiplier modulus (1).
    a3, clearance : float
        The cubic (ft^-2) and the flange clearance (ft).
    stop_reasons : tuple of str
        Why the exact continuation ended at either end.
    units : Mapping[str, str]
    """

    max_nontrivial_modulus: np.ndarray
    a3: float
    clearance: float
    stop_reasons: tuple = ()
    units: Mapping[str, str] = field(default_factory=dict)

    _exact_columns: ClassVar[tuple[str, ...]] = (
        "speed", "amplitude", "frequency", "stable", "max_nontrivial_modulus")

    def _metadata(self):
        return {"a3": self.a3, "clearance": self.clearance, "variants": list(self.variants),
                "stop_reasons": list(self.stop_reasons), "summary": to_jsonable(self.summary()),
                "exact_loss": to_jsonable(self.exact_loss())}

    def summary(self) -> dict:
        """Per variant and stability, over the rows beyond the clearance: RMS and max
        ``|relative error|`` of amplitude and frequency, rows compared and rows missed."""
        on_flange = self.amplitude > self.clearance
        return {v: {kind: self.error_statistics(v, on_flange & (self.stable == flag))
                    for flag, kind in ((True, "stable"), (False, "unstable"))}
                for v in self.variants}

    def exact_loss(self) -> tuple:
        """``(speed, amplitude, where)`` of the fastest exact orbit beyond the clearance.

        ``where`` is ``'fold'`` when the fastest orbit is interior to the branch (then
        refined by the parabola ``V(Y)`` through it and its two neighbours: an estimate
        whose error is set by the continuation's step) and ``'end of branch'`` otherwise
        (e.g. the cone, whose branch reaches the validity limit first).  For the fold to
        the integration tolerance use :func:`dfhunt.wheelset.speed_branch.fold_orbit` on the
        branch (the parabola agrees with it to 0.02 % on the study's cubics).
        """
        m = np.nonzero(self.amplitude > self.clearance)[0]
        if m.size == 0:
            return (math.nan, math.nan, "none")
        i = int(m[np.argmax(self.speed[m])])
        if i in (0, self.speed.size - 1) or i - 1 not in m or i + 1 not in m:
            return (float(self.speed[i]), float(self.amplitude[i]), "end of branch")
        c = np.polyfit(self.amplitude[i - 1:i + 2], self.speed[i - 1:i + 2], 2)
        if not c[0] < 0:
            return (float(self.speed[i]), float(self.amplitude[i]), "fold")
        y = -c[1] / (2 * c[0])
        return (float(np.polyval(c, y)), float(y), "fold")

    def plot(self, ax=None, **kwargs):
        """Errors against speed; see :func:`dfhunt.plotting.flange.flange_accuracy_plot`."""
        from ..plotting.flange import flange_accuracy_plot

        return flange_accuracy_plot({self.a3: self}, ax=ax, **kwargs)


def compare_flange_branch(study: FlangeStudy, a3: float, branch, **kwargs) -> FlangeBranchComparison:
    """Pair every exact orbit of ``branch`` with the describing-function cycles at its speed.

    The cycles of every variant at all the branch's speeds come from one call of
    :func:`~dfhunt.wheelset.bifurcation.bifurcation_diagram` with ``speeds=`` (refined at once
    on the closed form); each exact orbit is paired with the cycle of the same stability
    nearest in amplitude (:func:`~dfhunt.wheelset.df_accuracy.pair_prediction`).

    Parameters
    ----------
    study : FlangeStudy
    a3 : float
        Cubic of the study (ft^-2) the branch belongs to.
    branch : SpeedBranch or sequence of WheelsetOrbit
        Exact orbits, e.g. from :func:`exact_flange_branch` or
        :func:`~dfhunt.wheelset.speed_branch.orbit_branch` with the study's flange.

    Returns
    -------
    FlangeBranchComparison
    """
    check_kwargs(kwargs, "compare_flange_branch")
    orbits = tuple(getattr(branch, "orbits", branch))
    if not orbits:
        raise ValueError("`branch` holds no orbit; pass a SpeedBranch or a list of WheelsetOrbit.")
    case = study.case(a3, flange=True, conicity_df=study.variants[0])
    V = np.array([o.speed for o in orbits], dtype=float)
    Y = np.array([o.amplitude for o in orbits], dtype=float)
    W = np.array([o.frequency for o in orbits], dtype=float)
    st = np.array([o.stable for o in orbits], dtype=bool)
    mu = np.array([o.max_nontrivial_modulus for o in orbits], dtype=float)
    pa, pf, reasons = {}, {}, [[] for _ in orbits]
    for v in study.variants:  # two variants
        table = bifurcation_diagram(study.params, case.profile, conicity_df=v, method=study.method,
                                    lateral_blocks=study.lateral_blocks, speeds=V).speed_table
        a = np.full(V.shape, np.nan)
        w = np.full(V.shape, np.nan)
        for i, row in enumerate(table):  # bookkeeping over the few cycles of each row
            k = pair_prediction(Y[i], st[i], row["amplitude"], row["stable"])
            if k is not None:
                a[i], w[i] = row["amplitude"][k], row["frequency"][k]
            else:
                reasons[i].append(f"no {v} cycle of this stability")
        pa[v], pf[v] = a, w
    L, S = "ft", f"{study.params.units.length}/{study.params.units.time}"
    F = f"rad/{study.params.units.time}"
    units = {"speed": S, "amplitude": L, "frequency": F, "stable": "", "max_nontrivial_modulus": "1",
             "reason": "", **DFComparison.prediction_units(study.variants, L, F)}
    return FlangeBranchComparison(
        speed=V, amplitude=Y, frequency=W, stable=st, max_nontrivial_modulus=mu,
        predicted_amplitude=pa, predicted_frequency=pf,
        amplitude_error=DFComparison.relative_errors(pa, Y),
        frequency_error=DFComparison.relative_errors(pf, W),
        reason=np.array(["; ".join(r) for r in reasons], dtype=str), variants=study.variants,
        a3=float(a3), clearance=study.clearance,
        stop_reasons=tuple(getattr(branch, "stop_reasons", ())), units=units,
    )


def exact_flange_branch(study: FlangeStudy, a3: float, *,
                        start_speed: float = EXACT_BRANCH_START_SPEED, speed_range=None,
                        rtol: float = STUDY_ORBIT_RTOL, atol: float = STUDY_ORBIT_ATOL, **kwargs):
    """The exact orbit family through the stable flange cycle at ``start_speed``.

    Shoots the stable flange-contact orbit from the SIDF (or first variant's) cycle at
    ``start_speed`` and continues it in speed with
    :func:`~dfhunt.wheelset.speed_branch.orbit_branch` both ways: down to the contact fold and the
    tread branch, up through the loss fold and back along the unstable flange branch to the
    validity limit.  Expensive: 1-2 s per orbit, 35-65 orbits per cubic of the study.

    Parameters
    ----------
    study : FlangeStudy
    a3 : float
        Cubic of the study (ft^-2).
    start_speed : float, default 200
        Speed (ft/s) on the stable flange branch.
    speed_range : (float, float), optional
        Default ``(EXACT_BRANCH_SPEED_FACTORS[0] contact_speed,
        EXACT_BRANCH_SPEED_FACTORS[1] climb_speed)`` of the case (0.8, 1.2).
    rtol, atol : float
        Shooting tolerances.
    **kwargs
        Passed to :func:`~dfhunt.wheelset.speed_branch.orbit_branch` (``step``, ``max_points``,
        ``progress``, ...).

    Returns
    -------
    SpeedBranch
    """
    variant = _reference_variant(study)
    case = study.case(a3, flange=True, conicity_df=variant)
    V0 = check_positive(start_speed, "start_speed", "ft/s")
    cyc = [c for c in hunting_limit_cycles(study.params, case.profile, V0, conicity_df=variant,
                                           lateral_blocks=study.lateral_blocks)
           if c.stable and c.amplitude > study.clearance]
    if not cyc:
        raise ValueError(
            f"no stable flange-contact cycle at start_speed={V0:g} ft/s for a3={a3:g}; choose a "
            f"speed between {case.contact_speed:.5g} and {case.climb_speed:.5g} ft/s."
        )
    first = periodic_orbit(study.params, case.profile, V0, guess=cyc[0],
                           lateral_blocks=study.lateral_blocks, rtol=rtol, atol=atol)
    if speed_range is None:
        lo, hi = EXACT_BRANCH_SPEED_FACTORS
        speed_range = (lo * case.contact_speed, hi * case.climb_speed)
    return orbit_branch(study.params, case.profile, speed_range, start=first,
                        lateral_blocks=study.lateral_blocks, rtol=rtol, atol=atol, **kwargs)
