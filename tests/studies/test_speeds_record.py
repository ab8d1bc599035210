"""One record of a diagram's speeds, read the same way by the diagram, the study, the assessment
and the fleet (:class:`dfhunt.wheelset.DiagramSpeeds`).

Independent checks: a study member's record against the single diagram of that member, an
assessment's rows against its diagrams' records, a fleet row written from an assessment and
read back, and the fold speed against the grid's own maximum of ``V(Y)`` (a refined maximum
is at least the sampled one, and within the grid's step).
"""

import numpy as np

from dfhunt.studies import assess, parameter_study
from dfhunt.studies.fleet._profile import COLUMNS
from dfhunt.studies.fleet._results import FleetResult
from dfhunt.wheelset import DiagramSpeeds, bifurcation_diagram, get_preset, get_profile
from dfhunt.wheelset.diagram import ROW_KEYS

BASE = get_preset("garg-base")
CONICAL = get_profile("garg-conical-new")
GRID = np.linspace(0.0, CONICAL.max_amplitude, 401)


def test_study_assessment_and_fleet_read_one_record():
    s = parameter_study(BASE, CONICAL, {"k_psi": [5e4, 1e5]}, amplitudes=GRID)
    rec = s.speeds
    assert isinstance(rec, DiagramSpeeds) and rec.fold_speed.shape == (2,)
    for i, k in enumerate([5e4, 1e5]):
        d = bifurcation_diagram(BASE.replace(k_psi=k), CONICAL, amplitudes=GRID)
        assert rec[i] == d.speeds
        assert {key: s.rows[i][key] for key in ROW_KEYS} == d.speeds.row()
        # the refined fold: at least the sampled maximum, and no further than one grid step in V
        top = np.nanmax(d.speed)
        assert d.speeds.fold_at == "fold" and top <= d.speeds.fold_speed < top + np.nanmax(np.abs(np.diff(d.speed)))
    a = assess(BASE.replace(k_psi=1e5), CONICAL, amplitudes=GRID, conicity_df="report")
    assert a.speeds["report"] == rec[1]
    assert a.describing_function["report"] == rec[1].row()
    row = {"profile": "w.csv", "status": "ok", "reason": "", "conicity_3mm": 0.05, "max_amplitude": 0.2,
           **a.describing_function["report"]}
    fleet = FleetResult.from_rows([row], settings={}, dfhunt_version="", units={})
    assert set(ROW_KEYS) <= set(COLUMNS)
    assert fleet.speeds[0].row() == rec[1].row()
