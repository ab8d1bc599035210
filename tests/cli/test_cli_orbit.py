"""``dfhunt orbit``: JSON contract, sweeps with progress on stderr, one-line errors."""

import json
import math

import pytest

from dfhunt.cli import main
from dfhunt.wheelset import get_preset, get_profile
from dfhunt.wheelset.orbits import periodic_orbit


def run(args, capsys):
    code = main(args)
    out, err = capsys.readouterr()
    return code, out, err


def test_orbit_json_matches_the_library(capsys):
    code, out, err = run(["orbit", "--profile", "garg-conical-new", "--speed", "150",
                          "--conicity-df", "sidf", "--json"], capsys)
    assert code == 0 and err == ""
    d = json.loads(out)
    assert len(d["orbits"]) == 1
    o = d["orbits"][0]
    ref = periodic_orbit(get_preset("garg-base"), get_profile("garg-conical-new"), 150.0)
    assert o["amplitude"] == pytest.approx(ref.amplitude, rel=1e-12)
    assert o["frequency"] == pytest.approx(ref.frequency, rel=1e-12)
    assert o["stable"] is False
    mu = [complex(m["real"], m["imag"]) for m in o["floquet_multipliers"]]
    assert abs(mu[0] - 1) < 1e-8 and abs(mu[1]) > 1
    assert d["units"]["amplitude"] == "ft" and d["units"]["frequency"] == "rad/s"
    assert "k_track" in d["note"]


def test_orbit_sweep_reports_progress_on_stderr(capsys):
    code, out, err = run(["orbit", "--speed", "183,183.5", "--conicity-df", "sidf",
                          "--set", "k_track=inf"], capsys)
    assert code == 0
    assert err.count("dfhunt orbit: V =") == 2 and "(2/2)" in err
    assert "4 periodic orbit(s)" in out
    assert "ignored" not in out  # k_track = inf given explicitly


@pytest.mark.parametrize("argv, text", [
    (["orbit", "--speed", "-3"], "speed"),
    (["orbit", "--speed", "abc"], "not a number"),
    (["orbit", "--speed", "150", "--conicity-df", "kb"], "invalid choice"),
    (["orbit", "--speed", "150", "--set", "bogus=1"], "unknown parameter"),
    (["orbit"], "required"),
])
def test_orbit_errors_are_one_line(argv, text, capsys):
    code, out, err = run(argv, capsys)
    assert code == 2
    assert err.count("\n") == 1 and text in err and "Traceback" not in err


def test_no_cycle_means_an_empty_list(capsys):
    code, out, _ = run(["orbit", "--speed", "190", "--json"], capsys)
    assert code == 0
    d = json.loads(out)
    assert d["orbits"] == [] and d["failures"] == []
    assert math.isfinite(d["speeds"][0])


def test_flange_option_flows_through(capsys):
    code, out, _ = run(["orbit", "--speed", "150", "--conicity-df", "sidf", "--flange", "0.1:2e5",
                        "--json"], capsys)
    assert code == 0
    (o,) = json.loads(out)["orbits"]
    from dfhunt.wheelset.flange import flange_contact
    from dfhunt.wheelset.hunting import hunting_limit_cycles

    params = get_preset("garg-base").replace(k_track=math.inf)
    fl = flange_contact(0.1, 2e5, params=params)
    (df,) = hunting_limit_cycles(params, get_profile("garg-conical-new"), 150.0, conicity_df="sidf",
                                 lateral_blocks=(fl,)).cycles
    # the flange reached the command: the orbit is the flanged one the DF predicts (within a few %)
    assert o["amplitude"] > 0.1 and o["amplitude"] == pytest.approx(df.amplitude, rel=0.05)
    assert o["frequency"] == pytest.approx(df.frequency, rel=0.05)


def test_branch_continuation_with_progress(capsys):
    code, out, err = run(["orbit", "--speed", "182", "--branch", "181.5:183", "--json"], capsys)
    assert code == 0
    d = json.loads(out)
    V = [o["speed"] for o in d["orbits"]]
    assert min(V) >= 181.5 and max(V) <= 183 and len(V) >= 3
    assert all(o["stable"] for o in d["orbits"])  # below the fold, above the Hopf point
    assert len(d["stop_reasons"]) == 2
    assert "continuation point" in err
    code, _, err = run(["orbit", "--speed", "182,183", "--branch", "181:183"], capsys)
    assert code == 2 and "single --speed" in err
