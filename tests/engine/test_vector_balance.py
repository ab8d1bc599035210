"""Vector harmonic balance: first harmonics of vector maps and the balance of loops.

Independent references: closed forms (a circle keeps |v| constant; a line reduces a radial
map to a SISO block whose describing function has a closed form; polynomial maps), adaptive
quadrature with the breakpoints located by root finding, the textbook saturation loop and
python-independent SISO routes (Nyquist / -1/N of dfhunt.engine.limit_cycles, the report's
closed-form critical speed).
"""

import dataclasses
import math
import warnings

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st
from scipy.integrate import quad
from scipy.optimize import brentq

from dfhunt.engine.limit_cycles import find_limit_cycles
from dfhunt.engine.vector_balance import VectorLoop, balance_at_amplitudes, balance_at_parameter, perturbed_balance
from dfhunt.engine.vector_maps import DiagonalMap, FunctionMap, RadialMap
from dfhunt.nonlinearities import saturation, saturation_gain


def she(r):
    r = np.asarray(r, dtype=float)
    return np.where(r < 3.0, r - r * r / 3.0 + r**3 / 27.0, 1.0)


def polach_original(r):
    e = np.pi * np.asarray(r, dtype=float) / 4.0
    return 2.0 / np.pi * (e / (1.0 + e * e) + np.arctan(e))


def _reference_first_harmonic(rho, V, level):
    """(1/pi) int phi(v(t)) e^{-jt} dt by adaptive quadrature between located kinks of |v|."""
    def r_of(t):
        return float(np.linalg.norm(V.real * np.cos(t) - V.imag * np.sin(t)))

    ts = np.linspace(0.0, 2 * np.pi, 4001)
    r = np.array([r_of(t) for t in ts])
    pts = [0.0, 2 * np.pi]
    for i in np.nonzero(np.diff(np.sign(r - level)) != 0)[0]:
        pts.append(brentq(lambda t: r_of(t) - level, ts[i], ts[i + 1], xtol=1e-15))
    # the minimum of |v| (a near-kink on a thin ellipse): |v|^2 = c0 + R cos(2t - psi0)
    a, b = V.real, V.imag
    psi0 = np.arctan2(-a @ b, 0.5 * (a @ a - b @ b))
    pts += [(0.5 * psi0 + 0.5 * np.pi + k * np.pi) % (2 * np.pi) for k in (0, 1)]
    pts = np.unique(pts)
    out = np.zeros(V.size, complex)
    for i in range(V.size):
        for part, trig in ((1.0, np.cos), (-1j, np.sin)):
            def f(t):
                v = V.real * np.cos(t) - V.imag * np.sin(t)
                rr = np.linalg.norm(v)
                ratio = float(rho(rr) / rr) if rr > 0 else 1.0
                return v[i] * ratio * trig(t) / np.pi
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                out[i] += part * sum(quad(f, lo, hi, epsabs=0.0, epsrel=1e-13, limit=2000)[0]
                                     for lo, hi in zip(pts[:-1], pts[1:]))
    return out


# -- first harmonics ---------------------------------------------------------------------------
@pytest.mark.parametrize("rho, bp", [(she, (3.0,)), (polach_original, ())])
def test_radial_map_on_a_circle_is_the_ratio_times_the_phasor(rho, bp):
    m = RadialMap(rho, breakpoints=bp)
    r = np.array([0.2, 1.0, 2.9, 3.0, 7.0, 40.0])
    V = np.stack([r, -1j * r], axis=-1)                  # v(t) = r (cos t, sin t): |v| = r
    np.testing.assert_allclose(m.first_harmonic(V), (rho(r) / r)[:, None] * V, rtol=1e-14)


def test_radial_map_on_a_line_is_the_siso_describing_function():
    # v(t) = (A cos t, 0): phi_1 = sign S(|A cos t|), the SISO block S; for S = min(u, 1) the
    # Gelb-Vander Velde saturation closed form, for the SHE cubic 1 - 8A/(9 pi) + A^2/36 (A <= 3)
    A = np.array([0.3, 0.9, 1.7, 4.0, 25.0])
    sat = RadialMap(lambda r: np.minimum(r, 1.0), breakpoints=(1.0,))
    got = sat.first_harmonic(np.stack([A + 0j, 0 * A], axis=-1))
    np.testing.assert_allclose(got[:, 0].real, A * saturation_gain(A, 1.0), rtol=1e-13)
    assert np.all(got[:, 1] == 0) and np.all(np.abs(got[:, 0].imag) < 1e-15 * A)
    A = np.array([0.5, 1.5, 2.9])
    shem = RadialMap(she, breakpoints=(3.0,))
    got = shem.first_harmonic(np.stack([0 * A, 1j * A], axis=-1))   # phase is irrelevant
    np.testing.assert_allclose(got[:, 1], 1j * A * (1 - 8 * A / (9 * np.pi) + A**2 / 36), rtol=1e-14)


@pytest.mark.parametrize("rho, level", [(she, 3.0), (polach_original, 1e9)])
def test_radial_map_on_ellipses_against_adaptive_quadrature(rho, level):
    rng = np.random.default_rng(7)
    V = (rng.normal(size=(6, 2)) + 1j * rng.normal(size=(6, 2))) * rng.uniform(0.3, 6, size=(6, 1))
    V[0, 1] = 1.0001 * V[0, 0] * np.exp(1e-3j)            # a thin ellipse: |v| nearly 0 at its minimum
    m = RadialMap(rho, breakpoints=(3.0,) if level == 3.0 else ())
    got = m.first_harmonic(V)
    for i, (v, g) in enumerate(zip(V, got)):
        ref = _reference_first_harmonic(rho, v, level)
        # on the thin ellipse the double-precision reference itself cancels to ~1e-12 (a 30-digit
        # tanh-sinh quadrature put the engine within 1.4e-16 and this reference 1.4e-12 off)
        tol = 1e-11 if i == 0 else 1e-14
        assert np.max(np.abs(g - ref)) <= tol * np.max(np.abs(ref))


def test_radial_map_kink_found_without_declaring_it():
    # the saturation's kink at r = 1 undeclared: resolve_map locates it, same result
    rng = np.random.default_rng(3)
    V = (rng.normal(size=(20, 2)) + 1j * rng.normal(size=(20, 2))) * 2.0
    a = RadialMap(lambda r: np.minimum(r, 1.0), breakpoints=(1.0,)).first_harmonic(V)
    b = RadialMap(lambda r: np.minimum(r, 1.0)).first_harmonic(V)
    np.testing.assert_allclose(b, a, rtol=1e-12, atol=1e-14)


@pytest.mark.parametrize("make", [
    lambda: RadialMap(she, breakpoints=(3.0,)),
    lambda: RadialMap(polach_original),
    lambda: FunctionMap(lambda v: np.stack([v[..., 0] ** 3 + v[..., 1], np.tanh(v[..., 1])], -1), 2),
    lambda: DiagonalMap([saturation(1.0), lambda x: x**3]),
])
def test_first_harmonic_jacobian_against_central_differences(make):
    m = make()
    rng = np.random.default_rng(11)
    V = (rng.normal(size=(8, 2)) + 1j * rng.normal(size=(8, 2))) * 2.0
    _, jac = m.first_harmonic(V, jacobian=True)
    h = 1e-6
    for j in range(4):
        d = np.zeros(2, complex)
        d[j % 2] = 1.0 if j < 2 else 1j
        fd = (m.first_harmonic(V + h * d) - m.first_harmonic(V - h * d)) / (2 * h)
        np.testing.assert_allclose(jac[..., j], fd, rtol=2e-6, atol=2e-8)


def test_function_map_polynomials_by_hand():
    # (v1^3, 2 v2 - v1): first harmonics (3/4)|V1|^2 V1 and 2 V2 - V1
    m = FunctionMap(lambda v: np.stack([v[..., 0] ** 3, 2 * v[..., 1] - v[..., 0]], -1), 2)
    V = np.array([[1.5 - 0.5j, 0.3 + 2j], [0.1j, -4.0]])
    want = np.stack([0.75 * np.abs(V[:, 0]) ** 2 * V[:, 0], 2 * V[:, 1] - V[:, 0]], -1)
    np.testing.assert_allclose(m.first_harmonic(V), want, rtol=1e-14, atol=1e-15)


def test_diagonal_map_equals_the_generic_quadrature_of_the_same_smooth_map():
    f = [lambda x: np.tanh(x), lambda x: x + 0.2 * x**3]
    d = DiagonalMap(f)
    g = FunctionMap(lambda v: np.stack([f[0](v[..., 0]), f[1](v[..., 1])], -1), 2)
    V = np.array([[0.7 + 1.1j, 2.0 - 0.3j], [3.0, -0.5j]])
    np.testing.assert_allclose(d.first_harmonic(V), g.first_harmonic(V), rtol=1e-12)


def test_bad_shapes_are_refused():
    m = RadialMap(she)
    with pytest.raises(ValueError, match="dimension 2.*shape \\(\\.\\.\\., 2\\)"):
        m.first_harmonic(np.ones(3, complex))
    with pytest.raises(ValueError, match="finite"):
        m.first_harmonic(np.array([np.nan, 1.0]))


# -- the balance of loops ----------------------------------------------------------------------------
A3 = np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [0.0, -2.0, -3.0]])   # 1/(s (s+1) (s+2))
B3 = np.array([[0.0], [0.0], [1.0]])
C3 = np.array([[-1.0, 0.0, 0.0]])


def _textbook_loop(K=None):
    """u = sat(-x1), G = K/(s(s+1)(s+2)); the parameter is K when K is None."""
    def matrices(p, Y):
        gain = p if K is None else np.full(np.shape(p), K)
        return A3, B3 * gain[:, None, None], C3
    return VectorLoop(matrices, DiagonalMap([saturation(1.0)]))


def test_siso_loop_matches_the_textbook_closed_form_and_the_nyquist_route():
    K = 20.0
    res = balance_at_parameter(_textbook_loop(K), 1.0, np.linspace(0.0, 30.0, 121))
    assert len(res) == 1
    c = res.cycles[0]
    # G(j w) real at w = sqrt(2) where G = -K/6: N(A) = 6/K
    A_exact = brentq(lambda a: float(saturation_gain(a, 1.0)) - 6.0 / K, 1.0, 100.0, xtol=1e-15)
    assert c["frequency"] == pytest.approx(math.sqrt(2.0), rel=1e-12)
    assert c["amplitude"] == pytest.approx(A_exact, rel=1e-11)
    import control

    G = control.ss(A3, B3 * K, -C3, 0)                   # loop closed through -N (Nyquist convention)
    ny = find_limit_cycles(G, saturation(1.0), amplitudes=np.linspace(1.01, 30, 300))
    assert len(ny.cycles) == 1
    assert c["amplitude"] == pytest.approx(ny.cycles[0].amplitude, rel=1e-10)
    assert c["stable"] == ny.cycles[0].stable is True     # generalised Loeb = Loeb


def test_balance_at_amplitudes_gives_the_exact_parameter_curve():
    # at amplitude A the cycle needs K N(A) = 6: K(A) = 6 / N(A), omega = sqrt(2)
    A = np.array([0.0, 0.5, 1.0, 1.5, 3.0, 10.0])
    sol = balance_at_amplitudes(_textbook_loop(), A, np.geomspace(0.1, 1e3, 41))
    assert sol.valid.all()
    np.testing.assert_allclose(sol.parameter, 6.0 / saturation_gain(A, 1.0), rtol=1e-11)
    np.testing.assert_allclose(sol.frequency, math.sqrt(2.0), rtol=1e-12)
    # stable where K(A) grows with A (beyond the saturation point); neutral below (N constant)
    assert sol.stable[A > 1].all()
    np.testing.assert_allclose(sol.states[:, 0], A, rtol=1e-15)


def test_perturbed_growth_rate_without_vector_map_is_the_critical_eigenvalue():
    # phi = None: the balance is the eigenproblem of A(p, Y); sigma is its spectral abscissa
    def matrices(p, Y):
        A = np.zeros((len(Y), 2, 2))
        A[:, 0, 1] = 1.0
        A[:, 1, 0] = -4.0
        A[:, 1, 1] = 0.5 - Y**2          # negative damping shrinking with amplitude: Van der Pol-like
        return A, None, None

    loop = VectorLoop(matrices)
    Y = np.linspace(0.0, 2.0, 41)
    g = perturbed_balance(loop, 1.0, Y)
    d = 0.5 - Y**2
    np.testing.assert_allclose(g.growth_rate, d / 2, rtol=1e-12, atol=1e-14)
    np.testing.assert_allclose(g.frequency, np.sqrt(4 - d**2 / 4), rtol=1e-12)
    np.testing.assert_allclose(g.growth_slope, -Y, rtol=1e-6, atol=1e-5)  # forward difference at 0
    c = balance_at_parameter(loop, 1.0, Y).cycles
    assert len(c) == 1 and c[0]["amplitude"] == pytest.approx(math.sqrt(0.5), rel=1e-12)
    assert c[0]["stable"]


def test_the_quasi_linear_wheelset_without_vector_map_reproduces_the_closed_form():
    # today's multi-block harmonic balance: det(j w I - A(Y, V)) = 0, the report's V_cr(Y)
    from dfhunt.wheelset import QuasiLinearWheelset, critical_speed_curve, get_preset, get_profile
    from dfhunt.wheelset.speed_at_amplitude import SPEED_BRACKET_FACTORS

    p, prof = get_preset("garg-base"), get_profile("garg-conical-new")
    prob = QuasiLinearWheelset(p, prof, "report", ())
    loop = VectorLoop(lambda V, Y: (prob.state_matrix(Y, V), None, None), amplitude_scale=0.185)
    Y = np.linspace(0.0, 0.18, 19)
    sol = balance_at_amplitudes(loop, Y, 100.0 * SPEED_BRACKET_FACTORS)
    curve = critical_speed_curve(p, prof, Y, conicity_df="report")
    np.testing.assert_allclose(sol.parameter, curve.V_cr, rtol=1e-10)
    np.testing.assert_allclose(sol.frequency, curve.frequency, rtol=1e-10)


def _saturation_gain_slope(A):
    """dN/dA of the unit saturation for A > 1: -(4 / (pi A^2)) sqrt(1 - 1/A^2) (by hand)."""
    return -4.0 / (math.pi * A**2) * np.sqrt(1.0 - 1.0 / A**2)


def test_growth_slope_is_the_exact_derivative_of_the_critical_root():
    # perturbed balance s (s+1) (s+2) + K N(A) = 0: at the cycle s = j sqrt(2), so
    # d sigma/dA = Re(-K N'(A) / P'(j sqrt 2)) = K N'(A) / 22 (P'(s) = 3 s^2 + 6 s + 2)
    A = np.array([1.5, 3.0, 10.0])
    sol = balance_at_amplitudes(_textbook_loop(), A, np.geomspace(0.1, 1e3, 41))
    K = 6.0 / saturation_gain(A, 1.0)
    np.testing.assert_allclose(sol.growth_slope, K * _saturation_gain_slope(A) / 22.0, rtol=1e-9)
    c = balance_at_parameter(_textbook_loop(20.0), 1.0, np.linspace(0.0, 30.0, 121)).cycles[0]
    assert c["growth_slope"] == pytest.approx(20.0 * _saturation_gain_slope(c["amplitude"]) / 22.0, rel=1e-9)


def test_balance_continued_from_a_coarser_solution_is_the_exact_curve(monkeypatch):
    import dfhunt.engine.vector_balance as vb

    grid = np.geomspace(0.1, 1e3, 41)
    coarse = balance_at_amplitudes(_textbook_loop(), np.array([0.0, 1.0, 2.0, 4.0, 8.0, 12.0]), grid)
    cold_rows = []
    real = vb._balance_from_linearization
    monkeypatch.setattr(vb, "_balance_from_linearization",
                        lambda loop, Y, G: cold_rows.append(Y.size) or real(loop, Y, G))
    A = np.array([0.5, 1.2, 1.5, 3.0, 7.9, 10.0, 12.0, 20.0])   # 20 lies beyond the start
    sol = balance_at_amplitudes(_textbook_loop(), A, grid, start=coarse)
    np.testing.assert_allclose(sol.parameter, 6.0 / saturation_gain(A, 1.0), rtol=1e-11)
    assert cold_rows == [1]                                    # only Y = 20 from the linearized loop
    # a start far from the branch (parameter 100 too high) is not trusted: the rows are solved afresh
    cold_rows.clear()
    bad = dataclasses.replace(coarse, parameter=coarse.parameter + 100.0)
    sol = balance_at_amplitudes(_textbook_loop(), A, grid, start=bad)
    np.testing.assert_allclose(sol.parameter, 6.0 / saturation_gain(A, 1.0), rtol=1e-11)
    assert sum(cold_rows) == A.size


def test_parameter_slope_is_the_exact_derivative_of_the_parameter_curve():
    # K(A) = 6 / N(A): dK/dA = -6 N'(A) / N(A)^2, N' by hand (_saturation_gain_slope)
    A = np.array([1.5, 3.0, 10.0])
    sol = balance_at_amplitudes(_textbook_loop(), A, np.geomspace(0.1, 1e3, 41))
    N = saturation_gain(A, 1.0)
    np.testing.assert_allclose(sol.parameter_slope, -6.0 * _saturation_gain_slope(A) / N**2, rtol=1e-7)
    # below the saturation point N = 1: the curve is flat
    flat = balance_at_amplitudes(_textbook_loop(), np.array([0.3, 0.7]), np.geomspace(0.1, 1e3, 41))
    np.testing.assert_allclose(flat.parameter_slope, 0.0, atol=1e-7)


def test_continuation_along_the_amplitudes_is_the_exact_curve_with_one_cold_level(monkeypatch):
    import dfhunt.engine.vector_balance as vb

    A = np.linspace(0.0, 12.0, 101)
    grid = np.geomspace(0.1, 1e3, 41)
    cold_rows = []
    real = vb._balance_from_linearization
    monkeypatch.setattr(vb, "_balance_from_linearization",
                        lambda loop, Y, G: cold_rows.append(Y.size) or real(loop, Y, G))
    sol = balance_at_amplitudes(_textbook_loop(), A, grid, stride=4)
    assert sol.valid.all()
    np.testing.assert_allclose(sol.parameter, 6.0 / saturation_gain(A, 1.0), rtol=1e-11)
    np.testing.assert_allclose(sol.frequency, math.sqrt(2.0), rtol=1e-12)
    sat = A > 1.05   # the kink of N at A = 1: its one-sided derivatives differ
    N = saturation_gain(A[sat], 1.0)
    np.testing.assert_allclose(sol.parameter_slope[sat], -6.0 * _saturation_gain_slope(A[sat]) / N**2, rtol=1e-6)
    assert cold_rows == [vb._levels(A.size, 4)[-1].size]   # only the coarsest level from the linearized loop
    assert cold_rows[0] < 8


def test_continuation_options_are_checked():
    grid = np.geomspace(0.1, 1e3, 41)
    A = np.linspace(0.0, 3.0, 20)
    with pytest.raises(ValueError, match="`stride` must be an integer >= 2"):
        balance_at_amplitudes(_textbook_loop(), A, grid, stride=1)
    with pytest.raises(ValueError, match="strictly increasing"):
        balance_at_amplitudes(_textbook_loop(), A[::-1], grid, stride=4)
    coarse = balance_at_amplitudes(_textbook_loop(), A[::4], grid)
    with pytest.raises(ValueError, match="exclude each other"):
        balance_at_amplitudes(_textbook_loop(), A, grid, stride=4, start=coarse)


@settings(max_examples=15, deadline=None)
@given(stride=st.integers(2, 12), n=st.integers(3, 80), top=st.floats(1.5, 20.0))
def test_any_stride_continues_onto_the_same_curve_as_fresh_homotopies(stride, n, top):
    # the continuation is a way of starting Newton: whatever the nesting, the rows are the balance's
    A = np.linspace(0.0, top, n)
    grid = np.geomspace(0.1, 1e3, 41)
    sol = balance_at_amplitudes(_textbook_loop(), A, grid, stride=stride)
    assert sol.valid.all()
    np.testing.assert_allclose(sol.parameter, 6.0 / saturation_gain(A, 1.0), rtol=1e-10)
    np.testing.assert_allclose(sol.frequency, math.sqrt(2.0), rtol=1e-11)
