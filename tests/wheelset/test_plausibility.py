"""Values far outside a wheelset's physical range: one warning, never a refusal (issue 23, item 7)."""

import warnings

import pytest

from dfhunt.cli import main
from dfhunt.wheelset import get_preset, linear_stability
from dfhunt.wheelset.plausibility import ImplausibleValueWarning, warn_if_implausible

P = get_preset("garg-base")


def test_a_conicity_of_5_warns_and_is_still_computed():
    with pytest.warns(ImplausibleValueWarning, match=r"conicity = 5 is far outside"):
        r = linear_stability(P, 5)
    assert r.critical_speed > 0


def test_real_values_do_not_warn():
    with warnings.catch_warnings():
        warnings.simplefilter("error", ImplausibleValueWarning)
        linear_stability(P, 0.05)
        warn_if_implausible(P, speed=900.0, conicity=0.8, mu=0.6)   # 987 km/h, worn, dry: real


def test_the_speed_limit_is_1080_kmh_in_any_unit_system():
    with pytest.warns(ImplausibleValueWarning, match=r"\(1\.1e\+03 km/h\)"):
        warn_if_implausible(P, speed=1000.0)                        # ft/s: 1097 km/h
    si = P.to_units("si")
    with warnings.catch_warnings():
        warnings.simplefilter("error", ImplausibleValueWarning)
        warn_if_implausible(si, speed=250.0)                        # m/s: 900 km/h
    with pytest.warns(ImplausibleValueWarning, match=r"speed = 400 m/s \(1\.4e\+03 km/h\)"):
        warn_if_implausible(si, speed=400.0)


def test_mu_far_outside_the_wheel_rail_range_warns():
    with pytest.warns(ImplausibleValueWarning, match="mu = 3000"):
        warn_if_implausible(mu=3000.0)


def test_the_cli_says_it_in_one_warning_line(capsys):
    assert main(["limit-cycles", "--speed", "1e9"]) == 0
    err = capsys.readouterr().err.strip().splitlines()
    assert [line for line in err if "far outside" in line] == [err[-1]]
    # on the command line the warning names the option and its value (issue 23.7), not `speed`
    assert err[-1].startswith("dfhunt: warning: --speed 1e9: 1e+09 ft/s (1.1e+09 km/h) is far outside")
