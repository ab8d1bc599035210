"""``dfhunt assess``: the report's case on one screen, JSON, real geometry, one-line errors.

Truth: the report's case numbers stated in the issue (Hopf 181.124 ft/s supercritical,
folds 184.094 / 185.144 ft/s, lowest speeds 103.27 / 86.84 ft/s) and the Python route.
"""

import json
import math

import pytest

from dfhunt.cli import main
from dfhunt.studies import assess
from dfhunt.wheelset import get_preset, get_profile


def run(args, capsys):
    code = main(args)
    out, err = capsys.readouterr()
    return code, out, err


def test_report_case_text(capsys):
    code, out, _ = run(["assess"], capsys)
    assert code == 0
    for words in ("181.124 ft/s", "supercritical", "184.094", "185.144", "103.27", "86.84",
                  "validity limit", "garg-base", "r0 = 1.5 ft", "EN 15302"):
        assert words in out, words
    assert len(out.splitlines()) <= 40


def test_json_is_the_python_route(capsys):
    code, out, _ = run(["assess", "--json", "--conicity-df", "sidf", "--set", "k_y=2e4"], capsys)
    assert code == 0
    d = json.loads(out)
    a = assess(get_preset("garg-base").replace(k_y=2e4), get_profile("garg-conical-new"),
               conicity_df="sidf")
    assert list(d["describing_function"]) == ["sidf"] and d["exact"] is None
    assert d["describing_function"]["sidf"]["fold_speed"] == a.describing_function["sidf"]["fold_speed"]
    assert d["hopf_speed"] == a.hopf_speed and d["units"]["lowest_speed"] == "ft/s"


def test_poly_profile_with_validity_and_out_dir(tmp_path, capsys):
    out = tmp_path / "a"
    code, text, _ = run(["assess", "--profile", "poly:0,0.05,0,2.5344", "--max-amplitude", "0.3",
                         "--preset", "law-brand", "--out", str(out)], capsys)
    assert code == 0 and "subcritical" in text
    assert (out / "assessment.png").stat().st_size > 0
    d = json.loads((out / "assessment.json").read_text())
    assert d["hopf_kind"] == "subcritical" and math.isclose(d["geometry"]["max_amplitude"], 0.3)


def test_wheel_and_rail_and_the_pair_profile_agree(capsys):
    # S1002 on UIC60 is a two-point contact at y = 0 (no Hertz patch, so no creep coefficients of
    # its own: tests/cli/test_cli_contact_load.py): the preset's creep coefficients here
    code, out, _ = run(["assess", "--wheel", "s1002", "--rail", "uic60", "--json",
                        "--creep-coefficients", "preset"], capsys)
    assert code == 0
    d = json.loads(out)
    assert d["geometry"]["r0_mm"] == pytest.approx(460.0) and d["geometry"]["l_mm"] == pytest.approx(750.0)
    assert d["geometry"]["equivalent_conicity_3mm"] > 0
    assert any("measuring circle" in s for s in d["assumptions"])
    code, out, _ = run(["assess", "--profile", "wheel=s1002,rail=uic60", "--json",
                        "--creep-coefficients", "preset"], capsys)
    assert code == 0
    e = json.loads(out)
    assert e["describing_function"] == d["describing_function"] and e["geometry"]["l_mm"] == pytest.approx(750.0)
    # --set wins over the contact set-up
    code, out, _ = run(["assess", "--wheel", "s1002", "--rail", "uic60", "--set", "r0=1.5", "--json",
                        "--creep-coefficients", "preset"], capsys)
    assert code == 0 and json.loads(out)["geometry"]["r0"] == 1.5


def test_a_pairs_folds_are_checked_by_default(capsys):
    # S1002/UIC60 (0.1 mm table): the report DF's highest speed with a cycle, 140.99 ft/s at
    # 0.2 mm, is a fold of the table's grid (docs/geometry.md: it moves 140.99 -> 141.07 ->
    # 141.35 ft/s on tables 2x and 4x finer); it is flagged, never a plain number
    pair = ["assess", "--profile", "wheel=s1002,rail=uic60", "--creep-coefficients", "preset"]
    code, out, _ = run(pair + ["--json"], capsys)
    assert code == 0
    d = json.loads(out)
    r = d["describing_function"]["report"]
    assert d["fold_check"].startswith("checked") and r["fold_at"] == "fold"
    assert r["fold_speed"] == pytest.approx(140.99, abs=0.01) and r["fold_speed_resolved"] is False
    assert "moves under refinement" in r["fold_resolution"]["fold_speed"]
    code, out, _ = run(pair, capsys)
    assert code == 0 and "140.988*" in out and "140.988 " not in out
    assert "report DF fold speed 140.99 ft/s: not resolved" in out
    code, out, _ = run(pair + ["--no-check-folds"], capsys)
    assert code == 0 and "folds: not checked against finer tables" in out
    assert "dfhunt bifurcation --profile" in " ".join(out.split())


@pytest.mark.parametrize("args, words", [
    (["assess", "--check-folds"], "no pair"),
    (["assess", "--profile", "cone:0.05"], "--max-amplitude"),
    (["assess", "--wheel", "w.prw"], "--wheel and --rail"),
    (["assess", "--conicity-df", "nope"], "invalid choice"),
    (["assess", "--set", "k_y=-1"], "`k_y`"),
])
def test_errors_are_one_line(args, words, capsys):
    code, out, err = run(args, capsys)
    assert code == 2 and out == ""
    assert err.count("\n") == 1 and words in err


def test_module_has_no_heavy_import_at_module_level():
    # the CLI is lazy: numpy, scipy, matplotlib and the compute layers load inside run()
    import ast
    from pathlib import Path

    import dfhunt.cli.assess as module

    tree = ast.parse(Path(module.__file__).read_text())
    top = []
    for node in tree.body:
        if isinstance(node, ast.Import):
            top += [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            top.append("." * node.level + (node.module or ""))
    heavy = [n for n in top if n.split(".")[0] in ("numpy", "scipy", "matplotlib", "control", "dfhunt")
             or (n.startswith("..") and not n.startswith("..cli"))]
    assert heavy == []



@pytest.mark.slow
def test_exact_progress_on_stderr_on_a_branch_without_fold(capsys):
    # a softening cubic: V(Y) rises to the validity limit, so the highest speed with a cycle is
    # the orbit on the limit and the lowest the Hopf point (about 15 exact orbits)
    code, out, err = run(["assess", "--profile", "poly:0,0.05,0,-1", "--max-amplitude", "0.1",
                          "--set", "k_track=inf", "--conicity-df", "sidf", "--exact", "--json"], capsys)
    assert code == 0
    e = json.loads(out)["exact"]
    assert err.count("exact orbit") >= 5 and "k_track = inf" in e["note"]
    assert e["fold_at"] == "validity limit" and e["fold_amplitude"] == pytest.approx(0.1, rel=1e-6)
    assert e["lowest_speed_at"] == "hopf" and e["hopf_kind"] == "supercritical"
    # the branch rises monotonically: the orbit on the limit is above every orbit of the branch
    df = json.loads(out)["describing_function"]["sidf"]
    assert df["fold_at"] == "validity limit" and abs(e["describing_function_error"]["sidf"]["fold_speed"]) < 0.02
