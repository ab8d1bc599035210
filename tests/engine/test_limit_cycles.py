"""The generic SISO limit-cycle solver against exact and independent solutions.

Every expected amplitude/frequency is derived here from the loop's own algebra
(phase-crossover frequencies solved analytically or by a 1-D root finder, the
describing function inverted in closed form), never from the solver's output.
"""

import math

import control
import numpy as np
import pytest
from hypothesis import given, settings, strategies as st
from scipy.optimize import brentq

from dfhunt.engine.limit_cycles import ParametricPlant, find_limit_cycles


def n_saturation(A):
    """SIDF of the unit saturation (slope 1, limits +-1), written out here."""
    A = np.asarray(A, dtype=float)
    x = np.minimum(1.0 / np.maximum(A, 1e-300), 1.0)
    return np.where(A <= 1.0, 1.0, (2.0 / np.pi) * (np.arcsin(x) + x * np.sqrt(1.0 - x * x)))


def saturation_amplitude(gain):
    """Amplitude with N_sat(A) = gain (0 < gain < 1) by Brent's method on the formula."""
    return brentq(lambda a: float(n_saturation(a)) - gain, 1.0 + 1e-15, 1e9, xtol=1e-15, rtol=1e-15)


def relay_dead_zone(M, d):
    def N(A):
        A = np.asarray(A, dtype=float)
        with np.errstate(invalid="ignore", divide="ignore"):
            v = 4 * M / (np.pi * A) * np.sqrt(np.clip(1 - (d / A) ** 2, 0, None))
        return np.where(A > d, v, 0.0)
    return N


TEXTBOOK = control.tf(8, [1, 2, 2, 1])


def test_textbook_saturation_loop():
    # G(j sqrt2) = 8 / (-j 2 sqrt2 - 4 + j 2 sqrt2 + 1) = -8/3, so N_sat(A) = 3/8.
    A_expected = saturation_amplitude(3.0 / 8.0)
    assert A_expected == pytest.approx(3.3439987, abs=1e-7)
    sat = control.saturation_nonlinearity(1.0)
    res = find_limit_cycles(TEXTBOOK, sat, np.geomspace(1.001, 1e3, 300))
    assert len(res.cycles) == 1
    c = res.cycles[0]
    assert c.amplitude == pytest.approx(A_expected, rel=1e-12)
    assert c.frequency == pytest.approx(math.sqrt(2.0), rel=1e-13)
    assert c.stable
    assert c.residual <= 1e-12
    # independent residual with python-control's own evaluation of G
    assert abs(1 + TEXTBOOK(1j * c.frequency) * n_saturation(c.amplitude)) < 1e-11


def test_callable_and_state_space_give_the_same_cycle():
    A_expected = saturation_amplitude(3.0 / 8.0)
    res = find_limit_cycles(control.ss(TEXTBOOK), n_saturation, np.geomspace(1e-2, 1e3, 400))
    assert [round(c.amplitude, 10) for c in res.cycles] == [round(A_expected, 10)]


def test_no_spurious_intersection_where_N_is_zero_and_two_cycles_of_relay_with_dead_zone():
    # G = K/(s(s+1)(s+2)): pole on the imaginary axis at 0; G(j sqrt2) = -K/6.
    K, M, d = 4.0, 1.0, 0.2
    G = control.tf(K, [1, 3, 2, 0])
    c = 6.0 / K  # required N
    k = (4 * M / (np.pi * c)) ** 2
    roots = np.sqrt((k + np.array([-1, 1]) * math.sqrt(k * k - 4 * k * d * d)) / 2)
    res = find_limit_cycles(G, relay_dead_zone(M, d), np.linspace(1e-3, 5.0, 800))
    assert len(res.cycles) == 2
    assert res.amplitude == pytest.approx(roots, rel=1e-11)
    assert res.frequency == pytest.approx([math.sqrt(2)] * 2, rel=1e-12)
    assert list(res.stable) == [False, True]  # small: unstable, large: stable
    assert res.unconverged == ()
    # gain too low for the relay's peak N = 2M/(pi d): no cycle, nothing spurious from N = 0
    res0 = find_limit_cycles(control.tf(0.5, [1, 3, 2, 0]), relay_dead_zone(M, d), np.linspace(1e-3, 5, 800))
    assert res0.cycles == () and res0.unconverged == ()


def test_relay_with_hysteresis_complex_describing_function():
    # -1/N = -(pi/4b)(sqrt(A^2 - c^2) + j c): a horizontal line Im = -pi c/(4 b).
    b, hc = 1.0, 0.1
    G = control.tf(1.0, [1, 3, 2, 0])
    im = -math.pi * hc / (4 * b)
    w = brentq(lambda x: TEXTBOOK_IM(G, x) - im, 0.3, 10.0, xtol=1e-15, rtol=1e-15)
    re = complex(G(1j * w)).real
    A = math.hypot(4 * b * (-re) / math.pi, hc)
    relay = control.relay_hysteresis_nonlinearity(b, hc)
    res = find_limit_cycles(G, relay, np.geomspace(0.05, 10.0, 300))  # NaN below hc is excluded
    assert len(res.cycles) == 1
    assert res.cycles[0].amplitude == pytest.approx(A, rel=1e-10)
    assert res.cycles[0].frequency == pytest.approx(w, rel=1e-10)
    assert res.cycles[0].stable


def TEXTBOOK_IM(G, w):
    return complex(G(1j * w)).imag


def test_backlash_below_width_gives_no_spurious_cycle():
    # python-control's backlash has N = 0 for A <= b/2; put most of the grid there.
    bl = control.friction_backlash_nonlinearity(2.0)
    G = control.tf(1.0, [1, 3, 2, 0])
    res = find_limit_cycles(G, bl, np.linspace(0.01, 1.0, 200))
    assert res.cycles == () and res.unconverged == ()


def test_poles_on_the_imaginary_axis_without_cycle():
    # G = 2/((s^2+1)(s+1)): Im G = -2w/((1-w^2)(1+w^2)) vanishes only at w = 0 -> no cycle,
    # although G passes through infinity at w = 1.
    G = control.tf(2.0, np.polymul([1, 0, 1], [1, 1]))
    res = find_limit_cycles(G, n_saturation, np.geomspace(0.01, 100, 300),
                            omega=np.linspace(0.01, 5.0, 1000))  # contains w = 1 exactly
    assert res.cycles == ()


def test_frequency_dependent_describing_function():
    # saturation followed by a delay tau: N(A, w) = N_sat(A) exp(-j w tau).
    tau = 0.3
    G = control.tf(8, [1, 2, 2, 1])
    w0 = brentq(lambda w: np.angle(complex(G(1j * w)) * np.exp(-1j * w * tau) * -1), 0.5, 1.41421,
                xtol=1e-15)
    A0 = saturation_amplitude(1.0 / abs(complex(G(1j * w0))))
    res = find_limit_cycles(G, lambda A, w: n_saturation(A) * np.exp(-1j * w * tau),
                            np.geomspace(1e-2, 1e3, 300))
    assert len(res.cycles) == 1
    assert res.cycles[0].amplitude == pytest.approx(A0, rel=1e-10)
    assert res.cycles[0].frequency == pytest.approx(w0, rel=1e-12)


@settings(max_examples=25, deadline=None)
@given(K=st.floats(0.5, 60.0).filter(lambda k: abs(k - 3.0) > 1e-3))
def test_saturation_loop_gain_sweep(K):
    # G(j sqrt2) = -K/3: one stable cycle iff K > 3, with N_sat(A) = 3/K.
    G = control.tf(K, [1, 2, 2, 1])
    res = find_limit_cycles(G, n_saturation, np.geomspace(1e-2, 1e5, 500))
    if K > 3.0:
        assert len(res.cycles) == 1
        assert res.cycles[0].amplitude == pytest.approx(saturation_amplitude(3.0 / K), rel=1e-10)
        assert res.cycles[0].stable
    else:
        assert res.cycles == ()


def test_parametric_plant_from_state_space_matches_python_control():
    # G(s; A) with an amplitude-dependent stiffness, checked against control.ss evaluation
    def Amat(A):
        A = np.asarray(A, dtype=float)
        M = np.zeros(A.shape + (3, 3))
        M[..., 0, 1] = 1.0
        M[..., 1, 2] = 1.0
        M[..., 2, 0] = -(1.0 + A)
        M[..., 2, 1] = -2.0
        M[..., 2, 2] = -2.0
        return M
    B, C = np.array([[0.0], [0.0], [1.0]]), np.array([[3.0, 1.0, 0.0]])
    plant = ParametricPlant.from_state_space(Amat, B, C)
    for a in (0.0, 0.5, 2.0):
        ref = control.ss(Amat(a), B, C, 0)
        for w in (0.1, 1.0, 7.0):
            assert complex(plant.frequency_response(a, w)) == pytest.approx(complex(ref(1j * w)), rel=1e-12)


def test_errors():
    with pytest.raises(TypeError, match="unexpected keyword"):
        find_limit_cycles(TEXTBOOK, n_saturation, [1, 2], bogus=1)
    with pytest.raises(ValueError, match="SISO"):
        find_limit_cycles(control.ss(np.eye(2) * -1, np.eye(2), np.eye(2), 0), n_saturation, [1, 2])
    with pytest.raises(ValueError, match="breakpoints"):
        find_limit_cycles(TEXTBOOK, n_saturation)
    with pytest.raises(ValueError, match="omega"):
        find_limit_cycles(TEXTBOOK, n_saturation, [1, 2], omega=[-1, 2])
    with pytest.raises(ValueError, match="continuous"):
        find_limit_cycles(control.tf(1, [1, 0.5], 0.1), n_saturation, [1, 2])


def test_plot_returns_handle():
    import matplotlib
    matplotlib.use("Agg")
    res = find_limit_cycles(TEXTBOOK, n_saturation, np.geomspace(1e-2, 1e3, 300))
    cplt = res.plot()
    assert cplt.figure is not None and len(cplt.axes.ravel()) == 1
    texts = [t.get_text() for t in cplt.axes.ravel()[0].texts]
    assert any("3.344" in t for t in texts)
    import matplotlib.pyplot as plt
    plt.close(cplt.figure)


# -- with the dfhunt block library ------------------------------------------------
def _blocks():
    from dfhunt.nonlinearities import backlash, dead_zone, relay, saturation

    return saturation, dead_zone, relay, backlash


def test_dfhunt_saturation_default_grid():
    saturation, *_ = _blocks()
    res = find_limit_cycles(TEXTBOOK, saturation(1.0))
    assert len(res.cycles) == 1
    assert res.cycles[0].amplitude == pytest.approx(saturation_amplitude(3.0 / 8.0), rel=1e-12)
    assert res.cycles[0].stable


def test_dfhunt_dead_zone_unstable_cycle():
    # N_dz(A) = 1 - N_sat-shape(d/A); G(j sqrt2) = -8/3 -> N_dz = 3/8, N increasing: unstable
    _, dead_zone, *_ = _blocks()
    d = 0.5
    n_dz = lambda A: 1.0 - float(n_saturation(A / d))
    A0 = brentq(lambda a: n_dz(a) - 3.0 / 8.0, d * (1 + 1e-12), 1e6 * d, xtol=1e-15, rtol=1e-15)
    res = find_limit_cycles(TEXTBOOK, dead_zone(d))
    assert len(res.cycles) == 1 and res.unconverged == ()
    assert res.cycles[0].amplitude == pytest.approx(A0, rel=1e-11)
    assert not res.cycles[0].stable


def test_dfhunt_relays():
    *_, relay, _ = _blocks()
    K, M, d = 4.0, 1.0, 0.2
    c = 6.0 / K
    k = (4 * M / (np.pi * c)) ** 2
    roots = np.sqrt((k + np.array([-1, 1]) * math.sqrt(k * k - 4 * k * d * d)) / 2)
    res = find_limit_cycles(control.tf(K, [1, 3, 2, 0]), relay(M, dead_zone=d))
    assert res.amplitude == pytest.approx(roots, rel=1e-11)
    assert list(res.stable) == [False, True]
    # hysteresis (memory block, no declared breakpoints: documented wide default grid)
    G = control.tf(1.0, [1, 3, 2, 0])
    b, hc = 1.0, 0.1
    w = brentq(lambda x: TEXTBOOK_IM(G, x) + math.pi * hc / (4 * b), 0.3, 10.0, xtol=1e-15, rtol=1e-15)
    A = math.hypot(4 * b * (-complex(G(1j * w)).real) / math.pi, hc)
    res = find_limit_cycles(G, relay(b, hysteresis=hc))
    assert len(res.cycles) == 1
    assert res.cycles[0].amplitude == pytest.approx(A, rel=1e-10)
    assert res.cycles[0].frequency == pytest.approx(w, rel=1e-10)


def test_dfhunt_backlash_checked_with_python_control_df():
    *_, backlash = _blocks()
    res = find_limit_cycles(TEXTBOOK, backlash(0.4))
    assert len(res.cycles) == 1 and res.unconverged == ()
    c = res.cycles[0]
    ref = control.friction_backlash_nonlinearity(0.4)  # independent implementation of N
    assert abs(1 + complex(TEXTBOOK(1j * c.frequency)) * ref.describing_function(c.amplitude)) < 1e-10
    pc = control.describing_function_response(TEXTBOOK, ref, np.geomspace(0.21, 100, 300)).intersections
    assert len(pc) == 1 and pc[0][0] == pytest.approx(c.amplitude, rel=1e-4)


def test_dfhunt_ideal_relay_scale_free():
    # N = 4M/(pi A) (unbounded at 0, no breakpoint); G(j sqrt2) = -K/6 -> A = 4 M K / (6 pi)
    *_, relay, _ = _blocks()
    K, M = 3.0, 0.5
    res = find_limit_cycles(control.tf(K, [1, 3, 2, 0]), relay(M))
    assert len(res.cycles) == 1 and res.unconverged == ()
    assert res.cycles[0].amplitude == pytest.approx(4 * M * K / (6 * math.pi), rel=1e-11)
    assert res.cycles[0].frequency == pytest.approx(math.sqrt(2), rel=1e-12)
    assert res.cycles[0].stable


def test_result_outputs(tmp_path):
    import json

    res = find_limit_cycles(TEXTBOOK, n_saturation, np.geomspace(1e-2, 1e3, 300))
    d = res.to_dict()
    json.dumps(d, allow_nan=False)
    assert d["cycles"][0]["gain"]["imag"] == 0.0 and d["units"]["frequency"] == "rad/time"
    text = res.to_csv(tmp_path / "lc.csv")
    assert text.startswith("# units:") and "gain_real,gain_imag" in text.splitlines()[1]
    with pytest.raises(FileExistsError):
        res.to_csv(tmp_path / "lc.csv", overwrite=False)


def test_lightly_damped_fifth_order_plant_all_phase_crossovers():
    # For a real N (memoryless block) the cycles sit at the phase crossovers (Im G = 0) with
    # Re G < -1: N_sat(A) = -1/Re G.  Crossovers found here by a dense scan + Brent.
    den = np.polymul(np.polymul([1, 0.02, 1], [1, 0.04, 4]), [1, 1])
    G = control.tf(30.0, den)
    im = lambda w: complex(G(1j * w)).imag
    ws = np.linspace(1e-3, 20, 200001)
    vals = np.array([complex(v).imag for v in G(1j * ws)])
    idx = np.nonzero(np.sign(vals[:-1]) * np.sign(vals[1:]) < 0)[0]
    expected = []
    for k in idx:
        w = brentq(im, ws[k], ws[k + 1], xtol=1e-15, rtol=1e-15)
        re = complex(G(1j * w)).real
        if abs(re) < 1e6 and re < -1:  # skip sign changes through the poles (|G| -> inf)
            expected.append((saturation_amplitude(-1 / re), w))
    assert len(expected) >= 1
    res = find_limit_cycles(G, n_saturation, np.geomspace(1e-2, 1e5, 600))
    got = sorted((c.amplitude, c.frequency) for c in res.cycles)
    assert len(got) == len(expected) and res.unconverged == ()
    for (a, w), (a0, w0) in zip(got, sorted(expected)):
        assert a == pytest.approx(a0, rel=1e-9) and w == pytest.approx(w0, rel=1e-10)
