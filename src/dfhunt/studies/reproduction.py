"""The report's analysis reproduced (Sections 3, 4 and Appendix C) as one result.

:func:`reproduce_report` is what ``dfhunt report`` prints and writes: the linear critical
speed of the Section 3 cone model (no gravitational stiffness) by every linear route, the
same cone with its own gravitational stiffnesses, the profile's Hopf point, the
describing-function curves ``V_cr(Y1)`` by both conicity describing functions and — on the
report's own case — the comparison with its printed Appendix C output.  The result is a
frozen :class:`ReportReproduction` with ``.plot()``, ``.to_dict()``, ``.to_csv()`` and a
short repr; its text summary is :func:`dfhunt.studies.formatting.report_text`.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..results import Result, describe_blocks

__all__ = ["ReportReproduction", "reproduce_report", "REPORT_FIGURES", "FIGURE_POINTS"]

#: Quantities drawn by :meth:`ReportReproduction.plot` (one figure each in ``dfhunt report``).
REPORT_FIGURES = ("V_cr", "alpha_e", "K_g", "K_a", "psi")
#: Points of the fine amplitude grid of the figures.
FIGURE_POINTS = 400
#: Columns of Appendix C drawn against each figure's quantity.
_APPENDIX_C_COLUMN = {"V_cr": "VCR", "alpha_e": "ALPHA_E", "K_g": "KG_STAR", "K_a": "KA_STAR", "psi": "SI"}


@dataclass(frozen=True, repr=False)
class ReportReproduction(Result):
    """The report's analysis of one wheelset on one profile (:func:`reproduce_report`).

    Attributes
    ----------
    params, profile, lateral_blocks :
        The model analysed.
    conicity : float
        Cone conicity of the Section 3 linear analysis (1).
    linear : dict
        Route name -> :class:`~dfhunt.wheelset.LinearStability` of the cone without
        gravitational stiffness; ``linear_spread`` the relative spread of the routes.
    cone_with_gravity : LinearStability
        The same cone with its own ``K_g`` and ``K_a``.
    hopf : CriticalSpeedCurve
        The profile's curve at ``Y1 = 0`` (its Hopf point).
    curves : dict
        Conicity DF -> :class:`~dfhunt.wheelset.CriticalSpeedCurve` on the amplitudes asked for.
    fine_curves : tuple
        The same on :data:`FIGURE_POINTS` amplitudes inside the validity, for the figures.
    appendix_c : dict or None
        The comparison with the report's printed Appendix C (report DF): ``max_rel`` (the
        largest ``|dV_cr|/V_cr``), ``rows`` compared, ``up_to`` (amplitude); None when the case
        is not the report's.
    """

    params: object
    profile: object
    lateral_blocks: tuple
    conicity: float
    linear: dict
    linear_spread: float
    cone_with_gravity: object
    hopf: object
    curves: dict
    fine_curves: tuple = field(repr=False)
    appendix_c: dict | None = None

    @property
    def units(self) -> dict:
        L, T = self.params.units.length, self.params.units.time
        return {"Y1": L, **{f"V_cr_{v}": f"{L}/{T}" for v in self.curves},
                **{f"valid_{v}": "" for v in self.curves}}

    def columns(self) -> dict:
        """``Y1`` and, per conicity DF, ``V_cr_<df>`` and ``valid_<df>``."""
        first = next(iter(self.curves.values()))
        out = {"Y1": np.asarray(first.Y1)}
        for v, c in self.curves.items():
            out[f"V_cr_{v}"] = np.asarray(c.V_cr)
            out[f"valid_{v}"] = np.asarray(c.valid)
        return out

    def _repr_items(self) -> list[str]:
        L, T = self.params.units.length, self.params.units.time
        lin = self.linear["eigenvalues"]
        items = [f"conicity={self.conicity:g}",
                 "cone V_cr=" + ("stable" if lin.stable_at_all_speeds else f"{lin.critical_speed:.3f} {L}/{T}")]
        if self.hopf.valid[0]:
            items.append(f"hopf={self.hopf.V_cr[0]:.3f} {L}/{T}")
        if self.appendix_c is not None:
            items.append(f"appendix_c max|dV|/V={self.appendix_c['max_rel']:.1e}")
        return items

    def to_dict(self) -> dict:
        """The summary ``dfhunt report`` writes as ``summary.json``."""
        L, T = self.params.units.length, self.params.units.time
        return {
            "parameters": self.params.to_dict(),
            "profile": self.profile.to_dict(),
            "lateral_blocks": describe_blocks(self.lateral_blocks),
            "linear": {m: r.to_dict() for m, r in self.linear.items()},
            "linear_cone_with_gravitational_stiffness": self.cone_with_gravity.to_dict(),
            "curves": {v: {"peak": c.peak if np.any(c.valid) else None,
                           "minimum": c.minimum if np.any(c.valid) else None,
                           "invalid": [{"Y1": y, "reason": r} for y, r in zip(c.Y1[~c.valid], c.reason[~c.valid])]}
                       for v, c in self.curves.items()},
            "units": {"speed": f"{L}/{T}", "amplitude": L, "frequency": f"rad/{T}"},
        }

    def summary(self) -> str:
        """The text ``dfhunt report`` prints (:func:`dfhunt.studies.formatting.report_text`)."""
        from .formatting import report_text

        return report_text(self, how_to_limit="pass a profile with a validity interval, e.g. "
                                              "get_profile(..., max_amplitude=...)")

    def plot(self, quantity: str = "V_cr", ax=None, **kwargs):
        """``quantity`` (one of :data:`REPORT_FIGURES`) against ``Y1`` on the fine grid, both
        conicity DFs, with Appendix C on the report's case; ``V_cr`` also shows the cone's
        level and the profile's Hopf point.  Returns a :class:`~dfhunt.plotting.PlotHandle`."""
        from ..plotting.curves import critical_speed_plot

        ref = None
        if self.appendix_c is not None:
            from ..wheelset.appendix_c import APPENDIX_C

            ok = APPENDIX_C["Y"] <= self.profile.max_amplitude
            ref = (APPENDIX_C["Y"][ok], APPENDIX_C[_APPENDIX_C_COLUMN[quantity]][ok])
        extra = dict(zip(("levels", "marks"), self._speed_marks())) if quantity == "V_cr" else {}
        return critical_speed_plot(list(self.fine_curves), quantity, ax=ax, reference=ref,
                                   reference_label="report Appendix C (printed)", show_invalid=False,
                                   **extra, **kwargs)

    def _speed_marks(self):
        """The cone's level and the profile's Hopf mark of the ``V_cr`` figure: why the cone's
        line lies above the curve's ``Y1 -> 0`` limit (no gravitational stiffness)."""
        L, T = self.params.units.length, self.params.units.time
        lin0, levels, marks = self.linear["eigenvalues"], (), ()
        if not lin0.stable_at_all_speeds and not hasattr(self.profile, "y_grid"):
            # (a tabulated wheel-rail pair is not the Section 3 cone: its line would mean nothing)
            levels = ((lin0.critical_speed, f"Section 3 cone model (conicity {self.conicity:g}), no "
                                            f"gravitational stiffness: {lin0.critical_speed:.3f} {L}/{T}"),)
        if self.hopf.valid[0]:
            marks = ((0.0, float(self.hopf.V_cr[0]), f"curve at Y1 → 0 = the profile's Hopf speed (with "
                                                     f"its gravitational stiffness): {self.hopf.V_cr[0]:.3f} {L}/{T}"),)
        return levels, marks


def _is_reports_case(params, profile, lateral_blocks) -> bool:
    from ..wheelset.parameters import get_preset
    from ..wheelset.profile import get_profile

    return (not lateral_blocks and params == get_preset("garg-base")
            and profile == get_profile("garg-conical-new"))


def _against_appendix_c(curve, profile):
    """``{'max_rel', 'rows', 'up_to'}`` of the report-DF curve against the printed Appendix C."""
    from ..wheelset.appendix_c import APPENDIX_C

    ref_y, ref_v = APPENDIX_C["Y"], APPENDIX_C["VCR"]
    on_grid = np.isin(np.round(ref_y, 10), np.round(curve.Y1, 10)) & (ref_y <= profile.max_amplitude)
    if not np.any(on_grid):
        return {"max_rel": float("nan"), "rows": 0, "up_to": float(profile.max_amplitude)}
    idx = np.searchsorted(curve.Y1, ref_y[on_grid])
    rel = np.abs(curve.V_cr[idx] / ref_v[on_grid] - 1.0)
    return {"max_rel": float(rel.max()), "rows": int(on_grid.sum()), "up_to": float(profile.max_amplitude)}


def reproduce_report(params="garg-base", profile="garg-conical-new", amplitudes=None, *,
                     conicity: float = 0.05, lateral_blocks=(), appendix_c: bool | None = None
                     ) -> ReportReproduction:
    """The report's analysis of a wheelset on a profile (module docstring).

    Parameters
    ----------
    params : WheelsetParameters or str, default 'garg-base'
    profile : profile or str, default 'garg-conical-new'
        A profile object or any profile source (:func:`dfhunt.geometry.profile_source`); a
        wheel-rail pair's ``r0`` and ``l`` replace the preset's, as on the command line.
    amplitudes : array_like, optional
        Amplitudes ``Y1`` of the curves (length unit); default Appendix C's 0.005 .. 0.195 ft.
    conicity : float, default 0.05
        Cone conicity of the Section 3 linear analysis (1).
    lateral_blocks : tuple of Block
        Extra lateral forces (e.g. :func:`~dfhunt.wheelset.flange_contact`).
    appendix_c : bool, optional
        Compare with the printed Appendix C; default: on the report's own case (``garg-base``
        on ``garg-conical-new``, no extra blocks).

    Raises
    ------
    ValueError
        The linear routes disagree (no number they contradict is returned), bad arguments.
    """
    from ..wheelset.closed_form import critical_speed_curve
    from ..wheelset.linear import linear_cross_check, linear_stability
    from ..wheelset.parameters import get_preset
    from ..wheelset.profile import PolynomialProfile
    from ..wheelset.report_df import CONICITY_DF_VARIANTS

    params = get_preset(params) if isinstance(params, str) else params
    if not hasattr(profile, "max_amplitude"):
        from ..geometry.sources import profile_source

        src = profile_source(profile, params.units.length)
        params, profile = src.vehicle(params)[0], src.profile
    if amplitudes is None:
        from ..wheelset.appendix_c import APPENDIX_C

        amplitudes = APPENDIX_C["Y"]
    amps = np.asarray(amplitudes, dtype=float)
    lateral_blocks = tuple(lateral_blocks)
    lin, spread = linear_cross_check(params, conicity)  # refused when the routes disagree
    cone = linear_stability(params, profile=PolynomialProfile.cone(conicity, length_unit=params.units.length))
    curves = {v: critical_speed_curve(params, profile, amps, conicity_df=v, lateral_blocks=lateral_blocks)
              for v in CONICITY_DF_VARIANTS}
    hopf = critical_speed_curve(params, profile, [0.0], lateral_blocks=lateral_blocks)
    top = (min(float(amps.max()), profile.max_amplitude) if np.isfinite(profile.max_amplitude)
           else float(amps.max()))
    fine = np.linspace(top / FIGURE_POINTS, top, FIGURE_POINTS)
    fine_curves = tuple(critical_speed_curve(params, profile, fine, conicity_df=v, lateral_blocks=lateral_blocks)
                        for v in CONICITY_DF_VARIANTS)
    if appendix_c is None:
        appendix_c = _is_reports_case(params, profile, lateral_blocks)
    compared = _against_appendix_c(curves["report"], profile) if appendix_c else None
    return ReportReproduction(params, profile, lateral_blocks, float(conicity), lin, spread, cone, hopf,
                              curves, fine_curves, compared)

