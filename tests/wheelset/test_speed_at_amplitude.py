"""The speed of a cycle of given amplitude: every route, any shape, the result object.

Expected values: the report's closed form (:func:`critical_speed_curve`, an independent
route for the harmonic-balance and Nyquist solvers) and, for the result, the
definition of its table (flattened C order) and JSON form.
"""

import json

import numpy as np
import pytest

from dfhunt.wheelset import critical_speed_curve, get_preset, get_profile
from dfhunt.wheelset.speed_at_amplitude import (
    SPEED_METHODS,
    CriticalSpeedAtAmplitude,
    critical_speed_at_amplitude,
)

BASE = get_preset("garg-base")
CONICAL = get_profile("garg-conical-new")


def test_critical_speed_at_amplitude_every_route_keeps_shape():
    Y = np.array([[0.0, 0.05, 0.1], [0.12, 0.15, 0.18]])
    ref = critical_speed_curve(BASE, CONICAL, Y.ravel(), conicity_df="sidf")
    for m in SPEED_METHODS:
        out = critical_speed_at_amplitude(BASE, CONICAL, Y, method=m, conicity_df="sidf")
        assert isinstance(out, CriticalSpeedAtAmplitude) and out.method == m
        assert out.speed.shape == Y.shape and out.valid.all() and out.amplitude.shape == Y.shape
        assert out.speed.ravel() == pytest.approx(ref.V_cr, rel=1e-11)
        assert out.frequency.ravel() == pytest.approx(ref.frequency, rel=1e-11)
        assert out.conicity_df == "sidf"


def test_result_table_json_and_repr(tmp_path):
    Y = np.array([[0.0, 0.1], [0.15, 0.195]])  # the last amplitude is beyond the validity limit
    r = critical_speed_at_amplitude(BASE, CONICAL, Y)
    assert r.valid.tolist() == [[True, True], [True, False]]
    assert "validity interval" in r.reason[1, 1] and np.isnan(r.speed[1, 1])
    text = r.to_csv(tmp_path / "v.csv")
    lines = text.splitlines()
    assert lines[0] == "# units: amplitude=ft, speed=ft/s, frequency=rad/s, valid=, reason="
    assert lines[1] == "amplitude,speed,frequency,valid,reason" and len(lines) == 2 + Y.size
    assert [float(row.split(",")[0]) for row in lines[2:]] == Y.ravel().tolist()  # C order
    with pytest.raises(FileExistsError):
        r.to_csv(tmp_path / "v.csv", overwrite=False)
    d = r.to_dict()
    json.dumps(d, allow_nan=False)
    assert d["shape"] == [2, 2] and d["method"] == "harmonic-balance" and d["conicity_df"] == "report"
    assert d["columns"]["speed"][3] is None and d["units"]["speed"] == "ft/s"
    text = repr(r)
    assert len(text) < 200 and "harmonic-balance" in text and "valid=3/4" in text
    with pytest.raises(ValueError, match="unknown method 'magic'; available: closed-form"):
        critical_speed_at_amplitude(BASE, CONICAL, Y, method="magic")
    with pytest.raises(TypeError, match="bogus"):
        critical_speed_at_amplitude(BASE, CONICAL, Y, bogus=1)
