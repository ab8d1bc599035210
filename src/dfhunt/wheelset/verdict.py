"""What a set of limit cycles means: the centred wheelset's stability and a one-sentence verdict.

"0 limit cycles" reads the same whether the wheelset is safe or not: at a speed
below the linear critical speed the centred wheelset is stable and no cycle means
every disturbance decays; above it the centre is unstable and no cycle means the
motion grows until it leaves the profile's validity (flange contact).  Every
limit-cycle, orbit and bifurcation result therefore states

* ``centre_stable`` — the linear stability of the centred wheelset at that speed,
  from the profile linearised at ``y = 0`` **with** its zero-amplitude ``K_g``,
  ``K_a`` (:func:`dfhunt.wheelset.linear.linear_stability` with ``profile=``),
  by the eigenvalue route (spectral abscissa < 0) cross-checked against the
  Routh-Hurwitz criterion (all coefficients and ``H3`` positive)
  (:func:`centre_stability`); and
* ``verdict`` — one sentence combining it with the cycles found, ordered by
  amplitude (:func:`stability_verdict`):

  ``'stable'``
      centre stable, no cycle within the validity: disturbances decay;
  ``'stable-bounded-basin'``
      centre stable, but an unstable cycle at ``A`` bounds the basin of attraction:
      larger disturbances grow (to a stable cycle beyond, or out of the validity);
  ``'hunting'``
      centre unstable, small disturbances grow to the stable cycle at ``A``;
  ``'unstable'``
      centre unstable and no bounded (stable) cycle within the profile's validity.

For a bifurcation diagram :func:`regime_ranges` gives the speed ranges of each
regime: the regime can change only at the Hopf speed, the folds and the speeds
where a branch enters or leaves the amplitude grid's valid range, so it is
evaluated once between consecutive such speeds.  A fifth regime, ``'undetermined'``,
is only a range's: where a saturated-creep harmonic balance ends inside the validity
(:attr:`~dfhunt.wheelset.bifurcation.BifurcationDiagram.balance_end`), the speeds on the
side its branch was heading (above the end's speed if the branch rises there, below it
if it falls) rest on the rows beyond the end, which the balance does not have.
A sixth, ``'unresolved'``, is only a range's too: once the folds of a diagram on a contact
table have been checked (:func:`dfhunt.wheelset.fold_check.check_fold_resolution`), the ranges
are bounded by the resolved folds only; a range inside which the table's regime changes at
folds its grid does not resolve is ``'unresolved'`` and lists the table's regimes there
(``"on_table"``), never a finding.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import ClassVar, Mapping

import numpy as np

from ..results import TabularResult
from .linear import linear_stability, profile_linearisation
from .parameters import WheelsetParameters
from .plant import Wheelset

__all__ = ["CentreStability", "centre_stability", "stability_verdict", "cycles_verdict",
           "regime_ranges", "REGIMES", "BOUNDARY_ABSCISSA_RTOL", "BREAKPOINT_RTOL", "saturation_caveat"]

#: The regimes of :func:`stability_verdict`: key -> meaning.
REGIMES = {
    "stable": "centred wheelset stable, no limit cycle within the validity: disturbances decay",
    "stable-bounded-basin": "centred wheelset stable, but an unstable cycle bounds its basin: larger "
                            "disturbances grow",
    "hunting": "centred wheelset unstable: small disturbances grow to a stable hunting cycle",
    "unstable": "centred wheelset unstable and no bounded cycle within the profile's validity",
    "undetermined": "not known: the harmonic balance ends inside the profile's validity and the "
                    "cycles at these speeds would continue its branch beyond its last amplitude "
                    "(check with exact orbits, dfhunt orbit --creep)",
    "unresolved": "not resolved by the contact table: on the table the regime changes inside this "
                  "range at folds its grid does not resolve (left out; each fold's resolution says why)",
}
#: Breakpoints of :func:`regime_ranges` closer than this (relative) are one speed.
BREAKPOINT_RTOL = 1e-9
#: A spectral abscissa below this fraction of the largest eigenvalue modulus counts as the
#: stability boundary itself, where the eigenvalue and Routh-Hurwitz routes may round differently.
BOUNDARY_ABSCISSA_RTOL = 1e-10


@dataclass(frozen=True, repr=False)
class CentreStability(TabularResult):
    """Linear stability of the centred wheelset at one or more speeds (:func:`centre_stability`).

    Attributes
    ----------
    speed : ndarray
        Speeds (length/time).
    stable : ndarray of bool
        Linearly (asymptotically) stable: spectral abscissa < 0.
    spectral_abscissa : ndarray
        Largest real part of the eigenvalues of the linearised state matrix (1/time).
    hurwitz_stable : ndarray of bool
        Routh-Hurwitz: ``a3, a2, a1, a0 > 0`` and ``H3 = a3 a2 a1 - a1^2 - a3^2 a0 > 0``.
    critical_speed : float
        Linear critical speed of the same linearisation (length/time; inf if stable at
        every speed; NaN when the centred conicity is <= 0, where the stability does not
        depend on the speed).
    model : str
        The linearisation (:attr:`LinearStability.model_description`).
    units : Mapping[str, str]
    """

    speed: np.ndarray
    stable: np.ndarray
    spectral_abscissa: np.ndarray
    hurwitz_stable: np.ndarray
    critical_speed: float
    model: str
    units: Mapping[str, str] = field(default_factory=dict)

    _columns: ClassVar[tuple[str, ...]] = ("speed", "stable", "spectral_abscissa", "hurwitz_stable")
    no_plot_reason: ClassVar[str] = (
        "one stability flag per speed; plot the bifurcation diagram, whose regimes it decides")


def centre_stability(params: WheelsetParameters, profile, speed, *,
                     lateral_blocks=()) -> CentreStability:
    """Linear stability of the centred wheelset at ``speed`` (vectorized), by two routes.

    The profile (and any lateral block) is linearised at ``y = 0``
    (:func:`dfhunt.wheelset.linear.profile_linearisation`: centred conicity,
    ``K_g*(0)`` in series with ``params.k_track``, ``K_a*(0)``).  The eigenvalue
    route (sign of the spectral abscissa) and the Routh-Hurwitz criterion must
    agree, and both must agree with ``speed < critical_speed``; away from the
    boundary itself (spectral abscissa within :data:`BOUNDARY_ABSCISSA_RTOL` of 0)
    a disagreement raises ``RuntimeError`` (it would be a bug).

    Parameters
    ----------
    params : WheelsetParameters
    profile : PolynomialProfile or any object of the profile protocol
    speed : float or array_like
        Forward speed(s) (length/time), > 0.
    lateral_blocks : sequence, default ()

    Returns
    -------
    CentreStability

    Examples
    --------
    >>> from dfhunt.wheelset import get_preset, get_profile
    >>> c = centre_stability(get_preset("garg-base"), get_profile("garg-conical-new"), [100.0, 200.0])
    >>> c.stable.tolist(), round(c.critical_speed, 3)
    ([True, False], 181.124)
    """
    V = np.asarray(speed, dtype=float)
    if V.size == 0 or not np.all(np.isfinite(V)) or np.any(V <= 0):
        L, T = params.units.length, params.units.time
        raise ValueError(f"`speed` must hold finite speeds > 0 ({L}/{T}); got {speed!r}.")
    blocks = tuple(lateral_blocks)
    alpha, kg, ka = profile_linearisation(params, profile, blocks)
    L, T = params.units.length, params.units.time
    if alpha > 0:
        lin = linear_stability(params, profile=profile, lateral_blocks=blocks, method="routh-hurwitz")
        critical, model = float(lin.critical_speed), lin.model_description
    else:
        # no kinematic oscillation: a0 (hence the stability) does not depend on the speed, so the
        # centre is stable at every speed or at none; there is no critical speed
        critical = math.nan
        model = (f"profile {getattr(profile, 'name', '') or 'custom'} linearised at y = 0: centred "
                 f"conicity {alpha:.6g} <= 0 (no kinematic oscillation), K_g = {kg:.6g} "
                 f"{params.unit_of('k_y')}, K_a = {ka:.6g} {params.unit_of('k_psi')}")
    ws = Wheelset(params)
    ev = np.linalg.eigvals(ws.state_matrix(V, alpha, kg, ka))
    sa = np.max(ev.real, axis=-1)
    a3, a2, a1, a0 = (np.asarray(a, dtype=float) for a in
                      np.broadcast_arrays(*ws.characteristic_coefficients(V, alpha, kg, ka)))
    H3 = a3 * a2 * a1 - a1**2 - a3**2 * a0
    hurwitz = (a3 > 0) & (a2 > 0) & (a1 > 0) & (a0 > 0) & (H3 > 0)
    eig_stable = sa < 0
    boundary = np.abs(sa) <= BOUNDARY_ABSCISSA_RTOL * np.max(np.abs(ev), axis=-1)
    below = eig_stable if math.isnan(critical) else V < critical
    bad = ~boundary & ((eig_stable != hurwitz) | (eig_stable != below))
    # where the eigenvalues cannot tell (the spectral abscissa within rounding of the largest
    # eigenvalue: at 1e-6 ft/s the creep damping is ~1e10 1/s), the two exact sign tests decide
    # when they agree; on the boundary itself they may not, and the eigenvalues' sign stands
    stable = np.where(boundary & (hurwitz == below), hurwitz, eig_stable)
    if np.any(bad):
        v = float(V[bad].ravel()[0])
        raise RuntimeError(
            f"centre stability at V = {v:g}: eigenvalue route ({bool(stable[bad].ravel()[0])}), "
            f"Routh-Hurwitz ({bool(hurwitz[bad].ravel()[0])}) and the critical speed "
            f"{critical:g} disagree; please report this."
        )
    return CentreStability(speed=V, stable=stable, spectral_abscissa=sa, hurwitz_stable=hurwitz,
                           critical_speed=critical, model=model,
                           units={"speed": f"{L}/{T}", "stable": "", "spectral_abscissa": f"1/{T}",
                                  "hurwitz_stable": "", "critical_speed": f"{L}/{T}"})


def _limit_phrase(limit: float, is_validity: bool, L: str) -> str:
    if not math.isfinite(limit):
        return "within the amplitudes searched"
    what = "the profile's validity" if is_validity else "the amplitudes searched"
    return f"within {what} (|y| <= {limit:g} {L})"


def stability_verdict(centre_stable: bool, amplitudes, stable, *, limit: float, length_unit: str,
                      limit_is_validity: bool = True, what: str = "cycle",
                      clearance: float | None = None) -> tuple[str, str]:
    """The regime and one-sentence verdict of the cycles at one speed.

    Parameters
    ----------
    centre_stable : bool
        Linear stability of the centred wheelset (:func:`centre_stability`).
    amplitudes : sequence of float
        Amplitudes of the cycles found (length), any order.
    stable : sequence of bool
        Their stability.
    limit : float
        Largest amplitude searched (length), normally the profile's validity limit.
    length_unit : str
    limit_is_validity : bool, default True
        Whether ``limit`` is the profile's validity limit (wording only).
    what : str, default 'cycle'
        Noun for a cycle (e.g. ``'orbit'`` for exact periodic orbits).
    clearance : float, optional
        Flange clearance (length): a stable cycle larger than it is said to run in flange
        contact.

    Returns
    -------
    regime : str
        A key of :data:`REGIMES`.
    verdict : str

    Examples
    --------
    >>> print(stability_verdict(True, [0.1228], [False], limit=0.185, length_unit="ft")[1])
    stable, but the unstable cycle at Y = 0.1228 ft bounds the basin: larger disturbances grow beyond the profile's validity (|y| <= 0.185 ft).
    >>> stability_verdict(False, [], [], limit=0.185, length_unit="ft")[0]
    'unstable'
    """
    L = length_unit
    order = np.argsort(np.asarray(amplitudes, dtype=float), kind="stable")
    cyc = [(float(np.asarray(amplitudes, dtype=float)[i]), bool(np.asarray(stable)[i])) for i in order]
    within = _limit_phrase(limit, limit_is_validity, L)

    def contact(a):
        """', in flange contact (...)' for a stable cycle beyond the flange clearance."""
        if clearance is None or not a > clearance:
            return ""
        return f", in flange contact (beyond the {clearance:.4g} {L} flange clearance)"

    def beyond(start):
        """Where disturbances larger than the unstable cycle cyc[start - 1] go."""
        nxt = next((a for a, s in cyc[start:] if s), None)
        if nxt is None:
            return f"beyond {within.replace('within ', '')}"
        return f"to the stable {what} at Y = {nxt:.4g} {L}{contact(nxt)}"

    if centre_stable:
        if not cyc:
            return "stable", (f"stable: the centred wheelset is linearly stable and there is no "
                              f"limit {what} {within}: disturbances within it decay.")
        i = next((k for k, (_, s) in enumerate(cyc) if not s), None)
        if i is None:  # only stable cycles (a degenerate count): report them
            a = cyc[0][0]
            return "stable", (f"stable: the centred wheelset is linearly stable; a stable {what} "
                              f"exists at Y = {a:.4g} {L}.")
        a = cyc[i][0]
        return "stable-bounded-basin", (
            f"stable, but the unstable {what} at Y = {a:.4g} {L} bounds the basin: larger "
            f"disturbances grow {beyond(i + 1)}.")
    i = next((k for k, (_, s) in enumerate(cyc) if s), None)
    if i is None:
        return "unstable", (f"unstable with no bounded {what} {within}: the centred wheelset is "
                            "linearly unstable and disturbances grow until they leave it "
                            "(towards flange contact).")
    a = cyc[i][0]
    text = (f"hunting on the stable {what} at Y = {a:.4g} {L}{contact(a)}: the centred wheelset "
            "is linearly unstable and small disturbances grow to it")
    j = next((k for k, (_, s) in enumerate(cyc) if k > i and not s), None)
    if j is not None:
        text += (f"; beyond the unstable {what} at Y = {cyc[j][0]:.4g} {L} disturbances grow "
                 f"{beyond(j + 1)}")
    return "hunting", text + "."


def saturation_caveat(creep, amplitudes, stable, *, speed: float, length_unit: str) -> str:
    """A caveat sentence for the large stable cycles of a saturated-creep balance, or ``''``.

    With saturated creep a stable cycle larger than an unstable one at the same speed lies on
    the balance's large-amplitude branch (beyond its minimum fold): there the saturated creep
    force is far from sinusoidal and, for garg-base on garg-conical-new at ``mu = 0.3``, the
    exact equations have no such cycle (shooting from it lands on the unstable orbit 2-11 %
    away: docs/creep.md).  Such a cycle is a first-harmonic prediction to check with exact
    orbits; the caveat names them and the command that checks them.  Linear creep (or None)
    gives ``''``.

    Examples
    --------
    >>> from dfhunt.wheelset import creep_model
    >>> saturation_caveat(creep_model("she:0.3"), [0.03, 0.10], [True, False], speed=183.0,
    ...                   length_unit="ft")
    ''
    >>> saturation_caveat(creep_model(None), [0.1, 0.12], [False, True], speed=183.0, length_unit="ft")
    ''
    """
    if creep is None or creep.is_linear:
        return ""
    Y = np.asarray(amplitudes, dtype=float)
    st = np.asarray(stable, dtype=bool)
    if not (Y.size and np.any(~st)):
        return ""
    big = Y[st & (Y > np.min(Y[~st]))]
    if big.size == 0:
        return ""
    where = ", ".join(f"{a:.4g}" for a in np.sort(big))
    return (f"Caveat ({creep.label}): the stable cycle at Y = {where} {length_unit} lies beyond an "
            "unstable one, on the balance's large-amplitude branch, where the first harmonic of the "
            "saturated creep force is poor and the exact equations may have no such cycle "
            f"(docs/creep.md); check it with dfhunt orbit --speed {speed:g} --creep {creep.label}.")


def cycles_verdict(params: WheelsetParameters, profile, speed: float, amplitudes, stable, *,
                   lateral_blocks=(), limit: float | None = None, what: str = "cycle") -> dict:
    """``centre_stable``, ``regime``, ``verdict`` and the centre's ``critical_speed`` at one speed.

    :func:`centre_stability` at ``speed`` combined with the cycles found
    (:func:`stability_verdict`); ``limit`` defaults to the profile's validity limit.
    """
    c = centre_stability(params, profile, float(speed), lateral_blocks=lateral_blocks)
    ymax = float(profile.max_amplitude)
    lim = ymax if limit is None else float(limit)
    clearances = [float(b.clearance) for b in lateral_blocks
                  if hasattr(b, "clearance") and hasattr(b, "stiffness")]
    regime, text = stability_verdict(bool(c.stable), amplitudes, stable, limit=lim,
                                     length_unit=params.units.length,
                                     limit_is_validity=lim >= ymax * (1.0 - 1e-12), what=what,
                                     clearance=min(clearances) if clearances else None)
    return {"centre_stable": bool(c.stable), "regime": regime, "verdict": text,
            "critical_speed": float(c.critical_speed)}


def regime_ranges(diagram, *, max_speed_factor: float = 2.0) -> tuple:
    """Speed ranges of each regime of a bifurcation diagram (closed-form branches).

    Parameters
    ----------
    diagram : BifurcationDiagram
        With ``amplitude``, ``speed`` (``V(Y)``), ``valid``, ``folds``,
        ``params``, ``profile`` and ``lateral_blocks``.
    max_speed_factor : float, default 2
        The last range is reported up to ``inf``; this only places the point at
        which its regime is evaluated (beyond the last breakpoint).

    Returns
    -------
    tuple of dict
        ``{"from", "to", "regime", "centre_stable", "description"}`` in speed order
        (length/time; ``to`` may be inf); adjacent ranges of one regime merged.  With a
        balance end (``diagram.balance_end``, saturated creep) its speed is a breakpoint only
        as the edge of the ``'undetermined'`` ranges: those on the side the branch was heading
        (module docstring), whose cycles would continue it beyond its last amplitude.
        Folds flagged ``resolved=False`` (:func:`~dfhunt.wheelset.fold_check.check_fold_resolution`)
        are no breakpoints: a range inside which the table's regime changes at them is
        ``'unresolved'``, with ``"on_table"`` (its parts ``{"from", "to", "regime"}`` on the table).
    """
    p = diagram.params
    Y = np.asarray(diagram.amplitude, dtype=float)
    V = np.asarray(diagram.speed, dtype=float)
    valid = np.asarray(diagram.valid, dtype=bool) & np.isfinite(V)
    centre = centre_stability(p, diagram.profile, 1.0, lateral_blocks=diagram.lateral_blocks)
    vc = centre.critical_speed
    if not math.isfinite(vc):
        vc = math.nan  # no speed at which the centre changes stability
    # breakpoints: the linear critical speed, the folds, the ends of every valid run
    edges = np.flatnonzero(np.diff(np.concatenate([[0], valid.astype(int), [0]])))
    run_ends = np.concatenate([edges[0::2], edges[1::2] - 1]) if edges.size else np.zeros(0, int)
    firm = [vc] + [f.speed for f in diagram.folds if getattr(f, "resolved", None) is not False] \
        + [float(V[k]) for k in run_ends]
    loose = [f.speed for f in diagram.folds if getattr(f, "resolved", None) is False]
    bps = _breakpoints(firm + loose)
    firm = _breakpoints(firm)
    mids = np.concatenate([[0.5 * bps[0]], 0.5 * (bps[:-1] + bps[1:]),
                           [bps[-1] * max(float(max_speed_factor), 1.0 + 1e-6)]])
    # cycles at each midpoint: sign changes of V(Y) - v along the grid (vectorized over speeds)
    f = V[None, :] - mids[:, None]
    ok = valid[None, :-1] & valid[None, 1:]
    cross = ok & (np.sign(f[:, :-1]) * np.sign(f[:, 1:]) < 0)
    grows = f[:, 1:] > f[:, :-1]  # V increasing with Y at the crossing: stable cycle
    cstab = centre_stability(p, diagram.profile, mids, lateral_blocks=diagram.lateral_blocks).stable
    regimes = []
    for k in range(mids.size):  # one classification per range (a handful)
        idx = np.flatnonzero(cross[k])
        regimes.append(stability_verdict(bool(cstab[k]), Y[idx], grows[k, idx],
                                         limit=float(Y[valid][-1]) if valid.any() else math.nan,
                                         length_unit=p.units.length)[0])
    end = getattr(diagram, "balance_end", None)
    if end is not None:  # the branch carries on beyond its end, towards higher (rising) speeds
        beyond = mids > end["speed"] if end["stable"] else mids < end["speed"]
        regimes = ["undetermined" if b else r for r, b in zip(regimes, beyond)]
    lo = np.concatenate([[0.0], bps])
    hi = np.concatenate([bps, [math.inf]])
    # a range starts at 0 or at a firm breakpoint: an unresolved fold only splits it on the table
    starts = np.concatenate([[True], _is_firm(bps, firm)])
    out = []
    for a, b, r, c, new in zip(lo, hi, regimes, cstab, starts):
        if not new:
            last = out[-1]
            last["on_table"].append({"from": float(a), "to": float(b), "regime": r})
            last["to"] = float(b)
            continue
        out.append({"from": float(a), "to": float(b), "regime": r, "centre_stable": bool(c),
                    "on_table": [{"from": float(a), "to": float(b), "regime": r}]})
    for rng in out:
        parts = _merged(rng.pop("on_table"))
        if len({q["regime"] for q in parts}) > 1:
            rng["regime"] = "unresolved"
            rng["on_table"] = parts
    merged = []
    for rng in out:
        if (merged and merged[-1]["regime"] == rng["regime"] != "unresolved"
                and merged[-1]["centre_stable"] == rng["centre_stable"]):
            merged[-1]["to"] = rng["to"]
            continue
        merged.append(rng)
    return tuple({**r, "description": REGIMES[r["regime"]]} for r in merged)


def _breakpoints(speeds) -> np.ndarray:
    """The positive finite ``speeds`` sorted, one per cluster within :data:`BREAKPOINT_RTOL`
    (``V(0)`` of the branch and the centre's critical speed are one point by two routes)."""
    bps = np.unique(np.asarray([b for b in speeds if math.isfinite(b) and b > 0], dtype=float))
    if bps.size:
        bps = bps[np.concatenate([[True], np.diff(bps) > BREAKPOINT_RTOL * bps[1:]])]
    return bps if bps.size else np.array([1.0])


def _is_firm(bps, firm) -> np.ndarray:
    """Which breakpoints are (within :data:`BREAKPOINT_RTOL`) one of the ``firm`` ones."""
    d = np.abs(bps[:, None] - firm[None, :])
    return np.any(d <= BREAKPOINT_RTOL * np.maximum(bps[:, None], firm[None, :]), axis=1)


def _merged(parts) -> list:
    """Adjacent parts of one regime as one."""
    out = []
    for q in parts:
        if out and out[-1]["regime"] == q["regime"]:
            out[-1]["to"] = q["to"]
        else:
            out.append(dict(q))
    return out
