"""The resolved hunting model: checked once, passed down, and a second route to the same numbers.

Expected values come from independent routes: the protocol's characteristic polynomial
against ``numpy.poly`` of the state matrix's eigenvalues, its state matrix against the
plant's, the model's diagram against the former entry points (which build the model) and a
single model as a family of shape ``()`` against the scalar diagram.
"""

import math
import sys

import numpy as np
import pytest

import dfhunt.wheelset.creep._laws as creep_module
from dfhunt.studies import assess
from dfhunt.studies.checks import linear_routes_check
from dfhunt.wheelset import (
    DiagramSpeeds,
    HuntingModel,
    PolynomialProfile,
    VehicleModel,
    as_hunting_model,
    bifurcation_diagram,
    bifurcation_family,
    get_preset,
    get_profile,
    highest_speed,
    model_diagram,
)
from dfhunt.wheelset.creep import LINEAR_CREEP, CreepModel
from dfhunt.wheelset.plant import Wheelset

BASE = get_preset("garg-base")
CONICAL = get_profile("garg-conical-new")
GRID = np.linspace(0.0, CONICAL.max_amplitude, 201)


def test_the_wheelset_model_satisfies_the_vehicle_protocol():
    m = HuntingModel(BASE, CONICAL)
    assert isinstance(m, VehicleModel)
    assert (m.order, m.wheelsets) == (4, 1)
    assert len(m.state_names) == m.order and m.output_names == ("y", "psi")
    A = m.state_matrix(150.0, 0.05)
    q = m.quasilinear()
    ref = Wheelset(BASE).state_matrix(150.0, q.conicity(0.05), q.lateral_stiffness(0.05), q.yaw_stiffness(0.05))
    assert np.array_equal(A, ref)
    # the closed quartic against the polynomial of the eigenvalues (an independent route)
    coeffs = np.array([float(c) for c in m.characteristic_polynomial(150.0, 0.05)])
    assert coeffs.size == m.order + 1 and coeffs[0] == 1.0
    np.testing.assert_allclose(coeffs, np.real(np.poly(np.linalg.eigvals(A))), rtol=1e-9)
    eq = m.equations()
    assert eq.creep is m.creep and callable(eq.rhs) and callable(eq.jacobian)


def test_linear_creep_is_one_creep_model_and_specs_resolve_at_construction():
    m = HuntingModel(BASE, CONICAL)
    assert isinstance(m.creep, CreepModel) and m.creep.is_linear
    assert m.creep.to_dict() == LINEAR_CREEP.to_dict()
    s = HuntingModel(BASE, CONICAL, creep="she:0.3")
    assert isinstance(s.creep, CreepModel) and not s.creep.is_linear and s.creep.mu == 0.3
    assert m.conicity_df.name == "report" and m.with_conicity_df("sidf").conicity_df.name == "sidf"
    assert m.with_conicity_df("report") is m


@pytest.mark.parametrize("kwargs, error, match", [
    ({"profile": CONICAL.to_length_unit("m")}, ValueError, "profile length unit 'm' differs"),
    ({"profile": "garg-conical-new"}, TypeError, "must be a wheel-rail profile"),
    ({"creep": "she:abc"}, ValueError, "not a friction coefficient"),
    ({"conicity_df": "kb"}, ValueError, "unknown conicity_df 'kb'"),
    ({"params": {"m": 1.0}}, TypeError, "must be a WheelsetParameters"),
])
def test_an_invalid_model_is_refused_at_construction(kwargs, error, match):
    args = {"params": BASE, "profile": CONICAL, **kwargs}
    with pytest.raises(error, match=match):
        HuntingModel(**args)


def test_a_model_with_its_parts_given_again_is_refused():
    m = HuntingModel(BASE, CONICAL)
    with pytest.raises(ValueError, match="either a HuntingModel or params with creep"):
        as_hunting_model(m, creep="she:0.3", what="assess")
    with pytest.raises(ValueError, match="profile"):
        bifurcation_diagram(m, CONICAL)
    assert as_hunting_model(m) is m


def test_the_missing_validity_is_refused_once_with_what_needs_it():
    m = HuntingModel(BASE, PolynomialProfile.cone(0.05))
    with pytest.raises(ValueError, match=r"^the assessment needs .* \(CLI: --max-amplitude\)\.$"):
        assess(m)


def test_assess_of_a_built_model_resolves_nothing_again(monkeypatch):
    """``creep_model`` is never called below a built model, and the linear check runs once."""
    m = HuntingModel(BASE, CONICAL)
    calls = []
    real = creep_module.creep_model

    def counting(*args, **kwargs):
        calls.append(args)
        return real(*args, **kwargs)

    for mod in list(sys.modules.values()):  # every module that bound the name
        if getattr(mod, "__name__", "").startswith("dfhunt") and getattr(mod, "creep_model", None) is real:
            monkeypatch.setattr(mod, "creep_model", counting)
    first = linear_routes_check(m)
    a = assess(m, amplitudes=GRID)
    assert calls == []
    assert a.model is m and a.creep is m.creep and a.params is BASE and a.profile is CONICAL
    assert m.cached("linear_routes_check", lambda: None) == first
    # the convenience signature gives the same numbers
    b = assess(BASE, CONICAL, amplitudes=GRID)
    assert a.to_dict() == b.to_dict()


def test_rigid_track_is_the_model_itself_when_already_rigid():
    m = HuntingModel(BASE, CONICAL)
    r = m.rigid_track()
    assert math.isinf(r.params.k_track) and r.rigid_track() is r and m.rigid_track() is r
    assert r.creep is m.creep and r.conicity_df is m.conicity_df
    assert not math.isinf(m.params.k_track)


def test_diagram_method_is_chosen_in_one_place():
    assert HuntingModel(BASE, CONICAL).diagram_method() == "closed-form"
    s = HuntingModel(BASE, CONICAL, creep="she:0.3")
    assert s.diagram_method() == "harmonic-balance"
    with pytest.raises(ValueError, match="cannot include creep saturation"):
        s.diagram_method("closed-form")


@pytest.mark.parametrize("variant", ["report", "sidf"])
def test_a_single_model_is_a_family_of_shape_empty(variant):
    m = HuntingModel(BASE, CONICAL, conicity_df=variant)
    fam = bifurcation_family(m, amplitudes=GRID)
    d = bifurcation_diagram(m, amplitudes=GRID)
    one = fam.member(())
    assert fam.shape == ()
    for name in ("speed", "frequency", "stable", "branch", "valid"):
        assert np.array_equal(getattr(one, name), getattr(d, name), equal_nan=name in ("speed", "frequency"))
    assert one.folds == d.folds and one.speeds == d.speeds
    assert model_diagram(m, GRID).speeds == d.speeds
    # the family's fold speed is the single diagram's highest speed, one rule
    assert (float(fam.fold_speed), float(fam.fold_amplitude)) == highest_speed(d)[:2]


def test_the_speeds_record_of_a_family_holds_its_members():
    fam = bifurcation_family(BASE.sweep(k_psi=[5e4, 1e5, 5e5]), CONICAL, amplitudes=GRID)
    s = fam.speeds
    assert isinstance(s, DiagramSpeeds) and s.fold_speed.shape == (3,)
    for i in range(3):
        d = bifurcation_diagram(BASE.replace(k_psi=[5e4, 1e5, 5e5][i]), CONICAL, amplitudes=GRID)
        assert s[i] == d.speeds
        assert s[i].row() == {k: getattr(d.speeds, k) for k in s[i].row()}
    # a fold is where dV/dY = 0: the refined speed is the largest on the grid around it
    d = fam.member(1)
    f = [x for x in d.folds if x.kind == "maximum"][0]
    assert d.speeds.fold_at == "fold" and d.speeds.fold_speed == f.speed
    assert f.speed >= np.nanmax(d.speed) * (1 - 1e-12)
    stacked = DiagramSpeeds.stack([s[i] for i in range(3)], (3,))
    assert stacked == s
