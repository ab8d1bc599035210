"""The closed-form bifurcation diagram of a whole parameter family at once.

For a family of wheelsets (:mod:`~dfhunt.wheelset.parameters`: array fields,
``params.shape``) the report's ``V_cr(Y)`` curve of every member is one
broadcast evaluation of the closed form
(:func:`~dfhunt.wheelset.closed_form.critical_speed_curve`, shape
``params.shape + (amplitudes,)``); the diagram's features are then located for
all members together, with the algorithm of
:func:`~dfhunt.wheelset.bifurcation.bifurcation_diagram`:

* stability of every row from the slope of ``V(Y)`` (``dV/dY > 0``: stable);
* the folds at the sign changes of consecutive differences, refined as roots of
  the centred derivative — the folds of all members in one vectorized
  regula-falsi iteration in which every member iterates exactly as it would
  alone (:func:`~dfhunt.engine.roots.grouped_bracketed_roots`);
* the Hopf point ``V(0)``, the lowest speed with a limit cycle and — what a
  parameter study plots (the report's Figure 6-7) — the **highest** speed with
  a limit cycle inside the profile's validity (:attr:`BifurcationFamily.fold_speed`):
  the highest maximum fold, or an end of the branch when the curve has none above it.

``family.member(i)`` is the :class:`~dfhunt.wheelset.bifurcation.BifurcationDiagram`
of one member, identical (every number, bit for bit) to
``bifurcation_diagram(params[i], ...)``; :func:`highest_speed` gives the same
peak for any single diagram, whatever its route.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from typing import ClassVar, Mapping

import numpy as np

from .._validation import check_kwargs
from ..results import TabularResult, describe_blocks, to_jsonable
from .closed_form import closed_form_columns, closed_form_speed, decode_reasons
from .creep import LINEAR_CREEP
from .diagram import BifurcationDiagram, DiagramSpeeds, diagram_features, fold_units
from .model import HuntingModel, as_hunting_model
from .parameters import WheelsetParameters
from .quasilinear import check_diagram_size, member_chunks
from .verdict import regime_ranges

__all__ = ["BifurcationFamily", "bifurcation_family", "highest_speed"]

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
        The smallest integer type that holds ``n`` (int16 up to 32,767 amplitudes).
    reason : ndarray of str (object), shape S + (n,)
        Property: ``reason_labels[reason_code]``, made on access (eight bytes a row, the
        strings shared); ``member(i).reason`` decodes one row.
    reason_code : ndarray of uint8, shape S + (n,)
        The rows' reasons as codes into ``reason_labels`` (0: valid, ``''``): one byte a row.
    reason_labels : tuple of str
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
    model : HuntingModel
        The family's model (:class:`~dfhunt.wheelset.model.HuntingModel`); ``member(i)`` carries
        ``model.member(i)``.
    """

    amplitude: np.ndarray = field(repr=False)
    speed: np.ndarray = field(repr=False)
    frequency: np.ndarray = field(repr=False)
    stable: np.ndarray = field(repr=False)
    branch: np.ndarray = field(repr=False)
    valid: np.ndarray = field(repr=False)
    reason_code: np.ndarray = field(repr=False)
    reason_labels: tuple = field(repr=False)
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
    model: HuntingModel = field(default=None, repr=False, compare=False)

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

    @property
    def reason(self) -> np.ndarray:
        """The rows' reasons (object array of shared str, shape ``S + (n,)``): ``''`` where valid."""
        return decode_reasons(self.reason_code, self.reason_labels)

    def __len__(self):
        return self.params.size

    def _index(self, index):
        if isinstance(index, (int, np.integer)):
            return np.unravel_index(int(index), self.shape)
        return index if isinstance(index, tuple) else (index,)

    @property
    def speeds(self) -> DiagramSpeeds:
        """Every member's speeds as one :class:`~dfhunt.wheelset.diagram.DiagramSpeeds` of the
        family's shape (the closed form has no balance end: NaN)."""
        none = np.full(self.shape, np.nan)
        return DiagramSpeeds(**{k: getattr(self, k) for k in self.SUMMARY},
                             balance_end_amplitude=none, balance_end_speed=none)

    def _member_model(self, idx):
        if self.model is not None:
            return self.model.member(idx) if self.params.is_family else self.model
        # the closed form is the linear-creep model
        return HuntingModel(self.params[idx], self.profile, self.lateral_blocks, LINEAR_CREEP, self.conicity_df)

    def member(self, index):
        """The :class:`~dfhunt.wheelset.bifurcation.BifurcationDiagram` of one member.

        ``index`` is a flat (C-order) integer or a tuple, as for ``params[index]``.
        """
        idx = self._index(index)
        flat = int(np.ravel_multi_index(idx, self.shape)) if self.shape else 0
        f = lambda name: getattr(self, name)[idx]  # noqa: E731
        units = {k: v for k, v in self.units.items()
                 if k not in self.params.varied and not k.startswith("fold_")}
        d = BifurcationDiagram(
            amplitude=self.amplitude, speed=f("speed"), frequency=f("frequency"),
            stable=f("stable"), branch=f("branch").astype(int), valid=f("valid"),
            reason=decode_reasons(f("reason_code"), self.reason_labels),
            hopf_speed=float(f("hopf_speed")), hopf_frequency=float(f("hopf_frequency")),
            hopf_kind=str(f("hopf_kind")), folds=self.folds[flat],
            lowest_speed=float(f("lowest_speed")),
            lowest_speed_amplitude=float(f("lowest_speed_amplitude")),
            lowest_speed_at=str(f("lowest_speed_at")), method=self.method,
            conicity_df=self.conicity_df, model=self._member_model(idx), speed_table=(), units=units,
            speeds=self.speeds[idx],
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


def bifurcation_family(params, profile=None, *, conicity_df=None,
                       amplitudes=None, lateral_blocks=(), **kwargs) -> BifurcationFamily:
    """Closed-form bifurcation diagrams of every member of a parameter family, at once.

    Parameters
    ----------
    params : HuntingModel or WheelsetParameters
        The model of a family (array fields) or of a single wheelset (a family of shape ``()``),
        or its parameters (:func:`~dfhunt.wheelset.model.as_hunting_model`); its creep must
        be linear (the closed form).
    profile, conicity_df, lateral_blocks
        As in :func:`~dfhunt.wheelset.bifurcation.bifurcation_diagram`.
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
    model = as_hunting_model(params, profile, lateral_blocks=lateral_blocks, conicity_df=conicity_df,
                             what="bifurcation_family")
    if not model.creep.is_linear:
        raise ValueError(f"bifurcation_family() is the closed form, which assumes linear creep; the model "
                         f"has {model.creep.label}: use bifurcation_diagram(model.member(i)).")
    params, profile, df, blocks = model.params, model.profile, model.conicity_df, model.lateral_blocks
    L, T = params.units.length, params.units.time
    # the model of one member gives the amplitude grid
    one = model.member((0,) * len(params.shape)) if params.is_family else model
    Y = one.quasilinear().amplitude_grid(amplitudes)
    if Y[0] != 0.0:
        raise ValueError(
            f"`amplitudes` must start at 0 ({L}) so that the diagram contains the Hopf point; "
            f"got {Y[0]:g}."
        )
    S, n = params.shape, Y.size
    F = params.size
    check_diagram_size(F, n)  # bounded memory (issue 24.5): refused before computing
    flat_params = params.take(np.arange(F)) if params.is_family else params
    rows = _FamilyRows(F, n)
    f = {"folds": [], "speeds": []}
    for lo, hi in member_chunks(F, n):  # bounded memory: the closed form's columns of a chunk
        part = flat_params.take(np.arange(lo, hi)) if params.is_family else params
        g = _chunk_diagrams(part, profile, Y, df, blocks, units=fold_units(L, T))
        rows.fill(lo, hi, g)
        f["folds"].extend(g["folds"])
        f["speeds"].append(g["speeds"])
    f["speeds"] = DiagramSpeeds(**{k: np.concatenate([np.atleast_1d(getattr(s, k)) for s in f["speeds"]])
                                   for k in DiagramSpeeds.__dataclass_fields__})
    V, W, valid = rows.speed, rows.frequency, rows.valid
    f["stable"], f["branch"] = rows.stable, rows.branch
    sp = f["speeds"]
    units = {"amplitude": L, "speed": f"{L}/{T}", "frequency": f"rad/{T}", "stable": "",
             "branch": "", "valid": "", "reason": "", "hopf_speed": f"{L}/{T}",
             "hopf_frequency": f"rad/{T}", "lowest_speed": f"{L}/{T}",
             "lowest_speed_amplitude": L, "fold_speed": f"{L}/{T}", "fold_amplitude": L,
             "fold_frequency": f"rad/{T}"}
    units.update({name: params.unit_of(name) for name in params.varied})
    rs = lambda a: a.reshape(S + a.shape[1:])  # noqa: E731
    return BifurcationFamily(
        amplitude=Y, speed=rs(V), frequency=rs(W), stable=rs(f["stable"]), branch=rs(f["branch"]),
        valid=rs(valid), reason_code=rs(rows.reason_code), reason_labels=rows.reason_labels,
        hopf_speed=rs(sp.hopf_speed),
        hopf_frequency=rs(sp.hopf_frequency), hopf_kind=rs(sp.hopf_kind),
        fold_speed=rs(sp.fold_speed), fold_amplitude=rs(sp.fold_amplitude),
        fold_frequency=rs(sp.fold_frequency), fold_at=rs(sp.fold_at), lowest_speed=rs(sp.lowest_speed),
        lowest_speed_amplitude=rs(sp.lowest_speed_amplitude), lowest_speed_at=rs(sp.lowest_speed_at),
        folds=tuple(tuple(m) for m in f["folds"]), method="closed-form", conicity_df=df.name,
        params=params, profile=profile, lateral_blocks=blocks, units=units, model=model,
    )


class _FamilyRows:
    """The per-row arrays of a family of ``F`` members and ``n`` amplitudes, filled chunk by chunk."""

    def __init__(self, F: int, n: int):
        self.speed, self.frequency = np.empty((F, n)), np.empty((F, n))
        self.stable, self.valid = np.empty((F, n), dtype=bool), np.empty((F, n), dtype=bool)
        self.branch = np.empty((F, n), dtype=np.int16 if n <= np.iinfo(np.int16).max else np.int32)
        self.reason_code = np.empty((F, n), dtype=np.uint8)
        self.reason_labels = ()

    def fill(self, lo: int, hi: int, g: dict) -> None:
        for name in ("speed", "frequency", "stable", "valid", "branch", "reason_code"):
            getattr(self, name)[lo:hi] = g[name]
        self.reason_labels = g["reason_labels"]  # the same table for every chunk


def _chunk_diagrams(p, profile, Y, df, blocks, *, units) -> dict:
    """The rows and features of the members ``p`` (a 1-D family or one set): the closed form's
    columns of all of them at once, then :func:`diagram_features`."""
    cols = closed_form_columns(p.expand_dims(1), profile, Y, df, blocks, coded=True)
    size = p.size if p.is_family else 1
    V = np.array(cols["V_cr"], dtype=float).reshape(size, Y.size)
    W = np.array(cols["frequency"], dtype=float).reshape(size, Y.size)
    valid = np.asarray(cols["valid"], dtype=bool).reshape(size, Y.size) & np.isfinite(V)
    code, labels = cols["reason"]
    del cols
    V = np.where(valid, V, np.nan)
    W = np.where(valid, W, np.nan)

    def speed_at(y, members):  # the lean evaluation: V and frequency only (the refinement's)
        q = p.take(members) if p.is_family else p
        return closed_form_speed(q, profile, np.asarray(y, dtype=float), df, blocks)

    speed_at.elementwise = True  # each entry its own amplitude's: the kernel may batch them

    g = diagram_features(Y, V, W, valid, speed_at, units=units)
    g.update(speed=V, frequency=W, valid=valid, reason_code=np.reshape(code, (size, Y.size)),
             reason_labels=labels)
    return g


def highest_speed(diagram) -> tuple[float, float, float, str]:
    """``(speed, amplitude, frequency, at)`` of the highest speed with a cycle on a single diagram.

    The diagram's fold speed (:attr:`~dfhunt.wheelset.diagram.BifurcationDiagram.speeds`,
    the one rule of :func:`~dfhunt.wheelset.diagram.diagram_features`) — the same number as
    :attr:`BifurcationFamily.fold_speed` of the family it belongs to, whatever its route.
    """
    s = diagram.speeds
    return float(s.fold_speed), float(s.fold_amplitude), float(s.fold_frequency), str(s.fold_at)
