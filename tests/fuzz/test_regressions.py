"""Every defect of the reliability issue, as a regression test (the issue's own command lines).

Expected ranges come from the limits by hand: with ``SCALE_LIMITS = (1e-30, 1e30)`` the
yaw creep term ``f_T l^2 / C`` of garg-base (f_T = 4e5 lbf, C = 360 slug ft^2) stays in
range for ``l`` in ``[sqrt(1e-30 C / f_T), sqrt(1e30 C / f_T)] = [3.00e-17, 3.00e+13]`` ft.
"""

from __future__ import annotations

import json
import math
import time
import warnings

import control
import numpy as np
import pytest

import dfhunt
from dfhunt.cli import main
from dfhunt.nonlinearities import backlash
from dfhunt.wheelset import critical_speed_curve, get_preset, get_profile

C_GARG, F_T_GARG = 360.0, 4e5


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def refused(capsys, *argv):
    """Run ``dfhunt ARGV``; assert a one-line refusal with no numpy warning named; return the line."""
    code, out, err = run(capsys, *argv)
    assert code == 2, err
    assert err.count("\n") == 1 and err.startswith("dfhunt: error: "), err
    assert "numpy warned" not in err and "Traceback" not in err
    return err


# -- tracebacks (exit 1) that are now one-line refusals --------------------------------------

@pytest.mark.parametrize("command", [
    ["linear"], ["curve"], ["limit-cycles", "--speed", "150"], ["orbit", "--speed", "150"],
    ["report", "--out", "{tmp}/r"], ["bifurcation", "--out", "{tmp}/b"],
])
def test_l_1e200_is_refused_naming_l_and_its_range(capsys, tmp_path, command):
    argv = [a.replace("{tmp}", str(tmp_path)) for a in command] + ["--set", "l=1e200"]
    err = refused(capsys, *argv)
    lo, hi = math.sqrt(1e-30 * C_GARG / F_T_GARG), math.sqrt(1e30 * C_GARG / F_T_GARG)
    assert err.startswith("dfhunt: error: `l` = 1e+200 ft is too large")
    assert f"l must lie in [{lo:.2e}, {hi:.2e}] ft" in err  # [3.00e-17, 3.00e+13]
    assert not any(tmp_path.iterdir())  # no --out directory made


@pytest.mark.parametrize("setting, value", [
    ("type", "inf"), ("type", "1e400"), ("mirror.y", "inf"), ("rotate", "inf"), ("type", "0.5"),
    ("inversion", "nan"),
])
def test_simpack_numeric_headers(capsys, tmp_path, setting, value):
    lines = {"type": "1", "units.len.f": "1000"}
    lines[setting] = value
    header = f" type = {lines.pop('type')}"
    spline = "\n".join(f" {k} = {v}" for k, v in lines.items())
    pts = "\n".join(f"{y} {0.001 * y * y}" for y in range(-60, 61, 2))
    path = tmp_path / "w.prw"
    path.write_text(f"header.begin\n{header}\nheader.end\nspline.begin\n{spline}\nspline.end\n"
                    f"point.begin\n{pts}\npoint.end\n")
    err = refused(capsys, "contact", "--wheel", str(path), "--rail", "uic60")
    key = "header.type" if setting == "type" else setting
    assert f"setting {key} = '{value}'" in err


@pytest.mark.parametrize("step", ["1e-9999999", "1e-999999"])
def test_absurd_steps_are_refused_at_once(capsys, step):
    t = time.perf_counter()
    err = refused(capsys, "curve", "--amplitudes", f"0:1:{step}")
    assert time.perf_counter() - t < 1.0  # before: decimal.Overflow, or 30-60 s in int(Decimal)
    assert f"'{step}'" in err and "outside the range of numbers" in err


def test_grid_points_counted_from_the_numbers(capsys):
    t = time.perf_counter()
    err = refused(capsys, "curve", "--amplitudes", "0:1e308:1e-300")
    assert time.perf_counter() - t < 1.0
    assert "about 1e608 points" in err  # 1e308 / 1e-300


def test_deep_json_profile(capsys, tmp_path):
    path = tmp_path / "deep.json"
    path.write_text('{"coefficients": ' + "[" * 100_000 + "]" * 100_000 + "}")
    err = refused(capsys, "curve", "--profile", str(path))
    assert "nests JSON deeper than 64 levels" in err


# -- hangs and memory ---------------------------------------------------------------------

def test_bifurcation_speed_grid_refused_before_expansion(capsys, tmp_path):
    t = time.perf_counter()
    err = refused(capsys, "bifurcation", "--out", str(tmp_path / "o"), "--speeds", "100:200:1e-4")
    assert time.perf_counter() - t < 2.0  # before: more than 60 s
    assert "1,000,001 points, more than the 10,000 allowed" in err
    assert not (tmp_path / "o").exists()


def test_cli_speed_cap_is_the_library_cap():
    from dfhunt.cli.bifurcation import MAX_SPEEDS
    from dfhunt.wheelset.bifurcation import MAX_TABLE_SPEEDS

    assert MAX_SPEEDS == MAX_TABLE_SPEEDS == 10_000


def test_chunked_describing_function_is_the_unchunked_one(monkeypatch):
    # chunks only bound memory: every amplitude's segments and rules are the same in any chunk, so
    # the results agree to rounding (the Gauss sums may be added in another order by BLAS)
    import dfhunt.engine.quadrature as quadrature

    A = np.linspace(0.0, 10.0, 3001)
    for f in (np.tanh, lambda x: np.clip(x, -1.0, 1.0)):
        whole = dfhunt.describing_function(f, A)
        monkeypatch.setattr(quadrature, "CHUNK_SAMPLES", 1000)  # a few amplitudes per chunk
        chunked = dfhunt.describing_function(f, A)
        monkeypatch.undo()
        assert np.max(np.abs(whole - chunked)) <= 4 * np.finfo(float).eps
    # and the saturation closed form of Gelb & Vander Velde, independently
    N = dfhunt.describing_function(lambda x: np.clip(x, -1.0, 1.0), A[A > 1])
    r = 1.0 / A[A > 1]
    assert np.max(np.abs(N - 2 / np.pi * (np.arcsin(r) + r * np.sqrt(1 - r * r)))) < 1e-13


def test_chunked_limit_cycle_grid_finds_the_same_cycles(monkeypatch):
    import dfhunt.engine.limit_cycles as lc
    from dfhunt.nonlinearities import saturation

    G, A = control.tf(8, [1, 2, 2, 1]), np.geomspace(1.01, 100, 300)
    whole = dfhunt.find_limit_cycles(G, saturation(1.0), A)
    monkeypatch.setattr(lc, "GRID_CHUNK_ELEMENTS", 5000)  # slices of a few amplitude rows
    sliced = dfhunt.find_limit_cycles(G, saturation(1.0), A)
    assert [(c.amplitude, c.frequency) for c in whole] == [(c.amplitude, c.frequency) for c in sliced]
    # the cycle of the doctest: omega = sqrt(2) where G's phase is -180 degrees
    assert abs(whole.cycles[0].frequency - math.sqrt(2.0)) < 1e-9


# -- half-written output ------------------------------------------------------------------

@pytest.mark.parametrize("argv", [
    ["report", "--flange", "a:b"], ["bifurcation", "--amplitudes", "0.1"], ["report", "--conicity", "0"],
    ["bifurcation", "--profile", "cone:1e6"], ["report", "--set", "f_T=1e-15"],
])
def test_refused_commands_create_no_out_dir(capsys, tmp_path, argv):
    out = tmp_path / "new" / "dir"
    refused(capsys, *argv, "--out", str(out))
    assert not (tmp_path / "new").exists()


def _interrupt_on_call(monkeypatch, target, attr, on_call: int):
    real = getattr(target, attr)
    calls = {"n": 0}

    def wrapper(*args, **kwargs):
        calls["n"] += 1
        if calls["n"] == on_call:
            raise KeyboardInterrupt
        return real(*args, **kwargs)

    monkeypatch.setattr(target, attr, wrapper)


@pytest.mark.parametrize("command, files", [
    (["report", "--amplitudes", "0.005:0.185:0.03"], 8),
    (["bifurcation", "--amplitudes", "0:0.18:0.01"], 4),
])
def test_interrupted_writing_leaves_nothing_and_the_rerun_works(capsys, tmp_path, monkeypatch, command, files):
    from dfhunt.plotting.handle import PlotHandle

    out = tmp_path / "out"
    # the interruption arrives while the figures are written, after the CSV and JSON files
    _interrupt_on_call(monkeypatch, PlotHandle, "savefig", 1)
    code, _, err = run(capsys, *command, "--out", str(out))
    assert code == 130 and err.splitlines()[-1] == "dfhunt: interrupted" and "Traceback" not in err
    assert all(line.startswith("dfhunt bifurcation: ") for line in err.splitlines()[:-1])  # progress
    assert not out.exists() and list(tmp_path.iterdir()) == []  # no truncated PNG, no CSV, no staging
    monkeypatch.undo()
    code, _, err = run(capsys, *command, "--out", str(out))
    assert code == 0, err
    assert len(list(out.iterdir())) == files


def test_interrupted_writing_into_an_existing_dir_keeps_its_files(capsys, tmp_path, monkeypatch):
    from dfhunt.plotting.handle import PlotHandle

    out = tmp_path / "out"
    out.mkdir()
    (out / "summary.json").write_text("the user's earlier summary\n")
    _interrupt_on_call(monkeypatch, PlotHandle, "savefig", 1)
    code, _, _ = run(capsys, "bifurcation", "--amplitudes", "0:0.18:0.01", "--out", str(out), "--force")
    assert code == 130
    assert [p.name for p in out.iterdir()] == ["summary.json"]
    assert (out / "summary.json").read_text() == "the user's earlier summary\n"


# -- numbers the cross-check contradicts ----------------------------------------------------

@pytest.mark.parametrize("f_T", ["1e-15", "1e-12"])
def test_linear_routes_that_disagree_are_refused(capsys, f_T):
    err = refused(capsys, "linear", "--set", f"f_T={f_T}")
    assert "the linear-stability routes disagree" in err and "no critical speed is reported" in err
    code, out, err = run(capsys, "linear", "--set", f"f_T={f_T}", "--json")
    assert code == 2 and out == ""


@pytest.mark.parametrize("sets, name", [
    (["f_T=1e-50"], "f_T"), (["m=1e308"], "m"), (["k_y=1e308", "k_psi=1e308"], "k_y"), (["m=1e-320"], "m"),
])
def test_parameters_that_overflow_into_stable_are_refused(capsys, sets, name):
    argv = ["linear"]
    for s in sets:
        argv += ["--set", s]
    err = refused(capsys, *argv)
    assert err.startswith(f"dfhunt: error: `{name}` = ") and f"{name} must lie in [" in err


def test_harmonic_conicity_of_a_huge_table_is_flagged(capsys, tmp_path):
    y = np.arange(-10, 10.01, 0.5)
    path = tmp_path / "dr.csv"
    path.write_text("y,delta_r\n" + "\n".join(f"{a},{0.1 * a * 1e307}" for a in y))
    code, out, err = run(capsys, "conicity", "--delta-r", str(path), "--method", "harmonic",
                         "--amplitudes", "1:5:1", "--format", "json")
    assert code == 0, err
    cols = json.loads(out)["columns"]
    assert not any(cols["valid"])
    assert all("overflowed" in r for r in cols["reason"])


def test_limit_cycles_stay_inside_the_searched_grid():
    with warnings.catch_warnings(record=True) as rec:
        warnings.simplefilter("always")
        res = dfhunt.find_limit_cycles(control.tf(1, [1, 0, 1]), backlash(0.5))
    for c in res.cycles:  # before: a "stable" cycle at A = 5.8e17, outside every grid
        assert res.amplitudes.min() <= c.amplitude <= res.amplitudes.max()
    assert res.unconverged
    assert any(f"{len(res.unconverged)} of" in str(w.message) and "did not converge" in str(w.message)
               for w in rec)


def test_python_control_nan_is_refused_naming_the_amplitude():
    relay = control.relay_hysteresis_nonlinearity(1, 0.5)
    with pytest.raises(ValueError, match=r"describing_function\(0\.1\) returned \(nan\+0j\)"):
        dfhunt.describing_function(relay, [0.1, 0.6])
    # above the hysteresis half-width python-control's own formula is used unchanged
    assert dfhunt.describing_function(relay, [0.6])[0] == relay.describing_function(0.6)


# -- numpy warnings and messages that named the wrong thing ----------------------------------

def test_subnormal_mass_is_refused_without_numpy_warnings(capsys):
    refused(capsys, "linear", "--set", "m=1e-320")


def test_tiny_speed_is_refused_naming_speed(capsys):
    err = refused(capsys, "limit-cycles", "--speed", "1e-300", "--method", "nyquist")
    assert err.startswith("dfhunt: error: --speed 1e-300 ft/s is too small")  # the option, not `speed`


def test_simpack_unit_factor_that_overflows(capsys, tmp_path):
    pts = "\n".join(f"{y} {0.001 * y * y}" for y in range(-60, 61, 2))
    path = tmp_path / "w.prw"
    path.write_text("header.begin\n type = 1\nheader.end\nspline.begin\n units.len.f = 1e-320\nspline.end\n"
                    f"point.begin\n{pts}\npoint.end\n")
    err = refused(capsys, "contact", "--wheel", str(path), "--rail", "uic60")
    assert "units.len.f" in err


def test_gauge_beyond_any_wheelset(capsys):
    err = refused(capsys, "contact", "--wheel", "s1002", "--rail", "uic60", "--gauge", "1e308")
    assert "--gauge 1e+308 mm" in err  # the option (was the Python name `gauge`)


def test_conicity_1e308_names_the_conicity(capsys):
    err = refused(capsys, "linear", "--conicity", "1e308")
    assert err.startswith("dfhunt: error: --conicity 1e+308 is too large")  # the option, not `conicity`


def test_bifurcation_prints_no_progress_before_a_refusal(capsys, tmp_path):
    refused(capsys, "bifurcation", "--out", str(tmp_path / "o"), "--amplitudes", "0.1")


@pytest.mark.parametrize("content, field", [
    ('{"coefficients": 5}', "'coefficients' must be a list of numbers"),
    ('{"coefficients": [0, 0.05], "length_unit": []}', "'length_unit' must be one of"),
    ('{"coefficients": [0, 0.05], "name": 3}', "'name' must be a string"),
    ('{"coefficients": [0, 0.05], "validity": 7}', "'validity' must be a list [lo, hi]"),
])
def test_json_profile_fields_are_named(capsys, tmp_path, content, field):
    path = tmp_path / "p.json"
    path.write_text(content)
    assert field in refused(capsys, "curve", "--profile", str(path))


def test_max_amplitude_restricts_a_built_in_profile(capsys):
    code, out, err = run(capsys, "curve", "--max-amplitude", "0.1", "--amplitudes", "0.05,0.15",
                         "--format", "json")
    assert code == 0, err
    cols = json.loads(out)["columns"]
    assert cols["valid"] == [True, False]  # before: the 0.15 ft row stayed valid
    assert "validity interval |y| <= 0.1" in cols["reason"][1]
    err = refused(capsys, "curve", "--max-amplitude", "0.3")
    assert "can only restrict a profile's validity" in err


@pytest.mark.parametrize("option", ["--flange", "--output"])
def test_empty_options_are_refused(capsys, option):
    assert "empty" in refused(capsys, "curve", option, "")


def test_a_third_column_is_refused(capsys, tmp_path):
    path = tmp_path / "t.csv"
    path.write_text("y,delta_r\n" + "\n".join(f"{y},{0.1 * y},7" for y in range(-10, 11)))
    assert "has 3 columns" in refused(capsys, "curve", "--profile", str(path))
    assert "has 3 columns" in refused(capsys, "conicity", "--delta-r", str(path))


def test_api_arguments_of_the_wrong_kind():
    p = get_preset("garg-base")
    with pytest.raises(ValueError, match="`maxiter` must be an integer >= 1; got 0"):
        dfhunt.find_limit_cycles(control.tf(8, [1, 2, 2, 1]), backlash(0.5), np.geomspace(0.3, 10, 50),
                                 maxiter=0)
    with pytest.raises(ValueError, match="`m` must be a positive number .* got the boolean True"):
        p.replace(m=True)
    with pytest.raises(ValueError, match=r"`name` must be a string \(a label\); got \[1.0\]"):
        p.replace(name=[1.0])
    with pytest.raises(TypeError, match="critical_speed_curve\\(\\): `params` must be a WheelsetParameters"):
        critical_speed_curve(None, get_profile("garg-conical-new"), [0.05])


def test_contact_csv_writes_no_second_contact_as_an_empty_field(fz):
    """Issue 24.13: rows marked valid carried ``nan`` in second_gap_*/y_wheel2_* where there is
    no second contact; now an empty field, and the units line says what it means."""
    import csv

    code, out, err = fz.run("contact --wheel s1002 --rail uic60 --format csv")
    fz.check(code, out, err, fmt="csv")
    assert code == 0
    units = out.splitlines()[0]
    for k in ("second_gap_right", "second_gap_left", "y_wheel2_right", "y_wheel2_left"):
        assert f"{k}=mm (empty: none)" in units
    rows = list(csv.DictReader(ln for ln in out.splitlines() if not ln.startswith("#")))
    cells = [r[k] for r in rows for k in ("second_gap_right", "y_wheel2_right")]
    assert "" in cells and "nan" not in cells  # the none cases exist and are empty
    assert all(c == "" or math.isfinite(float(c)) for c in cells)


def test_exact_orbit_progress_says_what_remains(capsys):
    """Issue 24.11: one line per orbit with the share of 0..ymax covered and the time left."""
    import types

    from dfhunt.cli.assess import _orbit_progress

    progress = _orbit_progress(0.2, "ft", "s")
    for k, y in enumerate([0.1, 0.08, 0.05, 0.15], 1):
        progress(k, types.SimpleNamespace(parameter=180.0 + k, max_abs=lambda i, y=y: y))
    lines = capsys.readouterr().err.splitlines()
    assert len(lines) == 4 and "time left not known yet" in lines[0]       # one orbit spans nothing
    assert "25% of 0..0.2 ft covered" in lines[2] and "s left" in lines[2]  # 0.05..0.1 of 0.2
    assert "50% of 0..0.2 ft covered" in lines[3]                          # 0.05..0.15


def test_exact_speeds_without_any_cycle_above_zero_refuses_with_the_reason():
    """Issue 24.11: ``assess --exact --creep she:1e-4`` failed with "`guess amplitude` must be
    > 0 (ft); got 0.0": the balance ended before the grid's first amplitude, only the Hopf row
    was valid and the branch was started from amplitude 0.  A diagram with that shape (every
    row but the Hopf point invalid) is now refused saying why."""
    import dataclasses

    from dfhunt.studies.exact import exact_speeds, rigid_df_diagram

    p, prof = get_preset("garg-base"), get_profile("garg-conical-new")
    d = rigid_df_diagram(p.replace(k_track=math.inf), prof, amplitudes=np.linspace(0, 0.185, 21))
    only_hopf = np.zeros_like(d.valid)
    only_hopf[0] = True
    fake = dataclasses.replace(d, valid=only_hopf, speed=np.where(only_hopf, d.speed, np.nan),
                               frequency=np.where(only_hopf, d.frequency, np.nan), folds=(),
                               stable=np.zeros_like(d.stable))
    with pytest.raises(ValueError, match="no cycle of amplitude > 0.*first amplitude 0.00925 ft"):
        exact_speeds(p, prof, diagram=fake)
