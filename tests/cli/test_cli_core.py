"""The dfhunt command line: report, linear, curve, and one-line errors with exit status 2."""

import csv
import io
import json
import subprocess
import sys

import numpy as np
import pytest

from dfhunt.cli import main
from dfhunt.cli._common import parse_range
from dfhunt.wheelset.appendix_c import APPENDIX_C


def run(args, capsys):
    code = main(args)
    out, err = capsys.readouterr()
    return code, out, err


def test_linear_json(capsys):
    code, out, err = run(["linear", "--json"], capsys)
    assert code == 0
    d = json.loads(out)
    assert round(d["critical_speed"], 3) == 184.160
    assert round(d["oscillation_frequency"], 3) == 21.146
    assert round(d["kinematic_frequency"], 3) == 21.265
    assert d["units"]["critical_speed"] == "ft/s"


def test_linear_set_and_text(capsys):
    code, out, _ = run(["linear", "--preset", "law-brand", "--conicity", "0.05", "--set", "k_track=inf"], capsys)
    assert code == 0 and "critical speed" in out


def test_range_includes_stop():
    assert parse_range("0.005:0.195:0.01").size == 20
    np.testing.assert_allclose(parse_range("0.005:0.195:0.01"), APPENDIX_C["Y"])
    assert parse_range("1:7.5:0.1").size == 66
    assert parse_range("0.01, 0.02,0.03").tolist() == [0.01, 0.02, 0.03]


def test_curve_csv(capsys):
    code, out, _ = run(["curve", "--profile", "garg-conical-new", "--amplitudes", "0.005:0.195:0.01",
                        "--format", "csv"], capsys)
    assert code == 0
    lines = out.splitlines()
    assert lines[0].startswith("# units:") and "V_cr=ft/s" in lines[0]
    rows = list(csv.DictReader(io.StringIO("\n".join(l for l in lines if not l.startswith("#")))))
    assert len(rows) == 20
    for col in ("Y1", "alpha_e", "beta_e", "K_a", "K_g", "omega_k", "V_cr", "psi", "F_g", "valid"):
        assert col in rows[0]
    v = np.array([float(r["V_cr"]) for r in rows[:18]])
    np.testing.assert_allclose(v, APPENDIX_C["VCR"][:18], rtol=1e-3)
    assert rows[-1]["valid"] == "false"


def test_curve_json_and_table_sidf(capsys):
    code, out, _ = run(["curve", "--profile", "poly:0,0.05,0,2.5344", "--preset", "law-brand",
                        "--amplitudes", "0.01,0.05", "--conicity-df", "sidf", "--format", "json"], capsys)
    assert code == 0
    d = json.loads(out)
    assert d["conicity_df"] == "sidf"
    assert "no validity interval" in d["note"]
    a = d["columns"]["alpha_e"]
    assert a[1] == pytest.approx(0.05 + 0.75 * 2.5344 * 0.05**2)
    code, out, _ = run(["curve", "--profile", "cone:0.05", "--max-amplitude", "0.2", "--format", "table"], capsys)
    assert code == 0 and "|y| <= 0.2 ft" in out


def test_curve_output_file_not_overwritten(tmp_path, capsys):
    f = tmp_path / "c.csv"
    f.write_text("precious")
    code, _, err = run(["curve", "--format", "csv", "--output", str(f)], capsys)
    assert code == 2 and f.read_text() == "precious"
    assert "exists" in err and err.count("\n") == 1
    code, _, _ = run(["curve", "--format", "csv", "--output", str(f), "--force"], capsys)
    assert code == 0 and f.read_text().startswith("# units:")


def test_report(tmp_path, capsys):
    out_dir = tmp_path / "rep"
    code, out, err = run(["report", "--out", str(out_dir)], capsys)
    assert code == 0, err
    assert "184.160" in out and "21.146" in out and "21.265" in out
    assert "Appendix C" in out
    for name in ("V_cr.png", "alpha_e.png", "K_g.png", "K_a.png", "psi.png", "curve_report.csv",
                 "curve_sidf.csv", "summary.json"):
        assert (out_dir / name).stat().st_size > 0
    summary = json.loads((out_dir / "summary.json").read_text())
    assert summary["linear"]["eigenvalues"]["critical_speed"] == pytest.approx(184.16, abs=5e-4)
    # non-empty directory: refused, nothing touched
    before = (out_dir / "curve_report.csv").stat().st_mtime_ns
    code, out, err = run(["report", "--out", str(out_dir)], capsys)
    assert code == 2 and "not empty" in err and err.count("\n") == 1
    assert (out_dir / "curve_report.csv").stat().st_mtime_ns == before
    code, _, _ = run(["report", "--out", str(out_dir), "--force"], capsys)
    assert code == 0


@pytest.mark.parametrize("args, match", [
    (["linear", "--preset", "nope"], "unknown preset"),
    (["linear", "--conicity", "abc"], "not a number"),
    (["linear", "--set", "m=nan"], "NaN"),
    (["linear", "--set", "m=-90"], "`m`"),
    (["linear", "--set", "mass=90"], "unknown parameter"),
    (["linear", "--set", "m"], "NAME=VALUE"),
    (["curve", "--amplitudes", "0.1:0.0:0.01"], "STOP"),
    (["curve", "--amplitudes", "0.1:0.2"], "START:STOP:STEP"),
    (["curve", "--amplitudes", "0:0.1:0"], "STEP"),
    (["curve", "--amplitudes", "a,b"], "not a number"),
    (["curve", "--amplitudes=-0.1,0.1"], ">= 0"),
    (["curve", "--profile", "s1003"], "unknown profile"),
    (["curve", "--profile", "poly:1"], "at least"),
    (["curve", "--conicity-df", "kb"], "invalid choice"),
    (["frobnicate"], "invalid choice"),
    ([], "required"),
])
def test_errors_are_one_line_exit_2(args, match, capsys):
    code, out, err = run(args, capsys)
    assert code == 2
    assert match in err
    assert err.count("\n") == 1 and "Traceback" not in err


def test_console_script_no_traceback(tmp_path):
    proc = subprocess.run([sys.executable, "-m", "dfhunt.cli", "linear", "--set", "k_y=-1"],
                          capture_output=True, text=True)
    assert proc.returncode == 2
    assert proc.stderr.count("\n") == 1 and "Traceback" not in proc.stderr
