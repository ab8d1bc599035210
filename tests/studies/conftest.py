"""Fixtures shared by the tests of the Law & Brand study (computed once per session)."""

import pytest

from dfhunt.studies.law_brand import flange_study
from dfhunt.wheelset.flange import flange_contact
from dfhunt.wheelset.parameters import get_preset


@pytest.fixture(scope="session")
def params():
    return get_preset("law-brand")


@pytest.fixture(scope="session")
def study():
    return flange_study()


@pytest.fixture(scope="session")
def fl():
    # Appendix B / Law & Brand: clearance 0.03 ft, flange stiffness 2e5 lbf/ft (typed here)
    return flange_contact(0.03, 2e5)
