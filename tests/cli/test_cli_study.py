"""``dfhunt study``: rows as JSON and text, zipped and grid variations, files, one-line errors.

Truth: the rows equal the Python route's single diagrams (bifurcation_diagram of each
member) and the report's base-case numbers.
"""

import json

import pytest

from dfhunt.cli import main
from dfhunt.wheelset import bifurcation_diagram, get_preset, get_profile, highest_speed


def run(args, capsys):
    code = main(args)
    out, err = capsys.readouterr()
    return code, out, err


def test_json_rows_are_the_members_diagrams(capsys):
    code, out, _ = run(["study", "--vary", "k_y=2000,50000", "--json"], capsys)
    assert code == 0
    d = json.loads(out)
    assert [r["values"] for r in d["rows"]] == [{"k_y": 2000.0}, {"k_y": 50000.0}]
    for r in d["rows"]:
        diag = bifurcation_diagram(get_preset("garg-base").replace(k_y=r["values"]["k_y"]),
                                   get_profile("garg-conical-new"))
        assert r["hopf_speed"] == diag.hopf_speed and r["lowest_speed"] == diag.lowest_speed
        assert (r["fold_speed"], r["fold_amplitude"]) == highest_speed(diag)[:2]
    assert round(d["rows"][1]["fold_speed"], 3) == 184.094 and round(d["rows"][1]["lowest_speed"], 2) == 103.27
    assert d["units"]["fold_speed"] == "ft/s" and d["units"]["k_y"] == "lbf/ft"


def test_zipped_grid_and_text(capsys):
    code, out, _ = run(["study", "--vary", "f_L=1e5,4e6", "--vary", "f_T=1e5,4e6", "--json",
                        "--conicity-df", "sidf"], capsys)
    d = json.loads(out)
    assert code == 0 and [r["values"] for r in d["rows"]] == [{"f_L": 1e5, "f_T": 1e5}, {"f_L": 4e6, "f_T": 4e6}]
    code, out, _ = run(["study", "--vary", "k_y=2e3,1e5", "--vary", "k_psi=5e4:5e5:2.25e5", "--grid",
                        "--json"], capsys)
    d = json.loads(out)
    assert code == 0 and d["shape"] == [2, 3] and len(d["rows"]) == 6
    code, out, _ = run(["study", "--vary", "k_track=1e5,inf"], capsys)
    assert code == 0 and "inf" in out and "fold_speed" in out and "[ft/s]" in out


def test_out_dir_files_and_force(tmp_path, capsys):
    out = tmp_path / "s"
    code, _, err = run(["study", "--vary", "k_psi=5e4,5e5", "--out", str(out)], capsys)
    assert code == 0
    for name in ("family.png", "peaks.png", "study.csv", "curves.csv", "study.json"):
        assert (out / name).stat().st_size > 0, name
    assert (out / "study.csv").read_text().startswith("# units:")
    code, _, err = run(["study", "--vary", "k_psi=5e4,5e5", "--out", str(out)], capsys)
    assert code == 2 and "not empty" in err
    code, _, _ = run(["study", "--vary", "k_psi=5e4,5e5", "--out", str(out), "--force"], capsys)
    assert code == 0


@pytest.mark.parametrize("args, words", [
    (["study"], "--vary"),
    (["study", "--vary", "mass=1,2"], "unknown parameter"),
    (["study", "--vary", "k_y=1,-2"], "> 0"),
    (["study", "--vary", "k_y=1,nan"], "NaN"),
    (["study", "--vary", "k_y=1,2", "--vary", "k_psi=1e5"], "equal lengths"),
    (["study", "--vary", "k_y=1,2", "--vary", "k_y=3"], "twice"),
    (["study", "--vary", "k_y"], "NAME=VALUES"),
    (["study", "--vary", "m=inf"], "> 0"),
])
def test_errors_are_one_line(args, words, capsys):
    code, out, err = run(args, capsys)
    assert code == 2 and out == ""
    assert err.count("\n") == 1 and words in err


def test_module_has_no_heavy_import_at_module_level():
    # the CLI is lazy: numpy, scipy, matplotlib and the compute layers load inside run()
    import ast
    from pathlib import Path

    import dfhunt.cli.study as module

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


@pytest.mark.parametrize("args", [["study", "--help"], ["assess", "--help"], ["study"],
                                  ["study", "--vary", "k_y=1", "--method", "guess"],
                                  ["assess", "--conicity-df", "kb"]])
def test_help_and_usage_errors_import_no_compute_layer(args):
    import json as _json
    import subprocess
    import sys

    probe = ("import json, sys\nfrom dfhunt.cli import main\ntry:\n    status = main(sys.argv[1:])\n"
             "except SystemExit as exc:\n    status = exc.code\n"
             "print('\\n' + json.dumps({'status': status, 'modules': sorted(sys.modules)}))")
    proc = subprocess.run([sys.executable, "-c", probe, *args], capture_output=True, text=True, timeout=300)
    data = _json.loads(proc.stdout.strip().splitlines()[-1])
    heavy = [m for m in data["modules"] if m.split(".")[0] in ("numpy", "scipy", "control", "matplotlib")
             or m.startswith(("dfhunt.wheelset", "dfhunt.studies", "dfhunt.engine", "dfhunt.geometry"))]
    assert heavy == [] and data["status"] in (0, 2)
