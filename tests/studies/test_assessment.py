"""The stability assessment: the report's case in numbers, a tabulated cone, real geometry, the plot.

Truth: the report's case numbers stated in the issue (Hopf 181.124 ft/s supercritical,
folds 184.094 / 185.144 ft/s, lowest speeds 103.27 / 86.84 ft/s, exact fold 185.143 ft/s
with k_track = inf); a tabulated cone against the straight cone's Routh-Hurwitz boundary
written from the printed characteristic polynomial and its EN 15302 conicity (exactly the
cone's); exact orbits for the exact column.
"""

import json
import math

import matplotlib

matplotlib.use("Agg")

import numpy as np  # noqa: E402
import pytest  # noqa: E402

from dfhunt import assess  # noqa: E402
from dfhunt.geometry import TabulatedProfile  # noqa: E402
from dfhunt.studies import params_for_contact  # noqa: E402
from dfhunt.studies.parameter_studies import ROW_KEYS  # noqa: E402
from dfhunt.wheelset import PolynomialProfile, get_preset, get_profile  # noqa: E402

BASE = get_preset("garg-base")
CONICAL = get_profile("garg-conical-new")


@pytest.fixture(scope="module")
def report_case():
    return assess(BASE, CONICAL)


def test_report_case_on_one_screen(report_case):
    a = report_case
    assert round(a.hopf_speed, 3) == 181.124 and a.hopf_kind == "supercritical"
    r, s = a.describing_function["report"], a.describing_function["sidf"]
    assert (round(r["fold_speed"], 3), round(s["fold_speed"], 3)) == (184.094, 185.144)
    assert (round(r["lowest_speed"], 2), round(s["lowest_speed"], 2)) == (103.27, 86.84)
    assert r["lowest_speed_at"] == s["lowest_speed_at"] == "validity limit"
    assert r["lowest_speed_amplitude"] == CONICAL.max_amplitude
    text = a.summary()
    assert len(text.splitlines()) <= 40 and max(len(line) for line in text.splitlines()) <= 100
    for number in ("181.124", "184.094", "185.144", "103.27", "86.84", "supercritical"):
        assert number in text


def test_hopf_speed_is_the_linear_speed_with_the_profiles_zero_amplitude_stiffnesses(report_case):
    # independent: the printed characteristic polynomial's Routh-Hurwitz boundary with
    # K_g(0) = (W/l) 2 a1 + 2 W a2 (in series with k_track) and K_a(0) = W l a1
    p, a = BASE, CONICAL.coefficients
    kg = 2 * p.W * a[1] / p.l + 2 * p.W * a[2]
    kg = kg * p.k_track / (kg + p.k_track)
    ka = p.W * p.l * a[1]
    m, C, fL, fT, r0, l = p.m, p.C, p.f_L, p.f_T, p.r0, p.l
    ky, kp = p.k_y + kg, p.k_psi - ka
    c = 2 * (fL / m + fT * l**2 / C)
    e = kp / C + ky / m
    f = 4 * fT * fL * l**2 / (m * C)
    d = 2 * (fL / m * kp / C + ky / m * fT * l**2 / C)
    a0 = ky / m * kp / C + 4 * fT * fL / (r0 * m * C) * l * a[1]
    V = math.sqrt(c * d * f / (d * d + c * c * a0 - c * d * e))
    assert report_case.hopf_speed == pytest.approx(V, rel=1e-12)


def test_json_keys_are_the_study_rows(report_case):
    d = json.loads(json.dumps(report_case.to_dict(), allow_nan=False))
    assert set(d["describing_function"]) == {"report", "sidf"}
    for v in ("report", "sidf"):
        assert set(d["describing_function"][v]) == set(ROW_KEYS)
    assert d["exact"] is None and d["units"]["fold_speed"] == "ft/s"
    assert d["geometry"]["r0"] == 1.5 and d["geometry"]["l"] == 2.5
    assert any("garg-base" in s for s in d["assumptions"])


def test_tabulated_cone_is_the_straight_cone():
    alpha = 0.05
    y_mm = np.linspace(-10, 10, 201)
    table = TabulatedProfile(y_mm, 2 * alpha * y_mm, name="cone table").to_length_unit("ft")
    cone = PolynomialProfile.cone(alpha, max_amplitude=table.max_amplitude)
    p = BASE.replace(k_track=math.inf)
    a, b = assess(p, table, conicity_df="sidf"), assess(p, cone, conicity_df="sidf")
    assert a.hopf_speed == pytest.approx(b.hopf_speed, rel=1e-9)
    # on a cone V_cr does not depend on the amplitude: the linear critical speed everywhere
    assert a.describing_function["sidf"]["lowest_speed"] == pytest.approx(a.hopf_speed, rel=1e-9)
    # EN 15302 on a cone is the cone's conicity
    assert a.geometry["equivalent_conicity_3mm"] == pytest.approx(alpha, rel=1e-12)
    assert b.geometry["equivalent_conicity_3mm"] == pytest.approx(alpha, rel=1e-9)
    assert any("gravitational terms" in s for s in a.assumptions)


def test_params_for_contact_uses_the_measuring_circles():
    from dfhunt.geometry import ContactSetup

    p = params_for_contact(BASE, ContactSetup())
    assert p.r0 == pytest.approx(460.0 / 304.8, rel=1e-15)
    assert p.l == pytest.approx(750.0 / 304.8, rel=1e-15)
    assert p.k_y == BASE.k_y and p.name == BASE.name


def test_errors():
    with pytest.raises(ValueError, match="family"):
        assess(BASE.sweep(k_y=[1e4, 2e4]), CONICAL)
    with pytest.raises(ValueError, match="validity"):
        assess(BASE, PolynomialProfile.cone(0.05))
    with pytest.raises(ValueError, match="conicity_df"):
        assess(BASE, CONICAL, conicity_df="nope")
    with pytest.raises(TypeError, match="unexpected"):
        assess(BASE, CONICAL, speed=3)


def test_plot_marks_every_speed_with_labels_that_do_not_overlap(report_case):
    from matplotlib.text import Text

    h = report_case.plot()
    labels = h.labels
    assert len(labels) == 5  # Hopf, and fold + lowest for each describing function
    texts = " ".join(t.get_text() for t in labels)
    for number in ("181.12", "184.09", "185.14", "103.27", "86.84"):
        assert number in texts
    h.figure.canvas.draw()  # annotations place their text when drawn
    r = h.figure.canvas.get_renderer()
    boxes = [Text.get_window_extent(t, r) for t in labels]
    assert all(b.height > 0 and b.x0 > h.axes[0, 0].get_window_extent(r).x1 for b in boxes)
    assert not any(boxes[i].overlaps(boxes[j]) for i in range(len(boxes)) for j in range(i))
    import matplotlib.pyplot as plt

    plt.close(h.figure)


def test_s1002_on_uic60_gives_a_clear_answer_with_its_assumptions():
    from dfhunt.geometry import contact_geometry
    from dfhunt.geometry.builtin import get_profile_data

    wheel, rail = get_profile_data("s1002"), get_profile_data("uic60")
    g = contact_geometry(wheel, rail, np.round(np.arange(-120, 121) * 0.1, 10))
    p = params_for_contact(BASE, g.setup)
    a = assess(p, g.to_profile().to_length_unit("ft"))
    for v in ("report", "sidf"):
        r = a.describing_function[v]
        assert 0 < r["lowest_speed"] < a.hopf_speed <= r["fold_speed"] * (1 + 1e-12)
    text = a.summary()
    for words in ("460.0 mm", "750.0 mm", "garg-base", "EN 15302 equivalent conicity at 3 mm"):
        assert words in text
    # the EN 15302 conicity at 3 mm of the contact's own Delta_r
    ref = g.equivalent_conicity([3.0]).conicity[0]
    assert a.geometry["equivalent_conicity_3mm"] == pytest.approx(ref, rel=1e-12)


@pytest.mark.slow
def test_exact_column_of_the_report_case():
    a = assess(BASE, CONICAL, exact=True)
    e = a.exact
    assert round(e["fold_speed"], 3) == 185.143 and e["fold_at"] == "fold"
    assert e["hopf_kind"] == "supercritical" and a.hopf_kind == "supercritical"
    assert e["hopf_speed"] == pytest.approx(181.124, abs=1e-3)
    # the lowest speed is the orbit on the validity limit, below every orbit of the branch
    br = a.exact_result.branch
    assert e["lowest_speed_at"] == "validity limit"
    assert e["lowest_speed_amplitude"] == pytest.approx(CONICAL.max_amplitude, rel=1e-6)
    assert e["lowest_speed"] < br.speed.min()
    # the first harmonic predicts the fold to 1e-5 and the lowest speed better than the report's DF
    err = e["describing_function_error"]
    assert abs(err["sidf"]["fold_speed"]) < 1e-5
    assert 0 < err["sidf"]["lowest_speed"] < err["report"]["lowest_speed"]
    # a second Floquet multiplier is 1 at the fold (saddle-node of cycles)
    mu = np.sort(np.abs(a.exact_result.fold.floquet_multipliers))
    assert mu[-2] == pytest.approx(1.0, abs=1e-4)


def test_started_after_the_checks_before_the_first_diagram():
    from dfhunt.wheelset import get_preset, get_profile

    calls = []
    assess(get_preset("garg-base"), get_profile("garg-conical-new"), conicity_df="sidf",
           started=lambda: calls.append("started"),
           progress_df=lambda name, seconds: calls.append((name, seconds is None)))
    assert calls == ["started", ("sidf", True), ("sidf", False)]
    with pytest.raises(ValueError, match="validity interval"):  # a refusal comes before it
        assess(get_preset("garg-base"), PolynomialProfile.cone(0.05), started=lambda: calls.append("again"))
    assert "again" not in calls
