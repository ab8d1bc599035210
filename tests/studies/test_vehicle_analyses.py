"""What the describing-function commands compute on a vehicle preset (dfhunt.studies.vehicle_analyses).

Every number is checked against another route: the Hopf speed against the eigenvalues of the
profile-linearised vehicle, a limit cycle against the quasi-linear system at its own amplitudes
(a pair of eigenvalues on the imaginary axis at the cycle's frequency), the centre's stability
against the side of the linear critical speed, the text's km/h against 3.6 x m/s.
"""

from __future__ import annotations

import re

import numpy as np
import pytest

from dfhunt.studies import (
    VehicleAnalysis,
    vehicle_analysis,
    vehicle_limit_cycles,
    vehicle_orbit_analysis,
)
from dfhunt.studies.formatting import vehicle_analysis_text, vehicle_cycles_text, vehicle_orbits_text

AMPS = np.linspace(0.0, 0.012, 41)


@pytest.fixture(scope="module")
def model():
    from dfhunt.vehicle import VehicleHuntingModel, get_vehicle
    from dfhunt.wheelset.profile import PolynomialProfile

    poly = PolynomialProfile((0.0, 0.1, 0.0, 2000.0), (-0.012, 0.012), "m", "poly")
    return VehicleHuntingModel(get_vehicle("cooperrider-dytsi-roll-locked"), poly)


@pytest.fixture(scope="module")
def critical(model):
    from dfhunt.vehicle import vehicle_linear_stability

    return vehicle_linear_stability(model.vehicle, profile=model.profiles[0]).critical_speed


@pytest.fixture(scope="module")
def analysis(model):
    return vehicle_analysis(model, "both", amplitudes=AMPS, assumptions=("a sentence of the caller",))


def test_every_hopf_speed_is_the_eigenvalue_critical_speed(analysis, critical):
    assert [d.conicity_df for d in analysis.diagrams] == ["report", "sidf"]
    for d in analysis.diagrams:
        assert d.hopf_speed == pytest.approx(critical, rel=1e-6)
    assert analysis.exact is None and analysis.assumptions == ("a sentence of the caller",)


def test_the_lowest_point_carries_its_amplitudes(analysis):
    for d in analysis.diagrams:
        p = analysis.point(d.conicity_df, "lowest")
        assert p["speed"] == d.speeds.lowest_speed and p["at"] == d.speeds.lowest_speed_at
        assert p["amplitudes"]["y_1"] == pytest.approx(p["amplitude_y_1"], rel=1e-9)
        assert p["resolved"] is None  # a polynomial: no contact table to resolve a fold
    record = analysis.to_dict()
    assert [r["conicity_df"] for r in record["describing_function"]] == ["report", "sidf"]
    assert record["exact"] is None and record["assumptions"] == ["a sentence of the caller"]


def test_the_text_gives_each_speed_in_km_h(analysis):
    text = vehicle_analysis_text(analysis)
    hopf = re.findall(r"Hopf speed\s+([\d.]+) m/s \(([\d.]+) km/h\)", text)
    assert len(hopf) == 2
    for ms, kmh in hopf:
        assert float(kmh) == pytest.approx(3.6 * float(ms), abs=0.01)
    assert "assumes: a sentence of the caller" in text


def test_a_limit_cycle_is_a_neutral_pair_of_the_quasi_linear_vehicle(model, critical):
    speed = 0.85 * critical  # below the subcritical Hopf point: an unstable cycle
    r = vehicle_limit_cycles(model, speed, amplitudes=AMPS)
    assert r.centre_stable  # below the linear critical speed
    assert len(r.cycles) >= 1
    for c in r.cycles:
        ys = np.array([c["mode"][f"y_{k + 1}"][0] for k in range(model.wheelsets)])
        eig = np.linalg.eigvals(model.state_matrix(speed, ys))
        k = np.argmin(np.abs(eig - 1j * c["frequency"]))
        assert abs(eig[k].real) < 1e-3 * c["frequency"]
        assert eig[k].imag == pytest.approx(c["frequency"], rel=1e-3)
    assert f"{len(r.cycles)} limit cycle(s)" in vehicle_cycles_text(r)
    assert not vehicle_limit_cycles(model, 1.05 * critical, amplitudes=AMPS).centre_stable


def test_no_cycle_no_guess_and_the_text_says_so(model, critical):
    r = vehicle_orbit_analysis(model, 1.2 * critical)  # above a subcritical Hopf point: no DF cycle
    assert r.orbits == () and r.failures == ()
    assert "predicts no cycle at this speed" in vehicle_orbits_text(r)
    assert r.to_dict()["guesses_from"] == "sidf"


@pytest.mark.parametrize("call", [vehicle_limit_cycles, vehicle_orbit_analysis])
def test_a_speed_must_be_positive(model, call):
    with pytest.raises(ValueError, match="`speed` must be > 0"):
        call(model, -1.0)


def test_finer_tables_on_a_polynomial_are_refused(model):
    with pytest.raises(ValueError, match="`finer_profiles` recheck the folds of a contact table"):
        vehicle_analysis(model, finer_profiles=(model.profiles[0],))


def test_a_wheelset_model_is_refused_with_its_type():
    from dfhunt.wheelset import get_preset, get_profile
    from dfhunt.wheelset.model import HuntingModel

    with pytest.raises(TypeError, match="VehicleHuntingModel; got HuntingModel"):
        vehicle_analysis(HuntingModel(get_preset("garg-base"), get_profile("garg-conical-new")))


def test_the_figure_has_one_panel_per_diagram(analysis):
    import matplotlib.pyplot as plt

    h = analysis.plot()
    try:
        assert h.axes.shape == (1, 2)
        assert [ax.get_title().endswith(f"({v} conicity DF)") for ax, v in
                zip(h.axes[0], ("report", "sidf"))] == [True, True]
    finally:
        plt.close(h.figure)
    assert isinstance(analysis, VehicleAnalysis)


@pytest.mark.parametrize("call", ["analysis", "limit-cycles"])
def test_a_hopf_speed_the_eigenvalues_contradict_is_refused(model, critical, call, monkeypatch):
    """The diagram starts at its Hopf point; if the eigenvalues of the same vehicle linearised at
    y = 0 put the critical speed elsewhere (here: a linear route made to answer 1 % higher), no
    speed is reported."""
    import types

    import dfhunt.vehicle as vehicle

    real = vehicle.vehicle_linear_stability

    def shifted(*args, **kwargs):
        return types.SimpleNamespace(critical_speed=1.01 * real(*args, **kwargs).critical_speed)

    monkeypatch.setattr(vehicle, "vehicle_linear_stability", shifted)
    with pytest.raises(ValueError, match=r"Hopf speed 70\.\d+ m/s disagrees with the linear critical speed 71\.\d+ m/s"):
        if call == "analysis":
            vehicle_analysis(model, "sidf", amplitudes=AMPS)
        else:
            vehicle_limit_cycles(model, 0.9 * critical, amplitudes=AMPS)
