"""Every limit-cycles, orbit and bifurcation output says whether the centred wheelset is stable and
what the cycles mean; `linear` names its model (issue 11, items 2 and 3).

Independent expectations: the centre's stability from the eigenvalues of the
Section 3 state matrix written out here (errata item 1) with the profile's
zero-amplitude K_g = 2 W a1 / l + 2 W a2 (in series with k_track) and
K_a = W l a1 computed here from its coefficients; the Hopf speed 181.124 ft/s
and folds 184.094 / 185.144 ft/s of the README; the cone's K_g = 2 W alpha / l,
K_a = W l alpha giving the report's text value 184.26 ft/s.
"""

import json
import math

import numpy as np
import pytest

from dfhunt.cli import main
from dfhunt.wheelset import get_preset, get_profile


def run(args, capsys):
    code = main(args)
    out, err = capsys.readouterr()
    return code, out, err


def centre_stable_by_hand(p, prof, V):
    a1, a2 = prof.coefficients[1], prof.coefficients[2]
    kg0 = 2 * p.W * a1 / p.l + 2 * p.W * a2
    kg = kg0 if math.isinf(p.k_track) else kg0 * p.k_track / (kg0 + p.k_track)
    ka = p.W * p.l * a1
    A = np.array([
        [0.0, 1.0, 0.0, 0.0],
        [-(p.k_y + kg) / p.m, -2 * p.f_L / (p.m * V), 2 * p.f_L / p.m, 0.0],
        [0.0, 0.0, 0.0, 1.0],
        [-2 * p.f_T * p.l * a1 / (p.r0 * p.C), 0.0, -(p.k_psi - ka) / p.C,
         -2 * p.f_T * p.l**2 / (V * p.C)],
    ])
    return bool(np.max(np.linalg.eigvals(A).real) < 0)


@pytest.mark.parametrize("speed,centre,regime,start", [
    (100.0, True, "stable", "stable: "),
    (200.0, False, "unstable", "unstable with no bounded cycle within the profile's validity"),
])
def test_zero_limit_cycles_no_longer_read_the_same(speed, centre, regime, start, capsys):
    p, prof = get_preset("garg-base"), get_profile("garg-conical-new")
    assert centre_stable_by_hand(p, prof, speed) is centre
    code, out, err = run(["limit-cycles", "--speed", str(speed), "--json"], capsys)
    assert code == 0, err
    d = json.loads(out)
    assert d["cycles"] == []
    assert d["centre_stable"] is centre and d["regime"] == regime
    assert d["verdict"].startswith(start) and "0.185 ft" in d["verdict"]
    assert round(d["centre_critical_speed"], 3) == 181.124
    code, out, _ = run(["limit-cycles", "--speed", str(speed)], capsys)
    lines = out.splitlines()
    assert lines[0].startswith("# 0 limit cycle(s)")
    assert lines[1].startswith(f"# centred wheelset: linearly {'stable' if centre else 'unstable'}")
    assert lines[2] == f"# verdict: {d['verdict']}"


def test_limit_cycles_verdicts_between_hopf_and_fold(capsys):
    # 150 ft/s: stable centre, the unstable cycle bounds the basin; 183 ft/s: hunting
    code, out, _ = run(["limit-cycles", "--speed", "150", "--json"], capsys)
    d = json.loads(out)
    assert d["centre_stable"] is True and d["regime"] == "stable-bounded-basin"
    Y = d["cycles"][0]["amplitude"]
    assert f"unstable cycle at Y = {Y:.4g} ft bounds the basin" in d["verdict"]
    code, out, _ = run(["limit-cycles", "--speed", "183", "--json"], capsys)
    d = json.loads(out)
    assert d["centre_stable"] is False and d["regime"] == "hunting"
    assert d["verdict"].startswith(f"hunting on the stable cycle at Y = {d['cycles'][0]['amplitude']:.4g} ft")


def test_orbit_states_the_centre_at_every_speed(capsys):
    # the report DF has no cycle at 100 ft/s (lowest 103.27) nor at 200: no shooting, two verdicts
    p = get_preset("garg-base").replace(k_track=math.inf)
    prof = get_profile("garg-conical-new")
    code, out, err = run(["orbit", "--speed", "100,200", "--conicity-df", "report", "--json"], capsys)
    assert code == 0, err
    d = json.loads(out)
    assert d["orbits"] == []
    assert [v["centre_stable"] for v in d["verdicts"]] == [
        centre_stable_by_hand(p, prof, 100.0), centre_stable_by_hand(p, prof, 200.0)] == [True, False]
    assert [v["regime"] for v in d["verdicts"]] == ["stable", "unstable"]
    assert "no bounded orbit" in d["verdicts"][1]["verdict"]
    code, out, err = run(["orbit", "--speed", "200", "--conicity-df", "report"], capsys)
    # the speed also in km/h (issue 23.3): 200 ft/s = 200 * 0.3048 * 3.6 km/h
    assert (f"# V = 200 ft/s ({200 * 0.3048 * 3.6:.1f} km/h): centred wheelset linearly unstable" in out
            and "verdict: unstable" in out)
    code, out, err = run(["orbit", "--speed", "200", "--conicity-df", "report", "--json"], capsys)
    d = json.loads(out)
    assert d["centre_stable"] is False and d["regime"] == "unstable"


def test_bifurcation_regime_ranges(tmp_path, capsys):
    code, out, err = run(["bifurcation", "--out", str(tmp_path / "b"), "--speeds", "100,150,183,200"],
                         capsys)
    assert code == 0, err
    s = json.loads((tmp_path / "b" / "summary.json").read_text())
    for variant, fold in (("report", 184.094), ("sidf", 185.144)):
        reg = s[variant]["regimes"]
        assert [r["regime"] for r in reg] == ["stable", "stable-bounded-basin", "hunting", "unstable"]
        assert round(reg[2]["from"], 3) == 181.124 and round(reg[2]["to"], 3) == fold
        assert reg[-1]["to"] is None                   # JSON: no upper end
        rows = s[variant]["speed_table"]
        assert [r["centre_stable"] for r in rows] == [True, True, False, False]
        assert rows[0]["regime"] in ("stable", "stable-bounded-basin") and rows[3]["regime"] == "unstable"
    kmh = 0.3048 * 3.6  # the ranges and speeds also in km/h (issue 23.3)
    assert (f"181.1239 .. 184.0942 ft/s ({181.1239 * kmh:.1f} .. {184.0942 * kmh:.1f} km/h): hunting "
            "(centre unstable)") in out
    assert f"  V = 200 ft/s ({200 * kmh:.1f} km/h): unstable with no bounded cycle" in out


def test_linear_names_its_model(capsys):
    code, out, _ = run(["linear", "--json"], capsys)
    d = json.loads(out)
    assert d["model"] == "section-3-cone" and round(d["critical_speed"], 3) == 184.160
    code, out, _ = run(["linear", "--profile", "cone:0.05", "--json"], capsys)
    d = json.loads(out)
    p = get_preset("garg-base")
    kg_cone = 2 * p.W * 0.05 / p.l
    assert d["model"] == "profile-linearised" and d["profile"] == "cone:0.05"
    assert d["lateral_stiffness"] == pytest.approx(kg_cone * 1e6 / (kg_cone + 1e6), rel=1e-12)
    assert d["yaw_stiffness"] == pytest.approx(p.W * p.l * 0.05, rel=1e-12)
    assert round(d["critical_speed"], 3) == 184.258 and round(d["kinematic_frequency"], 3) == 21.276
    assert round(d["critical_speed"], 2) == 184.26       # the report's text value
    code, out, _ = run(["linear"], capsys)
    assert "model: section-3-cone" in out and "no gravitational stiffness" in out
    code, out, _ = run(["linear", "--profile", "cone:0.05"], capsys)
    assert "model: profile-linearised" in out and "184.258 ft/s" in out


def test_law_brand_both_linear_numbers_available(capsys):
    code, out, _ = run(["linear", "--preset", "law-brand", "--json"], capsys)
    sec3 = json.loads(out)
    code, out, _ = run(["linear", "--preset", "law-brand", "--profile", "cone:0.05", "--json"], capsys)
    prof = json.loads(out)
    code, out, _ = run(["curve", "--preset", "law-brand", "--profile", "cone:0.05", "--amplitudes",
                        "0.01,0.1", "--format", "json"], capsys)
    curve = json.loads(out)
    assert round(sec3["critical_speed"], 3) == 126.425 and sec3["model"] == "section-3-cone"
    assert round(prof["critical_speed"], 2) == 126.56 and prof["model"] == "profile-linearised"
    assert "rigid track" in prof["model_description"]
    V = curve["columns"]["V_cr"] if "columns" in curve else [r["V_cr"] for r in curve["rows"]]
    np.testing.assert_allclose(V, prof["critical_speed"], rtol=1e-10)


def test_linear_profile_and_conicity_are_exclusive(capsys):
    code, out, err = run(["linear", "--profile", "cone:0.05", "--conicity", "0.05"], capsys)
    assert code == 2 and err.count("\n") == 1 and "not allowed with" in err


def test_report_shows_both_linear_numbers_with_their_models(tmp_path, capsys):
    code, out, err = run(["report", "--out", str(tmp_path / "r")], capsys)
    assert code == 0, err
    sec3 = next(line for line in out.splitlines() if "critical speed" in line and "184.160" in line)
    assert sec3
    assert "report Section 3 model (no gravitational stiffness, K_g = K_a = 0)" in out
    cone = next(line for line in out.splitlines() if "184.258" in line)
    assert "own gravitational stiffnesses" in cone and "21.276 rad/s" in cone
    assert '"184.26 ft/sec" is this model, not a misprint' in cone
    s = json.loads((tmp_path / "r" / "summary.json").read_text())
    lin = s["linear_cone_with_gravitational_stiffness"]
    assert lin["model"] == "profile-linearised" and round(lin["critical_speed"], 3) == 184.258
    assert s["linear"]["eigenvalues"]["model"] == "section-3-cone"
