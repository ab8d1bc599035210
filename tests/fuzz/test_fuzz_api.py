"""Fuzzing the public API's numeric arguments: refuse with ValueError/TypeError, or answer finitely.

Every call either raises a ``ValueError`` (or a ``TypeError`` for an argument of the wrong
kind) whose message is one line, or returns numbers that are finite wherever they are not
flagged invalid — and no numpy ``RuntimeWarning`` escapes (a warning is turned into the
error that explains it, or silenced where the result is flagged).
"""

from __future__ import annotations

import math
import os
import warnings

import control
import numpy as np
from hypothesis import event, given, settings
from hypothesis import strategies as st

import dfhunt
from dfhunt.nonlinearities import backlash, dead_zone, polynomial, relay, saturation, tabulated
from dfhunt.wheelset import (
    PolynomialProfile,
    WheelsetParameters,
    critical_speed_curve,
    get_preset,
    get_profile,
    linear_stability,
)
from dfhunt.wheelset.linear import linear_cross_check

FUZZ = settings.get_profile("dfhunt-fuzz")
SCALE = max(1, int(os.environ.get("DFHUNT_FUZZ_EXAMPLES", "1") or "1"))
BASE = get_preset("garg-base")
NEW = get_profile("garg-conical-new")


def n(k: int) -> int:
    return k * SCALE


def mostly(plausible, *hostile, k: int = 3):
    return st.sampled_from([plausible] * k + list(hostile)).flatmap(lambda strategy: strategy)


ANY_FLOAT = st.floats(allow_nan=True, allow_infinity=True)
AMPLITUDES = mostly(
    st.lists(st.floats(0.0, 50.0), min_size=1, max_size=8),
    st.lists(ANY_FLOAT, min_size=0, max_size=5),
    st.lists(st.sampled_from([1e308, 1e-320, 5e-324, 0.0, 1e300, 1e-300]), min_size=1, max_size=4),
    k=4,
)
BLOCKS = st.sampled_from([
    ("tanh", lambda: np.tanh), ("clip", lambda: (lambda x: np.clip(x, -1, 1))),
    ("saturation", lambda: saturation(1.0)), ("dead_zone", lambda: dead_zone(0.5)),
    ("backlash", lambda: backlash(0.5)), ("relay", lambda: relay(1.0, hysteresis=0.2)),
    ("polynomial", lambda: polynomial([0.0, 1.0, 0.0, 0.5])),
    ("tabulated", lambda: tabulated(np.linspace(-5, 5, 13), np.tanh(np.linspace(-5, 5, 13)))),
    ("python-control relay", lambda: control.relay_hysteresis_nonlinearity(1, 0.5)),
    ("cube", lambda: (lambda x: x**3)),
])


def _calls(fn):
    """``fn()`` with warnings recorded: ``(result or exception, RuntimeWarnings)``."""
    with warnings.catch_warnings(record=True) as rec:
        warnings.simplefilter("always")
        try:
            out = fn()
            event("answered")
        except (ValueError, TypeError) as exc:
            out = exc
            event(f"refused: {type(exc).__name__}")
    numpy_warnings = [w for w in rec if issubclass(w.category, RuntimeWarning)
                      and "encountered" in str(w.message)]
    return out, numpy_warnings


def _refusal_ok(exc):
    text = str(exc)
    assert text and "\n" not in text.strip(), f"a refusal should be one line: {text!r}"


@settings(FUZZ, max_examples=n(60))
@given(block=BLOCKS, amps=AMPLITUDES)
def test_describing_function(block, amps):
    name, make = block
    out, leaked = _calls(lambda: dfhunt.describing_function(make(), np.array(amps, dtype=float)))
    assert not leaked, f"{name}: numpy warnings leaked: {[str(w.message) for w in leaked]}"
    if isinstance(out, Exception):
        _refusal_ok(out)
        return
    assert out.shape == (len(amps),)
    assert np.all(np.isfinite(out)), f"{name}: non-finite N at {amps}: {out}"


def _params(draw_values):
    return BASE.replace(**draw_values)


TYPICAL = {"m": 90.0, "C": 360.0, "k_y": 5e4, "k_psi": 1e5, "f_L": 4e5, "f_T": 4e5, "r0": 1.5, "l": 2.5,
           "W": 2898.0, "k_track": 1e6}


def _value(v):
    """A parameter value: mostly near the typical ``v``; sometimes decades away, non-finite or not a number."""
    return mostly(st.floats(0.2, 5.0).map(lambda f: v * f),
                  st.integers(-60, 60).map(lambda d: v * 10.0**d), ANY_FLOAT, st.sampled_from([True, "1", None]),
                  k=12)


PARAM_VALUES = st.fixed_dictionaries({}, optional={k: _value(v) for k, v in TYPICAL.items()})


@settings(FUZZ, max_examples=n(80))
@given(values=PARAM_VALUES, conicity=mostly(st.floats(0.005, 0.5), ANY_FLOAT, st.integers(-40, 40).map(
    lambda d: 0.05 * 10.0**d)))
def test_parameters_and_linear_stability(values, conicity):
    out, leaked = _calls(lambda: _params(values))
    assert not leaked
    if isinstance(out, Exception):
        _refusal_ok(out)
        return
    p = out
    res, leaked = _calls(lambda: linear_cross_check(p, conicity))
    assert not leaked, [str(w.message) for w in leaked]
    if isinstance(res, Exception):
        _refusal_ok(res)
        return
    results, spread = res
    for r in results.values():
        if r.stable_at_all_speeds:
            assert math.isinf(r.critical_speed)
        else:
            assert math.isfinite(r.critical_speed) and r.critical_speed > 0
            assert math.isfinite(r.oscillation_frequency) and math.isfinite(r.kinematic_frequency)
    assert spread <= 1e-6


@settings(FUZZ, max_examples=n(40))
@given(values=PARAM_VALUES, amps=AMPLITUDES, df=st.sampled_from(["report", "sidf"]))
def test_critical_speed_curve(values, amps, df):
    out, leaked = _calls(lambda: _params(values))
    if isinstance(out, Exception):
        return
    curve, leaked = _calls(lambda: critical_speed_curve(out, NEW, amps, conicity_df=df))
    assert not leaked, [str(w.message) for w in leaked]
    if isinstance(curve, Exception):
        _refusal_ok(curve)
        return
    cols = curve.columns()
    for name, col in cols.items():
        if col.dtype.kind in "fc":
            assert np.all(np.isfinite(col[curve.valid])), f"{name} not finite in a valid row"


@settings(FUZZ, max_examples=n(40))
@given(coeffs=mostly(st.lists(st.floats(-3.0, 3.0), min_size=2, max_size=8),
                     st.lists(st.floats(-1e300, 1e300), min_size=2, max_size=6),
                     st.lists(ANY_FLOAT, min_size=0, max_size=4)),
       ymax=mostly(st.floats(0.01, 0.5), ANY_FLOAT),
       amps=AMPLITUDES)
def test_polynomial_profiles(coeffs, ymax, amps):
    prof, leaked = _calls(lambda: PolynomialProfile(tuple([0.0, 0.05] + coeffs[2:]), (-ymax, ymax)))
    assert not leaked
    if isinstance(prof, Exception):
        _refusal_ok(prof)
        return
    Y = np.abs(np.nan_to_num(np.array(amps, dtype=float), nan=0.0, posinf=1.0, neginf=1.0)) % 0.5
    curve, leaked = _calls(lambda: critical_speed_curve(BASE, prof, Y))
    assert not leaked, [str(w.message) for w in leaked]
    if isinstance(curve, Exception):
        _refusal_ok(curve)
        return
    for name, col in curve.columns().items():
        if col.dtype.kind in "fc":
            assert np.all(np.isfinite(col[curve.valid])), f"{name} not finite in a valid row"


@settings(FUZZ, max_examples=n(12))
@given(block=st.sampled_from([saturation(1.0), dead_zone(0.5), backlash(0.5)]),
       plant=st.sampled_from([control.tf(8, [1, 2, 2, 1]), control.tf(1, [1, 0, 1]), control.tf(4, [1, 1, 0])]),
       tol=mostly(st.just(1e-12), st.sampled_from([0.0, -1.0, math.nan, math.inf, 1e-300, True])),
       maxiter=mostly(st.just(60), st.sampled_from([0, -3, 2.5, True, 10**9 * 0 + 1])),
       grid=mostly(st.none(), st.floats(1e-3, 10.0).map(lambda a: np.geomspace(a, 10 * a, 50)),
                   st.just([math.nan, 1.0]), st.just([1.0])))
def test_find_limit_cycles(block, plant, tol, maxiter, grid):
    res, leaked = _calls(lambda: dfhunt.find_limit_cycles(plant, block, grid, tol=tol, maxiter=maxiter))
    assert not leaked, [str(w.message) for w in leaked]
    if isinstance(res, Exception):
        _refusal_ok(res)
        return
    A, w = res.amplitudes, res.omega
    for c in res.cycles:  # inside the searched region, converged
        assert A.min() <= c.amplitude <= A.max() and w.min() <= c.frequency <= w.max()
        assert c.residual <= res.tol


def test_linear_stability_refuses_none():
    try:
        linear_stability(None, 0.05)
    except TypeError as exc:
        assert "WheelsetParameters" in str(exc)
    else:  # pragma: no cover
        raise AssertionError("linear_stability(None, ...) was accepted")
