"""Fuzzing every ``dfhunt`` command's numbers, ranges, presets and profile strings, in-process.

Hostile values on purpose: NaN, infinities, numbers beyond the float range, subnormals,
zero, negative, empty, garbage, huge and tiny grids.  Each run must keep the invariants of
``conftest.check_run`` (exit 0 or 2, one stderr line on 2, no NaN/inf in valid rows).
"""

from __future__ import annotations

import json
import math
import os

from hypothesis import given, settings
from hypothesis import strategies as st

from dfhunt.wheelset.parameters import SCALE_LIMITS, WheelsetParameters

FUZZ = settings.get_profile("dfhunt-fuzz")
SCALE = max(1, int(os.environ.get("DFHUNT_FUZZ_EXAMPLES", "1") or "1"))


def n(k: int) -> int:
    return k * SCALE


#: Texts a hostile user types where a number is expected.
HOSTILE = ["nan", "NaN", "inf", "-inf", "+inf", "1e400", "-1e400", "1e-400", "1e308", "1.7e308", "1e-320",
           "5e-324", "0", "-0", "-1", "", " ", "abc", "0x10", "1_000", "1e", "--", "1,5", "None", "True",
           "1e-300", "1e-9999999", "1e999999"]


def mostly(plausible, *hostile, k: int = 5):
    """``plausible`` about ``k`` times as often as each hostile strategy: most examples get past
    the first option and reach the computation, the rest probe the refusals."""
    return st.sampled_from([plausible] * k + list(hostile)).flatmap(lambda strategy: strategy)


def _scaled(typical: float, decades: int) -> str:
    mant, exp = f"{typical:.6e}".split("e")
    return f"{mant}e{int(exp) + decades}"


def number_text(lo=-1e6, hi=1e6):
    """A number as text: hostile spellings, any float (repr), or (most often) a plausible value."""
    plausible = st.floats(lo, hi).map(lambda v: f"{v:g}")
    return mostly(plausible, st.sampled_from(HOSTILE), st.floats(allow_nan=True, allow_infinity=True).map(repr),
                  k=3)


def positive_text(typical: float):
    """A parameter value as text: mostly near ``typical``; sometimes up to 400 decades away, or hostile."""
    near = st.floats(0.2, 5.0).map(lambda f: f"{typical * f:g}")
    far = st.integers(-400, 400).map(lambda d: _scaled(typical, d))
    return mostly(near, far, st.sampled_from(HOSTILE))


PARAMS = WheelsetParameters.DIMENSIONS
TYPICAL = {"m": 90, "C": 360, "k_y": 5e4, "k_psi": 1e5, "f_L": 4e5, "f_T": 4e5, "r0": 1.5, "l": 2.5,
           "W": 2898, "k_track": 1e6}
one_override = st.one_of(
    st.sampled_from(sorted(PARAMS)).flatmap(lambda k: positive_text(TYPICAL[k]).map(lambda v: f"{k}={v}")),
    st.sampled_from(["mass=1", "k_y", "=5", "k_y==5", "k_track=inf", "name=x", "units=SI"]),
)
overrides = mostly(st.just([]), st.lists(one_override, min_size=1, max_size=2), k=2)


def range_text(lo=-1.0, hi=1.0):
    """``START:STOP:STEP`` or a comma list: mostly a plausible grid in [lo, hi], else hostile."""
    span = hi - lo
    grid = st.tuples(st.floats(lo, hi), st.floats(0.0, 1.0), st.floats(1e-3, 0.5)).map(
        lambda t: f"{t[0]:.4g}:{t[0] + t[1] * (hi - t[0]):.4g}:{t[2] * span:.3g}")
    num = number_text(lo, hi)
    return mostly(
        grid,
        st.tuples(num, num, num).map(":".join),
        st.lists(num, min_size=1, max_size=4).map(",".join),
        st.sampled_from(["0:1:1e-9999999", "0:1:1e-999999", "0:1e308:1e-300", "1:2", "1:2:3:4", ":::",
                         "0.005:0.195:0.01", "0:0.185:0.0001", "1:1.0000000000000000001:1e-20"]),
    )


#: ``--profile`` (and ``--max-amplitude``) as argument lists: mostly a profile the analyses accept.
PLAUSIBLE_PROFILES = st.one_of(
    st.just(["--profile", "garg-conical-new"]),
    st.sampled_from(["cone:0.05", "cone:0.2", "poly:0,0.05,0,1.2672", "poly:0,0.1,0,-0.5"]).flatmap(
        lambda p: st.floats(0.02, 0.3).map(lambda m: ["--profile", p, "--max-amplitude", f"{m:.3g}"])),
    st.just(["--profile", "wheel=s1002,rail=uic60"]),
)
PROFILES = mostly(
    PLAUSIBLE_PROFILES,
    st.sampled_from(["nope", "", "cone:", "poly:", "poly:0", "s1002", "uic60", "s1002/uic60", "cone:0.05",
                     "wheel=s1002", "wheel=nope,rail=uic60", "profile.json", "x.csv"]).map(
        lambda p: ["--profile", p]),
    st.tuples(number_text(-10, 10), number_text(-1, 1)).map(
        lambda t: ["--profile", f"cone:{t[0]}", "--max-amplitude", t[1]]),
    st.lists(number_text(-10, 10), min_size=1, max_size=5).map(lambda c: ["--profile", "poly:" + ",".join(c)]),
    k=4,
)
PRESETS = mostly(st.sampled_from(["garg-base", "law-brand"]), st.sampled_from(["nope", "", "GARG-BASE"]))


def set_args(items):
    out = []
    for it in items:
        out += ["--set", it]
    return out


@settings(FUZZ, max_examples=n(80))
@given(preset=PRESETS, sets=overrides, conicity=positive_text(0.05),
       method=mostly(st.sampled_from(["eigenvalues", "routh-hurwitz", "closed-form"]), st.just("nope")),
       as_json=st.booleans())
def test_linear(fz, preset, sets, conicity, method, as_json):
    argv = ["linear", "--preset", preset, *set_args(sets), "--conicity", conicity, "--method", method]
    code, out, err = fz.run(argv + (["--json"] if as_json else []))
    fz.check(code, out, err, fmt="json" if as_json else None)
    if code == 0 and as_json:
        data = json.loads(out)
        speeds = list(data["cross_check"].values())
        if data["stable_at_all_speeds"]:
            assert all(v is None for v in speeds)
        else:  # a printed critical speed is one the three routes agree on
            assert all(v is not None and math.isfinite(v) and v > 0 for v in speeds)
            assert (max(speeds) - min(speeds)) / min(speeds) <= 1e-6


@settings(FUZZ, max_examples=n(60))
@given(amps=range_text(0.0, 0.3), profile=PROFILES, sets=overrides,
       max_amp=mostly(st.none(), number_text(-1, 1)),
       flange=mostly(st.none(), st.sampled_from(["", "0.03:2e5", "a:b", "0.03", "1e308:1e308", "0.03:-5",
                                                    "nan:1", "0.01:2e5:inf"])),
       df=st.sampled_from(["report", "sidf"]), fmt=st.sampled_from(["csv", "json", "table"]))
def test_curve(fz, amps, profile, sets, max_amp, flange, df, fmt):
    argv = ["curve", "--amplitudes", amps, *profile, *set_args(sets), "--conicity-df", df, "--format", fmt]
    if max_amp is not None and "--max-amplitude" not in profile:
        argv += ["--max-amplitude", max_amp]
    if flange is not None:
        argv += ["--flange", flange]
    code, out, err = fz.run(argv)
    fz.check(code, out, err, fmt=fmt)


@settings(FUZZ, max_examples=n(25))
@given(speed=positive_text(150.0), profile=PROFILES, sets=overrides,
       method=st.sampled_from(["closed-form", "harmonic-balance", "nyquist"]),
       amps=mostly(st.none(), range_text(0.0, 0.18), k=2))
def test_limit_cycles(fz, speed, profile, sets, method, amps):
    argv = ["limit-cycles", "--speed", speed, *profile, *set_args(sets), "--method", method, "--json"]
    if amps is not None:
        argv += ["--amplitudes", amps]
    code, out, err = fz.run(argv)
    fz.check(code, out, err, fmt="json")
    if code == 0:
        for c in json.loads(out).get("cycles", []):
            assert all(c[k] is not None for k in ("amplitude", "frequency")), c


@settings(FUZZ, max_examples=n(30))
@given(y=mostly(st.none(), range_text(-12, 12), k=2),
       gauge=mostly(st.floats(1425.0, 1445.0).map(lambda g: f"{g:.2f}"), positive_text(1435.0), k=3),
       inclination=st.one_of(st.just("0"), st.just("1:40"),
                             st.sampled_from(["1:0", "0:0", "1:20", "inf", "nan", "0.5"]), number_text(-1, 1)),
       wheel=mostly(st.sampled_from(["s1002", "worn-high-mileage"]), st.sampled_from(["uic60", "nope"])),
       rail=mostly(st.sampled_from(["uic60", "uic60-upright"]), st.just("s1002")),
       fmt=st.sampled_from(["csv", "json"]))
def test_contact(fz, y, gauge, inclination, wheel, rail, fmt):
    argv = ["contact", "--wheel", wheel, "--rail", rail, "--gauge", gauge,
            "--rail-inclination", inclination, "--format", fmt]
    if y is not None:
        argv += ["--y", y]
    code, out, err = fz.run(argv)
    # argparse's type=float accepts 'nan' and 'inf' for --gauge: the set-up refuses them
    fz.check(code, out, err, fmt=fmt)


def test_scale_limits_are_the_documented_ones():
    # the README's reliability promise quotes these numbers
    assert SCALE_LIMITS == (1e-30, 1e30)
