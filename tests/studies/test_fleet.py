"""assess_fleet: one row per profile, identical rows however it ran, nothing lost, nothing twice.

A small synthetic fleet (six worn S1002 wheels, a file that is no profile and a rail file
among the wheels) runs serially, on an embedded LocalCluster, through a scheduler address and
a Client, with a worker killed mid-run and with an interruption and a resumption.  The cluster
is the session's (``dask_cluster`` in ``conftest.py``, closed after its last test: two worker processes,
no dashboard), shared with the other cluster tests.
"""

from __future__ import annotations

import json
import math
import os
import shutil
import sys

import numpy as np
import pytest

from dfhunt.geometry import (contact_geometry, get_profile_data, pair_creep_coefficients, profile_data_path,
                             read_profile)
from dfhunt.studies.fleet import _run as fleet_mod
from dfhunt.studies.fleet import FleetProgress, assess_fleet, expand_wheel_paths
from dfhunt.studies.fleet._profile import COLUMNS, STRING_COLUMNS, assess_profile, fleet_settings
from dfhunt.studies.fleet._results import read_fleet_results
from dfhunt.studies.fleet._journal import Journal, JournalMismatch
from dfhunt.studies.fleet._synth import synthetic_fleet
from dfhunt.wheelset import get_preset
from dfhunt.wheelset import bifurcation_diagram

RAIL = "uic60"                                   # built-in: UIC60 as installed (1:40)
AMPLITUDES = 21
N_WORN = 4
FT = 0.3048


def stop_after(k):
    """A progress callback that interrupts the run (as Ctrl-C would) after ``k`` rows."""
    def callback(p: FleetProgress):
        if p.done == k:
            raise KeyboardInterrupt
    return callback


def canonical(rows) -> str:
    """Rows as text (NaN == NaN), for comparing runs exactly."""
    return json.dumps(sorted(rows, key=lambda r: r["profile"]), sort_keys=True)


@pytest.fixture(scope="module")
def wheel_dir(tmp_path_factory):
    d = tmp_path_factory.mktemp("fleet") / "wheels"
    synthetic_fleet(N_WORN, 2024, d)
    (d / "broken.prw").write_text("this is not a profile\n")
    shutil.copy(profile_data_path(RAIL), d / "a_rail.prw")   # a rail where a wheel should be
    return d


@pytest.fixture(scope="module")
def serial(wheel_dir, tmp_path_factory):
    out = tmp_path_factory.mktemp("serial") / "serial.csv"
    res = assess_fleet(wheel_dir, RAIL, out=out, amplitudes=AMPLITUDES, workers=1)
    return res, out


@pytest.fixture()
def cluster(dask_cluster):
    """The session's LocalCluster (``tests/studies/conftest.py``): one for every cluster test."""
    return dask_cluster


# -- the per-profile assessment ----------------------------------------------------------
def test_row_matches_the_pipeline_done_by_hand(wheel_dir, serial):
    path = str(wheel_dir / "wheel_0003.prw")
    row = next(r for r in serial[0].rows() if r["profile"] == path)
    wheel, rail = read_profile(path), get_profile_data(RAIL)
    g = contact_geometry(wheel, rail, np.round(np.arange(-120, 121) * 0.1, 10))   # -12 .. 12 mm
    # the EN 15302 set-up: wheel radius 460 mm, measuring circles 1500 mm apart
    params = get_preset("garg-base").replace(r0=0.46 / FT, l=0.75 / FT)
    # the pair's own creep coefficients (assess_fleet's default, as dfhunt fleet's): Kalker at
    # y = 0 under the preset's axle load (lbf -> N), f_T = f11, f_L = f22 per wheel
    pc = pair_creep_coefficients(g, params.W * params.units.factor_to_si({"force": 1}))
    params, _ = pc.to_params(params)
    prof = g.to_profile().to_length_unit("ft")
    from dfhunt.wheelset.plausibility import ImplausibleValueWarning

    with pytest.warns(ImplausibleValueWarning, match="conicity"):  # by hand, the warning is the flag
        d = bifurcation_diagram(params, prof, conicity_df="sidf",
                                amplitudes=np.linspace(0, prof.max_amplitude, AMPLITUDES))
    assert row["status"] == "ok"
    assert row["conicity_3mm"] == pytest.approx(g.equivalent_conicity([3.0]).conicity[0], rel=1e-12)
    assert (row["hopf_speed"], row["hopf_kind"]) == (d.hopf_speed, d.hopf_kind)
    assert (row["lowest_speed"], row["lowest_speed_at"]) == (d.lowest_speed, d.lowest_speed_at)
    # the highest speed with a cycle: the Hopf point, a maximum fold or the last valid row
    last = np.flatnonzero(d.valid)[-1]
    candidates = [(d.speed[last], d.amplitude[last], "validity limit")]
    candidates += [(f.speed, f.amplitude, "fold") for f in d.folds if f.kind == "maximum"]
    candidates += [(d.hopf_speed, 0.0, "hopf")] if np.isfinite(d.hopf_speed) else []
    top = max(candidates, key=lambda c: c[0])
    assert (row["fold_speed"], row["fold_amplitude"], row["fold_at"]) == top
    lo, hi = g.valid_range()
    assert row["max_amplitude"] == pytest.approx(min(-lo, hi) / 304.8, rel=1e-12)


def test_a_worn_wheel_with_a_contact_jump_at_the_centre_is_flagged_in_its_row(wheel_dir):
    """wheel_0003 (seed 2024) jumps from the tread to the flange root within 0.3 mm of y = 0:
    its contact table's centred slope gives Delta_r'(0)/2 > 1, beyond a 45-degree contact.
    That is the measured profile's, not a user's typo: the row's reason flags it (with the
    value, read here off the table's central difference) and no worker warns; a conicity the
    user gives (3.5) still warns."""
    import warnings

    from dfhunt.studies.fleet._profile import IMPLAUSIBLE_CONICITY
    from dfhunt.wheelset import linear_stability
    from dfhunt.wheelset.plausibility import ImplausibleValueWarning

    path = str(wheel_dir / "wheel_0003.prw")
    g = contact_geometry(read_profile(path), get_profile_data(RAIL), np.round(np.arange(-120, 121) * 0.1, 10))
    assert any(abs(j["y_from"]) < 0.5 for j in g.jumps)              # the jump near the centre
    i0 = int(np.flatnonzero(g.y == 0.0)[0])
    slope = (g.delta_r[i0 + 1] - g.delta_r[i0 - 1]) / (g.y[i0 + 1] - g.y[i0 - 1])  # mm/mm
    with warnings.catch_warnings():
        warnings.simplefilter("error", ImplausibleValueWarning)
        row = assess_profile(path, get_profile_data(RAIL), fleet_settings(RAIL, amplitudes=AMPLITUDES))
    assert row["status"] == "ok" and np.isfinite(row["hopf_speed"])
    note = next(n for n in row["reason"].split("; ") if n.startswith(IMPLAUSIBLE_CONICITY))
    value = float(note.split("= ")[1].split()[0])
    assert value > 1.0 and value == pytest.approx(slope / 2, rel=0.05)
    # a wheel without such a jump carries no flag
    plain = assess_profile(str(wheel_dir / "wheel_0001.prw"), get_profile_data(RAIL),
                           fleet_settings(RAIL, amplitudes=AMPLITUDES))
    assert IMPLAUSIBLE_CONICITY not in plain["reason"]
    with pytest.warns(ImplausibleValueWarning, match=r"conicity = 3\.5 is far outside"):
        linear_stability(get_preset("garg-base"), 3.5)


def test_failures_are_rows_and_the_batch_goes_on(serial, wheel_dir):
    res = serial[0]
    by = {r["profile"]: r for r in res.rows()}
    assert len(by) == N_WORN + 2
    broken = by[str(wheel_dir / "broken.prw")]
    assert broken["status"] == "failed" and "no points" in broken["reason"]
    rail_row = by[str(wheel_dir / "a_rail.prw")]
    assert rail_row["status"] == "failed" and "rail" in rail_row["reason"]
    assert all(math.isnan(rail_row[c]) for c in COLUMNS if c not in STRING_COLUMNS)
    assert sum(r["status"] == "ok" for r in by.values()) == N_WORN
    assert all(np.isfinite(r["lowest_speed"]) and np.isfinite(r["conicity_3mm"])
               for r in by.values() if r["status"] == "ok")


def test_assess_profile_never_raises(tmp_path):
    row = assess_profile(str(tmp_path / "missing.prw"), get_profile_data(RAIL),
                         fleet_settings(RAIL, conicity_df="report", amplitudes=AMPLITUDES))
    assert row["status"] == "failed" and "not found" in row["reason"]


def test_overrides_beat_the_geometry(wheel_dir):
    s = fleet_settings(RAIL, overrides={"r0": 1.25, "k_y": 2e4})
    m = s.model()
    assert (m.r0, m.l, m.k_y) == (1.25, 0.75 / FT, 2e4)


# -- identical rows whichever way it ran ---------------------------------------------------
def test_local_cluster_scheduler_and_client_give_identical_rows(serial, wheel_dir, cluster, tmp_path):
    from dask.distributed import Client

    ref_rows, ref_file = serial[0].rows(), serial[1]
    local = assess_fleet(wheel_dir, RAIL, out=tmp_path / "local.csv", amplitudes=AMPLITUDES,
                         workers=2)
    remote = assess_fleet(wheel_dir, RAIL, out=tmp_path / "remote.csv", amplitudes=AMPLITUDES,
                          scheduler=cluster.scheduler_address)
    with Client(cluster) as client:
        mine = assess_fleet(wheel_dir, RAIL, amplitudes=AMPLITUDES, client=client)
    for res in (local, remote, mine):
        assert canonical(res.rows()) == canonical(ref_rows)
    ref_bytes = ref_file.read_bytes()
    assert (tmp_path / "local.csv").read_bytes() == ref_bytes
    assert (tmp_path / "remote.csv").read_bytes() == ref_bytes


def test_a_killed_worker_has_its_task_retried(wheel_dir, cluster, tmp_path):
    from dask.distributed import Client, WorkerPlugin

    marker = tmp_path / "killed"

    class KillOnce(WorkerPlugin):
        """Kills its worker process the first time any task starts executing."""

        def __init__(self, marker):
            self.marker = str(marker)

        def transition(self, key, start, finish, **kwargs):
            if finish == "executing":
                try:  # atomic: of two workers starting at once, only one dies
                    os.close(os.open(self.marker, os.O_CREAT | os.O_EXCL))
                except FileExistsError:
                    return
                os._exit(1)

    seen = []
    with Client(cluster) as client:
        client.register_plugin(KillOnce(marker), name="kill-once")
        try:
            res = assess_fleet(wheel_dir, RAIL, out=tmp_path / "k.parquet", amplitudes=AMPLITUDES,
                               client=client, progress=seen.append)
        finally:
            client.unregister_worker_plugin("kill-once")
    assert marker.exists()                                   # a worker did die mid-run
    paths = expand_wheel_paths(wheel_dir)
    assert sorted(res.profile) == sorted(paths)              # every row, exactly once
    assert [p.done for p in seen] == list(range(len(paths) + 1))
    assert int(np.sum(res.ok)) == N_WORN                     # the killed task was rerun, not failed
    assert not (tmp_path / "k.parquet.journal").exists()


# -- nothing lost: journal, interruption, resumption ---------------------------------------
def test_interrupted_run_resumes_without_recomputing(serial, wheel_dir, tmp_path, monkeypatch):
    calls = []
    real = fleet_mod.assess_profile

    def counting(path, rail, settings):
        calls.append(path)
        return real(path, rail, settings)

    monkeypatch.setattr(fleet_mod, "assess_profile", counting)
    out = tmp_path / "r.csv"
    k = 3
    with pytest.raises(KeyboardInterrupt):
        assess_fleet(wheel_dir, RAIL, out=out, amplitudes=AMPLITUDES, workers=1, progress=stop_after(k))
    journal = out.with_name("r.csv.journal")
    lines = journal.read_text().splitlines()
    assert len(lines) == 1 + k and not out.exists()
    first = list(calls)
    seen = []
    res = assess_fleet(wheel_dir, RAIL, out=out, amplitudes=AMPLITUDES, workers=1, resume=True,
                       progress=seen.append)
    n = N_WORN + 2
    # the journal's ok rows are not computed again; its failed rows (a_rail.prw and broken.prw
    # sort first) are retried, with the profiles the interrupted run never reached
    journaled = [json.loads(ln) for ln in lines[1:]]
    failed_first = sorted(r["profile"] for r in journaled if r["status"] != "ok")
    assert [os.path.basename(p) for p in failed_first] == ["a_rail.prw", "broken.prw"]
    never_reached = [p for p in expand_wheel_paths(wheel_dir) if p not in first]
    assert len(never_reached) == n - k
    assert sorted(calls[k:]) == sorted(failed_first + never_reached)   # each once, no ok row
    assert (seen[0].done, seen[0].resumed, seen[0].retried) == (k - 2, k - 2, 2)
    assert seen[-1].done == n
    assert canonical(res.rows()) == canonical(serial[0].rows())
    assert out.read_bytes() == serial[1].read_bytes()
    assert not journal.exists()


def test_a_torn_last_line_is_cut_and_its_row_recomputed(serial, wheel_dir, tmp_path):
    out = tmp_path / "t.csv"
    with pytest.raises(KeyboardInterrupt):
        assess_fleet(wheel_dir, RAIL, out=out, amplitudes=AMPLITUDES, workers=1,
                     progress=stop_after(2))
    journal = out.with_name("t.csv.journal")
    with open(journal, "a") as fh:
        fh.write('{"profile": "half a ro')              # the crash happened mid-write
    res = assess_fleet(wheel_dir, RAIL, out=out, amplitudes=AMPLITUDES, workers=1, resume=True)
    assert canonical(res.rows()) == canonical(serial[0].rows())


def test_resume_refuses_other_settings_and_other_guards(wheel_dir, tmp_path):
    out = tmp_path / "g.csv"
    with pytest.raises(KeyboardInterrupt):
        assess_fleet(wheel_dir, RAIL, out=out, amplitudes=AMPLITUDES, workers=1,
                     progress=stop_after(1))
    with pytest.raises(JournalMismatch, match="other settings"):
        assess_fleet(wheel_dir, RAIL, out=out, amplitudes=AMPLITUDES, workers=1, resume=True,
                     conicity_df="report")
    with pytest.raises(FileExistsError, match="--resume"):
        assess_fleet(wheel_dir, RAIL, out=out, amplitudes=AMPLITUDES, workers=1)
    with pytest.raises(FileNotFoundError, match="no journal"):
        assess_fleet(wheel_dir, RAIL, out=tmp_path / "never.csv", workers=1, resume=True)
    (tmp_path / "exists.csv").write_text("mine\n")
    with pytest.raises(FileExistsError, match="refusing to overwrite"):
        assess_fleet(wheel_dir, RAIL, out=tmp_path / "exists.csv", workers=1)
    assert (tmp_path / "exists.csv").read_text() == "mine\n"


def test_journal_is_locked_while_open(tmp_path):
    path = tmp_path / "j"
    j = Journal.create(path, {"a": 1})
    try:
        with pytest.raises(OSError, match="in use"):
            Journal.resume(path, {"a": 1})
        assert j.append({"profile": "x", "v": 1.5}) and not j.append({"profile": "x", "v": 2})
    finally:
        j.close()
    with Journal.resume(path, {"a": 1}) as again:
        assert again.rows == {"x": {"profile": "x", "v": 1.5}}


# -- files ------------------------------------------------------------------------------------
def test_parquet_carries_units_settings_and_version(serial, wheel_dir, tmp_path):
    import pyarrow.parquet as pq

    from dfhunt import __version__

    res = serial[0]
    path = res.write(tmp_path / "r.parquet")
    schema = pq.read_schema(path)
    meta = {k.decode(): v.decode() for k, v in schema.metadata.items()}
    units = json.loads(meta["dfhunt.units"])
    assert units["lowest_speed"] == "ft/s" and units["fold_amplitude"] == "ft"
    assert units["conicity_3mm"] == "1"  # dimensionless, written 1 as in every conicity table
    assert schema.field("hopf_speed").metadata[b"unit"] == b"ft/s"
    settings = json.loads(meta["dfhunt.settings"])
    assert settings["conicity_df"] == "sidf" and settings["rail"] == RAIL
    assert settings["r0_used"] == pytest.approx(0.46 / FT) and settings["amplitudes"] == AMPLITUDES
    assert meta["dfhunt.version"] == __version__
    assert canonical(read_fleet_results(path).rows()) == canonical(res.rows())
    assert schema.names == list(COLUMNS)


def test_csv_has_units_line_then_provenance(serial):
    res, path = serial
    lines = path.read_text().splitlines()
    assert lines[0].startswith("# units: profile=, status=, reason=, conicity_3mm=1, hopf_speed=ft/s")
    assert lines[1].startswith("# dfhunt: ")
    assert json.loads(lines[2][len("# settings: "):])["conicity_df"] == "sidf"
    inputs = json.loads(lines[3][len("# inputs: "):])  # what a resumption compares (issue 24.1)
    assert sorted(inputs["wheels"]) == sorted(res.profile) and len(inputs["rail_sha256"]) == 16
    assert lines[4] == ",".join(COLUMNS)
    back = read_fleet_results(path)
    assert canonical(back.rows()) == canonical(res.rows()) and back.inputs == res.inputs


# -- inputs, summary, progress -------------------------------------------------------------
def test_expand_wheel_paths(wheel_dir):
    d = str(wheel_dir)
    all_ = expand_wheel_paths(d)
    assert all_ == sorted(all_) and len(all_) == N_WORN + 2          # manifest.json left out
    assert expand_wheel_paths([f"{d}/wheel_000[12].prw"]) == [f"{d}/wheel_0001.prw", f"{d}/wheel_0002.prw"]
    one = f"{d}/wheel_0002.prw"
    assert expand_wheel_paths([one, d])[0] == one and len(expand_wheel_paths([one, d])) == len(all_)
    with pytest.raises(ValueError, match="matches no file"):
        expand_wheel_paths([f"{d}/nothing_*.prw"])
    with pytest.raises(ValueError, match="empty"):
        expand_wheel_paths([])


def test_summary_counts_and_worst_first(serial):
    res = serial[0]
    s = res.summary(worst=3)
    ok = [r for r in res.rows() if r["status"] == "ok"]
    assert (s["profiles"], s["ok"], s["failed"]) == (N_WORN + 2, N_WORN, 2)
    expected = sorted(ok, key=lambda r: (r["lowest_speed"], r["profile"]))[:3]
    assert [r["profile"] for r in s["worst"]] == [r["profile"] for r in expected]
    c = np.array([r["conicity_3mm"] for r in ok])
    assert s["conicity_3mm"]["median"] == pytest.approx(float(np.median(c)))
    assert (s["conicity_3mm"]["min"], s["conicity_3mm"]["max"]) == (c.min(), c.max())
    text = res.summary_text(worst=3)
    assert f"{N_WORN + 2} profiles: {N_WORN} ok, 2 failed" in text
    assert "lowest_speed [ft/s]" in text and expected[0]["profile"] in text
    # each of the lowest rows in ft/s and in km/h (1 ft/s = 0.3048 * 3.6 km/h, by definition)
    for r in expected:
        v = r["lowest_speed"]
        assert f"{v:10.2f} ft/s ({v * 0.3048 * 3.6:6.1f} km/h)  conicity_3mm {r['conicity_3mm']:.3f}" in text


def test_fleet_histograms(serial):
    h = serial[0].plot(bins=5)
    assert h.axes.shape == (1, 2) and h.lines.shape == (1, 2)
    assert sum(b.get_height() for b in h.lines[0, 0]) == N_WORN
    assert "ft/s" in h.axes[0, 1].get_xlabel()


def test_progress_rate_and_eta():
    p = FleetProgress(total=100, done=30, failed=2, resumed=10, elapsed=4.0)
    assert p.rate == 5.0 and p.eta == 14.0
    assert math.isnan(FleetProgress(10, 3, 0, 3, 1.0).rate)


@pytest.mark.parametrize("kw, exc, match", [
    ({"workers": 0}, ValueError, "workers"),
    ({"workers": 2, "scheduler": "tcp://127.0.0.1:1"}, ValueError, "embedded cluster"),
    ({"client": object(), "scheduler": "tcp://127.0.0.1:1"}, ValueError, "not both"),
    ({"conicity_df": "mean"}, ValueError, "conicity_df"),
    ({"amplitudes": [0.001, 0.002, 0.003]}, ValueError, "starting at 0"),
    ({"overrides": {"mass": 1.0}}, ValueError, "unknown parameter"),
    ({"resume": True}, ValueError, "needs `out`"),
    ({"colour": "red"}, TypeError, "colour"),
])
def test_bad_arguments(wheel_dir, kw, exc, match):
    kw.setdefault("workers", None if ("client" in kw or "scheduler" in kw) else 1)
    with pytest.raises(exc, match=match):
        assess_fleet(wheel_dir, RAIL, **kw)


def test_missing_dask_says_what_to_install(wheel_dir, monkeypatch):
    monkeypatch.setitem(sys.modules, "dask.distributed", None)
    with pytest.raises(ImportError, match=r"dfhunt\[fleet\]"):
        assess_fleet(wheel_dir, RAIL, workers=2, amplitudes=AMPLITUDES)


def test_dask_and_pyarrow_are_imported_lazily():
    import subprocess

    code = ("import sys, dfhunt.studies, dfhunt.cli.fleet, dfhunt.plotting.fleet; "
            "print(sorted(m for m in ('dask', 'distributed', 'pyarrow') "
            "if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"


def test_the_same_worn_pair_assessed_alone_still_warns(wheel_dir):
    """Outside a fleet row nothing carries the flag but the warning: ``assess`` (and so
    ``dfhunt assess --wheel``) of the wheel with the jump warns of its centred conicity; the
    fleet row's guard drops that one warning only, and lets any other through."""
    import warnings

    from dfhunt.geometry import pair_source
    from dfhunt.studies import assess
    from dfhunt.studies.fleet._profile import conicity_flagged_not_warned
    from dfhunt.wheelset.plausibility import ImplausibleValueWarning

    source = pair_source(read_profile(str(wheel_dir / "wheel_0003.prw")), get_profile_data(RAIL))
    params = source.vehicle(get_preset("garg-base"))[0]
    with pytest.warns(ImplausibleValueWarning, match="conicity"):
        assess(params, source.profile, amplitudes=np.linspace(0, source.profile.max_amplitude, 21))
    with warnings.catch_warnings(record=True) as shown:
        warnings.simplefilter("always")
        with conicity_flagged_not_warned():
            warnings.warn(ImplausibleValueWarning("conicity = 3.5 ...", "conicity", "conicity"))
            warnings.warn(ImplausibleValueWarning("speed = 1e9 ...", "speed", "speed"))
            warnings.warn("another warning")
    assert [str(w.message) for w in shown] == ["speed = 1e9 ...", "another warning"]
    with warnings.catch_warnings(record=True) as shown:  # a row that fails keeps its warnings
        warnings.simplefilter("always")
        with pytest.raises(RuntimeError), conicity_flagged_not_warned():
            warnings.warn("said before the failure")
            raise RuntimeError("the row fails")
    assert [str(w.message) for w in shown] == ["said before the failure"]
