"""A Ctrl-C in the middle of a call to the embedded scheduler leaves no traceback behind.

Seen once in CI (issue 24): the interrupt landed during ``client.scatter``; the scheduler's
handler of the scatter then failed (``KeyError`` of a worker that had closed) and asyncio printed
"Task exception was never retrieved" with its traceback on stderr, before the command's one line.
Here the cluster and the client are stand-ins, so that the interrupt lands exactly there.
"""

from __future__ import annotations

import logging
import pytest

from dfhunt.studies.fleet import _run as fleet_mod


def _raised_in(filename: str) -> BaseException:
    """An exception whose traceback runs through a frame of ``filename``."""
    code = compile("raise KeyError('tcp://127.0.0.1:41817')", filename, "exec")
    try:
        exec(code, {})
    except KeyError as exc:
        return exc
    raise AssertionError("not raised")  # pragma: no cover


def _record(exc) -> logging.LogRecord:
    return logging.LogRecord("asyncio", logging.ERROR, __file__, 1, "Task exception was never retrieved",
                             None, (type(exc), exc, exc.__traceback__))


def test_the_filter_drops_only_errors_raised_inside_distributed():
    echo = fleet_mod._SchedulerEcho()
    site = f"{'/'}venv{'/'}lib{'/'}distributed{'/'}scheduler.py".replace("/", fleet_mod.os.sep)
    assert not echo.filter(_record(_raised_in(site)))
    assert echo.filter(_record(_raised_in("/home/me/my_app.py")))
    plain = logging.LogRecord("asyncio", logging.ERROR, __file__, 1, "no exception", None, None)
    assert echo.filter(plain)


class _Cluster:
    closed = False

    def __init__(self, **kwargs):
        pass

    def close(self):
        type(self).closed = True


class _Client:
    closed = False

    def __init__(self, cluster):
        pass

    def scatter(self, *args, **kwargs):
        raise KeyboardInterrupt  # the Ctrl-C lands in the scatter

    def close(self):
        type(self).closed = True


@pytest.fixture
def asyncio_log():
    logs = [logging.getLogger(name) for name in ("asyncio", "tornado.application")]
    before = [list(log.filters) for log in logs]
    yield logs[0]
    for log, filters in zip(logs, before):
        log.filters[:] = filters


def test_an_interrupt_in_the_scatter_closes_and_silences_the_echo(monkeypatch, asyncio_log, caplog):
    pytest.importorskip("dask.distributed")
    import dask.distributed

    monkeypatch.setattr(dask.distributed, "LocalCluster", _Cluster)
    monkeypatch.setattr(dask.distributed, "Client", _Client)
    with pytest.raises(KeyboardInterrupt):
        fleet_mod._run_on_dask(["a.prw"], None, None, lambda row: None,
                               client=None, scheduler=None, workers=1)
    assert _Cluster.closed and _Client.closed
    exc = _raised_in(fleet_mod.os.sep.join(["", "site-packages", "distributed", "core.py"]))
    asyncio_log.error("Task exception was never retrieved", exc_info=(type(exc), exc, exc.__traceback__))
    asyncio_log.error("an asyncio error of the user's own")
    logging.getLogger("tornado.application").error("Exception in callback",
                                                   exc_info=(type(exc), exc, exc.__traceback__))
    logged = [r.getMessage() for r in caplog.records if r.name in ("asyncio", "tornado.application")]
    assert logged == ["an asyncio error of the user's own"]


def test_a_users_client_leaves_the_asyncio_log_alone(asyncio_log):
    with pytest.raises(KeyboardInterrupt):
        fleet_mod._run_on_dask(["a.prw"], None, None, lambda row: None,
                               client=_Client(None), scheduler=None, workers=1)
    assert not any(isinstance(f, fleet_mod._SchedulerEcho) for f in asyncio_log.filters)
