"""``--creep LAW[:MU]`` on ``dfhunt study`` and ``dfhunt assess``: records, headers, progress, errors.

Truth: the rows equal the Python route's single diagrams (bifurcation_diagram of each member
with the same creep model, read by diagram_row), the describing-function fold lies within
0.1 % of the exact fold of the saturated model (187.885 ft/s, benchmarks/bench_creep.py), and
the Hopf speed is the linearised profile's (linear_stability, no describing function).
"""

import json
import math

import numpy as np
import pytest

from dfhunt.cli import main
from dfhunt.studies.parameter_studies import diagram_row
from dfhunt.wheelset import bifurcation_diagram, get_preset, get_profile, linear_stability
from dfhunt.wheelset.creep._balance import REFUSED_ROUTES

BASE = get_preset("garg-base")
CONICAL = get_profile("garg-conical-new")
COARSE = "0:0.185:0.0005"
EXACT_FOLD_MU_03 = 187.885


def run(args, capsys):
    code = main(args)
    out, err = capsys.readouterr()
    return code, out, err


def test_study_with_creep_rows_header_progress_and_files(capsys, tmp_path):
    args = ["study", "--vary", "k_psi=1e5,2e5", "--conicity-df", "sidf", "--creep", "she",
            "--amplitudes", COARSE]
    code, out, err = run(args + ["--json"], capsys)
    assert code == 0, err
    d = json.loads(out)
    assert d["method"] == "harmonic-balance"
    assert d["creep"]["law"] == "she" and d["creep"]["mu"] == 0.3 and d["creep"]["mu_defaulted"]
    amps = np.linspace(0, 0.185, 371)
    for r in d["rows"]:
        diag = bifurcation_diagram(BASE.replace(k_psi=r["values"]["k_psi"]), CONICAL, conicity_df="sidf",
                                   amplitudes=amps, creep="she:0.3")
        row = diagram_row(diag)
        assert r["fold_speed"] == pytest.approx(row["fold_speed"], rel=1e-12)
        assert r["lowest_speed"] == pytest.approx(row["lowest_speed"], rel=1e-12)
    assert d["rows"][0]["fold_speed"] == pytest.approx(EXACT_FOLD_MU_03, rel=1e-3)
    assert d["rows"][0]["hopf_speed"] == pytest.approx(linear_stability(BASE, profile=CONICAL).critical_speed,
                                                       rel=1e-8)
    # k_psi = 1e5: the balance stops short of the validity (flagged); k_psi = 2e5: it reaches it
    assert d["rows"][0]["balance_end_amplitude"] < CONICAL.max_amplitude
    assert d["rows"][0]["balance_end_speed"] > 2 * d["rows"][0]["fold_speed"]
    assert "balance_end_amplitude" not in d["rows"][1]
    lines = err.strip().splitlines()
    assert "2 bifurcation diagrams by harmonic-balance" in lines[0] and "mu = 0.3 (default" in lines[0]
    assert lines[1].startswith("dfhunt study: member 1/2 done (") and "s elapsed)" in lines[1]
    assert lines[2].startswith("dfhunt study: member 2/2 done (")

    code, out, err = run(args + ["--out", str(tmp_path / "o")], capsys)
    assert code == 0, err
    head = out.splitlines()[0]
    assert "harmonic-balance, creep law she, mu = 0.3 (default friction coefficient: none given)" in head
    flags = [line for line in out.splitlines() if "the harmonic balance ends inside the validity" in line]
    assert len(flags) == 1 and flags[0].startswith("# k_psi=100000: ")
    csv = (tmp_path / "o" / "study.csv").read_text().splitlines()
    assert csv[0].startswith("# units:") and csv[1] == "# creep: creep law she, mu = 0.3 (default " \
                                                       "friction coefficient: none given)"
    assert (tmp_path / "o" / "curves.csv").read_text().splitlines()[1].startswith("# creep: creep law she")
    assert json.loads((tmp_path / "o" / "study.json").read_text())["creep"]["mu_defaulted"] is True


def test_study_without_creep_keeps_its_header(capsys):
    code, out, _ = run(["study", "--vary", "k_psi=5e4,5e5"], capsys)
    assert code == 0
    assert out.splitlines()[0] == ("# 2 wheelset(s) of garg-base on garg-conical-new, report conicity DF, "
                                   "closed-form; speeds in ft/s, amplitudes in ft")


def test_assess_with_creep_names_the_law_and_records_it(capsys):
    code, out, err = run(["assess", "--creep", "she:0.3", "--conicity-df", "sidf", "--json"], capsys)
    assert code == 0, err
    d = json.loads(out)
    assert d["creep"]["law"] == "she" and d["creep"]["mu"] == 0.3 and not d["creep"]["mu_defaulted"]
    s = d["describing_function"]["sidf"]
    assert s["fold_at"] == "fold" and s["fold_speed"] == pytest.approx(EXACT_FOLD_MU_03, rel=1e-3)
    assert d["hopf_speed"] == pytest.approx(linear_stability(BASE, profile=CONICAL).critical_speed, rel=1e-8)
    assert "harmonic-balance diagram(s) (creep law she, mu = 0.3)" in err
    code, out, _ = run(["assess", "--creep", "she", "--conicity-df", "sidf"], capsys)
    assert code == 0
    assert out.splitlines()[1].startswith("creep law she, mu = 0.3 (default friction coefficient: none given)")


@pytest.mark.parametrize("argv, text", [
    (["study", "--vary", "k_y=2e4,5e4", "--method", "closed-form", "--creep", "she:0.3"],
     REFUSED_ROUTES["closed-form"]),
    (["study", "--vary", "k_y=2e4,5e4", "--method", "nyquist", "--creep", "she:0.3"],
     REFUSED_ROUTES["nyquist"]),
    (["study", "--vary", "k_y=2e4,5e4", "--creep", "wet:0.1"], "unknown creep law 'wet'"),
    (["assess", "--creep", "wet:0.1"], "unknown creep law 'wet'"),
    (["assess", "--creep", "she:-1"], "must be > 0"),
])
def test_creep_errors_are_one_line(argv, text, capsys):
    code, out, err = run(argv, capsys)
    assert code == 2 and out == ""
    assert err.count("\n") == 1 and text in err and "Traceback" not in err




@pytest.mark.parametrize("argv", [
    ["study", "--vary", "k_y=2e4", "--creep", "she:abc"],
    ["study", "--vary", "k_y=2e4", "--creep", ":0.3"],
    ["assess", "--creep", "she:abc"],
    ["assess", "--creep", "she:0"],
])
def test_malformed_creep_is_refused_before_the_model_loads(argv, tmp_path, cli_probe):
    status, modules, err = cli_probe(argv, cwd=tmp_path)
    assert status == 2 and err.count("\n") == 1 and "--creep" in err
    heavy = ("scipy", "control", "matplotlib", "dfhunt.wheelset", "dfhunt.engine", "dfhunt.studies")
    assert [m for m in modules if m.split(".")[0] in heavy[:3] or m.startswith(heavy[3:])] == []


def test_infinite_friction_study_is_the_closed_form(capsys):
    a = json.loads(run(["study", "--vary", "k_y=2e4,5e4", "--conicity-df", "sidf", "--amplitudes", COARSE,
                        "--creep", "she:1e9", "--json"], capsys)[1])
    b = json.loads(run(["study", "--vary", "k_y=2e4,5e4", "--conicity-df", "sidf", "--amplitudes", COARSE,
                        "--json"], capsys)[1])
    assert a["method"] == "harmonic-balance" and b["method"] == "closed-form"
    for ra, rb in zip(a["rows"], b["rows"]):
        for k in ("hopf_speed", "fold_speed", "lowest_speed"):
            assert ra[k] == pytest.approx(rb[k], rel=1e-7)
    assert math.isclose(a["creep"]["mu"], 1e9)


@pytest.mark.slow
def test_assess_exact_with_creep(capsys):
    # measured 45 s for both variants on 2 shared cores; one variant here
    code, out, err = run(["assess", "--creep", "she:0.3", "--exact", "--conicity-df", "sidf", "--json"], capsys)
    assert code == 0, err
    d = json.loads(out)
    assert d["exact"]["fold_at"] == "fold"
    assert d["exact"]["fold_speed"] == pytest.approx(EXACT_FOLD_MU_03, abs=2e-3)
    assert abs(d["exact"]["describing_function_error"]["sidf"]["fold_speed"]) < 1e-3
    assert "creep law she, mu = 0.3" in d["exact"]["note"]
    assert "following the exact orbit branch" in err and "dfhunt assess: exact orbit 2: V = " in err


def test_study_table_says_where_each_fold_is_and_why_one_is_missing(capsys):
    """k_psi = 5e4 at mu = 0.3: the balance's stable branch rises to its end without a maximum
    (tests/studies/test_balance_end_rows.py finds a stable cycle far above the Hopf speed by
    hunting_limit_cycles), so the table has no fold speed and says why; k_psi = 1e5 has its fold."""
    code, out, _ = run(["study", "--vary", "k_psi=5e4,1e5", "--conicity-df", "sidf", "--amplitudes", COARSE,
                        "--creep", "she:0.3"], capsys)
    lines = out.splitlines()
    assert code == 0 and "fold_at" in lines[1].split()
    assert lines[3].split()[2:5] == ["nan", "nan", "balance"]   # fold_speed, fold_amplitude, fold_at
    assert lines[4].split()[4] == "fold"
    assert any(line.startswith("# k_psi=50000: no fold speed: the stable branch rises without a maximum")
               for line in lines)
    linear = run(["study", "--vary", "k_psi=5e4,1e5", "--amplitudes", COARSE], capsys)[1]
    assert "fold_at" not in linear  # the linear table is unchanged
