"""``dfhunt assess`` and ``dfhunt study`` print no number the linear routes contradict.

Truth: ``f_T = 1e-15`` is a parameter set on which the three linear routes are known to
disagree by orders of magnitude (``dfhunt linear --set f_T=1e-15`` refuses it); garg-base is
the report's case (Hopf 181.124 ft/s, folds 184.094 / 185.144 ft/s).
"""

import json

import pytest

from dfhunt.cli import main

ROUTES = ("eigenvalues", "routh-hurwitz", "closed-form")


def run(args, capsys):
    code = main(args)
    out, err = capsys.readouterr()
    return code, out, err


def refused(args, capsys):
    code, out, err = run(args, capsys)
    assert code == 2 and out == "", err
    assert err.count("\n") == 1 and err.startswith("dfhunt: error: ") and "Traceback" not in err
    return err


@pytest.mark.parametrize("extra", [[], ["--json"], ["--conicity-df", "sidf"]])
def test_assess_refuses_what_the_linear_routes_contradict(capsys, extra):
    err = refused(["assess", "--set", "f_T=1e-15", *extra], capsys)
    assert "linear-stability routes disagree" in err and all(m in err for m in ROUTES)
    assert "147.204" not in err  # the number it used to print as the Hopf speed


@pytest.mark.parametrize("argv, member", [
    (["--vary", "f_T=1e-15,4e5"], "f_T = 1e-15"),
    (["--vary", "f_T=4e5,1e-15", "--method", "nyquist"], "f_T = 1e-15"),
    (["--vary", "f_T=1e-15,4e5", "--vary", "k_y=1e3,5e4", "--grid"], "k_y = 50000, f_T = 1e-15"),
])
def test_study_refuses_naming_the_members(capsys, argv, member):
    err = refused(["study", *argv], capsys)
    assert "linear-stability routes disagree" in err and all(m in err for m in ROUTES)
    assert f"({member}: eigenvalues" in err and "drop those values" in err
    if "--grid" in argv:
        assert "; k_y = 1000, f_T = 1e-15: eigenvalues" in err and "for 2 of 4 members" in err


@pytest.mark.parametrize("argv", [["--vary", "l=1,1e200"], ["--vary", "l=2.5,1e200", "--vary", "m=90,80"]])
def test_study_refuses_a_member_out_of_scale_like_a_single_set(capsys, argv):
    single = refused(["linear", "--set", "l=1e200"], capsys)
    err = refused(["study", *argv], capsys)
    assert err.startswith("dfhunt: error: `l` = 1e+200 ft (in the family's worst member, l = 1e+200; 1 of 2 ")
    assert err.split(" is too ")[1] == single.split(" is too ")[1]


def test_good_runs_print_what_they_printed_and_record_their_checks(capsys):
    code, out, _ = run(["assess", "--json"], capsys)
    d = json.loads(out)
    assert code == 0 and round(d["hopf_speed"], 3) == 181.124
    assert [round(d["describing_function"][v]["fold_speed"], 3) for v in ("report", "sidf")] == [184.094, 185.144]
    assert d["checks"]["linear_routes"]["relative_spread"] < 1e-12
    assert d["checks"]["hopf_against_linear"]["relative_difference"] < 1e-12
    code, out, _ = run(["study", "--vary", "k_psi=5e4,1e5", "--json"], capsys)
    d = json.loads(out)
    assert code == 0 and round(d["rows"][1]["fold_speed"], 3) == 184.094
    assert d["checks"]["hopf_against_linear"]["members"] == 2
    assert d["checks"]["hopf_against_linear"]["relative_difference"] < 1e-12


@pytest.mark.parametrize("command", [["assess"], ["study", "--vary", "f_T=1e-15,4e5"]])
def test_refused_runs_write_nothing(capsys, tmp_path, command):
    out = tmp_path / "new" / "out"
    args = command + (["--set", "f_T=1e-15"] if command == ["assess"] else [])
    refused([*args, "--out", str(out)], capsys)
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("command", [
    ["curve"], ["limit-cycles", "--speed", "150"], ["limit-cycles", "--speed", "150", "--creep", "she:0.3"],
    ["bifurcation", "--out", "OUT"], ["bifurcation", "--conicity-df", "sidf", "--creep", "she:0.3", "--out", "OUT"],
])
def test_curve_limit_cycles_and_bifurcation_refuse_it_too(capsys, tmp_path, command):
    """They printed a V_cr near 147 ft/s, 'linear critical speed inf' and a Hopf speed of
    147.2 ft/s for f_T = 1e-15, on which the three linear routes disagree."""
    args = [str(tmp_path / "out") if a == "OUT" else a for a in command]
    err = refused([*args, "--set", "f_T=1e-15"], capsys)
    assert "linear-stability routes disagree" in err and all(m in err for m in ROUTES)
    assert list(tmp_path.iterdir()) == []


def test_bifurcation_records_each_diagrams_hopf_check(capsys, tmp_path):
    code, _, _ = run(["bifurcation", "--amplitudes", "0:0.185:0.005", "--out", str(tmp_path / "b")], capsys)
    summary = json.loads((tmp_path / "b" / "summary.json").read_text())
    assert code == 0
    for v in ("report", "sidf"):
        c = summary[v]["checks"]
        assert c["linear_routes"]["relative_spread"] < 1e-12
        assert c["hopf_against_linear"]["relative_difference"] < 1e-12
        # the eigenvalue route's critical speed is the diagram's Hopf point (181.124 ft/s)
        assert round(c["linear_routes"]["critical_speed"], 3) == round(summary[v]["hopf_speed"], 3) == 181.124
