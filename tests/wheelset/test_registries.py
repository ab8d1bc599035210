"""Every registry of named choices in the wheelset and the studies: one check, one message.

An unknown name raises ``ValueError("unknown <what> <name>; available: <every key>")``
(:func:`dfhunt._validation.check_choice`); a known one returns the registered entry.
"""

import pytest

from dfhunt._validation import check_choice
from dfhunt.studies import flange_study
from dfhunt.wheelset import (
    BUILTIN_PROFILES,
    CONICITY_DFS,
    HUNTING_METHODS,
    LINEAR_METHODS,
    PRESETS,
    SPEED_METHODS,
    WheelsetParameters,
    bifurcation_diagram,
    critical_speed_at_amplitude,
    critical_speed_curve,
    get_conicity_df,
    get_preset,
    get_profile,
    hunting_limit_cycles,
    linear_stability,
    periodic_orbit,
)

BASE = get_preset("garg-base")
CONICAL = get_profile("garg-conical-new")

CASES = {
    "linear method": (LINEAR_METHODS, "method", lambda n: linear_stability(BASE, 0.05, method=n)),
    "hunting method": (HUNTING_METHODS, "method",
                       lambda n: hunting_limit_cycles(BASE, CONICAL, 150.0, method=n)),
    "speed method (diagram)": (SPEED_METHODS, "method",
                               lambda n: bifurcation_diagram(BASE, CONICAL, method=n)),
    "speed method": (SPEED_METHODS, "method",
                     lambda n: critical_speed_at_amplitude(BASE, CONICAL, [0.1], method=n)),
    "preset": (PRESETS, "preset", get_preset),
    "profile": (BUILTIN_PROFILES, "profile", get_profile),
    "wheelset parameter": (WheelsetParameters.DIMENSIONS, "wheelset parameter", BASE.unit_of),
    "conicity DF": (CONICITY_DFS, "conicity_df", get_conicity_df),
    "conicity DF (curve)": (CONICITY_DFS, "conicity_df",
                            lambda n: critical_speed_curve(BASE, CONICAL, [0.1], conicity_df=n)),
    "conicity DF (cycles)": (CONICITY_DFS, "conicity_df",
                             lambda n: hunting_limit_cycles(BASE, CONICAL, 150.0, conicity_df=n)),
    "conicity DF (orbit)": (CONICITY_DFS, "conicity_df",
                            lambda n: periodic_orbit(BASE, CONICAL, 150.0, conicity_df=n)),
    "conicity DF (study)": (CONICITY_DFS, "conicity_df",
                            lambda n: flange_study(a3_values=[0.0], variants=[n])),
}


@pytest.mark.parametrize("case", list(CASES))
def test_unknown_name_lists_every_registered_one(case):
    registry, what, call = CASES[case]
    with pytest.raises(ValueError) as err:
        call("no-such-name")
    text = str(err.value)
    assert f"unknown {what} 'no-such-name'; available: {', '.join(registry)}" in text


def test_check_choice():
    reg = {"a": 1, "b": 2}
    assert check_choice("b", reg, "route") == 2
    with pytest.raises(ValueError, match=r"^unknown route 'c'; available: a, b$"):
        check_choice("c", reg, "route")
    with pytest.raises(ValueError, match=r"unknown route \['a'\]; available: a, b \(hint\)"):
        check_choice(["a"], reg, "route", hint="(hint)")  # unhashable: still a ValueError
