"""The nonlinear equations of motion and their simulation.

Independent routes: on a cone the equations are linear and must equal the state
matrix of :mod:`dfhunt.wheelset.plant` (written separately, errata item 1), and
their solution is ``expm(A t) x0``; the fast polynomial maps must equal the
profile's own maps; a linear lateral block ``k y`` is the same as adding ``k``
to ``k_y``.
"""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.linalg import expm

from dfhunt.wheelset import PolynomialProfile, Wheelset, get_preset, get_profile
from dfhunt.wheelset.time_domain import (
    TERMINATIONS,
    WheelsetEquations,
    profile_maps,
    simulate,
)

P = get_preset("garg-base").replace(k_track=math.inf)
PROF = get_profile("garg-conical-new")


def cone_matrix(params, alpha, V):
    """State matrix of the cone from plant.py: K_g = 2 W alpha / l, K_a = W l alpha."""
    Kg = 2.0 * params.W * alpha / params.l
    Ka = params.W * params.l * alpha
    return Wheelset(params).state_matrix(V, alpha, Kg, Ka)


@pytest.mark.parametrize("V", [60.0, 150.0, 250.0])
def test_cone_equations_equal_the_plant_state_matrix(V):
    alpha = 0.05
    eq = WheelsetEquations(P, PolynomialProfile.cone(alpha))
    A = cone_matrix(P, alpha, V)
    rng = np.random.default_rng(1)
    for x in rng.normal(size=(5, 4)) * [0.01, 0.1, 0.001, 0.01]:
        assert np.allclose(eq.rhs(0.0, x, V), A @ x, rtol=1e-12, atol=1e-12)
        assert np.allclose(eq.jacobian(0.0, x, V), A, rtol=1e-12, atol=1e-12)


def test_cone_simulation_is_the_matrix_exponential():
    alpha, V = 0.05, 150.0
    x0 = np.array([0.01, 0.0, 0.002, 0.0])
    sim = simulate(P, PolynomialProfile.cone(alpha), V, x0, 1.0, t_eval=np.linspace(0, 1, 11))
    A = cone_matrix(P, alpha, V)
    exact = np.stack([expm(A * t) @ x0 for t in sim.t], axis=1)
    got = np.vstack([sim.y, sim.y_dot, sim.psi, sim.psi_dot])
    assert np.allclose(got, exact, rtol=1e-7, atol=1e-11)
    assert sim.termination == "completed"


@settings(max_examples=25, deadline=None)
@given(st.floats(-0.185, 0.185))
def test_polynomial_maps_equal_the_profile_protocol(protocol_only, y):
    maps = profile_maps(PROF, P.W, P.l)
    c, dc, fg, dfg, ka, dka = maps(y)
    assert c == pytest.approx(float(PROF.conicity_map(y)), rel=1e-10, abs=1e-14)
    assert fg == pytest.approx(float(PROF.gravitational_force(y, P.W, P.l)), rel=1e-9, abs=1e-9)
    # abs: 1e-12 of the largest |K_a| on the interval (1.14e4 lbf ft/rad): near a zero of K_a the two
    # routes round differently (4.7e-9 apart at y = -0.1794 ft, a falsifying example seen in a run)
    assert ka == pytest.approx(float(PROF.yaw_gravitational_stiffness(y, P.W, P.l)), rel=1e-10, abs=1.2e-8)
    # slope of Delta_r/2 from the profile's own derivative
    assert dc == pytest.approx(0.5 * float(PROF.delta_r_slope(y)), rel=1e-9, abs=1e-12)
    generic = profile_maps(protocol_only(PROF), P.W, P.l)(y)
    assert generic == pytest.approx((c, dc, fg, dfg, ka, dka), rel=1e-6, abs=1e-6)


def test_jacobian_and_speed_derivative_match_finite_differences():
    eq = WheelsetEquations(P, PROF)
    x = np.array([0.11, 0.3, 0.004, -0.05])
    V = 140.0
    J = eq.jacobian(0.0, x, V)
    for k in range(4):
        h = 1e-6 * max(abs(x[k]), 1e-2)
        e = np.zeros(4)
        e[k] = h
        fd = (eq.rhs(0, x + e, V) - eq.rhs(0, x - e, V)) / (2 * h)
        assert np.allclose(J[:, k], fd, rtol=1e-6, atol=1e-6 * np.abs(J).max())
    fdV = (eq.rhs(0, x, V + 1e-3) - eq.rhs(0, x, V - 1e-3)) / 2e-3
    assert np.allclose(eq.speed_derivative(0, x, V), fdV, rtol=1e-7, atol=1e-12)


def test_linear_lateral_block_equals_a_stiffer_suspension():
    k = 2e4
    spring = lambda y: k * np.asarray(y)  # noqa: E731
    a = simulate(P, PROF, 150.0, {"y": 0.05}, 1.0, lateral_blocks=[spring])
    b = simulate(P.replace(k_y=P.k_y + k), PROF, 150.0, {"y": 0.05}, 1.0)
    assert np.allclose(a.y, b.y, rtol=1e-8, atol=1e-12)
    assert np.allclose(a.psi, b.psi, rtol=1e-8, atol=1e-12)


def test_leaving_the_profile_is_a_terminal_event_at_the_validity_limit():
    sim = simulate(P, PROF, 150.0, {"y": 0.15}, 5.0)
    assert sim.termination == "left-profile"
    assert sim.event_time is not None and sim.t[-1] == sim.event_time
    assert abs(sim.y[-1]) == pytest.approx(PROF.max_amplitude, rel=1e-9)
    assert np.all(np.abs(sim.y) <= PROF.max_amplitude * (1 + 1e-9))
    assert sim.amplitude_trend == "left-profile"
    assert "validity limit" in sim.message
    assert set(TERMINATIONS) == {"completed", "left-profile", "failed"}


def test_extrema_are_zeros_of_the_lateral_velocity():
    sim = simulate(P, PROF, 150.0, {"y": 0.03}, 1.0)
    assert sim.extremum_times.size >= 4
    yd = np.interp(sim.extremum_times, sim.t, sim.y_dot)
    assert np.max(np.abs(yd)) < 1e-2 * np.max(np.abs(sim.y_dot))  # interpolation of a zero
    assert sim.amplitude_trend == "decaying"
    assert sim.final_amplitude < 0.03


def test_simulation_outputs(tmp_path):
    sim = simulate(P, PROF, 150.0, [0.02, 0.0, 0.0, 0.0], (0.0, 0.5), samples=101)
    d = sim.to_dict()
    assert d["units"]["y"] == "ft" and d["termination"] == "completed"
    assert len(d["columns"]["t"]) == 101
    text = sim.to_csv(tmp_path / "s.csv")
    assert text.startswith("# units: t=s, y=ft")
    with pytest.raises(FileExistsError):
        sim.to_csv(tmp_path / "s.csv", overwrite=False)
    h = sim.plot()
    assert h.axes.shape == (2, 1)  # y above psi
    import matplotlib.pyplot as plt

    plt.close("all")


def test_errors_say_what_is_wrong():
    with pytest.raises(ValueError, match="outside the profile's validity interval"):
        simulate(P, PROF, 150.0, {"y": 0.2}, 1.0)
    with pytest.raises(ValueError, match="unknown key"):
        simulate(P, PROF, 150.0, {"lateral": 0.01}, 1.0)
    with pytest.raises(ValueError, match="4 values"):
        simulate(P, PROF, 150.0, [0.01, 0.0], 1.0)
    with pytest.raises(ValueError, match="t_span"):
        simulate(P, PROF, 150.0, {"y": 0.01}, (1.0, 0.5))
    with pytest.raises(ValueError, match="speed"):
        simulate(P, PROF, -5.0, {"y": 0.01}, 1.0)
    with pytest.raises(TypeError, match="bogus"):
        simulate(P, PROF, 150.0, {"y": 0.01}, 1.0, bogus=True)
    with pytest.raises(ValueError, match="length unit"):
        WheelsetEquations(P, PROF.to_length_unit("m"))
    with pytest.raises(ValueError, match="lateral_blocks"):
        WheelsetEquations(P, PROF, (3.0,))


def test_yaw_stiffness_maps_agree_where_hypothesis_found_a_gap():
    """The falsifying example of the hypothesis test above, kept so that it is always run."""
    y = -0.179413
    ka = profile_maps(PROF, P.W, P.l)(y)[4]
    assert ka == pytest.approx(float(PROF.yaw_gravitational_stiffness(y, P.W, P.l)), rel=1e-10, abs=1.2e-8)


def test_simulation_carries_its_model():
    """The result holds the one model it integrated; the model's own route gives the same motion."""
    from dfhunt.wheelset.model import HuntingModel

    s = simulate(P, PROF, 150.0, {"y": 0.02}, 0.5, creep="she:0.3")
    m = s.model
    assert isinstance(m, HuntingModel)
    assert m.params is P and m.profile is PROF and s.params is P and s.creep is m.creep
    assert s.creep.label == m.creep.label and not s.creep.is_linear
    again = simulate(m, None, 150.0, {"y": 0.02}, 0.5)
    assert again.model is m
    np.testing.assert_array_equal(again.y, s.y)
    with pytest.raises(ValueError, match="not both"):
        simulate(m, PROF, 150.0, {"y": 0.02}, 0.5)
