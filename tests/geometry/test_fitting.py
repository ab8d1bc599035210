"""The FITIT step: stable-basis least squares, degree selection, monomial conversion, splines."""

import numpy as np
import pytest

from dfhunt.geometry.fitting import FIT_BASES, fit_profile, fit_profile_spline
from dfhunt.geometry.builtin import get_profile_data
from dfhunt.wheelset.profile import PolynomialProfile


@pytest.mark.parametrize("basis", sorted(FIT_BASES))
def test_exact_polynomial_recovered(basis):
    c = np.array([0.3, -0.05, 1e-3, 2e-5, -1e-7])
    y = np.linspace(-40, 60, 401)
    z = np.polynomial.polynomial.polyval(y, c)
    f = fit_profile(y, z, degree=range(1, 9), basis=basis, tolerance=1e-9)
    assert f.degree == 4
    np.testing.assert_allclose(f.monomial_coefficients()[:5], c, rtol=1e-6, atol=1e-12)
    assert f.max_abs < 1e-9 and f.monomial_error < 1e-9
    assert len(f.degrees) == 8 and np.all(np.diff(f.rms_by_degree[:4]) < 0)


def test_stable_basis_is_well_conditioned_where_monomials_are_not():
    y = np.linspace(-70, 60, 500)
    f = fit_profile(y, np.sin(y / 15), degree=20)
    V = np.vander(y, 21)
    assert f.condition < 1e3 < 1e20 < np.linalg.cond(V)


def test_gcv_selects_a_reasonable_degree_on_noisy_cubic():
    rng = np.random.default_rng(1)
    y = np.linspace(-30, 30, 301)
    z = 1e-4 * y**3 + rng.normal(0, 1e-3, y.size)
    f = fit_profile(y, z, degree="auto", max_degree=15)
    assert 3 <= f.degree <= 7 and f.rms < 1.2e-3


def test_to_polynomial_profile_is_the_knife_edge_g():
    w = get_profile_data("s1002")
    f = fit_profile(w, degree=12, domain=(-30, 40))
    prof = f.to_polynomial_profile("mm")
    assert isinstance(prof, PolynomialProfile)
    v = np.array([-10.0, 0.0, 10.0])
    # g(v) = -z(-v) + z(0): rolling radius rise at the knife edge
    np.testing.assert_allclose(prof.g(v), -f(-v) + f(0.0), atol=1e-6)
    assert prof.validity == (-40.0, 30.0)
    ft = f.to_polynomial_profile("ft")
    assert ft.length_unit == "ft" and ft.max_amplitude == pytest.approx(30e-3 / 0.3048)


def test_errors_and_spline(tmp_path):
    y = np.linspace(-30, 30, 61)
    with pytest.raises(ValueError, match="basis"):
        fit_profile(y, y, basis="hermite")
    with pytest.raises(ValueError, match="tolerance"):
        fit_profile(y, np.abs(y), degree=[1, 2], tolerance=1e-6)
    with pytest.raises(ValueError, match="points"):
        fit_profile(y[:5], y[:5], degree=8)
    with pytest.raises(TypeError, match="bogus"):
        fit_profile(y, y, bogus=1)
    s = fit_profile_spline(y, 0.01 * y**2)
    assert s.max_abs < 1e-2 and s.to_dict()["units"]["rms"] == "mm"
    f = fit_profile(y, y**2, degree=[1, 2, 3])
    assert f.to_csv(tmp_path / "fit.csv").startswith("# units: degrees=")


def test_smoothed_profiles_feed_the_contact():
    from dfhunt.geometry.contact import contact_geometry

    wheel = get_profile_data("en15302-r-uic519-b")
    rail = get_profile_data("en15302-s-uic519-a")
    smooth = fit_profile_spline(wheel, lam=1e-3).to_profile_data("wheel", step=0.1)
    assert smooth.kind == "wheel" and "resampled" in smooth.notes[0]
    y = np.linspace(-2, 2, 9)
    # R-UIC519-B is a 1:40 cone around the measuring circle: the smoothed wheel keeps Delta_r = 0.05 y
    np.testing.assert_allclose(contact_geometry(smooth, rail, y).delta_r, 0.05 * y, atol=2e-3)
    poly = fit_profile(wheel, degree=12, domain=(-20, 40)).to_profile_data(step=0.5)
    assert poly.extent == (-20.0, 40.0)
