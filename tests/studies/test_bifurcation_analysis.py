"""bifurcation_analysis: the diagrams of one model by each conicity DF, checked.

Independent routes: each diagram is the one `bifurcation_diagram` computes on its own, and its
Hopf speed V(0) is the profile-linearised wheelset's critical speed from the eigenvalues
(`linear_stability` of the linearisation), not a number read off the diagram.
"""

import numpy as np
import pytest

from dfhunt.studies import BifurcationAnalysis, bifurcation_analysis
from dfhunt.studies.formatting import bifurcation_text, diagram_text
from dfhunt.wheelset import bifurcation_diagram, get_preset, get_profile
from dfhunt.wheelset.model import HuntingModel

MODEL = HuntingModel(get_preset("garg-base"), get_profile("garg-conical-new"))
AMPS = np.linspace(0.0, 0.18, 91)


def test_each_diagram_is_the_diagram_of_its_conicity_df():
    seen = []
    a = bifurcation_analysis(MODEL, amplitudes=AMPS, progress=lambda stage, v: seen.append((stage, v)))
    assert isinstance(a, BifurcationAnalysis) and a.model is MODEL
    assert [d.conicity_df for d in a.diagrams] == ["report", "sidf"]
    assert seen == [("diagram", "report"), ("diagram", "sidf")]
    for d in a.diagrams:
        alone = bifurcation_diagram(MODEL, conicity_df=d.conicity_df, amplitudes=AMPS)
        np.testing.assert_array_equal(d.speed, alone.speed)
        assert d.speeds == alone.speeds
    assert a.columns()["conicity_df"].tolist() == ["report", "sidf"]
    np.testing.assert_array_equal(a.columns()["hopf_speed"], [d.hopf_speed for d in a.diagrams])


def test_hopf_speed_is_the_eigenvalue_critical_speed():
    from dfhunt.wheelset.linear import linear_stability

    a = bifurcation_analysis(MODEL, "sidf", amplitudes=AMPS)
    eig = linear_stability(MODEL.params, profile=MODEL.profile, method="eigenvalues").critical_speed
    assert a.diagrams[0].hopf_speed == pytest.approx(eig, rel=1e-6)
    check = a.checks["sidf"]["hopf_against_linear"]
    assert check["relative_difference"] <= check["rtol"]


def test_summary_and_text_say_what_was_assumed():
    a = bifurcation_analysis(MODEL, "report", amplitudes=AMPS, assumptions=["r0 from the set-up"],
                             converted={"--speeds": {"from": "km/h", "to": "ft/s", "factor": 0.911344}})
    data = a.to_dict()
    assert list(data) == ["report", "lateral_blocks", "creep", "assumptions", "converted"]
    assert "columns" not in data["report"] and "checks" in data["report"]
    text = bifurcation_text(a).splitlines()
    assert text[0] == "assumes: r0 from the set-up"
    assert text[1].startswith("units: --speeds given in km/h, converted to ft/s")
    assert "\n".join(text[2:]) == diagram_text(a.diagrams[0], MODEL.params, MODEL.creep.note)


def test_a_model_is_required():
    with pytest.raises(TypeError, match="HuntingModel"):
        bifurcation_analysis(MODEL.params)
