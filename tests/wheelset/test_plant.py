"""The python-control plant: named signals, and closing the loops reproduces the state matrix."""

import control
import numpy as np
import pytest

from dfhunt.wheelset.linear import linear_stability
from dfhunt.wheelset.parameters import get_preset
from dfhunt.wheelset.plant import INPUT_NAMES, OUTPUT_NAMES, STATE_NAMES, Wheelset


def test_named_signals():
    G = Wheelset(get_preset("garg-base")).plant(150.0)
    assert G.input_labels == list(INPUT_NAMES)
    assert G.output_labels == list(OUTPUT_NAMES)
    assert G.state_labels == list(STATE_NAMES)


def test_closing_blocks_as_gains_gives_quasi_linear_matrix():
    p = get_preset("garg-base")
    ws = Wheelset(p)
    V, alpha, kg, ka = 160.0, 0.07, 900.0, 400.0
    G = ws.plant(V)
    # delta_r_half = alpha y, F_g = kg y, M_N = ka psi, F_flange = 0
    K = np.array([[alpha, 0.0], [kg, 0.0], [0.0, ka], [0.0, 0.0]])
    A_cl = G.A + G.B @ K @ G.C
    np.testing.assert_allclose(A_cl, ws.state_matrix(V, alpha, kg, ka), rtol=1e-13, atol=1e-9)


def test_conicity_loop_nyquist_condition_at_critical_speed():
    p = get_preset("garg-base")
    r = linear_stability(p, 0.05)
    L = Wheelset(p).conicity_loop(r.critical_speed)
    val = control.evalfr(L, 1j * r.oscillation_frequency)
    # 1 + G(jw) alpha = 0 at the Hopf point
    assert complex(np.squeeze(val)) * 0.05 == pytest.approx(-1.0, abs=1e-9)


@pytest.mark.parametrize("bad", [0.0, -10.0, float("nan"), float("inf")])
def test_bad_speed(bad):
    with pytest.raises(ValueError, match="speed"):
        Wheelset(get_preset("garg-base")).plant(bad)


def test_wrong_params_type():
    with pytest.raises(TypeError, match="WheelsetParameters"):
        Wheelset({"m": 1})
