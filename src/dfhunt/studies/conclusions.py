"""The report's conclusions from its parameter studies, as statements checked in numbers.

Section 6 and the conclusions (Section 7) of the report draw four statements from
the parameter studies of the base wheelset on the new conical wheel.  Each is
written here as a test on the peak critical speed — the fold of the bifurcation
diagram, the highest speed with a limit cycle — at the values it speaks of:

1. ``k_y``: a ten-fold increase of the primary lateral stiffness more than doubles
   the peak (tested on the range's upper decade, 10,000 -> 100,000 lbf/ft);
2. ``k_psi``: a ten-fold increase of the yaw stiffness (50,000 -> 500,000 lbf ft/rad,
   the range's ends) raises it by more than half;
3. ``creep``: lowering the creep coefficients ``f_L = f_T`` raises it only slightly
   (less than 15 % from 4e6 down to 1e5 lbf) and only at small values (less than 1 %
   from 4e6 down to 4e5 lbf, and at least five times more below 4e5);
4. ``mass``: a lighter wheelset (with ``W = 32.2 m``) raises it (45, 90, 180 slug), and
   ``axle load``: a higher axle load (20,000 lbf more) raises it.

:func:`report_conclusions` evaluates them with the report's conicity describing
function, the first-harmonic one, and — on request — exact fold orbits
(:func:`~dfhunt.studies.exact.exact_fold`, ``k_track = inf``, about ten orbits'
worth of shooting per case): does each conclusion survive the better
approximation and the exact equations?
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable, ClassVar, Mapping

import numpy as np

from .._validation import check_choice, check_kwargs
from ..results import TabularResult
from ..wheelset import WheelsetParameters, bifurcation_family, get_preset, get_profile
from ..wheelset.parameters import GRAVITY_FT_S2

__all__ = ["Conclusion", "CONCLUSIONS", "CASES", "ConclusionTable", "report_conclusions",
           "case_parameters"]

_W90 = GRAVITY_FT_S2 * 90.0
#: The wheelsets the conclusions speak of: name -> changes to ``garg-base`` (report units).
CASES: dict[str, dict] = {
    "base": {},
    "k_y=1e4": {"k_y": 1e4},
    "k_y=1e5": {"k_y": 1e5},
    "k_psi=5e4": {"k_psi": 5e4},
    "k_psi=5e5": {"k_psi": 5e5},
    "creep=1e5": {"f_L": 1e5, "f_T": 1e5},
    "creep=4e6": {"f_L": 4e6, "f_T": 4e6},
    "m=45": {"m": 45.0, "W": GRAVITY_FT_S2 * 45.0},
    "m=180": {"m": 180.0, "W": GRAVITY_FT_S2 * 180.0},
    "W+20000": {"W": _W90 + 20000.0},
}


@dataclass(frozen=True)
class Conclusion:
    """One statement of the report and its test on the peak speeds of :data:`CASES`.

    ``check(peaks)`` returns ``(value, holds, detail)``: the number the statement is
    about, whether it holds, and the numbers in words.
    """

    key: str
    number: str
    statement: str
    check: Callable = field(repr=False)


def _k_y(P):
    r = P["k_y=1e5"] / P["k_y=1e4"]
    return r, r > 2.0, f"peak(k_y = 1e5) / peak(k_y = 1e4) = {r:.3f} (more than doubled: > 2)"


def _k_psi(P):
    r = P["k_psi=5e5"] / P["k_psi=5e4"]
    return r, r > 1.5, f"peak(k_psi = 5e5) / peak(k_psi = 5e4) = {r:.3f} (more than half: > 1.5)"


def _creep(P):
    small = P["creep=1e5"] / P["base"] - 1.0
    large = P["base"] / P["creep=4e6"] - 1.0
    total = P["creep=1e5"] / P["creep=4e6"] - 1.0
    holds = small > 0 and large >= 0 and large < 0.01 and total < 0.15 and small > 5 * large
    return total, holds, (f"4e6 -> 4e5 lbf: {large:+.2%}, 4e5 -> 1e5 lbf: {small:+.2%} "
                          f"(slight: < 15 % in all; only at small values: < 1 % above 4e5)")


def _mass(P):
    r = P["m=45"] / P["m=180"]
    holds = P["m=45"] > P["base"] > P["m=180"]
    return r, holds, (f"peak at m = 45 / 90 / 180 slug: {P['m=45']:.2f} / {P['base']:.2f} / "
                      f"{P['m=180']:.2f} (lighter is faster)")


def _axle_load(P):
    r = P["W+20000"] / P["base"]
    return r, r > 1.0, f"peak(W + 20,000 lbf) / peak(W = 32.2 m) = {r:.3f} (> 1)"


#: The report's conclusions from its parameter studies, in its order.
CONCLUSIONS: tuple[Conclusion, ...] = (
    Conclusion("k_y", "1", "a ten-fold increase in lateral stiffness k_y more than doubles the peak "
               "critical speed (Section 6, Figure 6-4; conclusion 3)", _k_y),
    Conclusion("k_psi", "2", "a ten-fold increase in yaw stiffness k_psi raises the critical speed by "
               "more than fifty percent (Figure 6-5; conclusion 3)", _k_psi),
    Conclusion("creep", "3", "lowering the creep coefficients raises the critical speed only slightly "
               "and only at small values (Figure 6-6)", _creep),
    Conclusion("mass", "4a", "a lighter wheelset (W = 32.2 m) has a higher peak critical speed "
               "(Figure 6-7; conclusion 4)", _mass),
    Conclusion("axle load", "4b", "a higher axle load raises the peak critical speed (Figure 6-1; "
               "conclusion 2)", _axle_load),
)


def case_parameters(params: WheelsetParameters | None = None) -> WheelsetParameters:
    """The :data:`CASES` as one parameter family (in their order), from ``params`` (default garg-base)."""
    p = get_preset("garg-base") if params is None else params
    names = sorted({k for c in CASES.values() for k in c})
    values = {n: [c.get(n, getattr(p, n)) for c in CASES.values()] for n in names}
    return p.sweep(**values)


@dataclass(frozen=True, repr=False)
class ConclusionTable(TabularResult):
    """Result of :func:`report_conclusions`: one row per conclusion and source.

    Attributes
    ----------
    number, conclusion, source, detail : ndarray of str
        The conclusion's number and key, where the peaks come from (``'report DF'``,
        ``'sidf DF'``, ``'exact orbits'``) and the numbers in words.
    value : ndarray
        The ratio or change the statement is about (1).
    holds : ndarray of bool
    peaks : Mapping[str, Mapping[str, float]]
        Source -> case -> peak critical speed (length/time).
    units : Mapping[str, str]
    """

    number: np.ndarray
    conclusion: np.ndarray
    source: np.ndarray
    value: np.ndarray
    holds: np.ndarray
    detail: np.ndarray
    peaks: Mapping[str, Mapping[str, float]] = field(default_factory=dict, repr=False)
    units: Mapping[str, str] = field(default_factory=dict)

    _columns: ClassVar[tuple[str, ...]] = ("number", "conclusion", "source", "value", "holds", "detail")
    no_plot_reason: ClassVar[str] = (
        "a table of verdicts (does each conclusion hold with each source); plot the studies it "
        "comes from: report_study(name).plot_peaks()")

    def verdict(self, key: str) -> dict:
        """``{source: holds}`` of conclusion ``key``."""
        key = check_choice(key, {str(k): str(k) for k in dict.fromkeys(self.conclusion)}, "conclusion")
        m = self.conclusion == key
        return {str(s): bool(h) for s, h in zip(self.source[m], self.holds[m])}

    def pivot(self) -> dict:
        """``{conclusion: {source: holds}}`` — the "does it survive" table."""
        return {c.key: self.verdict(c.key) for c in CONCLUSIONS}


def report_conclusions(params: WheelsetParameters | None = None, profile=None, *,
                       variants=("report", "sidf"), exact: bool = False, progress=None,
                       **kwargs) -> ConclusionTable:
    """Evaluate :data:`CONCLUSIONS` with each describing function and, optionally, exact orbits.

    Parameters
    ----------
    params : WheelsetParameters, optional
        Base wheelset, default ``garg-base`` (the report's; ``k_track = 1e6`` for the
        describing functions, ``inf`` for the exact orbits).
    profile : optional
        Default ``garg-conical-new`` (all the report's studies use it).
    variants : sequence of {'report', 'sidf'}
    exact : bool, default False
        Also from exact fold orbits, one per case (about a minute or two in all).
    progress : callable ``progress(case, orbit)``, optional
        Called after every exact fold.

    Returns
    -------
    ConclusionTable
    """
    check_kwargs(kwargs, "report_conclusions")
    prof = get_profile("garg-conical-new") if profile is None else profile
    fam = case_parameters(params)
    names = list(CASES)
    peaks = {}
    for v in variants:
        d = bifurcation_family(fam, prof, conicity_df=v)
        peaks[f"{v} DF"] = dict(zip(names, (float(x) for x in d.fold_speed)))
    if exact:
        from .exact import exact_fold

        out = {}
        for i, name in enumerate(names):  # one exact fold per case: shooting is not vectorized
            orbit = exact_fold(fam[i], prof)
            out[name] = float(orbit.speed)
            if progress is not None:
                progress(name, orbit)
        peaks["exact orbits"] = out
    rows = []
    for c in CONCLUSIONS:
        for source, P in peaks.items():
            value, holds, detail = c.check(P)
            rows.append((c.number, c.key, source, float(value), bool(holds), detail))
    col = lambda k, dtype=None: np.array([r[k] for r in rows], dtype=dtype)  # noqa: E731
    L, T = fam.units.length, fam.units.time
    return ConclusionTable(
        number=col(0, str), conclusion=col(1, str), source=col(2, str), value=col(3, float),
        holds=col(4, bool), detail=col(5, str), peaks=peaks,
        units={"number": "", "conclusion": "", "source": "", "value": "1", "holds": "",
               "detail": "", "peaks": f"{L}/{T}"},
    )
