"""Every public result follows one protocol (:mod:`dfhunt.results`).

The rule that finds the results: a *result* is a public class — in the ``__all__``
of a dfhunt (sub-)package — that is a dataclass with a ``to_dict`` method, except the
inputs of the computations listed in :data:`INPUTS` (each with the reason).  Every
result must derive from :class:`dfhunt.results.Result` and have

* ``to_dict()`` accepted by ``json.dumps(..., allow_nan=False)``;
* ``to_csv()`` (a ``# units:`` line, a header, one line per row of ``columns()``);
* ``to_pandas()`` (the same table; a one-line ImportError naming ``pip install pandas``
  when pandas is missing);
* a ``repr`` of at most :data:`MAX_REPR_LINES` short lines that prints no array;
* ``plot()`` returning a :class:`dfhunt.plotting.PlotHandle` with 2-D ``axes`` — or a
  documented ``no_plot_reason``.

A new result class found by the rule fails :func:`test_every_result_has_an_example` until
it gets an example in :data:`EXAMPLES` (built by the public functions, cheaply).
"""

from __future__ import annotations

import dataclasses
import functools
import importlib
import json
import pkgutil
import sys
import types

import numpy as np
import pytest

import dfhunt
from dfhunt.results import RecordResult, Result, ResultCollection, describe_setting

#: Public dataclasses with ``to_dict`` that are inputs of a computation, not its result.
INPUTS = {
    "WheelsetParameters": "the parameter set a computation starts from",
    "PolynomialProfile": "a wheel profile, input of every wheelset analysis",
    "ProfileData": "profile points read from a file, input of the geometry",
    "TabulatedProfile": "a tabulated wheel-rail pair, input of the wheelset analyses",
    "DeltaRTable": "a Delta_r(y) table, input of equivalent_conicity",
    "ContactSetup": "the track set-up, input of contact_geometry",
    "CreepModel": "a creep law with its friction coefficient, input of the creep-saturated routes",
    "FleetSettings": "what a fleet's rows depend on besides the profile, input of assess_profile",
    "WearParameters": "the wear of one synthetic wheel, input of the synthetic fleet",
    "ProfileSource": "a profile source read (the profile and the r0, l it implies), input of the analyses",
}
#: Longest repr (lines, characters per line).
MAX_REPR_LINES = 8
MAX_REPR_WIDTH = 120
#: Classes whose repr shows no number with a unit, each with the reason (every other public
#: result, record and input must show at least one, e.g. ``amplitude=0.057 ft``).
DIMENSIONLESS = {
    "ConclusionTable": "a table of the report's conclusions: text and holds/fails flags",
    "BalanceSolution": "the generic engine's loop has no units (units={})",
    "DescribingFunctionCurve": "a describing function N(A) of a generic block: no units",
    "NyquistLoci": "curves of a generic loop (counts only)",
    "OrbitBranch": "a generic ODE's branch: parameter and state have no units",
    "PeriodicOrbit": "a generic ODE's orbit: time has no unit",
    "CreepModel": "a law and a friction coefficient (dimensionless)",
    "FleetSettings": "names (rail, preset, conicity DF), a set-up and the preset's overrides",
}
#: A number followed by a unit (a base unit of the report, EN 15302, SI or the generic engine).
NUMBER_WITH_UNIT = r"\d[)\]]? (1/)?(ft|mm|m|s|lbf|slug|N|kg|Pa|rad|block input)\b"


def public_packages() -> list[str]:
    names = {"dfhunt", "dfhunt.nonlinearities"}
    for info in pkgutil.walk_packages(dfhunt.__path__, prefix="dfhunt."):
        if info.ispkg and not any(part.startswith("_") for part in info.name.split(".")):
            names.add(info.name)
    return sorted(names)


def result_classes(modules) -> dict[str, type]:
    """The rule: public dataclasses with ``to_dict`` that are not inputs, by name."""
    found = {}
    for module in modules:
        for name in getattr(module, "__all__", ()):
            obj = getattr(module, name, None)
            if (isinstance(obj, type) and dataclasses.is_dataclass(obj)
                    and callable(getattr(obj, "to_dict", None)) and name not in INPUTS):
                found[name] = obj
    return found


RESULTS = result_classes(importlib.import_module(p) for p in public_packages())


# -- examples, built by the public functions ------------------------------------------
@functools.cache
def _base():
    from dfhunt.wheelset import get_preset, get_profile

    return get_preset("garg-base"), get_profile("garg-conical-new")


@functools.cache
def _limit_cycles():
    import control

    from dfhunt.engine import find_limit_cycles
    from dfhunt.nonlinearities import saturation

    return find_limit_cycles(control.tf(8, [1, 2, 2, 1]), saturation(1.0),
                             np.geomspace(1e-2, 1e3, 200))


def _hopf(t, x, mu, w=2.0):
    r2 = x[0] ** 2 + x[1] ** 2
    return np.array([(mu - r2) * x[0] - w * x[1], w * x[0] + (mu - r2) * x[1]])


@functools.cache
def _hopf_orbit():
    from dfhunt.engine.periodic import shoot_periodic_orbit

    return shoot_periodic_orbit(_hopf, [0.5, 0.0], np.pi, args=(0.25,))


@functools.cache
def _hopf_branch():
    from dfhunt.engine.periodic import continue_periodic_orbits

    return continue_periodic_orbits(_hopf, _hopf_orbit(), 0.25, stop_parameter=1.0, step=0.2)


@functools.cache
def _hunting():
    from dfhunt.wheelset import hunting_limit_cycles

    return hunting_limit_cycles(*_base(), 183.5)


@functools.cache
def _diagram():
    from dfhunt.wheelset import bifurcation_diagram

    return bifurcation_diagram(*_base(), speeds=[183.5])


@functools.cache
def _orbit():
    from dfhunt.wheelset import periodic_orbit

    return periodic_orbit(*_base(), 183.5, guess=_hunting().cycles[0])


@functools.cache
def _orbits():
    from dfhunt.wheelset.orbits import WheelsetOrbits

    o = _orbit()
    return WheelsetOrbits(orbits=(o,), speed=o.speed, conicity_df="report", failures=(),
                          units=dict(o.units))


@functools.cache
def _accuracy():
    from dfhunt.wheelset import describing_function_accuracy

    return describing_function_accuracy(*_base(), [184.5], variants=("report",))


@functools.cache
def _study():
    from dfhunt.studies import flange_study

    return flange_study(a3_values=[2.5344], variants=["sidf"])


def _spline():
    from dfhunt.geometry import fit_profile_spline

    y = np.linspace(-30, 30, 121)
    return fit_profile_spline(y, 0.01 * y ** 2, lam=1e-6)


def _contact():
    from dfhunt.geometry import ProfileData, contact_geometry

    yw = np.linspace(-70, 60, 261)
    return contact_geometry(ProfileData(yw, 0.05 * yw, "wheel", "cone"), None,
                            np.linspace(-3, 3, 7), knife_edge=True)


def _conicity():
    from dfhunt.geometry import DeltaRTable, equivalent_conicity

    return equivalent_conicity(DeltaRTable.cone(0.1, 5), [1.0, 2.0, 6.0])


def _fit():
    from dfhunt.geometry import fit_profile

    yw = np.linspace(-70, 60, 261)
    return fit_profile(yw, 0.05 * yw, degree=[1, 2, 3])


def _speed_branch():
    from dfhunt.wheelset import orbit_branch

    return orbit_branch(*_base(), (182.0, 184.5), start=_orbit(), max_points=2)


def _simulation():
    from dfhunt.wheelset import simulate

    return simulate(*_base(), 183.5, [0.05, 0.0, 0.0, 0.0], (0.0, 1.0))


def _flange_comparison():
    from dfhunt.studies import compare_flange_branch

    return compare_flange_branch(_study(), 2.5344, [_orbit()])


def _curve():
    from dfhunt.wheelset import critical_speed_curve

    return critical_speed_curve(*_base(), np.linspace(0.005, 0.195, 20))


def _describing_curve():
    from dfhunt.engine import describing_function_curve
    from dfhunt.nonlinearities import backlash

    return describing_function_curve(backlash(1.0), np.linspace(0.6, 5, 30))


def _speed_at_amplitude():
    from dfhunt.wheelset import critical_speed_at_amplitude

    return critical_speed_at_amplitude(*_base(), [0.05, 0.1, 0.15])


def _linear():
    from dfhunt.wheelset import linear_stability

    return linear_stability(_base()[0], 0.05)


def _centre():
    from dfhunt.wheelset import centre_stability

    return centre_stability(*_base(), [100.0, 200.0])


def _balance():
    from dfhunt.engine import DiagonalMap, VectorLoop, balance_at_amplitudes
    from dfhunt.nonlinearities import saturation

    A = np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [0.0, -2.0, -3.0]])   # 1/(s (s+1) (s+2))
    B = np.array([[0.0], [0.0], [1.0]])
    C = np.array([[-1.0, 0.0, 0.0]])
    loop = VectorLoop(lambda p, Y: (A, B * p[:, None, None], C), DiagonalMap([saturation(1.0)]))
    return balance_at_amplitudes(loop, np.array([2.0, 4.0]), np.geomspace(0.1, 1e3, 41))


def _frame_check():
    from dfhunt.geometry import check_frame, get_profile_data

    return check_frame(get_profile_data("s1002"))


@functools.cache
def _family_grid():
    return np.linspace(0.0, 0.185, 201)


def _bifurcation_family():
    from dfhunt.wheelset import bifurcation_family

    params, profile = _base()
    return bifurcation_family(params.sweep(k_psi=[5e4, 1e5]), profile, amplitudes=_family_grid())


def _parameter_study():
    from dfhunt.studies import parameter_study

    params, profile = _base()
    return parameter_study(params, profile, {"k_psi": [5e4, 1e5]}, amplitudes=_family_grid())


def _conclusions():
    from dfhunt.studies import report_conclusions

    return report_conclusions(variants=("sidf",))


def _assessment():
    from dfhunt.studies import assess

    return assess(*_base(), amplitudes=_family_grid())


def _exact_speeds():
    # a softening cubic on a narrow validity: about 17 exact orbits, under two seconds
    from dfhunt.studies import exact_speeds
    from dfhunt.wheelset import PolynomialProfile

    params, _ = _base()
    cubic = PolynomialProfile((0.0, 0.05, 0.0, -1.0), (-0.04, 0.04), "ft", "softening cubic")
    return exact_speeds(params, cubic)


def _fleet():
    # two synthetic worn wheels and a file that is no profile, serially, on a coarse grid
    import tempfile

    from dfhunt.studies import assess_fleet, synthetic_fleet

    with tempfile.TemporaryDirectory(prefix="dfhunt-fleet-example-") as d:
        paths = synthetic_fleet(2, 1, d)
        with open(f"{d}/broken.prw", "w") as fh:
            fh.write("not a profile\n")
        return assess_fleet(paths + [f"{d}/broken.prw"], "uic60", amplitudes=21, workers=1)


def _patches():
    from dfhunt.geometry import contact_patches

    return contact_patches(_contact(), 160e3)


def _pair_creep():
    from dfhunt.geometry import contact_geometry, load_profile, pair_creep_coefficients

    g = contact_geometry(load_profile("worn-high-mileage"), load_profile("uic60"), [0.0])
    return pair_creep_coefficients(g, 160e3)


def _hertz():
    from dfhunt.contact_mechanics import hertz_contact

    return hertz_contact([1.0, 2.0, -1.0], [3.0, 2.0, 1.0], 1e4)


def _vehicle_linear():
    from dfhunt.vehicle import get_vehicle, vehicle_linear_stability

    return vehicle_linear_stability(get_vehicle("cooperrider-dytsi-roll-locked"), 0.1)


def _vehicle_model():
    from dfhunt.vehicle import VehicleHuntingModel, get_vehicle
    from dfhunt.wheelset.profile import PolynomialProfile

    poly = PolynomialProfile((0.0, 0.1, 0.0, 2000.0), (-0.012, 0.012), "m", "poly")
    return VehicleHuntingModel(get_vehicle("cooperrider-dytsi-roll-locked"), poly)


def _vehicle_diagram():
    from dfhunt.vehicle import vehicle_bifurcation_diagram

    return vehicle_bifurcation_diagram(_vehicle_model(), amplitudes=np.linspace(0.0, 0.012, 41))


def _vehicle_study():
    from dfhunt.studies import vehicle_parameter_study

    return vehicle_parameter_study(_vehicle_model(), {"u2": [1.0, 1.1]},
                                   amplitudes=np.linspace(0.0, 0.012, 41))
@functools.cache
def _vehicle_exact():
    from dfhunt.vehicle import vehicle_exact_speeds, wheelset_vehicle
    from dfhunt.wheelset import get_preset, get_profile

    return vehicle_exact_speeds(wheelset_vehicle(get_preset("garg-base")),
                                get_profile("garg-conical-new"), max_points=2)


def _vehicle_simulation():
    from dfhunt.vehicle import get_vehicle, vehicle_simulate
    from dfhunt.wheelset import PolynomialProfile

    prof = PolynomialProfile((0.0, 0.1, 0.0, 2000.0), (-0.012, 0.012), "m")
    return vehicle_simulate(get_vehicle("cooperrider-dytsi"), prof, 50.0, {"y_1": 0.002}, 0.2,
                            samples=51)


def _report():
    from dfhunt.studies import reproduce_report

    return reproduce_report(amplitudes=[0.005, 0.05, 0.1])


def _bifurcation_analysis():
    from dfhunt.studies import bifurcation_analysis
    from dfhunt.wheelset.model import HuntingModel

    return bifurcation_analysis(HuntingModel(*_base()), amplitudes=np.linspace(0.0, 0.18, 61))


def _orbit_analysis():
    from dfhunt.studies import orbit_analysis
    from dfhunt.wheelset.model import HuntingModel

    return orbit_analysis(HuntingModel(*_base()), 150.0, conicity_df="sidf")


EXAMPLES = {
    "BifurcationAnalysis": _bifurcation_analysis,
    "OrbitAnalysis": _orbit_analysis,
    "VehicleLinearStability": _vehicle_linear,
    "VehicleBifurcationDiagram": _vehicle_diagram,
    "VehicleParameterStudy": _vehicle_study,
    "VehicleExactSpeeds": _vehicle_exact,
    "VehicleOrbitBranch": lambda: _vehicle_exact().branch,
    "VehicleOrbit": lambda: _vehicle_exact().branch.orbits[-1],
    "VehicleSimulation": _vehicle_simulation,
    "ReportReproduction": _report,
    "ContactPatches": _patches,
    "PairCreepCoefficients": _pair_creep,
    "HertzContact": _hertz,
    "FleetResult": _fleet,
    "BifurcationFamily": _bifurcation_family,
    "ParameterStudy": _parameter_study,
    "ConclusionTable": _conclusions,
    "StabilityAssessment": _assessment,
    "ExactSpeeds": _exact_speeds,
    "BalanceSolution": _balance,
    "FrameCheck": _frame_check,
    "DescribingFunctionCurve": _describing_curve,
    "LimitCycle": lambda: _limit_cycles()[0],
    "LimitCycles": _limit_cycles,
    "NyquistLoci": lambda: _limit_cycles().loci,
    "PeriodicOrbit": _hopf_orbit,
    "OrbitBranch": _hopf_branch,
    "CriticalSpeedCurve": _curve,
    "LinearStability": _linear,
    "CentreStability": _centre,
    "HuntingCycle": lambda: _hunting()[0],
    "HuntingLimitCycles": _hunting,
    "CriticalSpeedAtAmplitude": _speed_at_amplitude,
    "BifurcationDiagram": _diagram,
    "Fold": lambda: _diagram().folds[0],
    "Simulation": _simulation,
    "WheelsetOrbit": _orbit,
    "WheelsetOrbits": _orbits,
    "SpeedBranch": _speed_branch,
    "DFComparison": _accuracy,
    "DFAccuracyTable": _accuracy,
    "EquivalentConicity": _conicity,
    "ContactGeometry": _contact,
    "ProfileFit": _fit,
    "SplineFit": _spline,
    "FlangeCase": lambda: _study().cases[0],
    "FlangeStudy": _study,
    "FlangeBranchComparison": _flange_comparison,
}


@functools.cache
def example(name):
    return EXAMPLES[name]()


NAMES = sorted(RESULTS)


# -- the rule ----------------------------------------------------------------------------
def test_the_rule_finds_the_results_of_every_layer():
    expected = {  # one per layer, from the list
        "LimitCycles", "PeriodicOrbit", "OrbitBranch", "CriticalSpeedCurve", "BifurcationDiagram",
        "HuntingLimitCycles", "CriticalSpeedAtAmplitude", "WheelsetOrbits", "EquivalentConicity",
        "ContactGeometry", "FlangeStudy",
    }
    assert expected <= set(RESULTS)
    assert not set(INPUTS) & set(RESULTS)


def test_the_rule_catches_a_result_outside_the_machinery():
    @dataclasses.dataclass(frozen=True)
    class Stray:
        x: float

        def to_dict(self):
            return {"x": self.x}

    @dataclasses.dataclass(frozen=True)
    class NoDict:
        x: float

    module = types.SimpleNamespace(__all__=["Stray", "NoDict", "WheelsetParameters"], Stray=Stray,
                                   NoDict=NoDict, WheelsetParameters=Stray)
    found = result_classes([module])
    assert found == {"Stray": Stray}
    assert not issubclass(found["Stray"], Result)  # what test_every_result_derives_from_result flags


def test_every_result_has_an_example():
    missing = sorted(set(RESULTS) - set(EXAMPLES))
    assert missing == [], f"result classes without an example in tests/test_results.py: {missing}"


@pytest.mark.parametrize("name", NAMES)
def test_every_result_derives_from_result(name):
    assert issubclass(RESULTS[name], Result), f"{name} does not derive from dfhunt.results.Result"
    assert isinstance(example(name), RESULTS[name])


# -- the protocol ---------------------------------------------------------------------------
@pytest.mark.parametrize("name", NAMES)
def test_to_dict_is_json(name):
    text = json.dumps(example(name).to_dict(), allow_nan=False)
    assert len(text) > 2


@pytest.mark.parametrize("name", NAMES)
def test_to_csv_is_the_table(name, tmp_path):
    r = example(name)
    cols = r.columns()
    lengths = {len(v) for v in cols.values()}
    assert len(lengths) == 1, f"{name}.columns() has columns of lengths {lengths}"
    text = r.to_csv()
    lines = text.splitlines()
    assert lines[0].startswith("# units: ")
    n_cols = sum(2 if np.iscomplexobj(v) else 1 for v in cols.values())
    assert len(lines[1].split(",")) == n_cols
    assert len(lines) == 2 + lengths.pop()
    path = tmp_path / "r.csv"
    assert r.to_csv(path) == text and path.read_text() == text
    assert r.to_csv(path) == text and path.read_text() == text  # replaced, as pandas does
    with pytest.raises(FileExistsError):
        r.to_csv(path, overwrite=False)


@pytest.mark.parametrize("name", NAMES)
def test_to_pandas_is_the_same_table(name):
    pd = pytest.importorskip("pandas")
    r = example(name)
    frame = r.to_pandas()
    cols = r.columns()
    assert isinstance(frame, pd.DataFrame)
    assert list(frame.columns) == list(cols)
    assert len(frame) == len(next(iter(cols.values())))
    assert frame.attrs["units"] == r.column_units() and frame.attrs["result"] == type(r).__name__
    for k, v in cols.items():
        if np.asarray(v).dtype.kind in "fc":
            np.testing.assert_array_equal(frame[k].to_numpy(), v)


@pytest.mark.parametrize("name", ["CriticalSpeedCurve", "LimitCycle", "OrbitBranch", "FlangeStudy"])
def test_to_pandas_without_pandas_says_how_to_get_it(name, monkeypatch):
    r = example(name)
    monkeypatch.setitem(sys.modules, "pandas", None)
    with pytest.raises(ImportError, match="pip install pandas") as info:
        r.to_pandas()
    assert "\n" not in str(info.value) and name in str(info.value)
    assert r.to_csv().startswith("# units:")  # everything else works without pandas


def _input_examples():
    from dfhunt.geometry import ContactSetup, DeltaRTable, TabulatedProfile, get_profile_data
    from dfhunt.geometry.sources import profile_source
    from dfhunt.studies import WearParameters, fleet_settings
    from dfhunt.wheelset.creep import creep_model

    params, profile = _base()
    y = np.linspace(-0.185, 0.185, 201)           # a 201-point table: its repr is still short
    return {
        "WheelsetParameters": lambda: params,
        "PolynomialProfile": lambda: profile,
        "ProfileData": lambda: get_profile_data("s1002"),
        "TabulatedProfile": lambda: TabulatedProfile(y, profile.delta_r(y), name="garg tab",
                                                     length_unit="ft"),
        "DeltaRTable": lambda: DeltaRTable.cone(0.1, 5),
        "ContactSetup": ContactSetup,
        "CreepModel": lambda: creep_model("she:0.3"),
        "FleetSettings": lambda: fleet_settings("uic60"),
        "WearParameters": lambda: WearParameters(hollow_depth=1.0, hollow_width=30.0),
        "ProfileSource": lambda: profile_source("wheel=s1002,rail=uic60"),
    }


def every_public_example(name):
    return _input_examples()[name]() if name in INPUTS else example(name)


def test_every_input_has_an_example():
    assert set(_input_examples()) == set(INPUTS)


@pytest.mark.parametrize("name", NAMES + sorted(INPUTS))
def test_repr_is_short_and_shows_numbers_with_units(name):
    import re

    r = every_public_example(name)
    text = repr(r)
    lines = text.splitlines()
    assert 1 <= len(lines) <= MAX_REPR_LINES, text
    assert max(len(line) for line in lines) <= MAX_REPR_WIDTH, text
    assert "array(" not in text and "\n       " not in text, text  # no numpy array dump
    assert type(r).__name__ in lines[0]
    assert not re.fullmatch(r"\w+\(\)", text) and re.search(r"\d", text), text   # never empty
    if name not in DIMENSIONLESS:
        assert re.search(NUMBER_WITH_UNIT, text), text


def test_dimensionless_classes_are_public_and_unitless():
    assert set(DIMENSIONLESS) <= set(RESULTS) | set(INPUTS)


@pytest.mark.parametrize("name", NAMES)
def test_plot_returns_the_one_handle_with_2d_axes(name):
    import matplotlib.pyplot as plt

    from dfhunt.plotting import PlotHandle

    cls, r = RESULTS[name], example(name)
    if cls.no_plot_reason is not None:
        assert isinstance(cls.no_plot_reason, str) and len(cls.no_plot_reason) > 20
        assert not hasattr(cls, "plot"), f"{name} has plot() and a no_plot_reason"
        return
    h = r.plot()
    try:
        assert isinstance(h, PlotHandle)
        assert h.axes.ndim == 2 and h.axes.size >= 1 and h.lines.shape == h.axes.shape
        assert h.figure is h.axes[0, 0].figure
        for idx in np.ndindex(h.axes.shape):
            assert all(a.axes is h.axes[idx] for a in h.lines[idx] if a.axes is not None)
    finally:
        plt.close("all")


# -- the machinery itself ---------------------------------------------------------------------
def test_collections_are_sequences_of_their_records_with_array_columns():
    r = _limit_cycles()
    assert isinstance(r, ResultCollection) and len(r) == 1 and list(r) == [r[0]]
    assert r.amplitude.dtype == float and r.stable.dtype == bool and r.gain.dtype == complex
    np.testing.assert_array_equal(r.amplitude, [c.amplitude for c in r.cycles])
    with pytest.raises(AttributeError, match="no_such_column"):
        r.no_such_column  # noqa: B018
    empty = dataclasses.replace(r, cycles=())
    assert len(empty) == 0 and empty.stable.dtype == bool and empty.gain.dtype == complex
    assert empty.amplitude.shape == (0,) and empty.to_csv().count("\n") == 2


def test_a_record_is_a_one_row_table_of_its_scalar_fields():
    c = _limit_cycles()[0]
    assert isinstance(c, RecordResult)
    cols = c.columns()
    assert list(cols) == ["amplitude", "frequency", "stable", "residual", "loeb", "gain",
                          "plant_response"]
    header = c.to_csv().splitlines()[1].split(",")
    assert header[-4:] == ["gain_real", "gain_imag", "plant_response_real", "plant_response_imag"]
    fc = _study().cases[0]
    assert "curve" not in fc.columns() and "diagram" not in fc.columns()


def test_repr_shows_the_setting_and_the_shape_not_the_numbers():
    from dfhunt.wheelset import critical_speed_curve

    params, profile = _base()
    Y = np.linspace(0.0, 0.185, 2001)
    c = critical_speed_curve(params, profile, Y)
    text = repr(c)
    assert text.splitlines()[0] == "CriticalSpeedCurve (garg-base / garg-conical-new): 2001 rows x 22 columns"
    assert f"{c.V_cr[1000]:.6g}" not in text and len(text) < 1000


def test_setting_names_preset_profile_and_flange():
    from dfhunt.wheelset import critical_speed_curve, flange_contact

    params, profile = _base()
    fl = flange_contact(0.1, 2e5, params=params)
    c = critical_speed_curve(params, profile, [0.05], lateral_blocks=[fl])
    assert c.setting == "garg-base / garg-conical-new / flange: clearance 0.1 ft, k_f 200000 lbf/ft"
    assert describe_setting() == "" and _limit_cycles().setting == ""
    series = flange_contact(0.1, 2e5, 1e6, params=params)
    assert describe_setting(blocks=[series]).endswith(", in series with 1e+06 lbf/ft")
    assert describe_setting(blocks=[np.tanh]) == "tanh"


def test_a_tuple_of_records_prints_its_numbers_with_units():
    # bifurcation_diagram(...).folds and .cycles print each record on one line with units (issue 23)
    from dfhunt.results import Records
    from dfhunt.wheelset import bifurcation_diagram, get_preset, get_profile, hunting_limit_cycles

    p, prof = get_preset("garg-base"), get_profile("garg-conical-new")
    d = bifurcation_diagram(p, prof)
    assert isinstance(d.folds, Records) and d.folds == tuple(d.folds)
    f = d.folds[0]
    text = repr(d.folds)
    assert text.startswith("(Fold(amplitude=") and text.endswith(",)") and "\n" not in text
    assert f"speed={f.speed:.6g} ft/s" in text and f"amplitude={f.amplitude:.6g} ft" in text
    assert "resolved=None" not in text  # an unchecked fold says nothing of its resolution
    h = hunting_limit_cycles(p, prof, 183.0)
    lines = repr(h.cycles).splitlines()
    assert len(lines) == len(h.cycles) == 2 and all(len(ln) <= 101 for ln in lines)
    assert f"amplitude={h.cycles[0].amplitude:.6g} ft" in lines[0]
    assert f"centre_critical_speed={h.centre_critical_speed:.6g} ft/s" in repr(h)


def test_the_speed_fields_are_declared_once():
    """The eight speed fields of a diagram are SpeedFields' (one declaration); every result that
    reports them derives from it and keeps its table's order (a vehicle's name first)."""
    from dfhunt.results import SPEED_KEYS, SpeedFields
    from dfhunt.wheelset.diagram import ROW_KEYS, DiagramSpeeds

    assert ROW_KEYS == SPEED_KEYS == tuple(f.name for f in dataclasses.fields(SpeedFields))
    assert issubclass(DiagramSpeeds, SpeedFields)
    for name in ("FleetResult", "ParameterStudy", "VehicleParameterStudy", "ExactSpeeds",
                 "VehicleExactSpeeds"):
        cls = RESULTS[name]
        assert issubclass(cls, SpeedFields), name
        assert not set(cls.__dict__.get("__annotations__", {})) & set(SPEED_KEYS), name
        row = example(name).speed_row()
        assert list(row) == list(SPEED_KEYS)
        assert all(k in example(name).columns() for k in SPEED_KEYS), name
    v = example("VehicleExactSpeeds")
    assert list(v.to_dict())[:2] == ["vehicle", "hopf_speed"] and list(v.columns())[:2] == ["vehicle", "hopf_speed"]
    units = SpeedFields.speed_units("ft", "s")
    assert list(units) == list(SPEED_KEYS) and units["fold_amplitude"] == "ft" and units["lowest_speed"] == "ft/s"
