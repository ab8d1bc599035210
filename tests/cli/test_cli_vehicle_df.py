"""The describing-function commands on a vehicle preset: ``assess``, ``limit-cycles`` and
``bifurcation --preset cooperrider-dytsi``, checked against the Python API's independent checks
(the linear critical speed at Y_1 -> 0) and each other, and their one-line refusals."""

import json

import numpy as np
import pytest

from dfhunt.cli import main
from dfhunt.vehicle import get_vehicle, vehicle_bifurcation_diagram, vehicle_linear_stability
from dfhunt.wheelset.profile import PolynomialProfile

BOGIE = ["--preset", "cooperrider-dytsi", "--profile", "poly:0,0.1,0,2000", "--max-amplitude", "0.012"]
FLANGE = ["--flange", "0.0091:1.4656e7"]
POLY = PolynomialProfile((0.0, 0.1, 0.0, 2000.0), (-0.012, 0.012), "m", "poly")


def run(args, capsys):
    code = main(args)
    out, err = capsys.readouterr()
    return code, out, err


def test_assess_json_on_the_bogie(capsys):
    code, out, _ = run(["assess", *BOGIE, *FLANGE, "--conicity-df", "report", "--json"], capsys)
    assert code == 0
    d = json.loads(out)
    assert d["vehicle"] == "cooperrider-dytsi" and d["wheelsets"] == 2
    (r,) = d["describing_function"]
    assert r["units"]["speed"] == "m/s"
    # the Hopf speed is the profile-linearised bogie's linear critical speed (eigenvalue route)
    lin = vehicle_linear_stability(get_vehicle("cooperrider-dytsi"), profile=POLY)
    assert r["hopf_speed"] == pytest.approx(lin.critical_speed, rel=1e-9)
    assert r["hopf_kind"] == "subcritical"  # the conicity rises with amplitude: V(Y) falls
    low = r["lowest"]
    assert low["at"] == "fold" and low["speed"] < r["hopf_speed"]
    assert set(low["amplitudes"]) == set(get_vehicle("cooperrider-dytsi").coordinates)
    assert low["amplitudes"]["y_1"] == pytest.approx(low["amplitude_y_1"], rel=1e-12)
    # the flange stiffens the wheelsets: the lowest speed is where it starts to bite
    assert 0.0091 < low["amplitude_y_1"] < 0.012
    assert d["exact"] is None  # without --exact


def test_limit_cycles_at_a_speed_lie_on_the_diagram(capsys):
    code, out, _ = run(["limit-cycles", *BOGIE, *FLANGE, "--speed", "45", "--json"], capsys)
    assert code == 0
    d = json.loads(out)
    assert d["vehicle"] == "cooperrider-dytsi" and d["centre_stable"] is True
    amps = [c["amplitude"] for c in d["cycles"]]
    assert len(amps) == 2 and [c["stable"] for c in d["cycles"]] == [False, True]
    # each cycle's amplitude gives back the speed 45 m/s on the diagram's own balance
    from dfhunt.vehicle import VehicleHuntingModel
    from dfhunt.nonlinearities import deadband_spring

    fl = deadband_spring(0.0091, 1.4656e7, units={"input": "m", "output": "N"})
    model = VehicleHuntingModel(get_vehicle("cooperrider-dytsi"), POLY, (fl,))
    diag = vehicle_bifurcation_diagram(model, amplitudes=np.concatenate([np.linspace(0, amps[0], 201),
                                                                         np.linspace(amps[0], amps[1], 401)[1:]]))
    assert diag.speed[200] == pytest.approx(45.0, rel=1e-9)
    assert diag.speed[-1] == pytest.approx(45.0, rel=1e-9)


def test_bifurcation_writes_the_files(tmp_path, capsys):
    out_dir = tmp_path / "out"
    code, out, _ = run(["bifurcation", *BOGIE, "--conicity-df", "report", "--amplitudes", "0:12:0.1mm",
                        "--out", str(out_dir)], capsys)
    assert code == 0 and "cooperrider-dytsi" in out and "Hopf speed" in out
    assert sorted(p.name for p in out_dir.iterdir()) == ["bifurcation.png", "branches_report.csv",
                                                         "summary.json"]
    csv = (out_dir / "branches_report.csv").read_text()
    assert "amplitude_y_2=m" in csv and "amplitude_y_f=m" in csv
    summary = json.loads((out_dir / "summary.json").read_text())
    assert summary["vehicle"] == "cooperrider-dytsi" and summary["report"]["hopf_kind"] == "subcritical"


@pytest.mark.parametrize("args, words", [
    (["assess", *BOGIE, "--creep", "she:0:3"], "--creep"),
    (["limit-cycles", *BOGIE, "--speed", "40", "--method", "nyquist"], "MIMO"),
    (["limit-cycles", *BOGIE, "--speed", "40", "--set", "k_y=1"], "has no parameter 'k_y'"),
    (["assess", "--preset", "cooperrider-dytsi", "--profile", "poly:0,0.1,0,2000"], "--max-amplitude"),
    (["assess", *BOGIE, "--flange", "0.02:1e7"], "could never touch"),
    (["assess", *BOGIE, "--flange=-0.0091:1.4656e7"], "--flange -0.0091:1.4656e7: the clearance must be a "
                                                      "finite number > 0 (m)"),
    (["assess", *BOGIE, "--check-folds"], "--check-folds"),
    (["limit-cycles", *BOGIE, "--speed", "40", "--amplitudes", "0:0.013:0.001"], "beyond the profile's validity"),
    (["limit-cycles", *BOGIE, "--speed", "40", "--amplitudes", "0.001:0.01:0.001"], "must start at 0"),
])
def test_vehicle_refusals_are_one_line(args, words, capsys):
    code, out, err = run(args, capsys)
    assert code == 2 and out == ""
    assert words in err and len(err.strip().splitlines()) == 1


def test_assess_with_saturated_creep_on_the_bogie(capsys):
    """--creep she:0.3 saturates every wheelset's creep forces: the command prints the Python API's
    saturated diagram (each wheelset at its own amplitude) and says so; the Hopf speed is the linear
    one (S'(0) = 1: the profile-linearised bogie's eigenvalue route)."""
    code, out, _ = run(["assess", *BOGIE, *FLANGE, "--conicity-df", "report", "--creep", "she:0.3",
                        "--json"], capsys)
    assert code == 0
    d = json.loads(out)
    (r,) = d["describing_function"]
    lin = vehicle_linear_stability(get_vehicle("cooperrider-dytsi"), profile=POLY)
    assert r["hopf_speed"] == pytest.approx(lin.critical_speed, rel=1e-9)
    from dfhunt.nonlinearities import deadband_spring

    fl = deadband_spring(0.0091, 1.4656e7, units={"input": "m", "output": "N"})
    ref = vehicle_bifurcation_diagram(get_vehicle("cooperrider-dytsi"), POLY, lateral_blocks=(fl,),
                                      creep="she:0.3", conicity_df="report")
    assert r["lowest"]["speed"] == pytest.approx(ref.lowest_speed, rel=1e-12)
    assert r["hopf_kind"] == ref.hopf_kind and r["fold"]["at"] == ref.speeds.fold_at
    assert any("she" in s and "own amplitude" in s for s in d["assumptions"])


def test_study_varies_a_bogie_parameter(tmp_path, capsys):
    code, out, _ = run(["study", *BOGIE, "--vary", "k1=1.5e6,1.823e6", "--amplitudes", "0:12:0.1mm",
                        "--json"], capsys)
    assert code == 0
    d = json.loads(out)
    assert d["vehicle"] == "cooperrider-dytsi" and d["varied"] == ["k1"]
    lin = vehicle_linear_stability(get_vehicle("cooperrider-dytsi").replace(k1=1.5e6), profile=POLY)
    assert d["columns"]["hopf_speed"][0] == pytest.approx(lin.critical_speed, rel=1e-9)
    code, _, err = run(["study", *BOGIE, "--vary", "k1=-1"], capsys)
    assert code == 2 and "k1" in err and len(err.strip().splitlines()) == 1


def test_assess_on_a_wheel_rail_pair(capsys):
    """A contact table on every wheelset (its DFs are NaN beyond the table: those rows are dropped,
    not raised); the Hopf speed is the linear route's on the pair, r0 and l its set-up's."""
    from dfhunt.geometry.sources import profile_source

    pair = ["assess", "--preset", "cooperrider-dytsi", "--profile", "wheel=s1002,rail=uic60",
            "--conicity-df", "sidf"]
    code, out, _ = run(pair + ["--creep-coefficients", "preset", "--json"], capsys)
    assert code == 0
    d = json.loads(out)
    src = profile_source("wheel=s1002,rail=uic60", "m")
    bogie = get_vehicle("cooperrider-dytsi").replace(r0=src.r0, l=src.l)
    lin = vehicle_linear_stability(bogie, profile=src.profile)
    (r,) = d["describing_function"]
    assert r["hopf_speed"] == pytest.approx(lin.critical_speed, rel=1e-9)
    # --check-folds is on by default on a pair (as for the wheelset): every fold followed through
    # the pair's tables 2x and 4x finer and flagged; a fold within the table's first grid steps that
    # moves under refinement is not resolved, and says so
    assert any("folds checked" in s for s in d["assumptions"])
    assert r["folds"] and all(f["resolved"] in (True, False) for f in r["folds"])
    for f in r["folds"]:
        if f["resolved"] is False:
            assert "finer" in f["resolution"]
    if r["lowest"]["at"] == "fold":
        assert r["lowest"]["resolved"] in (True, False)
    # the text flags every speed the JSON flags: never an unresolved speed as a plain number
    code, text, _ = run(pair + ["--creep-coefficients", "preset"], capsys)
    hopf_line = next(ln for ln in text.splitlines() if ln.strip().startswith("Hopf speed"))
    assert ("NOT resolved" in hopf_line) == (r["hopf_resolved"] is False)
    for key, name in (("fold", "fold speed"), ("lowest", "lowest speed")):
        line = next(ln for ln in text.splitlines() if ln.strip().startswith(name))
        flagged = r[key]["resolved"] is False or (r[key]["at"] == "hopf" and r["hopf_resolved"] is False)
        assert ("NOT resolved" in line) == flagged, line
    code, out, _ = run(pair + ["--creep-coefficients", "preset", "--no-check-folds", "--json"], capsys)
    d = json.loads(out)
    (r0,) = d["describing_function"]
    assert all(f["resolved"] is None for f in r0["folds"]) and r0["hopf_speed"] == r["hopf_speed"]
    assert any("not checked against finer tables" in s for s in d["assumptions"])


def test_pair_creep_coefficients_on_every_wheelset(capsys):
    """--creep-coefficients pair (the default) puts the pair's own Kalker coefficients on every
    wheelset (here a coned pair with one contact point at y = 0): the Hopf speed is the linear
    route's with those f11, f22."""
    from dfhunt.geometry import pair_creep_coefficients
    from dfhunt.geometry.sources import profile_source

    text = "wheel=s1002,rail=uic60-upright"
    src = profile_source(text, "m")
    bogie = get_vehicle("cooperrider-dytsi")
    pc = pair_creep_coefficients(src.contact, bogie.parameters["W"])
    assert pc.valid
    code, out, _ = run(["assess", "--preset", "cooperrider-dytsi", "--profile", text,
                        "--conicity-df", "sidf", "--json"], capsys)
    assert code == 0
    d = json.loads(out)
    lin = vehicle_linear_stability(bogie.replace(r0=src.r0, l=src.l, f11=pc.f11, f22=pc.f22),
                                   profile=src.profile)
    assert d["describing_function"][0]["hopf_speed"] == pytest.approx(lin.critical_speed, rel=1e-9)
    assert any("Kalker" in s for s in d["assumptions"])


def test_above_the_hopf_speed_the_centre_is_unstable(capsys):
    """Subcritical branch (V(Y) below the Hopf speed everywhere without a flange): no cycle above
    the Hopf speed, and the centred bogie's own eigenvalues say it is unstable there."""
    code, out, _ = run(["limit-cycles", *BOGIE, "--speed", "60", "--json"], capsys)
    d = json.loads(out)
    assert code == 0 and d["cycles"] == [] and d["centre_stable"] is False and d["hopf_speed"] < 60


def test_bifurcation_speed_table_has_the_cycles_of_limit_cycles(tmp_path, capsys):
    """--speeds tabulates every cycle at each speed (all brackets refined at once): at 45 m/s the
    two cycles of limit-cycles (each checked on the diagram above), each body's amplitude."""
    out_dir = tmp_path / "t"
    assert run(["bifurcation", *BOGIE, *FLANGE, "--conicity-df", "report", "--speeds", "40,45,50",
                "--out", str(out_dir)], capsys)[0] == 0
    table = json.loads((out_dir / "summary.json").read_text())["report"]["speed_table"]
    assert [r["speed"] for r in table] == [40.0, 45.0, 50.0] and table[0]["cycles"] == []
    _, out, _ = run(["limit-cycles", *BOGIE, *FLANGE, "--speed", "45", "--json"], capsys)
    single = json.loads(out)["cycles"]
    assert [c["amplitude"] for c in table[1]["cycles"]] == pytest.approx(
        [c["amplitude"] for c in single], rel=1e-12)
    assert set(table[1]["cycles"][0]["mode"]) == set(get_vehicle("cooperrider-dytsi").coordinates)


def test_assess_exact_passes_the_model_to_the_exact_speeds(capsys, monkeypatch):
    """--exact hands the bogie, its profile on every wheelset and its flange to
    dfhunt.vehicle.vehicle_exact_speeds (the lead's ground truth, tested in test_vehicle_orbits; a
    real branch costs minutes, so its result is stood in for here) and prints its record."""
    import dfhunt.vehicle as vehicle_pkg

    seen = {}

    class Exact:
        hopf_speed, hopf_kind, fold_speed, fold_amplitude, fold_at = 57.8, "subcritical", 58.0, 0.011, "fold"
        lowest_speed, lowest_speed_amplitude, lowest_speed_at = 41.0, 0.0099, "fold"

        def to_dict(self):
            return {"hopf_speed": self.hopf_speed, "fold_speed": self.fold_speed}

    def fake(vehicle, profile, *, lateral_blocks=(), creep=None, progress=None, **kw):
        seen.update(vehicle=vehicle.name, profiles=[p.name for p in profile], blocks=lateral_blocks,
                    linear=creep.is_linear)
        return Exact()

    monkeypatch.setattr(vehicle_pkg, "vehicle_exact_speeds", fake)
    code, out, _ = run(["assess", *BOGIE, *FLANGE, "--conicity-df", "report", "--exact", "--json"], capsys)
    assert code == 0 and json.loads(out)["exact"] == {"hopf_speed": 57.8, "fold_speed": 58.0}
    assert seen["vehicle"] == "cooperrider-dytsi" and seen["profiles"] == ["poly:0,0.1,0,2000"] * 2
    assert [len(b) for b in seen["blocks"]] == [1, 1] and seen["linear"]
    code, out, _ = run(["assess", *BOGIE, *FLANGE, "--conicity-df", "report", "--exact"], capsys)
    assert "exact periodic orbits" in out and "58.000 m/s" in out


def test_the_cli_prints_what_the_python_function_returns(capsys):
    """The thin CLI: ``assess --json`` on the bogie is ``vehicle_analysis(...).to_dict()`` of the
    same model, and ``limit-cycles`` prints ``vehicle_cycles_text`` of ``vehicle_limit_cycles``."""
    from dfhunt.results import to_jsonable
    from dfhunt.studies import vehicle_analysis, vehicle_limit_cycles
    from dfhunt.studies.formatting import vehicle_cycles_text
    from dfhunt.vehicle import VehicleHuntingModel

    poly = PolynomialProfile(POLY.coefficients, (-0.012, 0.012), "m", "poly:0,0.1,0,2000")
    model = VehicleHuntingModel(get_vehicle("cooperrider-dytsi"), poly)
    code, out, _ = run(["assess", *BOGIE, "--conicity-df", "both", "--json"], capsys)
    assert code == 0
    cli = json.loads(out)
    said = tuple(cli["assumptions"])  # what the CLI read into its options, in words
    assert cli == json.loads(json.dumps(to_jsonable(vehicle_analysis(model, "both", assumptions=said).to_dict())))
    code, out, _ = run(["limit-cycles", *BOGIE, "--speed", "50"], capsys)
    assert code == 0 and out == vehicle_cycles_text(vehicle_limit_cycles(model, 50.0, assumptions=said))
