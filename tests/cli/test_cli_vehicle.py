"""``dfhunt linear --preset VEHICLE``: the bogie's linear critical speed on the command line,
checked against the held-frame reduction (the report's closed form) and across its two routes."""

import json

import pytest

from dfhunt.cli import _choices, main
from dfhunt.vehicle import VEHICLE_PRESETS


def run(args, capsys):
    code = main(args)
    out, err = capsys.readouterr()
    return code, out, err


def test_vehicle_preset_names_mirror_the_registry():
    assert set(_choices.VEHICLE_PRESETS) == set(VEHICLE_PRESETS)
    assert not set(_choices.VEHICLE_PRESETS) & set(_choices.PRESETS)


def test_linear_json_on_the_bogie(capsys):
    code, out, _ = run(["linear", "--preset", "cooperrider-dytsi", "--conicity", "0.1", "--json"], capsys)
    assert code == 0
    d = json.loads(out)
    assert d["vehicle"] == "cooperrider-dytsi" and d["order"] == 14 and d["kind"] == "hopf"
    assert d["units"]["critical_speed"] == "m/s"
    assert d["critical_speed_km_h"] == pytest.approx(3.6 * d["critical_speed"], rel=1e-15)
    eig, rh = d["cross_check"]["eigenvalues"], d["cross_check"]["routh-hurwitz"]
    assert rh == pytest.approx(eig, rel=1e-9) and d["relative_spread"] < 1e-9
    assert d["conicity"] == [0.1, 0.1]


def test_set_changes_the_vehicle_parameter(capsys):
    """--set k1=... on the command line is the Python vehicle with that parameter replaced."""
    from dfhunt.vehicle import get_vehicle, vehicle_linear_stability

    code, out, _ = run(["linear", "--preset", "cooperrider-dytsi", "--conicity", "0.1", "--json",
                        "--set", "k1=3e6"], capsys)
    assert code == 0
    d = json.loads(out)
    ref = vehicle_linear_stability(get_vehicle("cooperrider-dytsi").replace(k1=3e6), 0.1)
    assert d["parameters"]["k1"] == 3e6 and d["parameter_units"]["k1"] == "N/m"
    assert d["critical_speed"] == ref.critical_speed


def test_text_names_the_vehicle_and_km_h(capsys):
    code, out, _ = run(["linear", "--preset", "cooperrider-dytsi", "--conicity", "0.1"], capsys)
    assert code == 0
    assert "vehicle: cooperrider-dytsi" in out and "km/h" in out and "mode shape" in out


@pytest.mark.parametrize("args, words", [
    (["--method", "closed-form"], "single wheelset's quartic"),
    (["--set", "k_y=5e4"], "has no parameter 'k_y'"),
    (["--conicity", "-0.1"], "conicity"),
])
def test_refusals_are_one_line(args, words, capsys):
    code, out, err = run(["linear", "--preset", "cooperrider-dytsi", *args], capsys)
    assert code == 2 and out == ""
    assert words in err and len(err.strip().splitlines()) == 1


def test_other_commands_say_vehicles_are_linear_only(capsys):
    try:
        code = main(["curve", "--preset", "cooperrider-dytsi"])
    except SystemExit as exc:  # argparse's usage error
        code = exc.code
    assert code == 2
    err = capsys.readouterr().err
    assert "vehicle preset" in err and "dfhunt linear" in err and len(err.strip().splitlines()) == 1


ORBIT_ARGS = ["orbit", "--preset", "cooperrider-dytsi", "--profile", "poly:0,0.1,0,2000",
              "--max-amplitude", "0.012", "--flange", "0.0091:1.4656e7"]


def test_orbit_on_the_bogie_shoots_from_the_df_cycle(capsys):
    """At 50 m/s the first-harmonic diagram has two cycles: the unstable one growing from the Hopf
    point and the stable one against the flange (on the branch followed past its turning point in
    Y_1; before, the continuation stopped short of it and only the first was found).  The exact
    orbit shot from each has its stability (Floquet), lies within 1 % of it (measured 0.6 %) and is
    a converged periodic orbit (trivial multiplier 1)."""
    from dfhunt.cli._vehicle_df import vehicle_model_from_args  # noqa: F401 (the CLI's own model path)
    from dfhunt.nonlinearities import deadband_spring
    from dfhunt.vehicle import get_vehicle, vehicle_bifurcation_diagram
    from dfhunt.wheelset import PolynomialProfile

    code, out, err = run(ORBIT_ARGS + ["--speed", "50", "--json"], capsys)
    assert code == 0, err
    d = json.loads(out)
    assert d["vehicle"] == "cooperrider-dytsi" and d["guesses_from"] == "sidf" and not d["failures"]
    prof = PolynomialProfile((0.0, 0.1, 0.0, 2000.0), (-0.012, 0.012), "m")
    fl = (deadband_spring(0.0091, 1.4656e7, units={"input": "m", "output": "N"}),)
    cycles = vehicle_bifurcation_diagram(get_vehicle("cooperrider-dytsi"), prof, lateral_blocks=fl,
                                         conicity_df="sidf").cycles_at(50.0)
    assert len(d["orbits"]) == len(cycles) == 2 and [c["stable"] for c in cycles] == [False, True]
    for orbit, cycle in zip(d["orbits"], cycles):
        assert orbit["amplitudes"]["y_1"] == pytest.approx(cycle["amplitude"], rel=0.01)
        assert orbit["stable"] is cycle["stable"]
        assert orbit["trivial_multiplier_error"] < 1e-6 and orbit["units"]["speed"] == "m/s"


def test_orbit_branch_on_a_vehicle_points_to_assess_exact(capsys):
    code, _, err = run(ORBIT_ARGS + ["--speed", "50", "--branch", "40:55"], capsys)
    assert code == 2 and "assess --exact" in err and len(err.strip().splitlines()) == 1
