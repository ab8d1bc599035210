"""Invariants checked on every built-in block (parametrized over the registry).

* closed form = numeric engine (independent routes through the math);
* a brute-force route: drive the block with a sampled sinusoid for several
  periods and Fourier-project the last one (independent of the engine);
* static first-harmonic blocks have Im N = 0, also through the full-cycle route;
* N(0) and N(tiny A) equal the slope at the origin;
* blocks that are a linear gain k give N = k;
* shapes, scalar input, python-control's describing_function agree.
"""

import importlib.metadata
import math

import control
import numpy as np
import pytest

from dfhunt.engine import registry
from dfhunt.engine.block import Block
from dfhunt.wheelset import PolynomialProfile, get_profile

GARG = get_profile("garg-conical-new")
CUBIC = PolynomialProfile((0.0, 0.05, 0.0, 2.0), validity=(-0.15, 0.15), name="cubic")
W, L = 32.2 * 90, 2.5

#: Example parameter sets for every built-in block (a new built-in must add one here).
EXAMPLES = {
    "saturation": [dict(upper=1.0), dict(upper=2.0, lower=-0.5, slope=3.0)],
    "dead_zone": [dict(half_width=0.5, slope=2.0)],
    "deadband_spring": [dict(clearance=0.03, stiffness=1e6, series_stiffness=2e6)],
    "relay": [dict(output=1.0, dead_zone=0.2), dict(output=2.0, dead_zone=0.3),
              dict(output=1.0, hysteresis=0.4), dict(output=1.5, hysteresis=0.1, dead_zone=0.3)],
    "backlash": [dict(width=0.6)],
    "polynomial": [dict(coefficients=[0.0, 1.0, 0.5, -2.0, 0.0, 3.0])],
    "relief_damper": [dict(damping=2.0, relief_force=1.0), dict(damping=0.5)],
    "tabulated": [dict(x=[-3.0, -1.2, -0.2, 0.0, 0.5, 1.0, 2.5, 3.0], y=[-2.0, -1.5, -0.3, 0.0, 0.4, 1.1, 1.2, 2.6])],
    "conicity": [dict(profile=GARG, conicity_df="sidf"), dict(profile=GARG, conicity_df="report"),
                 dict(profile=CUBIC, conicity_df="sidf")],
    "gravitational_force": [dict(profile=GARG, W=W, l=L), dict(profile=GARG, W=W, l=L, k_track=1e6)],
    "yaw_gravitational_stiffness": [dict(profile=GARG, W=W, l=L), dict(profile=CUBIC, W=W, l=L)],
}

#: Frequency (rad/s) used for frequency-dependent blocks.
OMEGA = 1.7

CASES = [(name, i) for name, sets in EXAMPLES.items() for i in range(len(sets))]
IDS = [f"{n}[{i}]" for n, i in CASES]


def make(name, i):
    return registry.get_block(name, **EXAMPLES[name][i])


def df(blk, A, **kw):
    """N(A), at OMEGA for frequency-dependent blocks."""
    if blk.frequency_dependent:
        return blk.describing_function(A, omega=OMEGA, **kw)
    return blk.describing_function(A, **kw)


def amplitudes(block, n=40):
    lo, hi = block.domain
    amax = min(hi, -lo)
    if math.isfinite(amax):
        return np.linspace(amax / n, amax, n)
    bp = block.breakpoints
    scale = float(bp.max()) if bp.size and bp.max() > 0 else 1.0
    if hasattr(block, "hysteresis"):
        scale = max(scale, block.switch_on)
    if hasattr(block, "width"):
        scale = block.width
    if block.frequency_dependent and math.isfinite(getattr(block, "relief_force", math.inf)):
        scale = block.relief_force / (block.damping * OMEGA)
    return scale * np.logspace(-1.5, 1.5, n)


def test_every_builtin_entry_point_has_examples():
    dist = importlib.metadata.distribution("dfhunt")
    names = {ep.name for ep in dist.entry_points if ep.group == registry.ENTRY_POINT_GROUP}
    assert names == set(EXAMPLES)


def _select(pred):
    """The cases whose block satisfies ``pred`` (chosen at collection time: no skipped tests)."""
    chosen = [(n, i) for n, i in CASES if pred(make(n, i))]
    return chosen, [f"{n}[{i}]" for n, i in chosen]


CLOSED_FORM_CASES, CLOSED_FORM_IDS = _select(lambda b: b.has_closed_form)
STATIC_FH_CASES, STATIC_FH_IDS = _select(
    lambda b: not (b.memory or b.frequency_dependent or b.describing_function_kind == "cycle-mean"))


def test_selected_cases_cover_the_library():
    assert len(CLOSED_FORM_CASES) >= 10 and len(STATIC_FH_CASES) >= 8


@pytest.mark.parametrize("name,i", CLOSED_FORM_CASES, ids=CLOSED_FORM_IDS)
def test_closed_form_equals_numeric(name, i):
    blk = make(name, i)
    assert blk.has_closed_form
    A = amplitudes(blk)
    Nc = df(blk, A, method="closed_form")
    Nn = df(blk, A, method="numeric")
    scale = np.max(np.abs(Nc))
    assert np.max(np.abs(Nc - Nn)) <= 1e-12 * scale


def brute_force(blk, A, M=8192, periods=3):
    """Sample the block's own response to A sin(theta) and project the last period (uniform grid)."""
    theta = 2 * np.pi * (np.arange(periods * M) + 0.5) / M
    x = A[:, None] * np.sin(theta)[None, :]
    kind = blk.describing_function_kind
    if kind == "cycle-mean":
        y = blk(x[:, -M:])
        if getattr(getattr(blk, "conicity_df", None), "name", None) == "report":
            y = y / x[:, -M:]  # the report's alpha_e*: the cycle mean of the secant conicity
        return y.mean(axis=1)
    if blk.frequency_dependent:
        xdot = OMEGA * A[:, None] * np.cos(theta)[None, :]
        y = blk.response(x, xdot)[:, -M:]
    else:
        y = blk(x)[:, -M:]
    t = theta[-M:]
    N = (2 / M) * (y @ np.sin(t) + 1j * (y @ np.cos(t))) / A
    if kind == "first-harmonic-series":
        k = blk.k_track
        N = N.real * k / (N.real + k)
    return N


@pytest.mark.parametrize("name,i", CASES, ids=IDS)
def test_against_brute_force_simulation(name, i):
    blk = make(name, i)
    A = amplitudes(blk, 12)
    N = df(blk, A)
    ref = brute_force(blk, A)
    scale = max(np.max(np.abs(ref)), 1e-300)
    # a uniform grid is O(h^2) at a kink and O(h) at a jump (relays): h = 2 pi / 8192
    tol = 5e-3 if name == "relay" else 1e-6
    assert np.max(np.abs(N - ref)) <= tol * scale


class _AsMemoryBlock(Block):
    """Wrap a static block so that the engine's full-cycle (memory) route computes its N."""

    memory = True

    def __init__(self, inner):
        super().__init__(name=f"cycle:{inner.name}")
        self.inner = inner

    def _initial_state(self, x0):
        return np.zeros(np.shape(x0))

    def _step(self, x, s):
        return self.inner._map(x), s

    def _cycle_breakpoints(self, A, omega):
        bp = self.inner.breakpoints
        if not bp.size:
            return None
        u = np.arcsin(np.minimum(bp[None, :] / A[:, None], 1.0))
        return np.concatenate([u, np.pi - u, np.pi + u, 2 * np.pi - u], axis=1)

    def _domain(self):
        return self.inner.domain


@pytest.mark.parametrize("name,i", STATIC_FH_CASES, ids=STATIC_FH_IDS)
def test_static_first_harmonic_blocks_have_no_imaginary_part(name, i):
    blk = make(name, i)
    A = amplitudes(blk, 15)
    for method in ("auto", "numeric"):
        assert np.all(blk.describing_function(A, method=method).imag == 0)
    if blk.describing_function_kind != "first-harmonic":
        return
    full = _AsMemoryBlock(blk).describing_function(A)
    scale = np.max(np.abs(full))
    assert np.max(np.abs(full.imag)) <= 1e-12 * scale
    assert np.max(np.abs(full - blk.describing_function(A))) <= 1e-11 * scale


@pytest.mark.parametrize("name,i", CASES, ids=IDS)
def test_small_amplitude_limit_is_the_slope_at_origin(name, i):
    blk = make(name, i)
    if blk.frequency_dependent:
        w = np.array([0.5, OMEGA, 4.0])
        N0 = blk.describing_function(np.zeros(3), omega=w)
        tiny = 1e-7 * amplitudes(blk)[0]
        np.testing.assert_allclose(blk.describing_function(tiny, omega=w), N0, rtol=1e-9)
        return
    s0 = blk.slope_at_origin
    if math.isinf(s0):
        with pytest.raises(ValueError, match="unbounded"):
            blk.describing_function(0.0)
        return
    N0 = complex(blk.describing_function(0.0))
    assert N0 == s0
    A = amplitudes(blk)
    tiny = 1e-7 * A[0]
    assert abs(complex(blk.describing_function(tiny)) - s0) <= 1e-9 * max(abs(s0), np.max(np.abs(blk.describing_function(A))))


LINEAR = [
    ("polynomial", dict(coefficients=[0.0, 2.5])),
    ("polynomial", dict(coefficients=[7.0, 2.5, 1.0])),          # constant and even terms: no fundamental
    ("saturation", dict(upper=1e9, slope=2.5)),
    ("tabulated", dict(x=[-10.0, 3.0, 10.0], y=[-25.0, 7.5, 25.0])),
    ("conicity", dict(profile=PolynomialProfile.cone(2.5, max_amplitude=10.0))),
]


@pytest.mark.parametrize("name,params", LINEAR, ids=[n for n, _ in LINEAR])
def test_linear_gain_gives_constant_n(name, params):
    blk = registry.get_block(name, **params)
    A = np.linspace(0.0, 9.0, 19)
    for method in ("auto", "numeric"):
        np.testing.assert_allclose(blk.describing_function(A, method=method), 2.5, rtol=1e-13, atol=0)


@pytest.mark.parametrize("name,i", CASES, ids=IDS)
def test_shapes_scalars_and_python_control(name, i):
    blk = make(name, i)
    A = amplitudes(blk, 12)
    N = df(blk, A.reshape(3, 4))
    assert N.shape == (3, 4) and N.dtype == complex
    np.testing.assert_array_equal(N.ravel(), df(blk, A))
    assert df(blk, float(A[3])).shape == ()
    if not blk.frequency_dependent:
        np.testing.assert_allclose(control.describing_function(blk, A[:4]), N.ravel()[:4], rtol=1e-14, atol=0)
    with pytest.raises(ValueError, match="amplitude"):
        df(blk, -A[0])
    with pytest.raises(ValueError, match="amplitude"):
        df(blk, [A[0], np.nan])


@pytest.mark.parametrize("name,i", CASES, ids=IDS)
def test_block_metadata(name, i):
    blk = make(name, i)
    assert isinstance(blk, Block) and isinstance(blk.name, str) and blk.name
    assert set(blk.units) == {"input", "output"}
    bp = blk.breakpoints
    assert bp.ndim == 1 and np.all(bp >= 0)
    lo, hi = blk.domain
    assert lo < 0 < hi
    if math.isfinite(hi):
        with pytest.raises(ValueError, match="validity domain"):
            df(blk, 1.01 * min(hi, -lo))


# -- properties over block parameters (hypothesis) -----------------------------------------
from hypothesis import given, settings, strategies as st  # noqa: E402

from dfhunt.nonlinearities import backlash, dead_zone, relay, relief_damper, saturation, tabulated  # noqa: E402

pos = st.floats(0.05, 5.0)


def _agree(blk, A, scale=0.0, **kw):
    """Closed form = numeric to 1e-12 of max|N| (or of ``scale`` where N may vanish)."""
    Nc = blk.describing_function(A, method="closed_form", **kw)
    Nn = blk.describing_function(A, method="numeric", **kw)
    return np.max(np.abs(Nc - Nn)) <= 1e-12 * max(np.max(np.abs(Nc)), scale, 1e-300)


@settings(max_examples=25, deadline=None)
@given(u=pos, l=pos, k=pos, A=st.lists(st.floats(0.01, 50.0), min_size=1, max_size=5))
def test_saturation_closed_form_property(u, l, k, A):
    assert _agree(saturation(u, -l, k), np.array(A))


@settings(max_examples=25, deadline=None)
@given(d=pos, k=pos, A=st.lists(st.floats(0.01, 50.0), min_size=1, max_size=5))
def test_dead_zone_closed_form_property(d, k, A):
    assert _agree(dead_zone(d, k), np.array(A))


@settings(max_examples=25, deadline=None)
@given(b=pos, h=st.floats(0.0, 2.0), d=st.floats(0.0, 2.0), A=st.lists(st.floats(0.01, 20.0), min_size=1, max_size=4))
def test_relay_closed_form_property(b, h, d, A):
    blk = relay(b, hysteresis=h, dead_zone=d)
    A = np.array(A)
    if h == 0 and d == 0:
        A = A[A > 0]
    # below switching the output is constant (N = 0): compare on the scale b / A
    assert _agree(blk, A, scale=b / A.min())


@settings(max_examples=25, deadline=None)
@given(w=pos, A=st.lists(st.floats(0.01, 50.0), min_size=1, max_size=5))
def test_backlash_closed_form_property(w, A):
    assert _agree(backlash(w), np.array(A))


@settings(max_examples=25, deadline=None)
@given(c=pos, F=pos, A=st.lists(st.floats(0.01, 20.0), min_size=1, max_size=4), w=st.floats(0.1, 10.0))
def test_relief_damper_closed_form_property(c, F, A, w):
    assert _agree(relief_damper(c, F), np.array(A), omega=w)


@settings(max_examples=25, deadline=None)
@given(y=st.lists(st.floats(-3.0, 3.0), min_size=3, max_size=8), A=st.floats(0.01, 1.0))
def test_tabulated_closed_form_property(y, A):
    x = np.linspace(-1.0, 1.0, len(y))
    blk = tabulated(x, y)
    Nc = complex(blk.describing_function(A))
    Nn = complex(blk.describing_function(A, method="numeric"))
    assert abs(Nc - Nn) <= 1e-12 * (1 + max(abs(v) for v in y) / A)
