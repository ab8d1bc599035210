"""The vehicle's harmonic balance against independent numbers: the single wheelset's closed-form
diagram (report Section 3 quartic), a bogie whose frame is held still (two wheelsets on their
primary suspension), the linear critical speed at Y_1 -> 0 and the flat V(Y) of a cone."""

import dataclasses

import numpy as np
import pytest

from dfhunt.units import SI
from dfhunt.vehicle import (VehicleHuntingModel, get_vehicle, vehicle_bifurcation_diagram,
                            vehicle_linear_stability, wheelset_vehicle)
from dfhunt.wheelset import WheelsetParameters, get_preset, get_profile
from dfhunt.wheelset.bifurcation import bifurcation_diagram
from dfhunt.wheelset.flange import flange_contact
from dfhunt.wheelset.profile import PolynomialProfile
from dfhunt.wheelset.quasilinear import QuasiLinearWheelset

POLY = PolynomialProfile((0.0, 0.1, 0.0, 2000.0), (-0.012, 0.012), "m", "poly")
FLATTER = PolynomialProfile((0.0, 0.06, 0.0, 1500.0), (-0.012, 0.012), "m", "flatter")
GRID = np.linspace(0.0, 0.012, 241)


def _same_diagram(vd, wd, rtol=1e-9):
    assert np.array_equal(vd.valid, wd.valid)
    ok = wd.valid
    np.testing.assert_allclose(vd.speed[ok], wd.speed[ok], rtol=rtol, atol=0)
    np.testing.assert_allclose(vd.frequency[ok], wd.frequency[ok], rtol=rtol, atol=0)
    assert np.array_equal(vd.stable, wd.stable)
    assert vd.hopf_kind == wd.hopf_kind
    assert vd.hopf_speed == pytest.approx(wd.hopf_speed, rel=rtol)
    assert [f.kind for f in vd.folds] == [f.kind for f in wd.folds]
    for a, b in zip(vd.folds, wd.folds):
        assert a.speed == pytest.approx(b.speed, rel=rtol)
        assert a.amplitude == pytest.approx(b.amplitude, rel=1e-6)  # a fold's amplitude is flat
    assert vd.lowest_speed == pytest.approx(wd.lowest_speed, rel=rtol)


@pytest.mark.parametrize("flange", [False, True])
def test_one_wheelset_vehicle_gives_the_wheelset_diagram(flange):
    """(a) The one-wheelset vehicle's balance is the report's closed-form diagram, to 1e-9."""
    p, prof = get_preset("garg-base"), get_profile("garg-conical-new")
    blocks = (flange_contact(0.03, 2e5, params=p),) if flange else ()
    Y = np.linspace(0.0, prof.max_amplitude, 371)
    wd = bifurcation_diagram(p, prof, amplitudes=Y, lateral_blocks=blocks)
    vd = vehicle_bifurcation_diagram(wheelset_vehicle(p), prof, amplitudes=Y, lateral_blocks=blocks)
    assert wd.method == "closed-form"
    _same_diagram(vd, wd)
    assert vd.units["speed"] == "ft/s" and vd.vehicle.coordinates == ("y_1", "psi_1")
    np.testing.assert_allclose(vd.coordinate_amplitude("y_1"), Y)


def _alone(P):
    """A wheelset of the held bogie: primary suspension to ground, k_y = 2 k1, k_psi = 2 k2 s1^2."""
    return WheelsetParameters(m=P["m_w"], C=P["I_wz"], k_y=2 * P["k1"], k_psi=2 * P["k2"] * P["s1"] ** 2,
                              f_L=P["f22"], f_T=P["f11"], r0=P["r0"], l=P["l"], W=P["W"], units=SI,
                              name="wheelset alone")


def _held(vehicle, swap=False):
    frame = dataclasses.replace(vehicle.bodies[0], locked=("y", "psi", "phi"))
    ws = vehicle.wheelsets[::-1] if swap else vehicle.wheelsets
    return dataclasses.replace(vehicle, bodies=(frame,), wheelsets=ws)


@pytest.mark.parametrize("swap", [False, True])
def test_held_frame_splits_into_two_wheelsets(swap):
    """(b) Frame held: the leading wheelset follows the single wheelset's V(Y) (its own profile),
    the other stays at rest.  Listed the other way round, the other wheelset leads."""
    bogie = get_vehicle("cooperrider-dytsi")
    held = _held(bogie, swap)
    lead = held.wheelsets[0].name
    assert held.coordinates == ((f"y_{lead}", f"psi_{lead}") + tuple(
        c for c in ("y_1", "psi_1", "y_2", "psi_2") if not c.endswith(lead)))
    # the leading wheelset gets the profile of the lower critical speed, the other a flatter one
    vd = vehicle_bifurcation_diagram(VehicleHuntingModel(held, (POLY, FLATTER)), amplitudes=GRID)
    wd = bifurcation_diagram(_alone(bogie.parameters), POLY, amplitudes=GRID)
    _same_diagram(vd, wd)
    other = held.wheelsets[1].name
    assert np.nanmax(vd.coordinate_amplitude(f"y_{other}")) == 0.0


@pytest.mark.parametrize("name", ["cooperrider-dytsi", "cooperrider-dytsi-roll-locked"])
@pytest.mark.parametrize("flange", [False, True])
def test_zero_amplitude_is_the_linear_critical_speed(name, flange):
    """(c) Y_1 -> 0: the Hopf point is the profile-linearised vehicle's critical speed."""
    bogie = get_vehicle(name)
    blocks = (flange_contact(0.0091, 1.4656e7, params=_alone(bogie.parameters)),) if flange else ()
    lin = vehicle_linear_stability(bogie, profile=POLY, lateral_blocks=blocks)
    d = vehicle_bifurcation_diagram(bogie, POLY, lateral_blocks=blocks, amplitudes=GRID)
    assert d.hopf_speed == pytest.approx(lin.critical_speed, rel=1e-9)
    assert d.hopf_frequency == pytest.approx(lin.oscillation_frequency, rel=1e-9)
    shape = np.array([lin.mode_shape[q] for q in bogie.coordinates])
    np.testing.assert_allclose(d.mode[0], shape, rtol=1e-6, atol=1e-9)


@pytest.mark.parametrize("name", ["cooperrider-dytsi", "cooperrider-dytsi-roll-locked"])
def test_cone_gives_a_flat_branch_at_the_linear_speed(name):
    """(d) On a cone (constant conicity 0.1 and constant gravitational stiffnesses, so every
    describing function is its centred value) V(Y) is flat at the cone's linear critical speed,
    with the same mode shape at every amplitude.  The cone profile's yaw stiffness is
    ``K_a = W l alpha``, which the report's Section 3 cone (``K_a = 0``) leaves out."""
    bogie = get_vehicle(name)
    cone = PolynomialProfile.cone(0.1, max_amplitude=0.01, length_unit="m")
    lin = vehicle_linear_stability(bogie, profile=cone)
    P = bogie.parameters
    assert lin.yaw_stiffness == pytest.approx((P["W"] * P["l"] * 0.1,) * 2, rel=1e-12)
    d = vehicle_bifurcation_diagram(bogie, cone, amplitudes=np.linspace(0.0, 0.01, 51))
    assert d.valid.all()
    np.testing.assert_allclose(d.speed, lin.critical_speed, rtol=1e-9)
    np.testing.assert_allclose(d.frequency, lin.oscillation_frequency, rtol=1e-9)
    np.testing.assert_allclose(np.abs(d.mode - d.mode[0]), 0.0, atol=1e-7)


def test_every_wheelset_at_its_own_amplitude():
    """The model's state matrix at (Y_1, Y_2) is the vehicle's at each wheelset's own DFs (those of
    the single wheelset's quasi-linear model)."""
    bogie = get_vehicle("cooperrider-dytsi")
    fl = flange_contact(0.0091, 1.4656e7, params=_alone(bogie.parameters))
    m = VehicleHuntingModel(bogie, (POLY, FLATTER), lateral_blocks=((fl,), ()))
    Y = np.array([[0.003, 0.011], [0.0095, 0.002]])
    q1 = QuasiLinearWheelset(_alone(bogie.parameters), POLY, lateral_blocks=(fl,))
    q2 = QuasiLinearWheelset(_alone(bogie.parameters), FLATTER)
    gains = [np.stack([q1.conicity(Y[:, 0]), q2.conicity(Y[:, 1])], -1),
             np.stack([q1.lateral_stiffness(Y[:, 0]), q2.lateral_stiffness(Y[:, 1])], -1),
             np.stack([q1.yaw_stiffness(Y[:, 0]), q2.yaw_stiffness(Y[:, 1])], -1)]
    np.testing.assert_array_equal(m.state_matrix(50.0, Y), bogie.state_matrix(50.0, *gains))
    assert m.state_matrix([40.0, 60.0], Y).shape == (2, 14, 14)
    assert m.characteristic_polynomial(50.0, Y).shape == (2, 15)


def test_model_checks_and_protocol():
    from dfhunt.wheelset.vehicle import VehicleModel

    bogie = get_vehicle("cooperrider-dytsi")
    m = VehicleHuntingModel(bogie, POLY)
    assert isinstance(m, VehicleModel)
    assert m.profiles == (POLY, POLY) and m.lateral_blocks == ((), ())
    assert m.input_names[:4] == ("delta_r_half_1", "F_g_1", "M_N_1", "F_flange_1")
    assert m.replace(k1=2e6).vehicle.parameters["k1"] == 2e6
    assert "cooperrider-dytsi" in repr(m) and "m/s" in repr(m)
    with pytest.raises(ValueError, match="to_length_unit"):
        VehicleHuntingModel(bogie, get_profile("garg-conical-new"))
    with pytest.raises(ValueError, match="one per wheelset"):
        VehicleHuntingModel(bogie, (POLY, POLY, POLY))
    assert VehicleHuntingModel(bogie, POLY, creep="she:0.3").creep.label == "she:0.3"
    with pytest.raises(ValueError, match="creep"):
        VehicleHuntingModel(bogie, POLY, creep="no-such-law:0.3")
    with pytest.raises(ValueError, match="MIMO"):
        vehicle_bifurcation_diagram(bogie, POLY, method="nyquist")
    with pytest.raises(ValueError, match="quartic"):
        vehicle_bifurcation_diagram(bogie, POLY, method="closed-form")
    with pytest.raises(ValueError, match="validity interval"):
        vehicle_bifurcation_diagram(bogie, POLY, amplitudes=np.linspace(0.0, 0.013, 11))
    with pytest.raises(ValueError, match="starting at 0"):
        vehicle_bifurcation_diagram(bogie, POLY, amplitudes=np.linspace(0.001, 0.01, 11))
    # the equations' Jacobian at the centre is the DF model's A(V, 0): the describing functions at
    # zero amplitude are the profile's linearisation (another assembly of the same terms)
    fl = flange_contact(0.0091, 1.4656e7, params=_alone(bogie.parameters))
    mf = VehicleHuntingModel(bogie, POLY, (fl,))
    J = mf.equations().jacobian(0.0, np.zeros(bogie.order), 50.0)
    np.testing.assert_allclose(J, mf.state_matrix(50.0, 0.0), rtol=1e-12, atol=1e-9)


def test_diagram_result_protocol():
    bogie = get_vehicle("cooperrider-dytsi")
    d = vehicle_bifurcation_diagram(bogie, POLY, amplitudes=np.linspace(0.0, 0.012, 121))
    cols = d.columns()
    assert {"amplitude_y_1", "amplitude_y_2", "amplitude_y_f", "phase_psi_f"} <= set(cols)
    assert d.column_units()["amplitude_y_f"] == "m" and d.column_units()["amplitude_psi_1"] == "rad"
    data = d.to_dict()
    assert data["vehicle"] == "cooperrider-dytsi" and data["hopf_kind"] == d.hopf_kind
    assert d.to_csv().startswith("# units:")
    assert "vehicle=cooperrider-dytsi" in repr(d)
    # every wheelset's amplitude inside the profile's validity on the valid rows
    assert np.all(d.coordinate_amplitude("y_2")[d.valid] <= 0.012)


def test_cycles_are_fixed_points_of_the_quasi_linear_eigenproblem(rows_solve_the_eigenproblem):
    """At every valid row, the quasi-linear bogie at the wheelsets' own amplitudes has the
    eigenvalue j omega (eigenvalues, an independent route), and its eigenvector gives back the
    amplitude ratios Y_2 / Y_1 of the row."""
    bogie = get_vehicle("cooperrider-dytsi")
    fl = flange_contact(0.0091, 1.4656e7, params=_alone(bogie.parameters))
    d = vehicle_bifurcation_diagram(bogie, POLY, lateral_blocks=(fl,), amplitudes=GRID)
    rows = np.flatnonzero(d.valid)[1::20]
    rows_solve_the_eigenproblem(d, rows)


def test_vehicle_study_members_against_the_linear_route():
    """Every member's Hopf speed is the linear critical speed of the bogie with that wheelbase
    (eigenvalue bracketing, another route than the balance's Newton); u2 = 1.074 m is the preset."""
    from dfhunt.studies import vehicle_parameter_study

    bogie = get_vehicle("cooperrider-dytsi")
    st = vehicle_parameter_study(VehicleHuntingModel(bogie, POLY), {"u2": [0.9, 1.074, 1.25]},
                                 amplitudes=GRID)
    for u2, v in zip(st.values["u2"], st.hopf_speed):
        lin = vehicle_linear_stability(bogie.replace(u2=float(u2)), profile=POLY)
        assert v == pytest.approx(lin.critical_speed, rel=1e-9)
    base = vehicle_bifurcation_diagram(bogie, POLY, amplitudes=GRID)
    assert st.lowest_speed[1] == base.lowest_speed and st.units["u2"] == "m"
    assert list(st.columns())[:2] == ["u2", "hopf_speed"]
    with pytest.raises(ValueError, match="no parameter 'k_y'"):
        vehicle_parameter_study(VehicleHuntingModel(bogie, POLY), {"k_y": [1.0]})


from hypothesis import given, settings, strategies as st  # noqa: E402


@settings(max_examples=8, deadline=None)
@given(alpha=st.floats(0.03, 0.4), k1=st.floats(5e5, 5e6), roll=st.booleans())
def test_cone_branch_is_flat_for_any_bogie(alpha, k1, roll):
    """Property: on any cone the branch is flat at the linear route's speed (Newton from the Hopf
    start converges, whatever the conicity and the primary stiffness)."""
    bogie = get_vehicle("cooperrider-dytsi-roll-locked" if roll else "cooperrider-dytsi").replace(k1=k1)
    cone = PolynomialProfile.cone(alpha, max_amplitude=0.01, length_unit="m")
    lin = vehicle_linear_stability(bogie, profile=cone)
    d = vehicle_bifurcation_diagram(bogie, cone, amplitudes=np.linspace(0.0, 0.01, 11))
    # a row is invalid only where a wheelset leaves the validity (the trailing one may move more)
    ratio = max(abs(lin.mode_shape["y_2"]), 1.0)
    np.testing.assert_array_equal(d.valid, d.amplitude * ratio <= 0.01 * (1 + 1e-9))
    np.testing.assert_allclose(d.speed[d.valid], lin.critical_speed, rtol=1e-9)


def test_a_cycle_is_unstable_where_another_mode_is():
    """Frame held: wheelset 1 on a profile whose conicity falls with amplitude (V(Y) rises: a
    supercritical branch), wheelset 2 at rest on a cone-like profile of a slightly higher linear
    speed V_2 (the single wheelset's closed form).  Above V_2 the resting wheelset is linearly
    unstable, so the rising branch's cycles are unstable there, with the reason; below, stable."""
    from dfhunt.vehicle._diagram import OTHER_MODE_REASON

    bogie = get_vehicle("cooperrider-dytsi")
    falling = PolynomialProfile((0.0, 0.1, 0.0, -300.0), (-0.012, 0.012), "m", "falling")
    second = PolynomialProfile((0.0, 0.095, 0.0, 0.0), (-0.012, 0.012), "m", "second")
    alone = _alone(bogie.parameters)
    V2 = bifurcation_diagram(alone, second, amplitudes=GRID).hopf_speed
    d = vehicle_bifurcation_diagram(VehicleHuntingModel(_held(bogie), (falling, second)), amplitudes=GRID)
    wd = bifurcation_diagram(alone, falling, amplitudes=GRID)
    np.testing.assert_allclose(d.speed[d.valid], wd.speed[d.valid], rtol=1e-9)
    assert d.hopf_kind == "supercritical" and d.hopf_speed < V2 < np.nanmax(d.speed)
    above = d.valid & (d.speed > V2 * (1 + 1e-6))
    below = d.valid & (d.speed < V2 * (1 - 1e-6))
    assert above.any() and below[1:].any()
    assert np.all(~d.stable[above]) and np.all(d.reason[above] == OTHER_MODE_REASON)
    assert np.all(d.stable[below][1:]) and np.all(wd.stable[below][1:])
