"""Fuzzing the files the commands read: JSON profiles, Delta_r tables, SIMPACK wheel profiles.

Empty files, binary junk, malformed and deeply nested JSON, wrong types and columns, NaN,
duplicated or non-monotonic points, huge or tiny values and unit factors.  The commands
must refuse in one line or answer with finite numbers in every valid row; reading a file
never writes anything.
"""

from __future__ import annotations

import json
import os
import uuid

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

FUZZ = settings.get_profile("dfhunt-fuzz")
SCALE = max(1, int(os.environ.get("DFHUNT_FUZZ_EXAMPLES", "1") or "1"))


def n(k: int) -> int:
    return k * SCALE


def mostly(plausible, *hostile, k: int = 4):
    return st.sampled_from([plausible] * k + list(hostile)).flatmap(lambda strategy: strategy)


def write(workdir, name: str, content) -> str:
    d = workdir / uuid.uuid4().hex
    d.mkdir()
    path = d / name
    if isinstance(content, bytes):
        path.write_bytes(content)
    else:
        path.write_text(content)
    return str(path)


JSON_NUMBER = st.one_of(st.floats(-2.0, 2.0), st.floats(allow_nan=False, allow_infinity=False),
                        st.integers(-10, 10), st.sampled_from([1e308, -1e308, 5e-324, 1e-320, 0.0]))
JSON_JUNK = st.one_of(st.none(), st.booleans(), st.text(max_size=5), st.lists(st.integers(), max_size=2),
                      st.dictionaries(st.text(max_size=3), st.integers(), max_size=2), JSON_NUMBER)


def _json_profile():
    coeffs = mostly(st.lists(st.floats(-2.0, 2.0), min_size=2, max_size=8).map(lambda c: [0.0, 0.05] + c[2:]),
                    st.lists(JSON_NUMBER, min_size=0, max_size=6), JSON_JUNK, k=3)
    validity = mostly(st.floats(0.02, 0.3).map(lambda m: [-m, m]), st.none(),
                      st.lists(st.one_of(JSON_NUMBER, st.none()), max_size=3), JSON_JUNK, k=2)
    unit = mostly(st.sampled_from(["ft", "m", "mm", "in"]), JSON_JUNK)
    name = mostly(st.text(max_size=8), JSON_JUNK)
    keys = st.fixed_dictionaries({"coefficients": coeffs},
                                 optional={"validity": validity, "length_unit": unit, "name": name,
                                           "extra": JSON_JUNK})
    return keys.map(lambda d: json.dumps(d, allow_nan=True))


def _deep_json(depth: int) -> str:
    return '{"coefficients": ' + "[" * depth + "]" * depth + "}"


JSON_FILES = st.one_of(
    _json_profile(), _json_profile(),
    st.integers(1, 200_000).map(_deep_json),
    st.sampled_from(["", "{", "[]", "null", "5", '{"coefficients": NaN}', '{"columns": {}}',
                     '{"columns": {"y": [1, 2]}}', '{"coefficients": [0, 0.05], "validity": [0.1, -0.1]}']),
    st.binary(max_size=64).map(lambda b: b.decode("latin-1")),
)


def _table_rows(rows, sep=",", header="y,delta_r"):
    body = "\n".join(sep.join(f"{v!r}" if isinstance(v, float) else str(v) for v in r) for r in rows)
    return (header + "\n" if header else "") + body + "\n"


#: A plausible Delta_r table (mm): a cone-like rising curve on -10..10 mm.
def _good_table(slope, curv, n_pts):
    y = np.linspace(-10.0, 10.0, n_pts)
    return [(float(a), float(2 * slope * a + curv * a**3)) for a in y]


TABLE_VALUE = st.one_of(st.floats(allow_nan=True, allow_infinity=True), st.sampled_from(["nan", "inf", "x", ""]))


@st.composite
def delta_r_files(draw):
    rows = draw(st.builds(_good_table, st.floats(0.01, 0.5), st.floats(-1e-3, 1e-3), st.integers(3, 60)))
    rows = [list(r) for r in rows]
    damage = draw(st.lists(st.sampled_from(["none", "nan", "value", "duplicate", "swap", "third-column",
                                            "scale", "drop", "header"]), max_size=3))
    for d in damage:
        if not rows:
            break
        i = draw(st.integers(0, len(rows) - 1))
        if d == "nan":
            rows[i][1] = float("nan")
        elif d == "value":
            rows[i][draw(st.integers(0, 1))] = draw(TABLE_VALUE)
        elif d == "duplicate":
            rows.insert(i, list(rows[i]))
        elif d == "swap" and i + 1 < len(rows):
            rows[i], rows[i + 1] = rows[i + 1], rows[i]
        elif d == "third-column":
            rows[i].append(7.0)
        elif d == "scale":
            f = draw(st.sampled_from([1e-300, 1e-30, 1e30, 1e300, 1e305, 1e308]))
            rows = [[r[0], r[1] * f if isinstance(r[1], float) else r[1]] + r[2:] for r in rows]
        elif d == "drop":
            rows = rows[: max(0, i)]
    header = draw(st.sampled_from(["y,delta_r", "", "# a comment\ny_mm;delta_r_mm", "y z"]))
    sep = draw(st.sampled_from([",", ";", " ", "\t"]))
    return _table_rows(rows, sep, header)


@settings(FUZZ, max_examples=n(60))
@given(content=JSON_FILES, sets=mostly(st.just([]), st.just(["--set", "r0=0.5"])),
       fmt=st.sampled_from(["csv", "json"]), max_amp=mostly(st.none(), st.sampled_from(["0.1", "0.01", "1e9"])))
def test_curve_with_json_profiles(fz, workdir, content, sets, fmt, max_amp):
    path = write(workdir, "profile.json", content)
    argv = ["curve", "--profile", path, "--amplitudes", "0.005:0.185:0.02", *sets, "--format", fmt]
    if max_amp is not None:
        argv += ["--max-amplitude", max_amp]
    code, out, err = fz.run(argv)
    fz.check(code, out, err, fmt=fmt, root=os.path.dirname(path))
    assert os.listdir(os.path.dirname(path)) == ["profile.json"]  # reading writes nothing


@settings(FUZZ, max_examples=n(60))
@given(content=mostly(delta_r_files(), st.binary(max_size=200).map(lambda b: b.decode("latin-1")),
                      st.sampled_from(["", "\n\n", "y,delta_r\n", "1,2\n"]), k=5),
       method=st.sampled_from(["en15302", "harmonic"]), fmt=st.sampled_from(["csv", "json"]),
       amps=mostly(st.just("1:7:0.5"), st.sampled_from(["0:20:1", "0.1,100", "5e-324:1:0.5"])))
def test_conicity_of_delta_r_tables(fz, workdir, content, method, fmt, amps):
    path = write(workdir, "table.csv", content)
    code, out, err = fz.run(["conicity", "--delta-r", path, "--method", method, "--amplitudes", amps,
                             "--format", fmt])
    fz.check(code, out, err, fmt=fmt, root=os.path.dirname(path))


@settings(FUZZ, max_examples=n(40))
@given(content=delta_r_files(), df=st.sampled_from(["report", "sidf"]))
def test_curve_with_delta_r_tables(fz, workdir, content, df):
    path = write(workdir, "table.csv", content)
    code, out, err = fz.run(["curve", "--profile", path, "--amplitudes", "0.001:0.03:0.002",
                             "--conicity-df", df, "--format", "json"])
    fz.check(code, out, err, fmt="json", root=os.path.dirname(path))


SIMPACK_NUMBER = st.one_of(st.sampled_from(["0", "1", "0.5", "inf", "-inf", "nan", "1e400", "1e-320", "1e308",
                                            "-1", "x", "", "2"]),
                           st.floats(-1e3, 1e3).map(lambda v: f"{v:g}"))


@st.composite
def simpack_wheels(draw):
    """A SIMPACK wheel file (S1002-like points in mm) whose header settings are fuzzed."""
    settings_ = {"type": mostly(st.just("1"), SIMPACK_NUMBER),
                 "units.len.f": mostly(st.just("1000"), SIMPACK_NUMBER, st.sampled_from(["1e-320", "1e308", "1"])),
                 "units.ang.f": mostly(st.just("1"), SIMPACK_NUMBER),
                 "shift.y": mostly(st.just("0"), SIMPACK_NUMBER, k=6), "shift.z": mostly(st.just("0"), SIMPACK_NUMBER, k=6),
                 "rotate": mostly(st.just("0"), SIMPACK_NUMBER),
                 "mirror.y": mostly(st.just("0"), SIMPACK_NUMBER), "mirror.z": mostly(st.just("0"), SIMPACK_NUMBER),
                 "inversion": mostly(st.just("0"), SIMPACK_NUMBER)}
    chosen = {k: draw(v) for k, v in settings_.items() if draw(st.booleans()) or k in ("type", "units.len.f")}
    from dfhunt.geometry.builtin import load_profile

    p = load_profile("s1002", kind="wheel")
    y, z = np.asarray(p.y), -np.asarray(p.z)  # SIMPACK z points down
    pts = [f"{a:.6f} {b:.6f}" for a, b in zip(y, z)]
    damage = draw(st.sampled_from(["none", "none", "nan", "duplicate", "short", "text"]))
    if damage == "nan":
        pts[len(pts) // 2] = "nan 0"
    elif damage == "duplicate":
        pts.insert(3, pts[3])
    elif damage == "short":
        pts = pts[:2]
    elif damage == "text":
        pts[1] = "a b"
    header = "\n".join(f" {k} = {v}" for k, v in chosen.items() if k == "type")
    spline = "\n".join(f" {k} = {v}" for k, v in chosen.items() if k != "type")
    return (f"header.begin\n{header}\nheader.end\nspline.begin\n{spline}\nspline.end\n"
            "point.begin\n" + "\n".join(pts) + "\npoint.end\n")


@settings(FUZZ, max_examples=n(25))
@given(content=simpack_wheels(), fmt=st.sampled_from(["csv", "json"]))
def test_contact_with_simpack_wheels(fz, workdir, content, fmt):
    path = write(workdir, "wheel.prw", content)
    code, out, err = fz.run(["contact", "--wheel", path, "--rail", "uic60", "--y", "-6:6:0.5",
                             "--normalize-wheel", "--format", fmt])
    fz.check(code, out, err, fmt=fmt, root=os.path.dirname(path))
