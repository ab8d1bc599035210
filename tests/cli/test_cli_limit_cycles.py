"""``dfhunt limit-cycles`` and ``dfhunt bifurcation``: outputs, files, one-line errors."""

import csv
import json

import numpy as np
import pytest

from dfhunt.cli import main
from dfhunt.wheelset import Wheelset, get_preset, get_profile
from dfhunt.wheelset.report_df import series_stiffness

BASE = get_preset("garg-base")
CONICAL = get_profile("garg-conical-new")


def run(args, capsys):
    code = main(args)
    out, err = capsys.readouterr()
    return code, out, err


def imaginary_pair(Y, V, variant, params=BASE, profile=CONICAL):
    alpha = profile.conicity_df(Y, variant)
    kg = series_stiffness(profile.gravitational_stiffness_df(Y, params.W, params.l), params.k_track)
    ka = profile.yaw_gravitational_stiffness_df(Y, params.W, params.l)
    ev = np.linalg.eigvals(Wheelset(params).state_matrix(V, alpha, kg, ka))
    return ev[np.argmin(np.abs(ev.real))]


@pytest.mark.parametrize("method", ["closed-form", "harmonic-balance", "nyquist"])
@pytest.mark.parametrize("variant", ["report", "sidf"])
def test_limit_cycles_json(method, variant, capsys):
    code, out, err = run(["limit-cycles", "--profile", "garg-conical-new", "--speed", "182",
                          "--method", method, "--conicity-df", variant, "--json"], capsys)
    assert code == 0, err
    d = json.loads(out)
    assert d["units"]["amplitude"] == "ft" and d["units"]["frequency"] == "rad/s"
    assert len(d["cycles"]) == 2
    assert [c["stable"] for c in d["cycles"]] == [True, False]
    for c in d["cycles"]:
        lam = imaginary_pair(c["amplitude"], 182.0, variant)
        assert abs(lam.real) < 1e-9 * abs(lam)
        assert abs(abs(lam.imag) - c["frequency"]) < 1e-9 * c["frequency"]
        assert c["method"] == method and c["speed"] == 182.0


def test_limit_cycles_table_and_set(capsys):
    code, out, _ = run(["limit-cycles", "--speed", "150", "--set", "k_track=inf"], capsys)
    assert code == 0 and "1 limit cycle(s) at V = 150" in out and "[ft]" in out


def test_limit_cycles_none(capsys):
    code, out, _ = run(["limit-cycles", "--speed", "190"], capsys)
    assert code == 0 and "0 limit cycle(s)" in out


@pytest.mark.parametrize("argv,needle", [
    (["limit-cycles", "--speed", "-3"], "speed"),
    (["limit-cycles", "--speed", "abc"], "--speed"),
    (["limit-cycles"], "--speed"),
    (["limit-cycles", "--speed", "150", "--method", "magic"], "invalid choice"),
    (["limit-cycles", "--speed", "150", "--profile", "poly:0,0.05,0,1"], "validity"),
    (["limit-cycles", "--speed", "150", "--amplitudes", "0:0.3:0.01"], "validity interval"),
    (["limit-cycles", "--speed", "150", "--set", "bogus=1"], "unknown parameter"),
])
def test_limit_cycles_errors_are_one_line(argv, needle, capsys):
    code, out, err = run(argv, capsys)
    assert code == 2
    assert err.count("\n") == 1 and "Traceback" not in err
    assert needle in err


def test_bifurcation_writes_png_and_csv_and_refuses_nonempty_dir(tmp_path, capsys):
    out_dir = tmp_path / "diagram"
    code, out, err = run(["bifurcation", "--out", str(out_dir)], capsys)
    assert code == 0, err
    names = sorted(p.name for p in out_dir.iterdir())
    assert names == ["bifurcation.png", "branches_report.csv", "branches_sidf.csv", "summary.json"]
    assert (out_dir / "bifurcation.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    lines = (out_dir / "branches_report.csv").read_text().splitlines()
    assert lines[0].startswith("# units:")
    rows = list(csv.DictReader(lines[1:]))
    assert len(rows) == 2001
    # each row: a cycle of that amplitude exists at that speed (imaginary eigenvalue pair)
    for r in rows[::400]:
        lam = imaginary_pair(float(r["amplitude"]), float(r["speed"]), "report")
        assert abs(lam.real) < 1e-9 * abs(lam)
    summary = json.loads((out_dir / "summary.json").read_text())
    assert summary["sidf"]["folds"][0]["kind"] == "maximum"
    assert "Hopf" in out and "lowest speed" in out
    # non-empty directory: refused without --force, one line, nothing changed
    before = (out_dir / "branches_report.csv").read_text()
    code, _, err = run(["bifurcation", "--out", str(out_dir), "--conicity-df", "sidf"], capsys)
    assert code == 2 and "--force" in err and err.count("\n") == 1
    assert (out_dir / "branches_report.csv").read_text() == before
    code, _, err = run(["bifurcation", "--out", str(out_dir), "--force", "--method", "harmonic-balance"],
                       capsys)
    assert code == 0, err


def test_bifurcation_errors(tmp_path, capsys):
    f = tmp_path / "file"
    f.write_text("x")
    code, _, err = run(["bifurcation", "--out", str(f)], capsys)
    assert code == 2 and "not a directory" in err
    code, _, err = run(["bifurcation", "--out", str(tmp_path / "n"), "--speeds", "1:2"], capsys)
    assert code == 2 and "--speeds" in err and "Traceback" not in err
    code, _, err = run(["bifurcation", "--out", str(tmp_path / "n"), "--speeds", "-5,100"], capsys)
    assert code == 2 and "--speeds" in err and "Traceback" not in err


def test_bifurcation_speed_table(tmp_path, capsys):
    code, _, err = run(["bifurcation", "--out", str(tmp_path / "d"), "--conicity-df", "report",
                        "--speeds", "150,182"], capsys)
    assert code == 0, err
    table = json.loads((tmp_path / "d" / "summary.json").read_text())["report"]["speed_table"]
    assert [row["speed"] for row in table] == [150.0, 182.0]
    assert [len(row["amplitude"]) for row in table] == [1, 2]
    assert table[1]["stable"] == [True, False]
    for row in table:
        for Y, w in zip(row["amplitude"], row["frequency"]):
            lam = imaginary_pair(Y, row["speed"], "report")
            assert abs(lam.real) < 1e-9 * abs(lam) and abs(abs(lam.imag) - w) < 1e-9 * w


def test_limit_cycles_with_flange(capsys):
    argv = ["limit-cycles", "--preset", "law-brand", "--profile", "poly:0,0.05,0,2.5344",
            "--max-amplitude", "0.1", "--speed", "126", "--json"]
    code, out, err = run(argv, capsys)
    assert code == 0, err
    assert [c["stable"] for c in json.loads(out)["cycles"]] == [False]
    code, out, err = run(argv + ["--flange", "0.03:2e5", "--method", "harmonic-balance"], capsys)
    assert code == 0, err
    cycles = json.loads(out)["cycles"]
    assert [c["stable"] for c in cycles] == [False, True] and cycles[1]["amplitude"] > 0.03
