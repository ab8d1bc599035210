"""The bifurcation diagrams of one model by each conicity describing function, with their checks.

:func:`bifurcation_analysis` is what ``dfhunt bifurcation`` computes, writes and prints: the
diagram of every conicity describing function asked for
(:func:`~dfhunt.wheelset.bifurcation_diagram`), the folds and the Hopf point of a wheel-rail
pair's contact table tested on finer tables
(:func:`~dfhunt.wheelset.fold_check.check_fold_resolution`), and each diagram's Hopf speed
``V(0)`` against the eigenvalue route's critical speed
(:func:`~dfhunt.studies.checks.hopf_check`), which refuses a model whose linear routes disagree
before any diagram is computed.  The result is a frozen :class:`BifurcationAnalysis` with
``.plot()``, ``.to_dict()`` (``summary.json``), ``.to_csv()`` and a short repr; its text is
:func:`dfhunt.studies.formatting.bifurcation_text`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Mapping

import numpy as np

from ..results import Result, describe_blocks, speed_table, speed_table_units, to_jsonable
from ..wheelset.model import HuntingModel, ModelParts
from ..wheelset.report_df import CONICITY_DF_VARIANTS

__all__ = ["BifurcationAnalysis", "bifurcation_analysis"]


@dataclass(frozen=True, repr=False)
class BifurcationAnalysis(ModelParts, Result):
    """Result of :func:`bifurcation_analysis`: one diagram per conicity describing function.

    Attributes
    ----------
    diagrams : tuple of BifurcationDiagram
        In the order asked for (``'both'``: report, then sidf); with a pair's finer tables,
        their folds and Hopf point flagged resolved or not.
    checks : Mapping[str, dict]
        Per conicity DF, :func:`~dfhunt.studies.checks.hopf_check`: the linear routes' relative
        spread and the Hopf speed's relative difference from the eigenvalue route (1).
    model : HuntingModel
        What was analysed; ``params``, ``profile``, ``lateral_blocks`` and ``creep`` are its
        fields (properties).
    method : str or None
        The speed route asked for (None: the model's default, :meth:`HuntingModel.diagram_method`).
    assumptions : tuple of str
        What the numbers assume, in words (e.g. a pair's ``r0``, ``l``).
    converted : Mapping[str, str]
        Units given by the caller and converted, for the record (the CLI's options).
    """

    diagrams: tuple
    checks: Mapping[str, dict] = field(repr=False)
    model: HuntingModel = field(repr=False)
    method: str | None = None
    assumptions: tuple = field(default=(), repr=False)
    converted: Mapping[str, str] = field(default_factory=dict, repr=False)

    _repr_span_columns = ("hopf_speed", "lowest_speed")

    @property
    def units(self) -> dict:
        """Units of the speed table (:meth:`columns`)."""
        return speed_table_units(self.params.units.length, self.params.units.time)

    def columns(self) -> dict:
        """One row per conicity DF: its name and its speeds (:func:`~dfhunt.results.speed_table`)."""
        return speed_table(self.diagrams)

    def branches_csv(self, conicity_df: str) -> str:
        """The diagram's branches as CSV (:meth:`BifurcationDiagram.to_csv`), with saturated creep
        the law on a ``# creep:`` line under the units line (``branches_<df>.csv``)."""
        from .formatting import with_creep_line

        (d,) = [d for d in self.diagrams if d.conicity_df == conicity_df]
        text = d.to_csv()
        return text if self.creep.is_linear else with_creep_line(text, self.creep.note)

    def to_dict(self) -> dict:
        """JSON-safe (``summary.json``): per conicity DF the diagram without its columns and its
        ``checks``, then ``lateral_blocks``, ``creep`` and (when given) ``assumptions`` and
        ``converted``."""
        out = {d.conicity_df: {k: v for k, v in d.to_dict().items() if k != "columns"}
               for d in self.diagrams}
        for d in self.diagrams:
            out[d.conicity_df]["checks"] = self.checks[d.conicity_df]
        out["lateral_blocks"] = describe_blocks(self.lateral_blocks)
        out["creep"] = self.creep.to_dict()
        if self.assumptions:
            out["assumptions"] = list(self.assumptions)
        if self.converted:
            out["converted"] = dict(self.converted)
        return to_jsonable(out)

    def plot(self, ax=None, **kwargs):
        """Every diagram on one axes (:func:`dfhunt.plotting.bifurcation.bifurcation_analysis_plot`)."""
        from ..plotting.bifurcation import bifurcation_analysis_plot

        return bifurcation_analysis_plot(self, ax=ax, **kwargs)


def bifurcation_analysis(model: HuntingModel, conicity_df: str = "both", *, method: str | None = None,
                         amplitudes=None, speeds=None, finer_profiles=None, assumptions=(),
                         converted=None, progress=None) -> BifurcationAnalysis:
    """The bifurcation diagram of ``model`` by each conicity describing function, checked.

    Parameters
    ----------
    model : HuntingModel
        One wheelset on its profile, with its lateral blocks and creep law.
    conicity_df : str, default 'both'
        A conicity describing function, or ``'both'`` (report, then sidf).
    method : str, optional
        Route of ``V(Y)`` (:data:`~dfhunt.wheelset.bifurcation.SPEED_METHODS`); default the
        model's (closed form with linear creep, harmonic balance with saturated creep).
    amplitudes : array_like, optional
        Amplitude grid from 0 (length); default the diagram's.
    speeds : array_like, optional
        Speeds (length/time) at which every diagram tabulates its cycles.
    finer_profiles : sequence of profiles, optional
        The pair's contact table computed finer (2x, 4x): a fold or Hopf point they do not keep
        is flagged unresolved.
    assumptions : sequence of str, optional
        What the caller assumed, kept on the result.
    converted : Mapping[str, str], optional
        Units the caller converted, kept on the result.
    progress : callable ``progress(stage, conicity_df)``, optional
        Called before each diagram (``'diagram'``) and before the fold test (``'folds'``, with
        ``None``), after the linear routes were checked.

    Returns
    -------
    BifurcationAnalysis

    Raises
    ------
    ValueError
        The linear routes disagree, or a diagram's Hopf speed is not the linear critical speed
        (:func:`~dfhunt.studies.checks.hopf_check`); the diagram's own refusals.
    """
    from ..wheelset import bifurcation_diagram
    from .checks import hopf_check, linear_routes_check

    if not isinstance(model, HuntingModel):
        raise TypeError(f"`model` must be a HuntingModel; got {type(model).__name__}.")
    variants = CONICITY_DF_VARIANTS if conicity_df == "both" else (conicity_df,)
    linear = linear_routes_check(model)  # no diagram of a model whose linear routes disagree
    diagrams = []
    for v in variants:
        if progress is not None:
            progress("diagram", v)
        diagrams.append(bifurcation_diagram(model, conicity_df=v, method=method,
                                            amplitudes=amplitudes, speeds=speeds))
    if finer_profiles is not None:  # a fold of the pair's table is a finding only if finer tables keep it
        from ..wheelset.fold_check import check_fold_resolution

        if progress is not None:
            progress("folds", None)
        diagrams = [check_fold_resolution(d, finer_profiles) for d in diagrams]
    checks = {d.conicity_df: hopf_check(linear, d.hopf_speed, model.params) for d in diagrams}
    return BifurcationAnalysis(diagrams=tuple(diagrams), checks=checks, model=model, method=method,
                               assumptions=tuple(assumptions), converted=dict(converted or {}))
