"""The quasi-linear wheelset: the profile nonlinearities replaced by their describing functions.

At a lateral amplitude ``Y`` every profile term becomes a gain — effective
conicity ``alpha_e*(Y)``, lateral gravitational stiffness ``K_g*(Y)`` (in series
with ``params.k_track``, plus the describing functions of any
``lateral_blocks``, e.g. a flange deadband spring) and yaw gravitational
stiffness ``K_a*(Y)`` — and the wheelset is the linear system
``x' = A(Y, V) x`` of :meth:`Wheelset.state_matrix`.  A (describing-function)
limit cycle of amplitude ``Y`` and frequency ``omega`` at speed ``V`` is a pair
of imaginary eigenvalues ``+-j omega`` of ``A(Y, V)``.

:class:`QuasiLinearWheelset` holds one wheelset / profile / conicity describing
function / lateral blocks and evaluates everything vectorized in ``Y`` (and
``V``, ``omega``); the hunting routes (:mod:`.hunting`), the speed at an
amplitude (:mod:`.speed_at_amplitude`) and the bifurcation diagram
(:mod:`.bifurcation`) are built on it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .._validation import as_amplitudes
from ..engine.limit_cycles import ParametricPlant
from .parameters import WheelsetParameters, check_params
from .plant import Wheelset
from .report_df import DEFAULT_CONICITY_DF, effective_conicity, get_conicity_df, series_stiffness

__all__ = ["QuasiLinearWheelset", "DEFAULT_AMPLITUDE_POINTS", "default_amplitude_grid",
           "MAX_DIAGRAM_POINTS", "MAX_DIAGRAM_AMPLITUDES", "MAX_STUDY_MEMBERS"]

#: Number of points of the default amplitude grid over the profile's validity interval.
DEFAULT_AMPLITUDE_POINTS = 2001
#: Most rows (members x amplitudes) one diagram or family keeps: the one size limit of the
#: diagrams, the parameter studies and ``dfhunt study``.  The closed form computes them in
#: chunks of :data:`CHUNK_POINTS`, so what is kept is what costs: a family row about 20 bytes
#: (speed, frequency, flags, a 2-byte branch and a 1-byte reason code), 2001 amplitudes of 6,000
#: members within 300 MB above the imports; a single diagram keeps more per row (its grid,
#: 8-byte branch and reason references, and the features' differences of the whole row), so it
#: takes at most :data:`MAX_DIAGRAM_AMPLITUDES` amplitudes.  ``tests/fuzz/test_fuzz_memory.py``
#: measures both in a subprocess.
MAX_DIAGRAM_POINTS = 12_000_000
#: Most amplitudes of one diagram (an eighth of :data:`MAX_DIAGRAM_POINTS`, for the row cost above).
MAX_DIAGRAM_AMPLITUDES = MAX_DIAGRAM_POINTS // 8
#: Most members of one parameter study, with or without its curves: a closed-form study beyond
#: :data:`MAX_DIAGRAM_POINTS` rows keeps every member's speeds and folds only (computed in
#: chunks), a few kB a member through ``dfhunt study`` (20,001 members: 245 MB above the imports).
MAX_STUDY_MEMBERS = 20_000
#: Rows (members x amplitudes) the closed form evaluates at once: its ~25 intermediate columns
#: of a chunk take about 15 MB.
CHUNK_POINTS = 65_536


def member_chunks(members: int, points: int, size: int = CHUNK_POINTS):
    """``(lo, hi)`` slices of ``members`` members of ``points`` rows each, ``size`` rows a chunk
    (at least one member)."""
    step = max(1, int(size) // max(1, int(points)))
    return [(lo, min(lo + step, int(members))) for lo in range(0, int(members), step)]


def check_diagram_size(members: int, points: int, *, cli: bool = False, curves: bool = True) -> None:
    """``ValueError`` if ``members`` diagrams of ``points`` amplitudes exceed the size limits
    (:data:`MAX_DIAGRAM_AMPLITUDES`, :data:`MAX_STUDY_MEMBERS` and, when their ``curves`` are
    kept, :data:`MAX_DIAGRAM_POINTS`); ``cli``: in the options' words."""
    total = int(members) * int(points)
    amps = "--amplitudes START:STOP:STEP" if cli else "`amplitudes`"
    if int(members) > MAX_STUDY_MEMBERS:
        raise ValueError(
            f"{'--vary gives' if cli else '`vary` gives'} {int(members):,} parameter sets, more than "
            f"the {MAX_STUDY_MEMBERS:,} of one study (MAX_STUDY_MEMBERS, within 300 MB): give fewer "
            f"values{' or a smaller --grid' if cli else ''}, or run several studies.")
    if not curves:
        total = int(points)
    if int(points) > MAX_DIAGRAM_AMPLITUDES:
        raise ValueError(
            f"{amps}: {int(points):,} amplitudes are more than {MAX_DIAGRAM_AMPLITUDES:,} per "
            f"diagram (a diagram row costs about 170 bytes at the peak: within 300 MB); "
            f"the default grid has {DEFAULT_AMPLITUDE_POINTS} and a finer one changes a fold "
            "speed only in its last digits: give fewer amplitudes.")
    if total <= MAX_DIAGRAM_POINTS:
        return
    fit = max(1, MAX_DIAGRAM_POINTS // int(points))
    vary = "--vary values (or a smaller --grid)" if cli else "parameter values"
    split = "run several studies" if cli else "split the study (params.take(...))"
    raise ValueError(
        f"{int(members):,} parameter sets x {int(points):,} amplitudes = {total:,} rows, more than "
        f"the {MAX_DIAGRAM_POINTS:,} a study keeps (about 20 bytes each, within 300 MB): give at "
        f"most {fit:,} {vary} at {int(points):,} amplitudes, a coarser amplitude grid ({amps}), "
        f"or {split}.")


def default_amplitude_grid(profile, points: int = DEFAULT_AMPLITUDE_POINTS) -> np.ndarray:
    """``points`` equally spaced amplitudes over ``[0, profile.max_amplitude]`` (length).

    Raises ``ValueError`` for a profile without a finite validity interval.
    """
    ymax = float(profile.max_amplitude)
    if not math.isfinite(ymax):
        raise ValueError(
            f"profile {getattr(profile, 'name', '')!r} has no finite validity interval, so there is "
            "no default amplitude grid; pass `amplitudes=` explicitly or give the profile a "
            "validity (PolynomialProfile(..., validity=(-Ymax, Ymax)); CLI: --max-amplitude)."
        )
    return np.linspace(0.0, ymax, int(points))


@dataclass(frozen=True)
class QuasiLinearWheelset:
    """The describing functions of one wheelset, profile and conicity DF, vectorized in ``Y``.

    Parameters
    ----------
    params : WheelsetParameters
    profile : PolynomialProfile or any object of the profile protocol
        In the length unit of ``params`` (:mod:`dfhunt.wheelset.profile`).
    conicity_df : str or ConicityDF, default 'report'
        Effective-conicity describing function (errata item 5); stored resolved
        (:func:`~dfhunt.wheelset.report_df.get_conicity_df`).
    lateral_blocks : sequence, default ()
        Extra lateral-force blocks whose describing functions ``N(Y)``
        (force/length) add to the lateral stiffness.

    Raises
    ------
    ValueError
        A profile in another length unit than ``params``, or an unknown ``conicity_df``.

    Examples
    --------
    >>> from dfhunt.wheelset import get_preset, get_profile
    >>> q = QuasiLinearWheelset(get_preset("garg-base"), get_profile("garg-conical-new"))
    >>> q.conicity_df.name, round(float(q.conicity(0.0)), 6)
    ('report', 0.051555)
    """

    params: WheelsetParameters
    profile: object
    conicity_df: object = DEFAULT_CONICITY_DF
    lateral_blocks: tuple = ()

    def __post_init__(self):
        check_params(self.params, type(self).__name__)
        self.params.require_single("the quasi-linear wheelset model")
        L = self.params.units.length
        if not hasattr(self.profile, "length_unit"):
            raise TypeError(f"{type(self).__name__}(): `profile` must be a wheel-rail profile (e.g. "
                            f"get_profile('garg-conical-new')); got {type(self.profile).__name__}.")
        if self.profile.length_unit != L:
            raise ValueError(
                f"profile length unit {self.profile.length_unit!r} differs from the parameters' "
                f"{L!r}; convert with profile.to_length_unit({L!r})."
            )
        object.__setattr__(self, "conicity_df", get_conicity_df(self.conicity_df))
        object.__setattr__(self, "lateral_blocks", tuple(self.lateral_blocks))

    # -- the describing functions ----------------------------------------------------------
    def conicity(self, Y):
        """``alpha_e*(Y)`` (1)."""
        return effective_conicity(self.profile, Y, self.conicity_df)

    def lateral_stiffness(self, Y):
        """``K_g*(Y)`` in series with ``k_track``, plus the lateral blocks' DFs (force/length)."""
        p = self.params
        k = series_stiffness(self.profile.gravitational_stiffness_df(Y, p.W, p.l), p.k_track)
        for blk in self.lateral_blocks:
            k = k + np.real(np.asarray(blk.describing_function(Y)))
        return k

    def yaw_stiffness(self, Y):
        """``K_a*(Y)`` (force length/rad)."""
        p = self.params
        return np.asarray(self.profile.yaw_gravitational_stiffness_df(Y, p.W, p.l), dtype=float)

    # -- the linear system at an amplitude ---------------------------------------------------
    def state_matrix(self, Y, V):
        """Quasi-linear ``A(Y, V)``, shape ``broadcast(Y, V) + (4, 4)``."""
        return Wheelset(self.params).state_matrix(
            V, self.conicity(Y), self.lateral_stiffness(Y), self.yaw_stiffness(Y))

    def critical_eigenvalue(self, Y, V):
        """``(Re, |Im|)`` of the eigenvalue of ``A(Y, V)`` with the largest real part.

        ``Re`` is the spectral abscissa (1/time): negative where the quasi-linear
        system of amplitude ``Y`` is stable at speed ``V``; ``|Im|`` its frequency
        (rad/time).  Broadcast over ``Y`` and ``V``.
        """
        ev = np.linalg.eigvals(self.state_matrix(Y, V))
        k = np.argmax(ev.real, axis=-1)
        lam = np.take_along_axis(ev, k[..., None], axis=-1)[..., 0]
        return lam.real, np.abs(lam.imag)

    def characteristic_determinant(self, Y, V, omega):
        """``det(j omega I - A(Y, V))`` (complex), broadcast over all arguments."""
        M = -self.state_matrix(Y, V).astype(complex)
        w = np.asarray(omega, dtype=float)
        shape = np.broadcast_shapes(M.shape[:-2], w.shape)
        n = M.shape[-1]  # the order of the system (4 for one wheelset)
        M = np.broadcast_to(M, shape + (n, n)).copy()
        idx = np.arange(n)
        M[..., idx, idx] += 1j * np.broadcast_to(w, shape)[..., None]
        return np.linalg.det(M)

    def inverse_condition(self, Y, V, omega):
        """``1 / cond(j omega I - A(Y, V))`` (1): zero exactly at a harmonic-balance solution."""
        M = -self.state_matrix(Y, V).astype(complex)
        w = np.broadcast_to(np.asarray(omega, dtype=float), M.shape[:-2])
        M = M + 1j * w[..., None, None] * np.eye(M.shape[-1])
        sv = np.linalg.svd(M, compute_uv=False)
        return sv[..., -1] / sv[..., 0]

    def yaw_ratio(self, Y, omega, V):
        """``psi / y`` (rad/length, complex) of the mode at amplitude ``Y`` and frequency ``omega``.

        From the lateral equation of the quasi-linear model:
        ``psi = (k_y + K - m w^2 + j w 2 f_L/V) y / (2 f_L)`` with ``K`` the lateral
        stiffness describing functions.
        """
        p = self.params
        w = np.asarray(omega, dtype=float)
        return (p.k_y + self.lateral_stiffness(Y) - p.m * w**2 + 1j * w * 2.0 * p.f_L / V) / (2.0 * p.f_L)

    # -- the Nyquist form --------------------------------------------------------------------
    def conicity_block(self):
        """The conicity block of the Nyquist route: ``N(Y) = alpha_e*(Y)`` on the validity interval.

        :func:`dfhunt.nonlinearities.profile_terms.conicity_block` with this model's
        conicity describing function.
        """
        from dfhunt.nonlinearities.profile_terms import conicity_block

        return conicity_block(self.profile, conicity_df=self.conicity_df)

    def nyquist_plant(self, V):
        """``G_Y(s)`` from ``-delta_r_half`` to ``y`` with ``K_g*(Y)``, ``K_a*(Y)`` inside (parametric in Y).

        ``B`` and ``C`` are those of :meth:`Wheelset.conicity_loop`; the state matrix
        is :meth:`Wheelset.state_matrix` with the amplitude's stiffnesses.
        """
        ws = Wheelset(self.params)
        loop = ws.conicity_loop(V)
        return ParametricPlant.from_state_space(
            lambda Y: ws.state_matrix(V, 0.0, self.lateral_stiffness(Y), self.yaw_stiffness(Y)),
            loop.B, loop.C, loop.D, name=f"conicity loop, V={V:g}")

    # -- amplitude grids ---------------------------------------------------------------------
    def amplitude_grid(self, amplitudes=None) -> np.ndarray:
        """The sorted distinct amplitudes (length) on which cycles are bracketed.

        ``None``: :func:`default_amplitude_grid`.  Otherwise at least two distinct
        values, all inside the profile's validity interval (``ValueError`` if not).
        """
        if amplitudes is None:
            return default_amplitude_grid(self.profile)
        L = self.params.units.length
        if np.size(amplitudes) > MAX_DIAGRAM_AMPLITUDES:  # before anything the size of it is made
            check_diagram_size(1, np.size(amplitudes))
        Y = np.unique(as_amplitudes(amplitudes, "amplitudes", L).ravel())
        if Y.size < 2:
            raise ValueError(
                f"`amplitudes` must hold at least two distinct values ({L}) to bracket limit cycles; "
                f"got {Y.size}."
            )
        out = ~self.profile.in_domain(Y)
        if np.any(out):
            raise ValueError(
                f"`amplitudes` must lie in the profile's validity interval |Y| <= "
                f"{self.profile.max_amplitude:g} {L}; got {Y[out][0]:g}. Beyond it the profile fit is "
                "not the wheel (errata item 10); restrict the grid."
            )
        return Y
