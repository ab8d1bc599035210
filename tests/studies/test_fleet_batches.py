"""assess_fleet submits its profiles to Dask in batches: the same rows as serially, in order.

Batches keep the scheduler's per-task cost small against a profile's ~50 ms; a batch whose
worker dies is submitted again profile by profile, so each row still carries its own outcome.
"""

from __future__ import annotations

import json
import os

import pytest
from hypothesis import given
from hypothesis import strategies as st

from dfhunt.studies.fleet import _run as fleet_mod
from dfhunt.studies.fleet import TASK_BATCH, assess_fleet, expand_wheel_paths
from dfhunt.studies.fleet._synth import synthetic_fleet

RAIL = "uic60"
AMPLITUDES = 21


def canonical(rows) -> str:
    return json.dumps(sorted(rows, key=lambda r: r["profile"]), sort_keys=True)


@given(n=st.integers(0, 3000), workers=st.integers(1, 64))
def test_batches_cover_the_profiles_in_order_and_balance_the_workers(n, workers):
    pending = [f"p{i}" for i in range(n)]
    batches = fleet_mod._batches(pending, workers)
    assert [p for b in batches for p in b] == pending
    assert all(1 <= len(b) <= TASK_BATCH for b in batches)
    if n >= 4 * workers:
        assert len(batches) >= 4 * workers or all(len(b) == TASK_BATCH for b in batches[:-1])


@pytest.fixture(scope="module")
def wheels(tmp_path_factory):
    d = tmp_path_factory.mktemp("batches") / "wheels"
    synthetic_fleet(7, 77, d)
    (d / "broken.prw").write_text("not a profile\n")
    return d


@pytest.fixture()
def client(dask_client):
    """The session's Dask client (``tests/studies/conftest.py``): one cluster for every cluster test."""
    return dask_client


@pytest.fixture()
def batches_of_three(monkeypatch):
    monkeypatch.setattr(fleet_mod, "_batches",
                        lambda pending, workers: [pending[i:i + 3] for i in range(0, len(pending), 3)])


def test_batched_rows_are_the_serial_rows(wheels, client, batches_of_three):
    serial = assess_fleet(wheels, RAIL, amplitudes=AMPLITUDES, workers=1)
    seen = []
    batched = assess_fleet(wheels, RAIL, amplitudes=AMPLITUDES, client=client, progress=seen.append)
    assert canonical(batched.rows()) == canonical(serial.rows())
    assert list(batched.profile) == list(serial.profile) == expand_wheel_paths(wheels)
    assert [p.done for p in seen] == list(range(len(serial.profile) + 1))


def test_a_killed_worker_loses_no_row_of_its_batch(wheels, client, batches_of_three,
                                                               tmp_path):
    from dask.distributed import WorkerPlugin

    marker = tmp_path / "killed"

    class KillOnce(WorkerPlugin):
        def __init__(self, marker):
            self.marker = str(marker)

        def transition(self, key, start, finish, **kwargs):
            if finish == "executing":
                try:
                    os.close(os.open(self.marker, os.O_CREAT | os.O_EXCL))
                except FileExistsError:
                    return
                os._exit(1)

    client.register_plugin(KillOnce(marker), name="kill-once-batches")
    try:
        res = assess_fleet(wheels, RAIL, amplitudes=AMPLITUDES, client=client)
    finally:
        client.unregister_worker_plugin("kill-once-batches")
    assert marker.exists()
    assert sorted(res.profile) == sorted(expand_wheel_paths(wheels))   # every row, once
    assert int(sum(res.ok)) == 7                                        # none failed by the kill


def test_embedded_cluster_workers_without_the_malloc_trim_threshold(monkeypatch):
    # Dask's nannies set MALLOC_TRIM_THRESHOLD_=65536 in the workers, which freezes glibc's
    # dynamic mmap threshold (a row took 12-16 % more CPU); the embedded cluster drops it,
    # keeps Dask's other variables, and leaves the user's configuration as it was
    import logging

    import dask
    import dask.distributed

    key = "distributed.nanny.pre-spawn-environ"
    before = dict(dask.config.get(key))
    seen = {}

    def cluster(**kw):
        seen.update(environ=dict(dask.config.get(key)), kw=kw)
        return "the cluster"

    monkeypatch.setattr(dask.distributed, "LocalCluster", cluster)
    assert fleet_mod.embedded_cluster(3, logging.CRITICAL) == "the cluster"
    assert seen["environ"] == {k: v for k, v in before.items() if k != "MALLOC_TRIM_THRESHOLD_"}
    assert "MALLOC_TRIM_THRESHOLD_" not in seen["environ"]
    assert seen["kw"]["n_workers"] == 3 and seen["kw"]["threads_per_worker"] == 1
    assert seen["kw"]["processes"] is True
    assert dict(dask.config.get(key)) == before
