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


#: The shared Dask cluster and client (:func:`dask_cluster`), and the last test that uses them.
_SHARED_DASK: dict = {}
_LAST_DASK_TEST: list = []


def pytest_collection_modifyitems(config, items):
    """Note the last collected test that uses the shared cluster (it is closed after it)."""
    users = [it.nodeid for it in items if "dask_cluster" in getattr(it, "fixturenames", ())]
    _LAST_DASK_TEST[:] = users[-1:]


@pytest.fixture()
def dask_cluster():
    """One Dask ``LocalCluster`` shared by the session's cluster tests.

    Two single-threaded worker *processes* (the tests kill a worker with ``os._exit``: only a
    separate process can die without taking pytest along), no dashboard.  Starting a cluster
    costs seconds, so it is started on first use and kept for the session's other cluster
    tests; an idle cluster still costs about a tenth of a core (heartbeats), so it is closed
    right after the last test that uses it (:func:`pytest_runtest_teardown`), not at the end of
    the session.  The tests that need an embedded cluster of their own (``workers=2``) still
    start one through ``assess_fleet``.
    """
    distributed = pytest.importorskip("dask.distributed")
    import logging

    if "cluster" not in _SHARED_DASK:
        _SHARED_DASK["cluster"] = distributed.LocalCluster(
            n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None,
            silence_logs=logging.ERROR, scheduler_kwargs={"dashboard_address": ":0"})
    return _SHARED_DASK["cluster"]


@pytest.fixture()
def dask_client(dask_cluster):
    """A ``Client`` of :func:`dask_cluster`, shared like it."""
    from dask.distributed import Client

    if "client" not in _SHARED_DASK:
        _SHARED_DASK["client"] = Client(dask_cluster)
    return _SHARED_DASK["client"]


def _close_shared_dask():
    for key in ("client", "cluster"):
        obj = _SHARED_DASK.pop(key, None)
        if obj is not None:
            obj.close()


def pytest_runtest_teardown(item, nextitem):
    """Close the shared cluster after the last test that uses it (or the session's last)."""
    if _SHARED_DASK and (nextitem is None or item.nodeid in _LAST_DASK_TEST):
        _close_shared_dask()


def pytest_sessionfinish(session, exitstatus):
    _close_shared_dask()
