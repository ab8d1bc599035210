"""Shared test fixtures.

Independent reference results (EN 15302 reference ``Delta_r`` and conicities, the report's
printed Appendix C table) are test data in ``tests/data/`` (see its README for sources and
licences); the real wheel and rail profiles are package data, reached by their built-in names
(``dfhunt.geometry.get_profile_data``). Nothing outside the repository is read, so no test
skips for missing data.
"""

import signal
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import numpy as np  # noqa: E402
import pytest  # noqa: E402

DATA = Path(__file__).resolve().parent / "data"

# A test run started in the background of a non-interactive shell inherits SIGINT ignored, and
# an ignored signal stays ignored across exec, so the dfhunt subprocesses of the Ctrl-C tests
# would never see it.  Python's own handler here is reset to the default by exec.
if signal.getsignal(signal.SIGINT) is signal.SIG_IGN:
    signal.signal(signal.SIGINT, signal.default_int_handler)


@pytest.fixture(scope="session")
def data_dir() -> Path:
    """Path of ``tests/data`` (in the repository)."""
    assert DATA.is_dir(), f"test data directory {DATA} is missing from the checkout"
    return DATA


@pytest.fixture(scope="session")
def en15302_reference(data_dir):
    """``case -> (DeltaRTable, amplitudes, reference tan(gamma_e))`` for the EN 15302 cases E1, E2 (mm)."""
    from dfhunt.geometry.delta_r import read_delta_r_table

    d = data_dir / "en15302"
    out = {}
    for case in ("E1", "E2"):
        table = read_delta_r_table(d / f"en15302_{case}_delta_r.csv")
        ref = np.loadtxt(d / f"en15302_{case}_conicity.csv", delimiter=",", comments="#", skiprows=2)
        out[case] = (table, ref[:, 0], ref[:, 1])
    return out


@pytest.fixture(scope="session")
def law_brand_flange_orbits_200():
    """The Law & Brand wheelset's two exact flange orbits at 200 ft/s (``a3 = 2.5344``).

    ``(cycles, orbits)``: the SIDF limit cycles of :func:`hunting_limit_cycles` (stable, then
    unstable) and the exact periodic orbits shot from each at the default tolerances
    (0.0456 ft stable, 0.2173 ft unstable).  Each costs seconds (the flange's kinks slow the
    integrator): computed once, shared by ``tests/studies/test_law_brand.py`` and
    ``tests/wheelset/test_orbit_minimal_period.py``.  Frozen results: no test can alter them.
    """
    from dfhunt.studies.law_brand import law_brand_profile
    from dfhunt.wheelset.flange import flange_contact
    from dfhunt.wheelset.hunting import hunting_limit_cycles
    from dfhunt.wheelset.orbits import periodic_orbit
    from dfhunt.wheelset.parameters import get_preset

    params, prof = get_preset("law-brand"), law_brand_profile(2.5344)
    fl = (flange_contact(0.03, 2e5, params=params),)
    cycles = hunting_limit_cycles(params, prof, 200.0, conicity_df="sidf", lateral_blocks=fl)
    return cycles, tuple(periodic_orbit(params, prof, 200.0, guess=c, lateral_blocks=fl) for c in cycles)


class _ProtocolOnly:
    """A profile seen through the profile protocol only (no coefficients, no ``delta_r_slope``):
    code given it takes the generic route of any profile (slopes by differences)."""

    def __init__(self, prof, name=None):
        self._p = prof
        self.name, self.length_unit, self.max_amplitude = name or prof.name, prof.length_unit, prof.max_amplitude

    def conicity_map(self, y):
        return self._p.conicity_map(y)

    def gravitational_force(self, y, W, l):
        return self._p.gravitational_force(y, W, l)

    def yaw_gravitational_stiffness(self, y, W, l):
        return self._p.yaw_gravitational_stiffness(y, W, l)

    def to_dict(self):
        return self._p.to_dict()


@pytest.fixture(scope="session")
def protocol_only():
    """The class wrapping a profile so that only the profile protocol shows (session scope: usable
    with hypothesis)."""
    return _ProtocolOnly
