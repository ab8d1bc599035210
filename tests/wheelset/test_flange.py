"""Flange contact (issue 7), closed-form route: the deadband spring's DF in the report's scheme."""

import math

import numpy as np
import pytest

from dfhunt.cli import main
from dfhunt.wheelset.closed_form import critical_speed_curve
from dfhunt.wheelset.flange import flange_contact
from dfhunt.wheelset.linear import spectral_abscissa
from dfhunt.wheelset.parameters import get_preset
from dfhunt.wheelset.profile import PolynomialProfile

DELTA, KF = 0.03, 2e5


def gelb_dead_zone(A, delta, k):
    """Gelb & Vander Velde: N = k [1 - (2/pi)(asin(d/A) + (d/A) sqrt(1 - (d/A)^2))] for A > d."""
    A = np.asarray(A, dtype=float)
    r = np.minimum(delta / np.maximum(A, delta), 1.0)
    return np.where(A > delta, k * (1 - 2 / math.pi * (np.arcsin(r) + r * np.sqrt(1 - r**2))), 0.0)


@pytest.fixture
def cubic():
    return PolynomialProfile((0.0, 0.05, 0.0, 2.5344), name="poly:0,0.05,0,2.5344")


def test_flange_df_is_the_dead_zone_closed_form():
    fl = flange_contact(DELTA, KF)
    Y = np.linspace(0.0, 0.3, 301)
    np.testing.assert_allclose(fl.describing_function(Y).real, gelb_dead_zone(Y, DELTA, KF),
                               rtol=1e-12, atol=1e-9)
    fs = flange_contact(DELTA, KF, 1e6)
    np.testing.assert_allclose(fs.describing_function(Y).real, gelb_dead_zone(Y, DELTA, KF * 1e6 / (KF + 1e6)),
                               rtol=1e-12, atol=1e-9)


def test_curve_with_flange(cubic):
    p = get_preset("law-brand")
    Y = np.linspace(0.005, 0.2, 40)
    free = critical_speed_curve(p, cubic, Y)
    fl = flange_contact(DELTA, KF, params=p)
    with_fl = critical_speed_curve(p, cubic, Y, lateral_blocks=[fl])
    inside = Y <= DELTA + 1e-12
    np.testing.assert_array_equal(with_fl.V_cr[inside], free.V_cr[inside])
    np.testing.assert_allclose(with_fl.K_f, gelb_dead_zone(Y, DELTA, KF), rtol=1e-12, atol=1e-9)
    assert np.all(with_fl.K_f[~inside] > 0)
    # each row sits on the Hopf boundary of the quasi-linear model with k_y + K_g* + K_f*
    v = with_fl.valid
    sa = spectral_abscissa(p, with_fl.V_cr[v], with_fl.alpha_e[v], with_fl.K_g[v] + with_fl.K_f[v], with_fl.K_a[v])
    np.testing.assert_allclose(sa, 0.0, atol=1e-8)
    # the flange stiffens the wheelset laterally: it raises the critical speed where it acts
    assert np.all(with_fl.V_cr[~inside] != free.V_cr[~inside])
    assert with_fl.to_dict()["lateral_blocks"][0]["parameters"]["clearance"] == DELTA


def test_cli_flange(capsys):
    code = main(["curve", "--preset", "law-brand", "--profile", "poly:0,0.05,0,2.5344",
                 "--amplitudes", "0.01,0.05", "--flange", "0.03:2e5", "--format", "json"])
    out, err = capsys.readouterr()
    assert code == 0, err
    import json

    d = json.loads(out)
    kf = d["columns"]["K_f"]
    assert kf[0] == 0.0 and kf[1] == pytest.approx(float(gelb_dead_zone(0.05, DELTA, KF)), rel=1e-12)


@pytest.mark.parametrize("bad, match", [("0.03", "CLEARANCE:STIFFNESS"), ("0.03:-1", "stiffness"),
                                        ("x:2e5", "not a number"), ("0:2e5", "clearance")])
def test_cli_flange_errors(bad, match, capsys):
    code = main(["curve", "--flange", bad])
    _, err = capsys.readouterr()
    assert code == 2 and match in err and err.count("\n") == 1


@pytest.mark.parametrize("bad, words", [
    ("-0.03:2e5", "--flange -0.03:2e5: the clearance must be a finite number > 0 (ft); got -0.03"),
    ("0.03:inf", "--flange 0.03:inf: the stiffness must be a finite number > 0 (lbf/ft); got inf"),
    ("0.03:2e5:0", "--flange 0.03:2e5:0: the series stiffness must be a finite number > 0 (lbf/ft); got 0"),
])
def test_cli_flange_errors_name_the_option_and_its_units(bad, words, capsys):
    """In the CLI's language: the option and which of its numbers, never the Python argument."""
    code = main(["assess", f"--flange={bad}"])
    _, err = capsys.readouterr()
    assert code == 2 and err == f"dfhunt: error: {words}\n"


def test_cli_flange_beyond_validity_refused(capsys):
    code = main(["curve", "--preset", "law-brand", "--profile", "poly:0,0.05,0,2.5", "--max-amplitude", "0.3",
                 "--flange", "0.5:2e5"])
    _, err = capsys.readouterr()
    assert code == 2 and "could never touch" in err and err.count("\n") == 1


def test_block_records_its_parameters():
    d = flange_contact(DELTA, KF, 1e6).to_dict()
    assert d["block"] == "deadband_spring"
    assert d["parameters"] == {"clearance": DELTA, "stiffness": KF, "series_stiffness": 1e6}
    assert flange_contact(DELTA, KF).to_dict()["parameters"]["series_stiffness"] == "inf"
    assert d["units"] == {"input": "ft", "output": "lbf"}
