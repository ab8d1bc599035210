"""``--creep LAW[:MU]`` on limit-cycles, bifurcation and orbit: results, records, one-line errors."""

import json

import numpy as np
import pytest

from dfhunt.cli import main
from dfhunt.wheelset import get_preset, get_profile, hunting_limit_cycles

BASE = get_preset("garg-base")
CONICAL = get_profile("garg-conical-new")
COARSE = "0:0.185:0.001"


def run(args, capsys):
    code = main(args)
    out, err = capsys.readouterr()
    return code, out, err


def test_limit_cycles_with_creep_match_the_library_and_record_the_model(capsys):
    code, out, err = run(["limit-cycles", "--speed", "150", "--conicity-df", "sidf", "--creep", "she:0.5",
                          "--amplitudes", COARSE, "--json"], capsys)
    assert code == 0, err
    d = json.loads(out)
    ref = hunting_limit_cycles(BASE, CONICAL, 150.0, conicity_df="sidf", creep="she:0.5",
                               amplitudes=np.linspace(0, 0.185, 186))
    assert [c["amplitude"] for c in d["cycles"]] == pytest.approx(list(ref.amplitude), rel=1e-10)
    assert d["method"] == "harmonic-balance"
    assert d["creep"]["law"] == "she" and d["creep"]["mu"] == 0.5 and not d["creep"]["mu_defaulted"]
    assert d["note"] == "creep law she, mu = 0.5"


def test_a_law_without_mu_uses_the_default_and_says_so(capsys):
    code, out, err = run(["limit-cycles", "--speed", "150", "--creep", "she", "--amplitudes", COARSE],
                         capsys)
    assert code == 0, err
    assert "mu = 0.3 (default friction coefficient: none given)" in out.splitlines()[0]


def test_linear_creep_changes_nothing(capsys):
    a = run(["limit-cycles", "--speed", "150", "--json"], capsys)
    b = run(["limit-cycles", "--speed", "150", "--creep", "linear", "--json"], capsys)
    da, db = json.loads(a[1]), json.loads(b[1])
    assert da["cycles"] == db["cycles"] and db["creep"]["law"] == "linear"


@pytest.mark.parametrize("argv, text", [
    (["limit-cycles", "--speed", "150", "--creep", "she:0.3", "--method", "closed-form"],
     "cannot include creep saturation (she:0.3): the report's closed form"),
    (["limit-cycles", "--speed", "150", "--creep", "she:0.3", "--method", "nyquist"],
     "SISO Nyquist route"),
    (["limit-cycles", "--speed", "150", "--creep", "wet:0.1"], "unknown creep law 'wet'"),
    (["limit-cycles", "--speed", "150", "--creep", "she:abc"], "--creep MU: 'abc' is not a number"),
    (["limit-cycles", "--speed", "150", "--creep", "she:-1"], "must be > 0"),
    (["orbit", "--speed", "150", "--creep", ":0.3"], "names no creep law"),
])
def test_creep_errors_are_one_line(argv, text, capsys):
    code, out, err = run(argv, capsys)
    assert code == 2 and out == ""
    assert len(err.strip().splitlines()) == 1 and text in err, err


def test_a_bad_creep_option_creates_no_output_directory(tmp_path, capsys):
    out = tmp_path / "never"
    code, _, err = run(["bifurcation", "--creep", "she:x", "--out", str(out)], capsys)
    assert code == 2 and not out.exists()


def test_bifurcation_with_creep_draws_and_records(tmp_path, capsys):
    out = tmp_path / "bif"
    code, stdout, err = run(["bifurcation", "--creep", "she:0.3", "--conicity-df", "sidf",
                             "--amplitudes", "0:0.185:0.005", "--speeds", "150,180", "--out", str(out)],
                            capsys)
    assert code == 0, err
    assert (out / "bifurcation.png").stat().st_size > 1000
    summary = json.loads((out / "summary.json").read_text())
    assert summary["creep"]["law"] == "she" and summary["sidf"]["creep"]["mu"] == 0.3
    assert summary["sidf"]["method"] == "harmonic-balance"
    assert "creep law she, mu = 0.3" in stdout
    csv_text = (out / "branches_sidf.csv").read_text()
    assert csv_text.startswith("# units:")


@pytest.mark.slow
def test_orbit_with_creep_records_it(capsys):
    code, out, err = run(["orbit", "--speed", "150", "--creep", "she:3", "--conicity-df", "sidf",
                          "--json"], capsys)
    assert code == 0, err
    d = json.loads(out)
    assert round(d["orbits"][0]["amplitude"], 4) == 0.1233          # the exact orbit at mu = 3
    assert d["orbits"][0]["creep"]["mu"] == 3.0 and d["creep"]["law"] == "she"
    assert "creep law she, mu = 3" in d["note"]
