"""``--flange CLEARANCE:STIFFNESS[:SERIES]`` on curve, limit-cycles, bifurcation, orbit and report.

Truth: the describing functions of the Law & Brand cubic and of the dead zone typed here
(report Section 4; Gelb & Vander Velde), fed to the eigenvalue route of ``linear_stability``.
"""

import csv
import io
import json
import math

import pytest

from dfhunt.cli import main
from dfhunt.wheelset.linear import linear_stability
from dfhunt.wheelset.parameters import get_preset

A1, A3, DELTA, KF = 0.05, 2.5344, 0.03, 2e5
MODEL = ["--preset", "law-brand", "--profile", f"poly:0,{A1},0,{A3}", "--max-amplitude", "0.3",
         "--flange", f"{DELTA}:{KF:g}"]
P = get_preset("law-brand")


def gelb(Y, delta=DELTA, k=KF):
    if Y <= delta:
        return 0.0
    r = delta / Y
    return k * (1 - 2 / math.pi * (math.asin(r) + r * math.sqrt(1 - r * r)))


def eigen_speed(Y, variant, k=KF):
    alpha = A1 + (0.75 if variant == "sidf" else 0.5) * A3 * Y * Y
    kg = P.W / P.l * (2 * A1 + 3 * A3 * Y * Y) + gelb(Y, k=k)
    ka = P.W * P.l * (A1 + 1.5 * A3 * Y * Y)
    return linear_stability(P, alpha, lateral_stiffness=kg, yaw_stiffness=ka).critical_speed


def run(args, capsys):
    code = main(args)
    out, err = capsys.readouterr()
    return code, out, err


def _csv_rows(text):
    lines = [ln for ln in text.splitlines() if ln and not ln.startswith("#")]
    return list(csv.DictReader(io.StringIO("\n".join(lines))))


@pytest.mark.parametrize("variant", ["report", "sidf"])
def test_curve_with_flange(capsys, variant):
    code, out, err = run(["curve", *MODEL, "--amplitudes", "0.02:0.2:0.03", "--conicity-df", variant,
                          "--format", "csv"], capsys)
    assert code == 0
    rows = _csv_rows(out)
    assert len(rows) == 7
    for r in rows:
        Y = float(r["Y1"])
        assert float(r["K_f"]) == pytest.approx(gelb(Y), rel=1e-12, abs=1e-9)
        assert float(r["V_cr"]) == pytest.approx(eigen_speed(Y, variant), rel=1e-10)


def test_curve_series_stiffness(capsys):
    model = MODEL[:-1] + [f"{DELTA}:{KF:g}:1e6"]
    code, out, _ = run(["curve", *model, "--amplitudes", "0.05:0.05:0.01", "--format", "csv"], capsys)
    assert code == 0
    (r,) = _csv_rows(out)
    assert float(r["K_f"]) == pytest.approx(gelb(0.05, k=KF * 1e6 / (KF + 1e6)), rel=1e-12)


def test_limit_cycles_with_flange(capsys):
    code, out, _ = run(["limit-cycles", *MODEL, "--speed", "200", "--conicity-df", "sidf",
                        "--json"], capsys)
    assert code == 0
    cyc = json.loads(out)["cycles"]
    assert [c["stable"] for c in cyc] == [True, False]
    for c in cyc:
        assert c["amplitude"] > DELTA
        # each cycle sits where the eigenvalue route puts the boundary at 200 ft/s
        assert eigen_speed(c["amplitude"], "sidf") == pytest.approx(200.0, rel=1e-9)


def test_bifurcation_with_flange(capsys, tmp_path):
    out_dir = tmp_path / "bif"
    code, out, err = run(["bifurcation", *MODEL, "--conicity-df", "sidf", "--out", str(out_dir),
                          "--speeds", "150:250:50"], capsys)
    assert code == 0
    s = json.loads((out_dir / "summary.json").read_text())["sidf"]
    kinds = [f["kind"] for f in s["folds"]]
    assert kinds == ["minimum", "maximum"]
    fmin, fmax = s["folds"]
    assert fmin["amplitude"] == pytest.approx(DELTA, abs=1e-5)
    assert fmax["speed"] == pytest.approx(eigen_speed(fmax["amplitude"], "sidf"), rel=1e-10)
    # the fold is the maximum: the eigenvalue route is lower on both sides
    for dy in (-2e-3, 2e-3):
        assert eigen_speed(fmax["amplitude"] + dy, "sidf") < fmax["speed"]
    row200 = [r for r in s["speed_table"] if r["speed"] == 200.0][0]
    assert row200["stable"] == [True, False]
    assert (out_dir / "bifurcation.png").stat().st_size > 0


def test_orbit_with_flange(capsys):
    code, out, _ = run(["orbit", *MODEL, "--speed", "150", "--conicity-df", "sidf", "--json"], capsys)
    assert code == 0
    (o,) = json.loads(out)["orbits"]
    mu = sorted(abs(complex(m["real"], m["imag"])) for m in o["floquet_multipliers"])
    assert o["stable"] is True and mu[-1] == pytest.approx(1.0, abs=1e-7) and mu[-2] < 1
    assert o["amplitude"] > DELTA
    # the exact flange-contact cycle is near the describing function's (SIDF within 0.5 %)
    assert eigen_speed(o["amplitude"], "sidf") == pytest.approx(150.0, rel=5e-3)


@pytest.fixture(scope="module")
def flange_report(tmp_path_factory):
    """``dfhunt report`` of the flanged model, run once for the module: (status, stdout, out dir).

    Two tests read it (the printed report and curve CSV; the summary JSON's flange record), so
    it is run in-process once with its output captured here, not once per test."""
    import contextlib

    out_dir = tmp_path_factory.mktemp("flange") / "rep"
    buf, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(buf), contextlib.redirect_stderr(err):
        code = main(["report", *MODEL, "--out", str(out_dir)])
    return code, buf.getvalue(), out_dir


def test_report_with_flange(flange_report):
    code, out, out_dir = flange_report
    assert code == 0
    assert f"clearance {DELTA:g} ft, stiffness {KF:g} lbf/ft" in out
    rows = _csv_rows((out_dir / "curve_sidf.csv").read_text())
    for r in rows[::4]:
        Y = float(r["Y1"])
        assert float(r["K_f"]) == pytest.approx(gelb(Y), rel=1e-12, abs=1e-9)
        assert float(r["V_cr"]) == pytest.approx(eigen_speed(Y, "sidf"), rel=1e-10)


BAD = [
    ("0.03", "CLEARANCE:STIFFNESS"),
    ("a:2e5", "not a number"),
    ("-0.03:2e5", "clearance"),
    ("0.03:0", "stiffness"),
    ("0.03:2e5:-1", "the series stiffness must be a finite number > 0"),
    ("0.03:2e5:1:2", "CLEARANCE:STIFFNESS"),
]
COMMANDS = {
    "curve": ["curve"],
    "limit-cycles": ["limit-cycles", "--speed", "200"],
    "bifurcation": ["bifurcation", "--out", "{tmp}"],
    "orbit": ["orbit", "--speed", "200"],
    "report": ["report", "--out", "{tmp}"],
}


@pytest.mark.parametrize("command", list(COMMANDS))
@pytest.mark.parametrize("value, text", BAD)
def test_bad_flange_values_exit_2_with_one_line(command, value, text, capsys, tmp_path):
    argv = [a.replace("{tmp}", str(tmp_path / "out")) for a in COMMANDS[command]]
    code, out, err = run(argv + MODEL[:-2] + [f"--flange={value}"], capsys)
    assert code == 2
    assert err.count("\n") == 1 and text in err and "Traceback" not in err
    assert not (tmp_path / "out").exists() or not any((tmp_path / "out").iterdir())


# Saved results must tell a flange run from a tread-only one: every JSON output records the
# flange block with its parameters (the flange study found the gap; Block.to_dict closes it).
# (`orbit --json` is covered in tests/wheelset by the orbit summaries; each orbit costs seconds.)
@pytest.mark.parametrize("argv, file", [
    (["limit-cycles", "--speed", "200", "--json"], None),
    (["bifurcation", "--conicity-df", "sidf", "--out", "{tmp}"], "summary.json"),
    (["report", "--out", "{tmp}"], "summary.json"),
])
def test_json_outputs_record_the_flange(argv, file, capsys, tmp_path, request):
    if argv[0] == "report":   # the same run as test_report_with_flange's (module fixture)
        code, out, out_dir = request.getfixturevalue("flange_report")
    else:
        out_dir = tmp_path / "o"
        code, out, _ = run([a.replace("{tmp}", str(out_dir)) for a in argv] + MODEL, capsys)
    assert code == 0
    text = out if file is None else (out_dir / file).read_text()
    assert str(DELTA) in text and ("flange" in text or "deadband" in text)
    import json

    data = json.loads(text)
    blocks = data["lateral_blocks"]
    assert blocks[0]["parameters"]["clearance"] == DELTA and blocks[0]["block"] == "deadband_spring"
