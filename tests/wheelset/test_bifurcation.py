"""The bifurcation diagram: routes agree, Hopf point and folds against independent counts.

Expected values come from routes independent of the code under test: the
eigenvalues of the quasi-linear state matrix built here with numpy (the number of
cycles at a speed is the number of sign changes of its spectral abscissa over the
amplitudes), the linear stability of the plant with the zero-amplitude describing
functions (the Hopf point), and the limit cycles of :func:`hunting_limit_cycles`.
"""

import numpy as np
import pytest

from dfhunt.wheelset import PolynomialProfile, Wheelset, get_preset, get_profile, linear_stability
from dfhunt.wheelset.bifurcation import bifurcation_diagram
from dfhunt.wheelset.hunting import hunting_limit_cycles
from dfhunt.wheelset.report_df import series_stiffness
from dfhunt.wheelset.speed_at_amplitude import SPEED_METHODS

BASE = get_preset("garg-base")
CONICAL = get_profile("garg-conical-new")
LAW_BRAND = get_preset("law-brand")


def spectral_abscissa(params, profile, Y, V, variant):
    """Largest real part of the eigenvalues of A(Y, V), built from the profile's DFs (numpy only)."""
    alpha = profile.conicity_df(Y, variant)
    kg = series_stiffness(profile.gravitational_stiffness_df(Y, params.W, params.l), params.k_track)
    ka = profile.yaw_gravitational_stiffness_df(Y, params.W, params.l)
    A = Wheelset(params).state_matrix(V, alpha, kg, ka)
    return np.max(np.linalg.eigvals(A).real, axis=-1)


def count_crossings(params, profile, V, variant, n=4001):
    """Number of sign changes of the spectral abscissa over the validity interval (numpy only)."""
    Y = np.linspace(0.0, profile.max_amplitude, n)
    s = spectral_abscissa(params, profile, Y, V, variant)
    return int(np.sum(np.sign(s[:-1]) * np.sign(s[1:]) < 0))


def law_brand_profile(a3):
    # Appendix B: a1 = 0.05, a3 in ft^-2, Y up to 0.1 ft (errata item 12)
    return PolynomialProfile((0.0, 0.05, 0.0, a3), (-0.1, 0.1), "ft", f"law-brand a3={a3}")


@pytest.fixture(scope="module", params=["report", "sidf"])
def diagrams(request):
    return {m: bifurcation_diagram(BASE, CONICAL, conicity_df=request.param, method=m)
            for m in SPEED_METHODS}


def test_bifurcation_routes_agree(diagrams):
    ref = diagrams["closed-form"]
    assert ref.amplitude.size >= 2000 and ref.valid.all()
    for m, d in diagrams.items():
        assert d.speed == pytest.approx(ref.speed, rel=1e-10)
        assert d.frequency == pytest.approx(ref.frequency, rel=1e-10)
        assert np.array_equal(d.stable, ref.stable)
        assert len(d.folds) == len(ref.folds) == 1
        assert d.folds[0].speed == pytest.approx(ref.folds[0].speed, rel=1e-12)
        assert d.folds[0].amplitude == pytest.approx(ref.folds[0].amplitude, rel=1e-6)


def test_hopf_is_the_linear_critical_speed(diagrams):
    d = diagrams["closed-form"]
    a1 = CONICAL.coefficients[1]
    kg0 = float(series_stiffness(CONICAL.gravitational_stiffness_df(0.0, BASE.W, BASE.l), BASE.k_track))
    ka0 = float(CONICAL.yaw_gravitational_stiffness_df(0.0, BASE.W, BASE.l))
    lin = linear_stability(BASE, a1, method="eigenvalues", lateral_stiffness=kg0, yaw_stiffness=ka0)
    assert d.hopf_speed == pytest.approx(lin.critical_speed, rel=1e-11)
    assert d.hopf_frequency == pytest.approx(lin.oscillation_frequency, rel=1e-9)
    assert d.hopf_kind == "supercritical"


def test_fold_and_lowest_speed_bound_the_cycle_counts(diagrams):
    d = diagrams["closed-form"]
    variant = d.conicity_df
    fold = d.folds[0]
    assert fold.kind == "maximum"
    # independent counts from the spectral abscissa of the quasi-linear matrix
    assert count_crossings(BASE, CONICAL, fold.speed * (1 - 1e-5), variant) == 2
    assert count_crossings(BASE, CONICAL, fold.speed * (1 + 1e-5), variant) == 0
    assert d.lowest_speed_at == "validity limit"
    assert d.lowest_speed_amplitude == pytest.approx(CONICAL.max_amplitude)
    assert count_crossings(BASE, CONICAL, d.lowest_speed * (1 - 1e-6), variant) == 0
    assert count_crossings(BASE, CONICAL, d.lowest_speed * (1 + 1e-6), variant) == 1
    # branches: stable from the Hopf point to the fold, unstable beyond it
    br = d.branches
    assert [b[2] for b in br] == [True, False]
    assert br[0][0].max() < fold.amplitude < br[1][0].min()


def test_diagram_cycles_match_hunting_limit_cycles(diagrams):
    d = diagrams["harmonic-balance"]
    r = hunting_limit_cycles(BASE, CONICAL, 182.0, conicity_df=d.conicity_df)
    for c in r.cycles:
        k = np.argmin(np.abs(d.amplitude - c.amplitude))
        assert d.stable[k] == c.stable


def test_law_brand_cubic_is_subcritical_without_folds():
    d = bifurcation_diagram(LAW_BRAND, law_brand_profile(2.5344), method="harmonic-balance")
    assert d.hopf_kind == "subcritical" and d.folds == ()
    assert d.lowest_speed_at == "validity limit" and not d.stable.any()
    lin = linear_stability(LAW_BRAND, 0.05, lateral_stiffness=2 * 0.05 * LAW_BRAND.W / LAW_BRAND.l,
                           yaw_stiffness=0.05 * LAW_BRAND.W * LAW_BRAND.l)
    assert d.hopf_speed == pytest.approx(lin.critical_speed, rel=1e-11)


def test_diagram_outputs(diagrams, tmp_path):
    import json

    import matplotlib.pyplot as plt

    d = diagrams["closed-form"]
    text = d.to_csv(tmp_path / "b.csv")
    lines = text.splitlines()
    assert lines[0].startswith("# units:") and "speed=ft/s" in lines[0]
    assert len(lines) == 2 + d.amplitude.size
    js = d.to_dict()
    json.dumps(js, allow_nan=False)
    assert js["units"]["speed"] == "ft/s" and js["folds"][0]["kind"] == "maximum"
    h = d.plot()
    assert h.figure is not None
    plt.close(h.figure)
    with pytest.raises(ValueError, match="start at 0"):
        bifurcation_diagram(BASE, CONICAL, amplitudes=[0.01, 0.1])


@pytest.mark.parametrize("method", ["closed-form", "harmonic-balance"])
def test_speed_table_matches_hunting_limit_cycles(method):
    speeds = [120.0, 150.0, 182.0, 183.5, 190.0]
    d = bifurcation_diagram(BASE, CONICAL, method=method, speeds=speeds)
    assert [row["speed"] for row in d.speed_table] == speeds and d.speed_window == (120.0, 190.0)
    for row in d.speed_table:
        cyc = hunting_limit_cycles(BASE, CONICAL, row["speed"], method="harmonic-balance").cycles
        assert row["amplitude"] == pytest.approx([c.amplitude for c in cyc], rel=1e-10)
        assert row["frequency"] == pytest.approx([c.frequency for c in cyc], rel=1e-10)
        assert row["stable"] == [c.stable for c in cyc]
    with pytest.raises(ValueError, match="speeds"):
        bifurcation_diagram(BASE, CONICAL, speeds=[-1.0])


def _without_first_cycle(valid):
    """``valid`` with every row's first amplitude above 0 made invalid (a failed route there)."""
    v = np.array(valid, dtype=bool, copy=True)
    v.reshape(-1, v.shape[-1])[:, 1] = False
    return v


def test_hopf_kind_is_undetermined_without_the_first_cycle(monkeypatch):
    """The kind is the sign of dV/dY at Y = 0; when the route finds no cycle at the grid's
    first amplitude above 0 there is no slope, and the diagram must not call it subcritical."""
    p, prof = get_preset("garg-base"), get_profile("garg-conical-new")
    Y = np.linspace(0.0, 0.185, 21)
    assert bifurcation_diagram(p, prof, amplitudes=Y, method="nyquist").hopf_kind == "supercritical"
    route = SPEED_METHODS["nyquist"]

    def failing(problem, y):
        V, W, valid, reason = route(problem, y)
        valid = np.asarray(valid, dtype=bool).copy()
        if np.size(y) == Y.size:
            valid = _without_first_cycle(valid)
        return V, W, valid, reason

    monkeypatch.setitem(SPEED_METHODS, "nyquist", failing)
    d = bifurcation_diagram(p, prof, amplitudes=Y, method="nyquist")
    assert d.hopf_kind == "undetermined" and d.valid[0] and not d.valid[1]


def test_family_hopf_kind_is_undetermined_without_the_first_cycle(monkeypatch):
    from dfhunt.wheelset import family_diagrams as fd

    fam = get_preset("garg-base").sweep(k_psi=[5e4, 1e5])
    prof = get_profile("garg-conical-new")
    Y = np.linspace(0.0, 0.185, 21)
    assert fd.bifurcation_family(fam, prof, amplitudes=Y).hopf_kind.tolist() == ["supercritical"] * 2
    columns = fd.closed_form_columns  # the family's closed form, chunk by chunk

    def without_first_cycle(*a, **k):
        cols = columns(*a, **k)
        return {**cols, "valid": _without_first_cycle(cols["valid"])}

    monkeypatch.setattr(fd, "closed_form_columns", without_first_cycle)
    assert fd.bifurcation_family(fam, prof, amplitudes=Y).hopf_kind.tolist() == ["undetermined"] * 2
