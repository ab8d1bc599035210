"""The report's closed-form hunting condition and its computational scheme (Section 4).

With the (effective) conicity ``alpha``, ``beta^2 = r0 l / alpha`` and

* ``w_psi^2 = (k_psi - K_a)/C``,  ``w_T^2 = 2 f_T l^2/(C beta)``,
* ``w_L^2 = 2 f_L/(m beta)``,     ``w_g^2 = (k_y + K_g)/m``,

the kinematic frequency at the stability boundary is (errata item 2: the
printed formula drops the square in ``Z``)

.. math::

    \\omega_k^2 = \\frac{X}{S Z},\\quad X = \\omega_\\psi^2 + \\frac{\\omega_T^2}{\\omega_L^2}\\omega_g^2,
    \\quad S = 1 + \\frac{\\omega_T^2}{\\omega_L^2},
    \\quad Z = 1 - \\frac{(\\omega_\\psi^2 - \\omega_g^2)^2}{(\\omega_L^2 + \\omega_T^2)^2},

and the critical speed is ``V_cr = beta omega_k``.  This is exactly the
Routh-Hurwitz boundary of the quasi-linear 4th-order model.  Replacing the
profile terms by their describing functions at amplitude ``Y1`` gives the
report's ``V_cr(Y1)`` curve: :func:`critical_speed_curve`.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from typing import ClassVar, Mapping

import numpy as np

from .._validation import as_amplitudes, check_kwargs
from ..results import TabularResult, describe_blocks
from .parameters import WheelsetParameters, check_params
from .profile import PolynomialProfile
from .report_df import CONICITY_DFS, DEFAULT_CONICITY_DF, effective_conicity, get_conicity_df, series_stiffness

__all__ = ["hunting_condition", "critical_speed_curve", "CriticalSpeedCurve", "closed_form_columns",
           "closed_form_speed"]


def _sqrt_or_nan(x):
    # the square root of a negative number is NaN (flagged with a reason by the callers)
    with np.errstate(invalid="ignore"):
        return np.sqrt(np.asarray(x, dtype=float))


def _reason_code(shape, checks) -> np.ndarray:
    """The bit code (uint8) of ``(mask, text)`` checks: bit ``i`` set where check ``i`` failed."""
    code = np.zeros(shape, dtype=np.uint8)  # up to 8 checks
    for bit, (mask, _) in enumerate(checks):
        code |= np.broadcast_to(mask, shape).astype(np.uint8) << np.uint8(bit)
    return code


def reason_labels(checks) -> tuple:
    """The lookup table of :func:`_reason_code`: entry ``c`` joins the texts of the bits of ``c``
    with '; ' (``''``: every check passed)."""
    return tuple("; ".join(text for bit, (_, text) in enumerate(checks) if c >> bit & 1)
                 for c in range(1 << len(checks)))


def decode_reasons(code, labels) -> np.ndarray:
    """``labels[code]`` as an object array: eight bytes a row, each string stored once."""
    table = np.empty(len(labels), dtype=object)
    table[:] = list(labels)
    return table[np.asarray(code)]


def _reasons(code, labels) -> np.ndarray:
    """The ``reason`` strings of a bit code: only the combinations that occur are formatted into
    the unicode array (its width is the longest of them)."""
    present = np.flatnonzero(np.bincount(code.ravel(), minlength=len(labels)))
    table = [""] * len(labels)
    for c in present:
        table[c] = labels[c]
    return np.array(table)[code] if code.size else np.full(code.shape, "")


def hunting_condition(params: WheelsetParameters, conicity, lateral_stiffness=0.0,
                      yaw_stiffness=0.0) -> dict:
    """Evaluate the closed-form hunting boundary (vectorized over all array arguments).

    Parameters
    ----------
    params : WheelsetParameters
        A single wheelset or a family (array fields); the family's arrays broadcast
        against the other arguments by plain numpy rules (right-aligned).
    conicity : array_like
        (Effective) conicity ``alpha`` (dimensionless), > 0 for a boundary to exist.
    lateral_stiffness : array_like, default 0
        ``K_g`` (+ ``K_f``) added to ``k_y`` (force/length).
    yaw_stiffness : array_like, default 0
        ``K_a`` subtracted from ``k_psi`` (force length/rad).

    Returns
    -------
    dict of ndarray
        Squared frequencies ``w_psi2, w_T2, w_L2, w_Y2, w_g2, w_k2`` (rad^2/s^2),
        ``beta`` (length), ``critical_speed`` (length/s, NaN where ``w_k2 <= 0``),
        ``omega_k = V_cr / beta`` and ``frequency`` — the frequency of the
        oscillation at the boundary, ``sqrt(a1/a3)`` of the characteristic
        polynomial (rad/s).  Entries that need the square root of a negative
        number are NaN; :func:`critical_speed_curve` flags them with a reason.
        Every entry has the broadcast shape of the arguments and ``params.shape``.

    Examples
    --------
    >>> from dfhunt.wheelset.parameters import get_preset
    >>> hc = hunting_condition(get_preset("garg-base"), 0.05)
    >>> round(float(hc["critical_speed"]), 3), round(float(hc["frequency"]), 3)
    (184.16, 21.146)
    """
    return _hunting_terms(params, conicity, lateral_stiffness, yaw_stiffness)


def _hunting_terms(p, conicity, lateral_stiffness, yaw_stiffness, keys=None) -> dict:
    """:func:`hunting_condition`'s entries, or only those named in ``keys`` (the others are
    computed but not broadcast: the fold refinement asks for two of thirteen)."""
    alpha = np.asarray(conicity, dtype=float)
    kg = np.asarray(lateral_stiffness, dtype=float)
    ka = np.asarray(yaw_stiffness, dtype=float)
    shape = np.broadcast_shapes(alpha.shape, kg.shape, ka.shape, p.shape)
    # intermediate results keep the smallest shape their inputs need (a family varying k_psi
    # leaves beta, w_T2, w_L2 on the amplitude axis); every output is broadcast at the end
    l2 = p.l * p.l  # a product, not a power, so that a family and a loop give identical bits
    with np.errstate(invalid="ignore", divide="ignore"):
        beta = _sqrt_or_nan(np.where(alpha > 0, p.r0 * p.l / np.where(alpha > 0, alpha, 1.0), -1.0))
        w_psi2 = (p.k_psi - ka) / p.C
        w_T2 = 2.0 * p.f_T * l2 / (p.C * beta)
        w_L2 = 2.0 * p.f_L / (p.m * beta)
        w_Y2 = np.asarray(p.k_y / p.m, dtype=float)
        w_g2 = (p.k_y + kg) / p.m
        ratio = w_T2 / w_L2
        X = w_psi2 + ratio * w_g2
        S = 1.0 + ratio
        Z = 1.0 - (w_psi2 - w_g2) ** 2 / (w_L2 + w_T2) ** 2
        w_k2 = X / (S * Z)
        omega_k = _sqrt_or_nan(w_k2)
        V = beta * omega_k
        # Oscillation frequency at the boundary: omega^2 = a1/a3 (independent of V).
        cL = 2.0 * p.f_L / p.m
        cT = 2.0 * p.f_T * l2 / p.C
        freq2 = (cL * w_psi2 + cT * w_g2) / (cL + cT)
        freq = _sqrt_or_nan(freq2)
    out = {
        "beta": beta, "w_psi2": w_psi2, "w_T2": w_T2, "w_L2": w_L2, "w_Y2": w_Y2,
        "w_g2": w_g2, "w_k2": w_k2, "omega_k": omega_k, "critical_speed": V,
        "frequency": freq, "X": X, "S": S, "Z": Z,
    }
    return {k: _broadcast(v, shape) for k, v in out.items() if keys is None or k in keys}


def _broadcast(x, shape):
    """``x`` with ``shape``: itself if it has it, else a read-only broadcast view (no copy)."""
    x = np.asarray(x, dtype=float) if not isinstance(x, np.ndarray) else x
    return x if x.shape == shape else np.broadcast_to(x, shape)


def _series(k, k_track):
    """``series_stiffness`` for a scalar or an array track stiffness (inf entries: rigid)."""
    if np.ndim(k_track) == 0:
        return series_stiffness(k, float(k_track))
    k = np.asarray(k, dtype=float)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(np.isinf(k_track), k, k * k_track / (k + k_track))


def _gravity_df(profile, method: str, Y, W, l):
    """A profile's ``method(Y, W, l)`` describing function for scalar or array ``W``, ``l``.

    The profile protocol takes one axle load and half gauge; for a family they are
    evaluated once per distinct ``(W, l)`` pair (typically one, or one per member of a
    mass study) and scattered, so every entry is the number a single wheelset gives.
    """
    fn = getattr(profile, method)
    if np.ndim(W) == 0 and np.ndim(l) == 0:
        return np.asarray(fn(Y, W, l), dtype=float)
    shape = np.broadcast_shapes(np.shape(Y), np.shape(W), np.shape(l))
    Yb, Wb, lb = (np.broadcast_to(np.asarray(a, dtype=float), shape).ravel() for a in (Y, W, l))
    pairs, inverse = np.unique(np.stack([Wb, lb], axis=-1), axis=0, return_inverse=True)
    inverse = inverse.ravel()
    out = np.empty(Yb.shape)
    for j, (w, ll) in enumerate(pairs):  # distinct (W, l) pairs, not amplitudes
        m = inverse == j
        out[m] = np.asarray(fn(Yb[m], float(w), float(ll)), dtype=float)
    return out.reshape(shape)


def _profile_dfs(p, profile, Y, conicity_df):
    """``alpha_e*``, ``K_g*`` (rigid track) and ``K_a*`` of the profile at ``Y``: at once where the
    profile gives the three together (a tabulated pair, one set-up, the same numbers)."""
    together = getattr(profile, "describing_functions", None)
    df = get_conicity_df(conicity_df)
    if together is not None and np.ndim(p.W) == 0 and np.ndim(p.l) == 0 and CONICITY_DFS.get(df.name) is df:
        return tuple(np.asarray(v, dtype=float) for v in together(Y, df.name, float(p.W), float(p.l)))
    return (np.asarray(effective_conicity(profile, Y, conicity_df), dtype=float),
            _gravity_df(profile, "gravitational_stiffness_df", Y, p.W, p.l),
            _gravity_df(profile, "yaw_gravitational_stiffness_df", Y, p.W, p.l))


def _scheme(p, profile, Y, conicity_df, lateral_blocks, keys=None):
    """The describing functions at ``Y`` and the hunting condition on them (errstate is the
    caller's; ``keys``: only those entries of the condition)."""
    alpha_e, K_g, K_a = _profile_dfs(p, profile, Y, conicity_df)
    K_g = _series(K_g, p.k_track)
    extra = np.zeros_like(Y)
    for blk in lateral_blocks:
        extra = extra + np.real(np.asarray(blk.describing_function(Y)))
    return alpha_e, K_g, extra, K_a, _hunting_terms(p, alpha_e, K_g + extra, K_a, keys)


def closed_form_speed(p: WheelsetParameters, profile, Y, conicity_df, lateral_blocks):
    """``(V_cr, frequency)`` of :func:`closed_form_columns`, bit for bit, without the other columns.

    What a root search on ``V_cr(Y)`` (the fold refinement) evaluates: the same
    describing functions and hunting condition, none of the reasons, creepages and forces.
    Arguments as for :func:`closed_form_columns`; entries are raw (invalid rows unflagged).
    """
    with np.errstate(all="ignore"):
        hc = _scheme(p, profile, Y, conicity_df, lateral_blocks, ("critical_speed", "frequency"))[-1]
    return hc["critical_speed"], hc["frequency"]


def closed_form_columns(p: WheelsetParameters, profile, Y, conicity_df, lateral_blocks, *,
                        coded: bool = False) -> dict:
    """Every column of the computational scheme, with plain broadcasting of ``p`` against ``Y``.

    :func:`critical_speed_curve` aligns a family against the amplitude axis first
    (:meth:`WheelsetParameters.expand_dims`, results ``p.shape + Y.shape``); the
    closed-form bifurcation family passes one member per amplitude (``p.shape ==
    Y.shape``, element by element).

    Parameters
    ----------
    p : WheelsetParameters
        A wheelset or a family whose array fields broadcast against ``Y``.
    profile : profile protocol object
        In the length unit of ``p`` (not checked here).
    Y : ndarray
        Amplitudes ``Y1`` (length), >= 0.
    conicity_df : str or ConicityDF
    lateral_blocks : sequence of blocks
    coded : bool, default False
        ``reason`` as ``(code, labels)``: a uint8 array of the broadcast shape and the tuple of
        strings it indexes (``labels[0] == ''``), instead of the unicode array (one byte a row
        instead of four a character: the bounded-memory families).

    Returns
    -------
    dict of ndarray
        The columns of :class:`CriticalSpeedCurve` (``Y1`` ... ``F_g``, ``valid``,
        ``reason``), all of the broadcast shape.
    """
    shape = np.broadcast_shapes(p.shape, Y.shape)
    # rows where a quantity overflows (an amplitude far outside the profile, say) are flagged
    # invalid below, so numpy's warnings about them are silenced here
    with np.errstate(all="ignore"):
        alpha_e, K_g, extra, K_a, hc = _scheme(p, profile, Y, conicity_df, lateral_blocks)
        beta = hc["beta"]
        psi = np.sqrt(((K_g + extra + p.k_y) - p.m * hc["w_k2"]) ** 2 + (2.0 * p.f_L / beta) ** 2) / (
            2.0 * p.f_L) * Y
        xi_T = np.sqrt((alpha_e * Y / p.r0) ** 2 + (psi * p.l / beta) ** 2)
        xi_L = np.sqrt((Y / beta) ** 2 + psi**2)
        F_g = profile.gravitational_force(Y, p.W, p.l)

    checks = _reason_checks(p, profile, Y, alpha_e, hc)
    code = _reason_code(shape, checks)
    computed = (alpha_e, beta, K_g, extra, K_a, hc["critical_speed"], hc["omega_k"], hc["frequency"], psi,
                xi_T, xi_L, F_g)
    finite = np.logical_and.reduce([_broadcast(np.isfinite(np.asarray(a, dtype=float)), shape) for a in computed])
    # a non-finite result where every check passed: the last bit, alone
    code |= ((code == 0) & ~finite).astype(np.uint8) << np.uint8(len(checks) - 1)

    def full(x):
        return _broadcast(np.asarray(x), shape)

    cols = dict(
        Y1=full(Y), omega_psi_e=_sqrt_or_nan(hc["w_psi2"]), omega_T=_sqrt_or_nan(hc["w_T2"]),
        omega_L=_sqrt_or_nan(hc["w_L2"]), omega_Y=_sqrt_or_nan(hc["w_Y2"]),
        omega_g=_sqrt_or_nan(hc["w_g2"]), omega_k=hc["omega_k"], frequency=hc["frequency"],
        alpha_e=alpha_e, beta_e=beta, K_a=K_a, K_g=K_g, K_f=extra, V_cr=hc["critical_speed"],
        psi=psi, xi_T=xi_T, F_cT=p.f_T * xi_T, xi_L=xi_L, F_cL=p.f_L * xi_L, F_g=F_g,
    )
    cols = {k: full(v) for k, v in cols.items()}
    cols["valid"] = code == 0
    if coded:  # the bit code and its lookup table instead of the strings (bounded memory)
        cols["reason"] = (code, reason_labels(checks))
    else:
        cols["reason"] = _reasons(code, reason_labels(checks))
    return cols


#: The reason of a row whose numbers overflowed though every check passed.
OVERFLOW_REASON = "a quantity overflowed at this amplitude (non-finite result)"


def _reason_checks(p, profile, Y, alpha_e, hc) -> list:
    """The ``(mask, text)`` checks of a closed-form row, in bit order; the last is the overflow,
    set apart by :func:`closed_form_columns` (its mask here is nowhere)."""
    L = p.units.length
    return [
        (~profile.in_domain(Y), f"outside the profile's validity interval |y| <= {profile.max_amplitude:g} {L}"),
        (~(alpha_e > 0), "effective conicity <= 0: beta_e undefined"),
        (hc["w_psi2"] < 0, "negative squared frequency omega_psi_e^2 (K_a* > k_psi)"),
        (hc["w_g2"] < 0, "negative squared frequency omega_g^2 (k_y + K_g* < 0)"),
        (~(hc["w_k2"] > 0), "negative squared frequency omega_k^2: no stability boundary"),
        (False, OVERFLOW_REASON),
    ]


@dataclass(frozen=True, repr=False)
class CriticalSpeedCurve(TabularResult):
    """Result of :func:`critical_speed_curve`: the report's ``V_cr(Y1)`` scheme, one row per amplitude.

    All arrays have the shape of the amplitude grid — for a parameter family
    (:mod:`~dfhunt.wheelset.parameters`) ``params.shape + amplitudes.shape``, one
    curve per member (:meth:`member`).  Units are those of the parameter set
    (report: ft, lbf, slug, s); :attr:`units` maps every column to its unit.

    Attributes
    ----------
    Y1 : ndarray
        Lateral amplitude of the limit cycle (length).
    omega_psi_e, omega_T, omega_L, omega_Y, omega_g : ndarray
        The report's frequency parameters (rad/s).
    omega_k : ndarray
        Kinematic frequency at the stability boundary, ``V_cr / beta_e`` (rad/s).
    frequency : ndarray
        Frequency of the hunting oscillation itself at the boundary (rad/s) —
        not the same as ``omega_k`` (errata item 3).
    alpha_e, beta_e : ndarray
        Effective conicity describing function (1) and ``sqrt(r0 l/alpha_e)`` (length).
    K_a, K_g : ndarray
        Yaw (force length/rad) and lateral (force/length) gravitational stiffness
        describing functions; ``K_g`` includes the series track stiffness.
    K_f : ndarray
        Sum of the describing functions of the extra lateral blocks, e.g. the
        flange deadband spring (force/length); zero without them.
    V_cr : ndarray
        Critical speed (length/s).
    psi : ndarray
        Yaw amplitude from the lateral equation, with ``omega = omega_k`` as in the
        Appendix C program (rad).
    xi_T, xi_L : ndarray
        Longitudinal and lateral creepage amplitudes (1).
    F_cT, F_cL : ndarray
        Creep force amplitudes ``f_T xi_T``, ``f_L xi_L`` (force).
    F_g : ndarray
        Gravitational force at ``y = Y1`` (force).
    valid : ndarray of bool
        False where the row is outside the profile's validity interval or needs
        the square root of a negative number.
    reason : ndarray of str
        Why a row is invalid ('' if valid).
    conicity_df : str
        Name of the conicity describing function (``'report'``, ``'sidf'`` or a user's).
    params, profile
        Inputs, for the record.
    units : Mapping[str, str]
    """

    Y1: np.ndarray
    omega_psi_e: np.ndarray
    omega_T: np.ndarray
    omega_L: np.ndarray
    omega_Y: np.ndarray
    omega_g: np.ndarray
    omega_k: np.ndarray
    frequency: np.ndarray
    alpha_e: np.ndarray
    beta_e: np.ndarray
    K_a: np.ndarray
    K_g: np.ndarray
    K_f: np.ndarray
    V_cr: np.ndarray
    psi: np.ndarray
    xi_T: np.ndarray
    F_cT: np.ndarray
    xi_L: np.ndarray
    F_cL: np.ndarray
    F_g: np.ndarray
    valid: np.ndarray
    reason: np.ndarray
    conicity_df: str
    lateral_blocks: tuple = field(default=(), repr=False)
    params: WheelsetParameters = field(default=None, repr=False)
    profile: PolynomialProfile = field(default=None, repr=False)
    units: Mapping[str, str] = field(default_factory=dict)

    _repr_span_columns: ClassVar[tuple[str, ...]] = ("Y1", "V_cr")
    _columns: ClassVar[tuple[str, ...]] = (
        "Y1", "omega_psi_e", "omega_T", "omega_L", "omega_Y", "omega_g", "omega_k",
        "frequency", "alpha_e", "beta_e", "K_a", "K_g", "K_f", "V_cr", "psi", "xi_T", "F_cT",
        "xi_L", "F_cL", "F_g", "valid", "reason",
    )

    def _metadata(self):
        return {
            "conicity_df": self.conicity_df,
            "lateral_blocks": describe_blocks(self.lateral_blocks),
            "params": self.params.to_dict(),
            "profile": self.profile.to_dict(),
        }

    @property
    def is_family(self) -> bool:
        """True when the curve holds one curve per member of a parameter family."""
        return self.params.is_family

    def columns(self) -> dict[str, np.ndarray]:
        """The columns as 1-D arrays; for a family, the varied parameters first, one row per
        (member, amplitude)."""
        cols = super().columns()
        if not self.is_family:
            return cols
        shape = self.V_cr.shape
        out = {}
        for name in self.params.varied:
            v = self.params.values_of(name).reshape(self.params.shape + (1,) * (len(shape) - len(self.params.shape)))
            out[name] = np.broadcast_to(v, shape).ravel()
        out.update({k: np.ravel(getattr(self, k)) for k in self._columns})
        return out

    def member(self, index) -> "CriticalSpeedCurve":
        """The curve of one member of the family (``index`` as for ``params[index]``)."""
        if not self.is_family:
            if index in ((), 0):
                return self
            raise IndexError(f"a single curve has no member {index!r}; only member(()).")
        idx = np.unravel_index(index, self.params.shape) if isinstance(index, (int, np.integer)) else index
        if not isinstance(idx, tuple):
            idx = (idx,)
        values = {k: np.asarray(getattr(self, k))[idx] for k in self._columns}
        units = {k: v for k, v in self.units.items() if k not in self.params.varied}
        return dataclasses.replace(self, **values, params=self.params[idx], units=units)

    def _extreme(self, fill, pick):
        v = np.where(self.valid, self.V_cr, fill)
        if not self.is_family:
            v = v.ravel()
            if not np.any(np.isfinite(v)):
                raise ValueError("no valid row in this curve; see `reason`.")
            i = int(pick(v))
            return float(self.Y1.ravel()[i]), float(v[i])
        S = self.params.shape
        v = v.reshape(S + (-1,))
        y = self.Y1.reshape(S + (-1,))
        i = pick(v, axis=-1)[..., None]
        vi = np.take_along_axis(v, i, -1)[..., 0]
        yi = np.take_along_axis(y, i, -1)[..., 0]
        ok = np.isfinite(vi)
        return np.where(ok, yi, np.nan), np.where(ok, vi, np.nan)

    @property
    def peak(self):
        """``(Y1, V_cr)`` of the highest valid critical speed on the grid.

        For a family two arrays of ``params.shape`` (NaN for a member without a valid row).
        """
        return self._extreme(-np.inf, np.argmax)

    @property
    def minimum(self):
        """``(Y1, V_cr)`` of the lowest valid critical speed on the grid (arrays for a family)."""
        return self._extreme(np.inf, np.argmin)

    def plot(self, quantity: str = "V_cr", ax=None, **kwargs):
        """Plot a column against ``Y1``; see :func:`dfhunt.plotting.curves.critical_speed_plot`
        (a family: one curve per member, :func:`dfhunt.plotting.studies.family_plot`)."""
        if self.is_family:
            from ..plotting.studies import family_plot

            return family_plot(self, quantity=quantity, ax=ax, **kwargs)
        from ..plotting.curves import critical_speed_plot

        return critical_speed_plot(self, quantity=quantity, ax=ax, **kwargs)


def critical_speed_curve(params: WheelsetParameters, profile: PolynomialProfile, amplitudes,
                         *, conicity_df=DEFAULT_CONICITY_DF, lateral_blocks=(), **kwargs
                         ) -> CriticalSpeedCurve:
    """The report's computational scheme: critical speed against limit-cycle amplitude.

    For every amplitude ``Y1`` the describing functions ``alpha_e*``, ``K_g*``
    (in series with ``params.k_track``), ``K_a*`` are evaluated and the
    closed-form hunting condition (:func:`hunting_condition`) gives ``V_cr``.

    Parameters
    ----------
    params : WheelsetParameters
        One wheelset, or a family (array fields): the whole family is computed at
        once, with results of shape ``params.shape + amplitudes.shape`` identical to
        a loop over ``params[i]``.
    profile : PolynomialProfile or any object of the profile protocol
        In the length unit of ``params`` (see :mod:`dfhunt.wheelset.profile`).
    amplitudes : array_like
        ``Y1`` values (length), any shape, >= 0.
    conicity_df : {'report', 'sidf'} or ConicityDF, default 'report'
        Effective-conicity describing function (errata item 5;
        :func:`~dfhunt.wheelset.report_df.get_conicity_df`).
    lateral_blocks : sequence, default ()
        Extra lateral-force blocks (e.g. a flange deadband spring) whose
        describing functions ``N(Y1)`` (force/length) add to the lateral
        stiffness: ``w_g^2 = (k_y + K_g* + sum N)/m``.  Each must provide
        ``describing_function(amplitude)``.

    Returns
    -------
    CriticalSpeedCurve

    Raises
    ------
    ValueError
        Bad amplitudes, unknown ``conicity_df``, or a profile in another length unit.

    References
    ----------
    Garg, Section 4 (computational scheme) and Appendix C (program and output).

    Examples
    --------
    >>> from dfhunt.wheelset.parameters import get_preset
    >>> from dfhunt.wheelset.profile import get_profile
    >>> c = critical_speed_curve(get_preset("garg-base"), get_profile("garg-conical-new"),
    ...                          [0.005, 0.195])
    >>> round(float(c.V_cr[0]), 1), bool(c.valid[1])
    (181.1, False)
    >>> fam = critical_speed_curve(get_preset("garg-base").sweep(k_psi=[5e4, 5e5]),
    ...                            get_profile("garg-conical-new"), [0.005, 0.05, 0.1])
    >>> fam.V_cr.shape, [round(float(v), 1) for v in fam.peak[1]]
    ((2, 3), [172.8, 269.1])
    """
    check_kwargs(kwargs, "critical_speed_curve")
    p = check_params(params, "critical_speed_curve")
    if profile.length_unit != p.units.length:
        raise ValueError(
            f"profile length unit {profile.length_unit!r} differs from the parameters' "
            f"{p.units.length!r}; convert with profile.to_length_unit({p.units.length!r})."
        )
    df = get_conicity_df(conicity_df)
    Y = as_amplitudes(amplitudes, "amplitudes", p.units.length)
    cols = closed_form_columns(p.expand_dims(Y.ndim), profile, Y, df, lateral_blocks)

    L = p.units.length
    T = p.units.time
    F = p.units.force
    units = {
        "Y1": L, "omega_psi_e": f"rad/{T}", "omega_T": f"rad/{T}", "omega_L": f"rad/{T}",
        "omega_Y": f"rad/{T}", "omega_g": f"rad/{T}", "omega_k": f"rad/{T}",
        "frequency": f"rad/{T}", "alpha_e": "1", "beta_e": L, "K_a": p.unit_of("k_psi"),
        "K_g": p.unit_of("k_y"), "K_f": p.unit_of("k_y"), "V_cr": f"{L}/{T}", "psi": "rad", "xi_T": "1",
        "F_cT": F, "xi_L": "1", "F_cL": F, "F_g": F, "valid": "", "reason": "",
    }
    units.update({name: p.unit_of(name) for name in p.varied})
    curve = CriticalSpeedCurve(**cols, conicity_df=df.name, lateral_blocks=tuple(lateral_blocks),
                               params=p, profile=profile, units=units)
    if Y.size and not np.any(curve.valid) and not _called_from_dfhunt():
        _warn_no_valid_row(curve, Y, profile, L)
    return curve


def _called_from_dfhunt() -> bool:
    """Whether :func:`critical_speed_curve`'s caller is dfhunt itself (its studies probe grids
    that may lie outside the validity and judge the rows themselves; the CLI refuses such a
    run with its own message): only a user's call gets the no-valid-row warning."""
    import sys

    caller = sys._getframe(2).f_globals.get("__name__", "")
    return caller == "dfhunt" or caller.startswith("dfhunt.")


def _warn_no_valid_row(curve, Y, profile, L: str) -> None:
    """A :class:`UserWarning` naming the validity interval and the unit when no row is valid."""
    import math
    import warnings

    ymax = float(getattr(profile, "max_amplitude", math.inf))
    why = str(np.ravel(curve.reason)[0])
    text = (f"critical_speed_curve: no valid row among the {Y.size} amplitudes "
            f"{float(np.min(Y)):g} .. {float(np.max(Y)):g} {L} ({why}); `amplitudes` are in the "
            f"parameters' length unit, {L}")
    if math.isfinite(ymax):
        text += f", and the profile is valid for |y| <= {ymax:g} {L}"
        if L != "mm" and float(np.min(Y)) > max(ymax, 1.0):  # millimetre-like numbers
            text += (f"; given in mm? convert them: amplitudes * length_factor('mm', {L!r}) "
                     f"(dfhunt.units)")
    warnings.warn(text + "; every number of the result is meaningless until a row is valid",
                  UserWarning, stacklevel=3)
