"""Describing functions against exact orbits: the accuracy table and the comparison base class.

Truth: the exact orbits of :func:`periodic_orbit` (shooting, Floquet) and the cycles of
:func:`hunting_limit_cycles` at the same speeds; the pairing rule and the error
statistics are checked against their definitions on hand-made rows.
"""

import json
import math

import numpy as np
import pytest

from dfhunt.wheelset import get_preset, get_profile
from dfhunt.wheelset.df_accuracy import (
    DFAccuracyTable,
    DFComparison,
    describing_function_accuracy,
    pair_prediction,
)
from dfhunt.wheelset.hunting import hunting_limit_cycles
from dfhunt.wheelset.orbits import periodic_orbit

BASE = get_preset("garg-base")
P = BASE.replace(k_track=math.inf)
PROF = get_profile("garg-conical-new")


def test_accuracy_table_pairs_predictions_with_exact_orbits(tmp_path):
    tab = describing_function_accuracy(BASE, PROF, [184.5, 150.0])
    assert list(tab.speed) == [150.0, 184.5, 184.5]
    for v in ("report", "sidf"):
        for V in (150.0, 184.5):
            cycles = hunting_limit_cycles(P, PROF, V, conicity_df=v).cycles
            m = tab.speed == V
            got = tab.predicted_amplitude[v][m]
            for c in cycles:
                assert np.any(np.isclose(got, c.amplitude, rtol=1e-12))
    exact = periodic_orbit(P, PROF, 150.0, conicity_df="sidf").amplitude
    assert tab.amplitude[0] == pytest.approx(exact, rel=1e-9)
    assert tab.amplitude_error["sidf"][0] == pytest.approx(tab.predicted_amplitude["sidf"][0] / exact - 1)
    # the report variant has no cycle at 184.5 (its V_cr(Y) peaks below 184.1)
    assert np.all(np.isnan(tab.predicted_amplitude["report"][1:]))
    assert "no report cycle" in tab.reason[1]
    s = tab.summary()
    assert s["report"]["missed"] == 2 and s["sidf"]["missed"] == 0
    assert "'sidf' predicts" in tab.verdict()
    assert tab.params.k_track == math.inf
    text = tab.to_csv(tmp_path / "acc.csv")
    assert "amplitude_error_sidf" in text.splitlines()[1]
    assert tab.to_dict()["verdict"] == tab.verdict()
    assert isinstance(tab, DFComparison) and isinstance(tab, DFAccuracyTable)
    h = tab.plot()
    import matplotlib.pyplot as plt

    plt.close(h.figure)


def test_one_variant_table_is_json_safe():
    tab = describing_function_accuracy(P, PROF, [184.5], variants=("report",))
    json.dumps(tab.to_dict(), allow_nan=False)  # NaN predictions become null
    assert tab.to_dict()["columns"]["amplitude_report"] == [None, None]
    with pytest.raises(ValueError, match="variants.*unknown conicity_df 'kb'"):
        describing_function_accuracy(P, PROF, [184.5], variants=("kb",))


def test_pairing_rule():
    # same stability, nearest in amplitude, closer than half the exact amplitude
    assert pair_prediction(0.10, True, [0.09, 0.12, 0.101], [True, True, False]) == 0
    assert pair_prediction(0.10, False, [0.09, 0.12, 0.101], [True, True, False]) == 2
    assert pair_prediction(0.10, True, [0.16, 0.02], [True, True]) is None  # both >= 0.05 away
    assert pair_prediction(0.10, True, [], []) is None


def test_comparison_statistics_and_columns():
    """Hand-made rows: errors +10 %, -20 %, missing; RMS sqrt((0.01 + 0.04)/2), max 0.2."""
    amp = np.array([1.0, 2.0, 4.0])
    pa = {"x": np.array([1.1, 1.6, np.nan])}
    pf = {"x": np.array([3.0, 3.0, np.nan])}
    freq = np.array([3.0, 3.0, 3.0])
    c = DFComparison(speed=np.array([1.0, 2.0, 3.0]), stable=np.array([True, True, False]),
                     amplitude=amp, frequency=freq, predicted_amplitude=pa, predicted_frequency=pf,
                     amplitude_error=DFComparison.relative_errors(pa, amp),
                     frequency_error=DFComparison.relative_errors(pf, freq),
                     reason=np.array(["", "", "no x cycle"]), variants=("x",))
    st = c.error_statistics("x")
    assert st["rms_amplitude_error"] == pytest.approx(math.sqrt((0.1**2 + 0.2**2) / 2), rel=1e-12)
    assert st["max_amplitude_error"] == pytest.approx(0.2, rel=1e-12)
    assert st["rms_frequency_error"] == 0.0 and st["compared"] == 2 and st["missed"] == 1
    only_first = c.error_statistics("x", np.array([True, False, False]))
    assert only_first["compared"] == 1 and only_first["max_amplitude_error"] == pytest.approx(0.1)
    assert math.isnan(c.error_statistics("x", np.array([False, False, True]))["rms_amplitude_error"])
    assert list(c.columns()) == ["speed", "stable", "amplitude", "frequency", "amplitude_x",
                                 "frequency_x", "amplitude_error_x", "frequency_error_x", "reason"]
    assert DFComparison.prediction_units(("x",), "ft", "rad/s")["amplitude_error_x"] == "1"
