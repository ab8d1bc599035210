"""Cross-checks before printing: the linear routes, then the diagrams' Hopf speeds against them.

:func:`~dfhunt.studies.assessment.assess` and
:func:`~dfhunt.studies.parameter_studies.parameter_study` report a Hopf speed (the
``Y1 -> 0`` end of the closed-form critical-speed curve, or of the harmonic-balance /
Nyquist diagram) and speeds read off the same diagrams.  Before the diagrams are drawn,
:func:`linear_routes_check` computes the profile-linearised critical speed by the three
routes of :data:`~dfhunt.wheelset.linear.LINEAR_METHODS` (eigenvalues, Routh-Hurwitz,
closed form; :func:`~dfhunt.wheelset.linear.linear_cross_check`, with the parameters'
``k_track`` and the lateral blocks at zero amplitude) and refuses parameters on which they
disagree: the model is ill-conditioned there and no speed of the diagram is trustworthy.
After the diagrams, :func:`hopf_check` compares every Hopf speed with the eigenvalue
route's critical speed (two independent routes: the report's closed-form scheme at
``Y1 -> 0`` against the spectral abscissa of the state matrix) and refuses a disagreement
beyond :data:`HOPF_LINEAR_RTOL`.  The spreads are recorded in the results' ``checks``
(``to_dict()``), so that a reader sees what was checked.

A parameter family is checked member by member, at once (no loop over the members).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

from ..wheelset.linear import (
    LINEAR_METHODS,
    LINEAR_ROUTES_RTOL,
    linear_cross_check,
    named_members,
    profile_linearisation,
)
from ..wheelset.model import HuntingModel

__all__ = ["HOPF_LINEAR_RTOL", "linear_routes_check", "hopf_check", "LinearRoutesCheck", "HopfCheck"]

#: Relative agreement required between a diagram's Hopf speed ``V(0)`` and the eigenvalue
#: route's profile-linearised critical speed.  Measured: <= 7e-16 for garg-base on
#: garg-conical-new and on s1002/uic60 (both ``k_track``), <= 3.8e-13 over a 100 x 100
#: ``k_y`` x ``k_psi`` grid (1e3..1e5 lbf/ft, 1e4..1e6 lbf ft/rad), <= 2e-15 by the
#: harmonic-balance and Nyquist routes.  The closed-form Hopf speed is the closed-form linear
#: route, so the tolerance is that of the routes (:data:`LINEAR_ROUTES_RTOL`): a parameter set
#: the routes accept is not refused here for the same spread.
HOPF_LINEAR_RTOL = 1e-6


class _Record(Mapping):
    """A small typed record that reads like the dict it replaced (``rec["key"]``, ``dict(rec)``,
    JSON through :func:`~dfhunt.results.to_jsonable`): its items are :meth:`to_dict`'s."""

    def __getitem__(self, key):
        return self.to_dict()[key]

    def __iter__(self):
        return iter(self.to_dict())

    def __len__(self):
        return len(self.to_dict())


@dataclass(frozen=True, eq=False, repr=False)
class LinearRoutesCheck(_Record):
    """What :func:`linear_routes_check` checked (items as :meth:`to_dict`).

    Attributes
    ----------
    critical_speed : float, ndarray or None
        The eigenvalue route's profile-linearised critical speed (length/time; the family's
        shape; ``inf`` where stable at every speed); None when skipped.
    relative_spread : float or None
        Largest relative spread of the routes over the members (1).
    routes : tuple of str
    rtol : float
        The agreement required (1).
    model : str
    skipped : str or None
        Why nothing was checked (a centred conicity <= 0).
    """

    critical_speed: object
    relative_spread: float | None
    routes: tuple = field(default=tuple(LINEAR_METHODS))
    rtol: float = LINEAR_ROUTES_RTOL
    model: str = "profile-linearised"
    skipped: str | None = None

    def to_dict(self) -> dict:
        """``model``, ``routes``, ``rtol``, ``critical_speed``, ``relative_spread`` (and ``skipped``)."""
        out = {"model": self.model, "routes": list(self.routes), "rtol": self.rtol}
        if self.skipped is not None:
            return dict(out, critical_speed=None, relative_spread=None, skipped=self.skipped)
        return dict(out, critical_speed=self.critical_speed, relative_spread=self.relative_spread)

    def __repr__(self) -> str:
        if self.skipped is not None:
            return f"LinearRoutesCheck(skipped: {self.skipped})"
        v = self.critical_speed
        speed = f"{v:.6g}" if np.ndim(v) == 0 else f"array{np.shape(v)}"
        return f"LinearRoutesCheck(critical_speed={speed}, relative_spread={self.relative_spread:.1e}, rtol={self.rtol:g})"


@dataclass(frozen=True, eq=False, repr=False)
class HopfCheck(_Record):
    """What :func:`hopf_check` checked: ``linear_routes`` (the linear summary) and the Hopf speeds
    against it (items as :meth:`to_dict`, the results' ``checks``)."""

    linear_routes: dict
    relative_difference: float
    rtol: float
    members: int
    with_hopf_point: int

    def to_dict(self) -> dict:
        """``{"linear_routes": ..., "hopf_against_linear": {"relative_difference", "rtol", "members",
        "with_hopf_point"}}``."""
        return {"linear_routes": dict(self.linear_routes),
                "hopf_against_linear": {"relative_difference": self.relative_difference, "rtol": self.rtol,
                                        "members": self.members, "with_hopf_point": self.with_hopf_point}}

    def __repr__(self) -> str:
        return (f"HopfCheck(relative_difference={self.relative_difference:.1e}, rtol={self.rtol:g}, "
                f"members={self.members}, with_hopf_point={self.with_hopf_point})")


def linear_routes_check(params, profile=None, lateral_blocks=()) -> LinearRoutesCheck:
    """The profile-linearised critical speed by every linear route, refused unless they agree.

    Parameters
    ----------
    params : HuntingModel or WheelsetParameters
        One wheelset or a family (with its ``k_track``).  A
        :class:`~dfhunt.wheelset.model.HuntingModel` is checked once: the result is kept on the
        model (:meth:`~dfhunt.wheelset.model.HuntingModel.cached`), so the CLI's check before its
        progress lines and the analysis's own are one computation.
    profile : profile protocol object
        In the length unit of ``params`` (not with a model).
    lateral_blocks : sequence, default ()
        Linearised at zero amplitude (:func:`~dfhunt.wheelset.linear.profile_linearisation`).

    Returns
    -------
    LinearRoutesCheck
        ``critical_speed`` (the eigenvalue route's, length/time; an array of the family's
        shape, ``inf`` where stable at every speed), ``relative_spread`` (max over the
        members, 1), ``routes``, ``rtol`` and ``model``; with a centred conicity <= 0 (no
        kinematic oscillation, no linear critical speed) ``critical_speed`` is None and
        ``skipped`` says why.  Reads like a dict (``c["critical_speed"]``, ``to_dict()``).

    Raises
    ------
    ValueError
        The routes disagree beyond :data:`~dfhunt.wheelset.linear.LINEAR_ROUTES_RTOL` (for a
        family the message names up to three members by their varied values).

    Examples
    --------
    >>> from dfhunt.wheelset import get_preset, get_profile
    >>> c = linear_routes_check(get_preset("garg-base"), get_profile("garg-conical-new"))
    >>> round(c["critical_speed"], 3), c["relative_spread"] < 1e-12
    (181.124, True)
    """
    if isinstance(params, HuntingModel):
        if profile is not None or tuple(lateral_blocks):
            raise ValueError("linear_routes_check(): pass a HuntingModel alone (it holds the profile "
                             "and the lateral blocks).")
        m = params
        return m.cached("linear_routes_check",
                        lambda: linear_routes_check(m.params, m.profile, m.lateral_blocks))
    blocks = tuple(lateral_blocks)
    alpha, _, _ = profile_linearisation(params, profile, blocks)
    if not alpha > 0:
        return LinearRoutesCheck(None, None, skipped=f"centred conicity {alpha:g} <= 0: no kinematic "
                                                     "oscillation, so no linear critical speed to cross-check")
    results, spread = linear_cross_check(params, profile=profile, lateral_blocks=blocks)
    V = results["eigenvalues"].critical_speed
    return LinearRoutesCheck(V if params.is_family else float(V), spread)


def hopf_check(linear: dict, hopf_speed, params) -> dict:
    """``checks`` of a result: :func:`linear_routes_check` and the diagrams' Hopf speeds against it.

    Parameters
    ----------
    linear : LinearRoutesCheck or dict
        From :func:`linear_routes_check` on the same ``params``.
    hopf_speed : float or ndarray
        The diagrams' Hopf speeds ``V(0)`` (length/time; NaN where a diagram has none), of
        the family's shape.
    params : WheelsetParameters

    Returns
    -------
    HopfCheck
        Items ``{"linear_routes": linear summary, "hopf_against_linear": {"relative_difference",
        "rtol", "members", "with_hopf_point"}}``, JSON-safe (maxima over a family).

    Raises
    ------
    ValueError
        A Hopf speed differs from the linear critical speed by more than
        :data:`HOPF_LINEAR_RTOL`, or one of them exists and the other does not.
    """
    L, T = params.units.length, params.units.time
    H = np.asarray(hopf_speed, dtype=float)
    lin = linear["critical_speed"]
    Vl = np.full(H.shape, math.inf) if lin is None else np.broadcast_to(np.asarray(lin, dtype=float), H.shape)
    has_h, has_l = np.isfinite(H), np.isfinite(Vl)
    with np.errstate(invalid="ignore", divide="ignore"):
        rel = np.where(has_h & has_l, np.abs(H / Vl - 1.0), np.where(has_h == has_l, 0.0, np.inf))
    summary = {k: v for k, v in linear.items() if k != "critical_speed"}
    if lin is not None and H.ndim == 0:
        summary["critical_speed"] = float(Vl)
    if not np.all(rel <= HOPF_LINEAR_RTOL):
        raise ValueError(_hopf_disagreement(params, H, Vl, rel, f"{L}/{T}"))
    return HopfCheck(summary, float(np.max(rel)) if rel.size else 0.0, HOPF_LINEAR_RTOL, int(H.size),
                     int(np.sum(has_h)))


def _hopf_disagreement(params, H, Vl, rel, unit) -> str:
    def speed(v):
        return f"{v:.6g} {unit}" if math.isfinite(v) else "none"

    def pair(idx):
        return f"diagram V(0) {speed(float(H[idx]))}, eigenvalues {speed(float(Vl[idx]))}"

    tail = (f"more than {HOPF_LINEAR_RTOL:g}): the diagram contradicts the linear stability of the same "
            "linearised model, so no speed is reported; check the profile near y = 0 and the lateral "
            "blocks' describing functions at zero amplitude")
    if H.ndim == 0:
        return (f"the Hopf speed of the diagram disagrees with the linear critical speed ({pair(())}; "
                f"relative difference {float(rel):.1e}, {tail}")
    bad = np.argwhere(~(rel <= HOPF_LINEAR_RTOL))
    return (f"the Hopf speeds of the diagrams disagree with the linear critical speeds for {len(bad)} of "
            f"{H.size} members ({named_members(params, bad, pair)}; relative difference up to "
            f"{float(np.max(rel)):.1e}, {tail}; "
            "drop those values from the family")
