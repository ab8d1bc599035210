"""The Block contract: validation, memory and frequency-dependent paths, python-control interop.

Expected values: formulas written out here (Coulomb friction and viscous damping
first harmonics, saturation SIDF, G(jw) phase crossover), python-control's own
analytic describing functions, and a brute-force time-domain simulation.
"""

import math

import control
import numpy as np
import pytest
from scipy.optimize import brentq

from dfhunt.engine.block import Block, FunctionBlock
from dfhunt.engine.describing import BlockEvaluationError, describing_function


def sat_exact(A, d=1.0):
    r = np.minimum(d / np.asarray(A, float), 1.0)
    return 2 / np.pi * (np.arcsin(r) + r * np.sqrt(1 - r * r))


class FrictionDamper(Block):
    """y = c xdot + F sign(xdot): N = j (c omega + 4 F / (pi A)) — written out, not computed."""

    name = "friction_damper"
    frequency_dependent = True

    def __init__(self, c, F, declare=True):
        super().__init__(units={"input": "m", "output": "N"})
        self.c, self.F, self.declare = c, F, declare

    def _map_rate(self, x, xdot):
        return self.c * xdot + self.F * np.sign(xdot)

    def _cycle_breakpoints(self, A, omega):
        if not self.declare:
            return None
        return np.stack([np.full(A.shape, np.pi / 2), np.full(A.shape, 1.5 * np.pi)], axis=-1)


def test_frequency_dependent_block_needs_and_uses_omega():
    blk = FrictionDamper(c=2.0, F=0.5)
    A = np.array([0.5, 1.0, 2.0])
    w = np.array([1.0, 3.0, 10.0])
    N = blk.describing_function(A, omega=w)
    np.testing.assert_allclose(N, 1j * (2.0 * w + 4 * 0.5 / (np.pi * A)), rtol=1e-13)
    with pytest.raises(ValueError, match="omega"):
        blk.describing_function(A)
    with pytest.raises(ValueError, match="omega"):
        blk.describing_function(A, omega=-1.0)
    with pytest.raises(ValueError, match="xdot"):
        blk(A)
    np.testing.assert_allclose(blk.response(A, xdot=-w), -2 * w - 0.5)


def test_frequency_dependent_broadcasts_amplitude_against_omega():
    blk = FrictionDamper(c=1.0, F=0.0)
    N = blk.describing_function(np.array([[1.0], [2.0]]), omega=np.array([1.0, 2.0, 5.0]))
    assert N.shape == (2, 3)
    np.testing.assert_allclose(N, 1j * np.array([1.0, 2.0, 5.0]) * np.ones((2, 1)), atol=1e-14)


def test_undeclared_switching_of_a_rate_map_is_located():
    blk = FrictionDamper(c=0.0, F=1.0, declare=False)
    assert abs(blk.describing_function(1.0, omega=1.0) - 4j / np.pi) <= 1e-12

    class Breakaway(Block):
        """Output jumps to sign(xdot) once |xdot| > v0: N = j 4/(pi A) sqrt(1 - (v0/(A w))^2)."""

        name = "breakaway"
        frequency_dependent = True

        def _map_rate(self, x, xdot):
            return np.where(np.abs(xdot) > 0.3, np.sign(xdot), 0.0)

    A = np.linspace(0.5, 5.0, 40)
    N = Breakaway().describing_function(A, omega=1.3)
    r = 0.3 / (1.3 * A)
    exact = 1j * 4 / (np.pi * A) * np.sqrt(np.maximum(1 - r * r, 0.0))
    np.testing.assert_allclose(N, exact, rtol=0, atol=1e-13)


# -- memory path ------------------------------------------------------------------------
class PlayOperator(Block):
    """Backlash written out again here (no closed form), to test the engine's memory path."""

    name = "play"
    memory = True

    def __init__(self, b, declare=True):
        super().__init__()
        self.b, self.declare = b, declare

    def _initial_state(self, x0):
        return np.zeros(np.shape(x0))

    def _step(self, x, y):
        y = np.clip(y, x - self.b / 2, x + self.b / 2)
        return y, y

    def _cycle_breakpoints(self, A, omega):
        if not self.declare:
            return None
        u = np.arcsin(np.clip(1 - self.b / A, -1, 1))
        return np.stack([np.pi - u, 2 * np.pi - u], axis=-1)

    def _slope_at_origin(self):
        return 0.0


def test_memory_block_matches_python_control_analytic_backlash():
    b = 0.8
    A = np.array([0.45, 0.6, 1.0, 3.0, 20.0])
    N = PlayOperator(b).describing_function(A)
    ref = np.array([control.friction_backlash_nonlinearity(b).describing_function(a) for a in A])
    np.testing.assert_allclose(N, ref, rtol=1e-12, atol=1e-14)


def test_memory_block_against_brute_force_time_simulation():
    """Simulate python-control's stateful backlash on a fine grid for 3 periods; FFT the last."""
    b, a = 0.8, 1.3
    nl = control.friction_backlash_nonlinearity(b)
    M = 20000
    t = 2 * np.pi * np.arange(3 * M) / M
    y = np.array([nl(v) for v in a * np.sin(t)])[-M:]
    tt = t[-M:]
    ref = (2 / M) * (np.sum(y * np.sin(tt)) + 1j * np.sum(y * np.cos(tt))) / a
    N = PlayOperator(b, declare=False).describing_function(a)
    assert abs(N - ref) < 5e-4       # the sampled simulation's own error is O(1/M) at the corners
    N_declared = PlayOperator(b).describing_function(a)
    assert abs(N_declared - ref) < 5e-4


@pytest.mark.parametrize("kind", ["backlash", "relay", "relay3"])
def test_undeclared_switching_instants_are_located(kind):
    """Without _cycle_breakpoints the engine refines the steady cycle until the switches are pinned."""
    if kind == "backlash":
        blk, pc = PlayOperator(0.8, declare=False), control.friction_backlash_nonlinearity(0.8)
        A = np.array([0.45, 0.7, 2.0, 9.0])
    else:
        from dfhunt.nonlinearities import Relay

        class Undeclared(Relay):
            def _cycle_breakpoints(self, A, omega):
                return None

        if kind == "relay":
            blk, pc = Undeclared(1.0, 0.5), control.relay_hysteresis_nonlinearity(1.0, 0.5)
        else:
            blk, pc = Undeclared(1.5, 0.1, 0.3), None
        A = np.array([0.55, 0.9, 3.0, 7.0])
    N = blk.describing_function(A)
    if pc is not None:
        ref = np.array([pc.describing_function(a) for a in A])
    else:  # relay with dead zone 0.3, hysteresis 0.1: output +b between the switching angles
        on, off = np.arcsin(0.4 / A), np.pi - np.arcsin(0.2 / A)
        ref = (2 * 1.5 / np.pi) * ((np.cos(on) - np.cos(off)) + 1j * (np.sin(off) - np.sin(on))) / A
    np.testing.assert_allclose(N, ref, rtol=0, atol=1e-12)


@pytest.mark.parametrize("declare", [True, False])
def test_memory_value_never_depends_on_other_amplitudes(declare):
    blk = PlayOperator(1.0, declare=declare)
    alone = blk.describing_function([2.0])[0]
    for others in ([0.1, 2.0, 50.0], [50.0, 0.3, 2.0], [2.0] * 3):
        mixed = blk.describing_function(others)
        assert mixed[others.index(2.0)] == alone


def test_memory_block_waveform_response_has_no_hidden_state():
    blk = PlayOperator(1.0)
    x = np.array([0.0, 0.4, 1.0, 0.8, 0.0, -1.0])
    y1 = blk(x)
    y2 = blk(x)
    np.testing.assert_array_equal(y1, y2)
    np.testing.assert_allclose(y1, [0.0, 0.0, 0.5, 0.5, 0.5, -0.5])
    nl = control.friction_backlash_nonlinearity(1.0)
    np.testing.assert_allclose(y1, [nl(v) for v in x])
    batch = blk(np.stack([x, 2 * x]))
    np.testing.assert_allclose(batch[1], [nl2 for nl2 in _pc_sequence(1.0, 2 * x)])


def _pc_sequence(b, x):
    nl = control.friction_backlash_nonlinearity(b)
    return [nl(v) for v in x]


def test_memory_block_without_small_amplitude_limit_refuses_zero():
    class NoLimit(PlayOperator):
        def _slope_at_origin(self):
            return math.nan

    with pytest.raises(ValueError, match="small-amplitude"):
        NoLimit(1.0).describing_function([0.0, 1.0])


def test_memory_block_that_never_settles_raises():
    class Drifting(Block):
        name = "drift"
        memory = True

        def _initial_state(self, x0):
            return np.zeros(np.shape(x0))

        def _step(self, x, s):
            s = s + 1.0
            return x, s

    with pytest.raises(RuntimeError, match="'drift'.*periodic"):
        Drifting().describing_function(1.0)


# -- validation ------------------------------------------------------------------------
def test_domain_refusal_names_block_amplitude_and_domain():
    blk = FunctionBlock(np.arcsin, name="asin", domain=(-1.0, 1.0), units={"input": "m", "output": "rad"})
    assert blk.in_domain([0.5, 1.0, 1.5]).tolist() == [True, True, False]
    with pytest.raises(ValueError) as exc:
        blk.describing_function([0.5, 1.5])
    msg = str(exc.value)
    assert "'asin'" in msg and "1.5" in msg and "[-1.0, 1.0]" in msg and "m" in msg
    with pytest.raises(ValueError, match="outside the domain"):
        blk(np.array([0.2, 1.2]))


def test_non_finite_block_output_names_block_and_amplitude():
    class Bad(Block):
        name = "bad"

        def _map(self, x):
            return np.where(np.abs(x) > 2.0, np.nan, x)

    with pytest.raises(BlockEvaluationError, match=r"'bad'.*3\.0"):
        Bad().describing_function([1.0, 3.0])
    with pytest.raises(ValueError, match="'bad'"):
        Bad()(np.array([3.0]))


def test_bad_closed_form_is_caught():
    class BadClosed(Block):
        name = "bad_closed"

        def _map(self, x):
            return x

        def _describing_function(self, A, omega):
            return 1.0 / (A - 2.0)

    with np.errstate(divide="ignore"):
        with pytest.raises(ValueError, match=r"'bad_closed'.*2\.0"):
            BadClosed().describing_function([1.0, 2.0])


def test_invalid_declarations_are_refused():
    with pytest.raises(ValueError, match="breakpoints"):
        FunctionBlock(np.tanh, breakpoints=[-1.0])
    with pytest.raises(ValueError, match="domain"):
        FunctionBlock(np.tanh, domain=(1.0, -1.0))
    with pytest.raises(ValueError, match="units"):
        FunctionBlock(np.tanh, units={"in": "m"})
    with pytest.raises(ValueError, match="method"):
        FunctionBlock(np.tanh).describing_function(1.0, method="closed_form")


def test_units_and_properties():
    blk = FunctionBlock(np.tanh, name="t", units={"input": "m", "output": "N"})
    assert blk.units == {"input": "m", "output": "N"}
    assert blk.name == "t" and not blk.memory and not blk.frequency_dependent
    assert blk.breakpoints.shape == (0,)
    assert blk.domain == (-math.inf, math.inf)
    assert abs(blk.slope_at_origin - 1.0) < 1e-12
    assert not blk.has_closed_form
    blk.units["input"] = "changed"            # a copy: the block is not modified
    assert blk.units["input"] == "m"


# -- python-control interoperability -----------------------------------------------------
def test_python_control_uses_the_block_method():
    from dfhunt.nonlinearities import saturation

    sat = saturation(1.0)
    A = np.linspace(0.5, 4, 9)
    np.testing.assert_allclose(control.describing_function(sat, A), sat_exact(A), atol=1e-15)
    assert isinstance(sat, control.DescribingFunctionNonlinearity)
    # python-control's own numerical path calls the block on scalars
    Nn = control.describing_function(sat, A, try_method=False)
    assert np.max(np.abs(Nn - sat_exact(A))) < 1e-3


def test_python_control_limit_cycle_with_a_dfhunt_block():
    """G = 8/(s^3 + 2 s^2 + 2 s + 1): phase crossover at w = sqrt(2), G = -8/3, so N(A) = 3/8."""
    from dfhunt.nonlinearities import saturation

    H = control.tf([8], [1, 2, 2, 1])
    resp = control.describing_function_response(H, saturation(1.0), np.linspace(1, 5, 40))
    A_exact = brentq(lambda a: sat_exact(a) - 3 / 8, 1.0, 10.0)
    (a, w), = resp.intersections
    # python-control refines with scipy.optimize.minimize at its default tolerance (~1e-4)
    assert abs(a - A_exact) < 1e-3 and abs(w - math.sqrt(2)) < 1e-3


def test_python_control_plot_accepts_blocks():
    import matplotlib

    matplotlib.use("Agg")
    from dfhunt.nonlinearities import backlash

    H = control.tf([8], [1, 2, 2, 1])
    cplt = control.describing_function_plot(H, backlash(0.5), np.linspace(0.3, 5, 30), warn_nyquist=False)
    assert cplt.figure is not None
    import matplotlib.pyplot as plt

    plt.close("all")


def test_foreign_python_control_nonlinearity_is_accepted():
    nl = control.relay_hysteresis_nonlinearity(1.0, 0.5)
    N = describing_function(nl, [1.0, 2.0])
    ref = [nl.describing_function(1.0), nl.describing_function(2.0)]
    np.testing.assert_allclose(N, ref)


# -- a subclass that forgets a required hook is told which (as scipy's OdeSolver does) ---------
def test_a_static_block_without_map_says_what_to_implement():
    class Forgetful(Block):
        name = "forgetful"

    blk = Forgetful()
    for call in (lambda: blk(1.0), lambda: blk.describing_function([0.5, 2.0]),
                 lambda: blk.describing_function(0.0), lambda: describing_function(blk, 1.0)):
        with pytest.raises(NotImplementedError) as exc:
            call()
        msg = str(exc.value)
        assert "'forgetful' (Forgetful)" in msg and "_map(self, x)" in msg and "vectorized" in msg
        assert "memory = True" in msg and "_map_rate" in msg and "Block" in msg


def test_memory_and_rate_blocks_name_their_missing_hooks():
    class NoState(Block):
        memory = True

    class NoStep(Block):
        memory = True

        def _initial_state(self, x0):
            return np.zeros(np.shape(x0))

    class NoRate(Block):
        frequency_dependent = True

    with pytest.raises(NotImplementedError, match=r"_initial_state\(self, x0\)"):
        NoState()(np.zeros(4))
    with pytest.raises(NotImplementedError, match=r"_initial_state\(self, x0\)"):
        NoState().describing_function([1.0, 2.0])
    with pytest.raises(NotImplementedError, match=r"_step\(self, x, state\)"):
        NoStep()(np.zeros(4))
    with pytest.raises(NotImplementedError, match=r"_step\(self, x, state\)"):
        NoStep().describing_function(1.0)
    with pytest.raises(NotImplementedError, match=r"_map_rate\(self, x, xdot\)"):
        NoRate().response(np.ones(3), np.ones(3))
    with pytest.raises(NotImplementedError, match=r"frequency_dependent = True"):
        NoRate().describing_function(1.0, omega=2.0)


def test_the_block_docstring_is_the_contract_for_the_required_hooks():
    doc = Block.__doc__
    assert "NotImplementedError" in doc
    for hook in ("_map(x)", "_initial_state(x0)", "_step(x, state)", "_map_rate(x, xdot)"):
        assert hook in doc
