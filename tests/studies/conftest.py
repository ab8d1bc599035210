"""Fixtures computed once per session: the Law & Brand study's, and one Dask cluster for the fleet tests."""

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


@pytest.fixture(scope="session")
def dask_cluster():
    """One Dask ``LocalCluster`` for every cluster test of the session (started on first use).

    Two single-threaded worker *processes* (the tests kill a worker with ``os._exit``: only a
    separate process can die without taking pytest along), no dashboard.  Starting a cluster
    costs seconds; the tests that need an embedded cluster of their own (``workers=2``) still
    start one through ``assess_fleet``.
    """
    distributed = pytest.importorskip("dask.distributed")
    import logging

    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None, silence_logs=logging.ERROR,
                                  scheduler_kwargs={"dashboard_address": ":0"}) as lc:
        yield lc


@pytest.fixture(scope="session")
def dask_client(dask_cluster):
    """A ``Client`` of :func:`dask_cluster`, shared by the session."""
    from dask.distributed import Client

    with Client(dask_cluster) as c:
        yield c
