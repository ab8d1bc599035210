"""The closed-form bifurcation diagram of a whole parameter family at once.

For a family of wheelsets (:mod:`~dfhunt.wheelset.parameters`: array fields,
``params.shape``) the report's ``V_cr(Y)`` curve of every member is one
broadcast evaluation of the closed form
(:func:`~dfhunt.wheelset.closed_form.critical_speed_curve`, shape
``params.shape + (amplitudes,)``); the diagram's features are then located for
all members together, with the algorithm of
:func:`~dfhunt.wheelset.hunting.bifurcation_diagram`:

* stability of every row from the slope of ``V(Y)`` (``dV/dY > 0``: stable);
* the folds at the sign changes of consecutive differences, refined as roots of
  the centred derivative — the folds of all members in one vectorized
  regula-falsi iteration in which every member iterates exactly as it would
  alone (:func:`~dfhunt.engine.roots.grouped_bracketed_roots`);
* the Hopf point ``V(0)``, the lowest speed with a limit cycle and — what a
  parameter study plots (the report's Figure 6-7) — the **highest** speed with
  a limit cycle inside the profile's validity (:attr:`BifurcationFamily.fold_speed`):
  the highest maximum fold, or an end of the branch when the curve has none above it.

``family.member(i)`` is the :class:`~dfhunt.wheelset.hunting.BifurcationDiagram`
of one member, identical (every number, bit for bit) to
``bifurcation_diagram(params[i], ...)``; :func:`highest_speed` gives the same
peak for any single diagram, whatever its route.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from typing import ClassVar, Mapping

import numpy as np

from .._validation import check_kwargs
from ..engine.roots import BRACKET_MAXITER, grouped_bracketed_roots
from ..results import TabularResult, describe_blocks, to_jsonable
from .bifurcation import (
    DIAGRAM_FOLD_XTOL_REL,
    FAMILY_METHODS,
    FOLD_SLOPE_REL_STEP,
    BifurcationDiagram,
    Fold,
)
from .closed_form import closed_form_columns, critical_speed_curve
from .creep import creep_model
from .parameters import WheelsetParameters
from .quasilinear import QuasiLinearWheelset, check_diagram_size
from .report_df import DEFAULT_CONICITY_DF, get_conicity_df
from .verdict import regime_ranges

__all__ = ["BifurcationFamily", "bifurcation_family", "highest_speed"]

#: Where a speed of the diagram lies: codes of the ``*_at`` arrays.
_AT = np.array(["hopf", "fold", "validity limit", "none"])


@dataclass(frozen=True, repr=False)
class BifurcationFamily(TabularResult):
    """Result of :func:`bifurcation_family`: one closed-form bifurcation diagram per family member.

    Per-member arrays have the family's shape ``S = params.shape``; per-row arrays
    ``S + (n,)`` with ``n`` amplitudes.

    Attributes
    ----------
    amplitude : ndarray, shape (n,)
        Amplitude grid ``Y`` (length), from 0.
    speed, frequency : ndarray, shape S + (n,)
        ``V(Y)`` (length/time) and the cycle frequency (rad/time); NaN where invalid.
    stable, valid : ndarray of bool, shape S + (n,)
    branch : ndarray of int, shape S + (n,)
    reason : ndarray of str, shape S + (n,)
    hopf_speed, hopf_frequency : ndarray, shape S
        ``V(0)`` (length/time) and its frequency (rad/time): the linear critical speed
        of the profile with its zero-amplitude gravitational stiffnesses.
    hopf_kind : ndarray of str, shape S
        ``'supercritical'``, ``'subcritical'``, ``'undetermined'`` (no cycle at the first amplitude
        above 0) or ``'none'``.
    fold_speed, fold_amplitude, fold_frequency : ndarray, shape S
        The highest speed with a limit cycle inside the validity (length/time), its
        amplitude (length) and frequency (rad/time): the peak of ``V_cr(Y1)``.
    fold_at : ndarray of str, shape S
        ``'fold'`` when the peak is a (refined) fold, ``'hopf'`` or ``'validity limit'``
        when it is an end of the branch, ``'none'`` without a valid row.
    lowest_speed, lowest_speed_amplitude : ndarray, shape S
        The lowest speed with a limit cycle inside the validity (length/time) and its
        amplitude (length).
    lowest_speed_at : ndarray of str, shape S
        ``'hopf'``, ``'fold'``, ``'validity limit'`` or ``'none'``.
    folds : tuple of tuple of Fold
        Every fold of every member (flat C order of the family).
    method, conicity_df : str
    params : WheelsetParameters
        The family.
    profile, lateral_blocks
    units : Mapping[str, str]
    """

    amplitude: np.ndarray = field(repr=False)
    speed: np.ndarray = field(repr=False)
    frequency: np.ndarray = field(repr=False)
    stable: np.ndarray = field(repr=False)
    branch: np.ndarray = field(repr=False)
    valid: np.ndarray = field(repr=False)
    reason: np.ndarray = field(repr=False)
    hopf_speed: np.ndarray = field(repr=False)
    hopf_frequency: np.ndarray = field(repr=False)
    hopf_kind: np.ndarray = field(repr=False)
    fold_speed: np.ndarray = field(repr=False)
    fold_amplitude: np.ndarray = field(repr=False)
    fold_frequency: np.ndarray = field(repr=False)
    fold_at: np.ndarray = field(repr=False)
    lowest_speed: np.ndarray = field(repr=False)
    lowest_speed_amplitude: np.ndarray = field(repr=False)
    lowest_speed_at: np.ndarray = field(repr=False)
    folds: tuple = field(repr=False)
    method: str
    conicity_df: str
    params: WheelsetParameters = field(repr=False)
    profile: object = field(repr=False)
    lateral_blocks: tuple = field(default=(), repr=False)
    units: Mapping[str, str] = field(default_factory=dict)

    _columns: ClassVar[tuple[str, ...]] = (
        "amplitude", "speed", "frequency", "stable", "branch", "valid", "reason",
    )
    #: Per-member quantities, in the order of :meth:`rows`.
    SUMMARY: ClassVar[tuple[str, ...]] = (
        "hopf_speed", "hopf_frequency", "hopf_kind", "fold_speed", "fold_amplitude",
        "fold_frequency", "fold_at", "lowest_speed", "lowest_speed_amplitude", "lowest_speed_at",
    )

    @property
    def shape(self) -> tuple:
        """The family's shape."""
        return self.params.shape

    def __len__(self):
        return self.params.size

    def _index(self, index):
        if isinstance(index, (int, np.integer)):
            return np.unravel_index(int(index), self.shape)
        return index if isinstance(index, tuple) else (index,)

    def member(self, index):
        """The :class:`~dfhunt.wheelset.hunting.BifurcationDiagram` of one member.

        ``index`` is a flat (C-order) integer or a tuple, as for ``params[index]``.
        """
        idx = self._index(index)
        flat = int(np.ravel_multi_index(idx, self.shape)) if self.shape else 0
        f = lambda name: getattr(self, name)[idx]  # noqa: E731
        units = {k: v for k, v in self.units.items()
                 if k not in self.params.varied and not k.startswith("fold_")}
        d = BifurcationDiagram(
            amplitude=self.amplitude, speed=f("speed"), frequency=f("frequency"),
            stable=f("stable"), branch=f("branch"), valid=f("valid"), reason=f("reason"),
            hopf_speed=float(f("hopf_speed")), hopf_frequency=float(f("hopf_frequency")),
            hopf_kind=str(f("hopf_kind")), folds=self.folds[flat],
            lowest_speed=float(f("lowest_speed")),
            lowest_speed_amplitude=float(f("lowest_speed_amplitude")),
            lowest_speed_at=str(f("lowest_speed_at")), method=self.method,
            conicity_df=self.conicity_df, params=self.params[idx], profile=self.profile,
            lateral_blocks=self.lateral_blocks, speed_table=(), units=units,
            creep=creep_model(None),  # the closed form is the linear-creep model
        )
        return dataclasses.replace(d, regimes=regime_ranges(d))

    def rows(self) -> list[dict]:
        """One JSON-safe dict per member (C order): ``{"values": {name: value}, "hopf_speed", ...}``."""
        out = []
        for idx in np.ndindex(*self.shape):
            row = {"values": {n: to_jsonable(float(self.params.values_of(n)[idx]))
                              for n in self.params.varied}}
            row.update({k: to_jsonable(getattr(self, k)[idx].item()) for k in self.SUMMARY})
            row["folds"] = [f.to_dict() for f in self.folds[int(np.ravel_multi_index(idx, self.shape))
                                                             if self.shape else 0]]
            out.append(row)
        return out

    def columns(self) -> dict[str, np.ndarray]:
        """One row per (member, amplitude): the varied parameters, then the diagram's columns."""
        shape = self.speed.shape
        out = {}
        for n in self.params.varied:
            out[n] = np.broadcast_to(self.params.values_of(n)[..., None], shape).ravel()
        out["amplitude"] = np.broadcast_to(self.amplitude, shape).ravel()
        for k in self._columns[1:]:
            out[k] = np.ravel(getattr(self, k))
        return out

    def _metadata(self):
        return {"rows": self.rows(), "method": self.method, "conicity_df": self.conicity_df,
                "params": self.params.to_dict(),
                "profile": self.profile.to_dict() if hasattr(self.profile, "to_dict") else str(self.profile),
                "lateral_blocks": describe_blocks(self.lateral_blocks)}

    def plot(self, ax=None, **kwargs):
        """Every member's diagram on one axes; see :func:`dfhunt.plotting.studies.bifurcation_family_plot`."""
        from ..plotting.studies import bifurcation_family_plot

        return bifurcation_family_plot(self, ax=ax, **kwargs)


def _pick(member, speed, amplitude, frequency, at, order, n, largest):
    """Per member: the candidate of least (or largest) speed, ties to the lowest ``order``.

    Returns ``speed, amplitude, frequency, at`` arrays of length ``n`` (NaN / 'none'
    for a member without a candidate).  NaN speeds never win.
    """
    key = np.where(np.isfinite(speed), -speed if largest else speed, np.inf)
    o = np.lexsort((order, key, member))
    first = np.ones(o.size, dtype=bool)
    first[1:] = member[o][1:] != member[o][:-1]
    sel = o[first & np.isfinite(key[o])]
    out_v, out_y, out_w = (np.full(n, np.nan) for _ in range(3))
    out_at = np.full(n, 3)
    m = member[sel]
    out_v[m], out_y[m], out_w[m], out_at[m] = speed[sel], amplitude[sel], frequency[sel], at[sel]
    return out_v, out_y, out_w, _AT[out_at]


def bifurcation_family(params: WheelsetParameters, profile, *, conicity_df=DEFAULT_CONICITY_DF,
                       amplitudes=None, lateral_blocks=(), **kwargs) -> BifurcationFamily:
    """Closed-form bifurcation diagrams of every member of a parameter family, at once.

    Parameters
    ----------
    params : WheelsetParameters
        A family (array fields) or a single wheelset (a family of shape ``()``).
    profile, conicity_df, lateral_blocks
        As in :func:`~dfhunt.wheelset.hunting.bifurcation_diagram`.
    amplitudes : array_like, optional
        Amplitude grid from 0 (length); default
        :data:`~dfhunt.wheelset.hunting.DEFAULT_AMPLITUDE_POINTS` points over the
        profile's validity interval.

    Returns
    -------
    BifurcationFamily

    Examples
    --------
    >>> from dfhunt.wheelset import get_preset, get_profile
    >>> fam = bifurcation_family(get_preset("garg-base").sweep(k_psi=[5e4, 1e5, 5e5]),
    ...                          get_profile("garg-conical-new"))
    >>> [round(v, 2) for v in fam.fold_speed.tolist()], fam.fold_at.tolist()
    ([173.84, 184.09, 270.64], ['fold', 'fold', 'fold'])
    >>> round(fam.member(1).folds[0].speed, 3)
    184.094
    """
    check_kwargs(kwargs, "bifurcation_family")
    L, T = params.units.length, params.units.time
    df = get_conicity_df(conicity_df)
    blocks = tuple(lateral_blocks)
    # the model of one member checks the profile's unit and gives the amplitude grid
    Y = QuasiLinearWheelset(params[(0,) * len(params.shape)] if params.is_family else params, profile,
                            df, blocks).amplitude_grid(amplitudes)
    if Y[0] != 0.0:
        raise ValueError(
            f"`amplitudes` must start at 0 ({L}) so that the diagram contains the Hopf point; "
            f"got {Y[0]:g}."
        )
    S, n = params.shape, Y.size
    F = params.size
    check_diagram_size(F, n)  # bounded memory (issue 24.5): refused before computing
    curve = critical_speed_curve(params, profile, Y, conicity_df=df, lateral_blocks=blocks)
    V = np.array(curve.V_cr, dtype=float).reshape(F, n)
    W = np.array(curve.frequency, dtype=float).reshape(F, n)
    valid = np.asarray(curve.valid, dtype=bool).reshape(F, n) & np.isfinite(V)
    reason = np.asarray(curve.reason).astype(str).reshape(F, n)
    V = np.where(valid, V, np.nan)
    W = np.where(valid, W, np.nan)

    dV = np.diff(V, axis=-1)
    slope = np.empty_like(V)
    slope[:, 0] = dV[:, 0] if n > 1 else np.nan
    slope[:, -1] = dV[:, -1] if n > 1 else np.nan
    slope[:, 1:-1] = np.where(np.isfinite(dV[:, :-1] + dV[:, 1:]), dV[:, :-1] + dV[:, 1:],
                              np.where(np.isfinite(dV[:, 1:]), dV[:, 1:], dV[:, :-1]))
    stable = valid & (slope > 0)

    # folds of every member: sign changes of consecutive differences, refined together
    fin = np.isfinite(dV[:, :-1]) & np.isfinite(dV[:, 1:])
    fm, fk = np.nonzero(fin & (np.sign(dV[:, :-1]) * np.sign(dV[:, 1:]) < 0))
    fk = fk + 1
    flat_params = params.take(np.arange(F)) if params.is_family else params

    def speed_at(y, members):
        p = flat_params.take(members) if params.is_family else params
        cols = closed_form_columns(p, profile, np.asarray(y, dtype=float), df, blocks)
        return cols["V_cr"], cols["frequency"]

    yf = vf = wf = np.zeros(0)
    if fm.size:
        h = FOLD_SLOPE_REL_STEP * float(Y[-1] - Y[0])

        def deriv(y, idx):
            m = fm[idx]
            return (speed_at(y + h, m)[0] - speed_at(y - h, m)[0]) / (2 * h)

        lo, hi = Y[fk - 1], Y[fk + 1]
        lo = np.maximum(lo, h)
        every = np.arange(fm.size)
        yf = grouped_bracketed_roots(deriv, lo, hi, deriv(lo, every), deriv(hi, every),
                                     xtol_rel=DIAGRAM_FOLD_XTOL_REL, maxiter=BRACKET_MAXITER,
                                     groups=fm)
        vf, wf = speed_at(yf, fm)
    maxima = dV[fm, fk - 1] > 0
    folds = [[] for _ in range(F)]
    for m, y, v, w, mx in zip(fm, yf, vf, wf, maxima):  # bookkeeping over the (few) folds found
        folds[m].append(Fold(float(y), float(v), float(w), "maximum" if mx else "minimum"))

    starts = valid & np.concatenate([np.ones((F, 1), dtype=bool),
                                     ~valid[:, :-1] | (stable[:, 1:] != stable[:, :-1])], axis=1)
    branch = np.where(valid, np.cumsum(starts, axis=1) - 1, -1)

    v0 = valid[:, 0]
    hopf_v = np.where(v0, V[:, 0], np.nan)
    hopf_w = np.where(v0, W[:, 0], np.nan)
    # the kind is the sign of dV/dY at the Hopf point: undetermined without the next row
    known = v0 & valid[:, 1]
    hopf_kind = np.where(known, np.where(stable[:, 0], "supercritical", "subcritical"),
                         np.where(v0, "undetermined", "none"))

    # candidates of the lowest and highest speed: the Hopf point, the folds, the last valid row
    members = np.arange(F)
    has_row = valid.any(axis=1)
    k_last = n - 1 - np.argmax(valid[:, ::-1], axis=1)
    cand = {
        "member": [members[v0], fm, members[has_row]],
        "speed": [hopf_v[v0], vf, V[has_row, k_last[has_row]]],
        "amplitude": [np.zeros(np.count_nonzero(v0)), yf, Y[k_last[has_row]]],
        "frequency": [hopf_w[v0], wf, W[has_row, k_last[has_row]]],
        "at": [np.zeros(np.count_nonzero(v0), dtype=int), np.ones(fm.size, dtype=int),
               np.full(np.count_nonzero(has_row), 2)],
        "order": [np.zeros(np.count_nonzero(v0)), 1.0 + np.arange(fm.size),
                  np.full(np.count_nonzero(has_row), np.inf)],
    }

    def select(keep_folds, largest):
        parts = {k: [v[0], v[1][keep_folds], v[2]] for k, v in cand.items()}
        c = {k: np.concatenate(v) for k, v in parts.items()}
        return _pick(c["member"], c["speed"], c["amplitude"], c["frequency"], c["at"], c["order"],
                     F, largest)

    low_v, low_y, _, low_at = select(~maxima, largest=False)
    top_v, top_y, top_w, top_at = select(maxima, largest=True)

    units = {"amplitude": L, "speed": f"{L}/{T}", "frequency": f"rad/{T}", "stable": "",
             "branch": "", "valid": "", "reason": "", "hopf_speed": f"{L}/{T}",
             "hopf_frequency": f"rad/{T}", "lowest_speed": f"{L}/{T}",
             "lowest_speed_amplitude": L, "fold_speed": f"{L}/{T}", "fold_amplitude": L,
             "fold_frequency": f"rad/{T}"}
    units.update({name: params.unit_of(name) for name in params.varied})
    rs = lambda a: a.reshape(S + a.shape[1:])  # noqa: E731
    return BifurcationFamily(
        amplitude=Y, speed=rs(V), frequency=rs(W), stable=rs(stable), branch=rs(branch),
        valid=rs(valid), reason=rs(reason), hopf_speed=rs(hopf_v), hopf_frequency=rs(hopf_w),
        hopf_kind=rs(hopf_kind), fold_speed=rs(top_v), fold_amplitude=rs(top_y),
        fold_frequency=rs(top_w), fold_at=rs(top_at), lowest_speed=rs(low_v),
        lowest_speed_amplitude=rs(low_y), lowest_speed_at=rs(low_at),
        folds=tuple(tuple(f) for f in folds), method="closed-form", conicity_df=df.name,
        params=params, profile=profile, lateral_blocks=blocks, units=units,
    )


def highest_speed(diagram) -> tuple[float, float, float, str]:
    """``(speed, amplitude, frequency, at)`` of the highest speed with a cycle on a single diagram.

    The rule of :attr:`BifurcationFamily.fold_speed` — the highest of the Hopf point,
    the maximum folds and the last valid row, ties to the first of them — for any
    :class:`~dfhunt.wheelset.hunting.BifurcationDiagram`, whatever its route.
    """
    cand = []
    if diagram.valid[0]:
        cand.append((diagram.hopf_speed, 0.0, diagram.hopf_frequency, "hopf"))
    cand += [(f.speed, f.amplitude, f.frequency, "fold") for f in diagram.folds if f.kind == "maximum"]
    last = np.nonzero(diagram.valid)[0]
    if last.size:
        k = last[-1]
        cand.append((float(diagram.speed[k]), float(diagram.amplitude[k]),
                     float(diagram.frequency[k]), "validity limit"))
    cand = [c for c in cand if math.isfinite(c[0])]
    if not cand:
        return math.nan, math.nan, math.nan, "none"
    best = cand[0]
    for c in cand[1:]:
        if c[0] > best[0]:
            best = c
    return tuple(float(x) for x in best[:3]) + (best[3],)


FAMILY_METHODS["closed-form"] = bifurcation_family
