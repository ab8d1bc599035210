"""The fuzz suite's harness: run ``dfhunt`` in-process and check the reliability invariants.

The invariants (the reliability issue), checked on every run by :func:`check_run`:

* the exit status is 0 or 2 (never 1, an internal error, nor a traceback);
* on 2, exactly one line on stderr, ``dfhunt: error: ...``;
* on 0, every stderr line is dfhunt's own (a progress line, ``wrote FILE`` or a one-line
  ``dfhunt: warning:``), never a multi-line numpy warning block;
* no NaN or inf (JSON ``null``) in any row or field marked valid;
* nothing half-written: no ``.*.part`` temporary file and no ``.dfhunt-partial-*`` staging
  directory is left anywhere under the test's directory;
* no existing file is touched (:class:`Sentinels`).

The suite is bounded: every test has ``max_examples`` and ``deadline=None`` and the whole
suite runs in under two minutes on a loaded two-core machine (``FUZZ_SETTINGS``);
``DFHUNT_FUZZ_EXAMPLES=N`` multiplies the examples (and lifts derandomization) for a longer
local hunt.
"""

from __future__ import annotations

import contextlib
import csv
import io
import json
import math
import os
import pathlib
import shlex
import types

import pytest
from hypothesis import HealthCheck, event, settings
from hypothesis.errors import InvalidArgument

from dfhunt.cli import main

#: Multiplier of every test's example count (1 in CI); above 1 the examples are random.
SCALE = max(1, int(os.environ.get("DFHUNT_FUZZ_EXAMPLES", "1") or "1"))

#: The suite's hypothesis profile (registered, not loaded: other tests keep their defaults).
#: Test modules use ``settings(settings.get_profile("dfhunt-fuzz"), max_examples=...)``.
settings.register_profile(
    "dfhunt-fuzz", deadline=None, derandomize=SCALE == 1, database=None, print_blob=True,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large, HealthCheck.filter_too_much],
)


def run_cli(argv) -> tuple[int, str, str]:
    """``dfhunt ARGV`` in this process: ``(exit status, stdout, stderr)``."""
    if isinstance(argv, str):
        argv = shlex.split(argv)
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            code = main(list(argv))
        except SystemExit as exc:  # argparse's --help/--version
            code = exc.code if isinstance(exc.code, int) else 2
    return code, out.getvalue(), err.getvalue()


def leftovers(root) -> list[str]:
    """Temporary files and staging directories left under ``root`` (must be none)."""
    bad = []
    for dirpath, dirnames, filenames in os.walk(root):
        bad += [os.path.join(dirpath, d) for d in dirnames if d.startswith(".dfhunt-partial-")]
        bad += [os.path.join(dirpath, f) for f in filenames if f.startswith(".") and f.endswith(".part")]
    return bad


#: Columns whose NaN is a documented "none" rather than a failed computation: the competing
#: contact point of a rigid contact (``ContactGeometry``: "NaN if there is none"; JSON null,
#: an empty field in CSV).
OPTIONAL_COLUMNS = {"second_gap_right", "second_gap_left", "y_wheel2_right", "y_wheel2_left"}
#: Columns that are infinite, by definition, where another column is <= 0: the kinematic
#: wavelength of an equivalent conicity tan(gamma_e) <= 0 (no kinematic oscillation).
INFINITE_WHEN_NONPOSITIVE = {"wavelength": "conicity"}


def _finite_number(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def _check_valid_rows_json(data, where="") -> None:
    """Every ``columns`` table with a ``valid`` column: no null/NaN/inf in a valid row."""
    if isinstance(data, dict):
        cols = data.get("columns")
        if isinstance(cols, dict) and isinstance(cols.get("valid"), list):
            valid = cols["valid"]
            for name, values in cols.items():
                if (name in ("valid", "reason") or name in OPTIONAL_COLUMNS or not isinstance(values, list)
                        or len(values) != len(valid)):
                    continue
                gate = cols.get(INFINITE_WHEN_NONPOSITIVE.get(name, ""))
                for i, (ok, v) in enumerate(zip(valid, values)):
                    if v is None and gate is not None and _finite_number(gate[i]) and gate[i] <= 0:
                        continue  # documented: inf (JSON null) where the gate is <= 0
                    if ok is True and not isinstance(v, (str, bool)):
                        parts = v.values() if isinstance(v, dict) else [v]
                        assert all(_finite_number(p) for p in parts), \
                            f"{where}columns.{name}[{i}] = {v!r} in a row marked valid"
        for k, v in data.items():
            _check_valid_rows_json(v, f"{where}{k}.")
    elif isinstance(data, list):
        for i, v in enumerate(data):
            _check_valid_rows_json(v, f"{where}{i}.")


def check_valid_rows_csv(text: str) -> None:
    """A CSV table with a ``valid`` column: no nan/inf in a row marked valid."""
    lines = [ln for ln in text.splitlines() if ln and not ln.startswith("#")]
    if not lines:
        return
    rows = list(csv.reader(lines))
    head = rows[0]
    if "valid" not in head:
        return
    iv = head.index("valid")
    skip = {iv} | ({head.index("reason")} if "reason" in head else set())
    # OPTIONAL_COLUMNS are not skipped in CSV: "none" there is an empty field, never "nan"
    gates = {head.index(a): head.index(b) for a, b in INFINITE_WHEN_NONPOSITIVE.items()
             if a in head and b in head}
    for r in rows[1:]:
        if r[iv] != "true":
            continue
        for j, cell in enumerate(r):
            if j in skip:
                continue
            try:
                x = float(cell)
            except ValueError:
                continue  # a label
            if j in gates and x == math.inf and float(r[gates[j]]) <= 0:
                continue  # documented: inf where the gate is <= 0
            assert math.isfinite(x), f"{head[j]} = {cell} in a row marked valid: {r}"


def check_run(code: int, out: str, err: str, *, fmt: str | None = None, root=None) -> None:
    """Assert the invariants of one run (module docstring)."""
    with contextlib.suppress(InvalidArgument):  # outside a hypothesis test there is no statistic
        event(f"exit {code}")  # --hypothesis-show-statistics: how many examples got past validation
    assert "Traceback" not in err and "Traceback" not in out, err
    assert code in (0, 2), f"exit status {code}: {err.strip()}"
    lines = err.splitlines()
    if code == 2:
        assert len(lines) == 1 and err.endswith("\n"), f"a refusal must be one stderr line: {err!r}"
        assert lines[0].startswith("dfhunt: error: "), lines[0]
    else:
        for line in lines:
            assert line.startswith(("dfhunt: warning: ", "dfhunt ", "wrote ")), \
                f"stray stderr line in a successful run: {line!r}"
        if fmt == "json" and out.strip():
            _check_valid_rows_json(json.loads(out))
        elif fmt == "csv":
            check_valid_rows_csv(out)
    if root is not None:
        assert not leftovers(root), f"half-written files left: {leftovers(root)}"


class Sentinels:
    """Files that exist before a command; :meth:`check` asserts none was touched."""

    def __init__(self, *paths):
        self.state = {}
        for p in paths:
            p = pathlib.Path(p)
            p.parent.mkdir(parents=True, exist_ok=True)
            p.write_text(f"sentinel {p.name}\n")
            self.state[p] = (p.read_bytes(), p.stat().st_mtime_ns)

    def check(self):
        for p, (content, mtime) in self.state.items():
            assert p.exists(), f"{p} was removed"
            assert p.read_bytes() == content and p.stat().st_mtime_ns == mtime, f"{p} was touched"


def pytest_collection_modifyitems(config, items):
    """Every test of this directory carries the ``fuzz`` marker (``pytest -m fuzz`` runs the suite)."""
    here = pathlib.Path(__file__).parent
    for item in items:
        if here in pathlib.Path(str(item.fspath)).parents:
            item.add_marker(pytest.mark.fuzz)


@pytest.fixture(scope="session")
def fz():
    """The harness, as one session-scoped object (hypothesis forbids function-scoped fixtures)."""
    return types.SimpleNamespace(run=run_cli, check=check_run, leftovers=leftovers, Sentinels=Sentinels,
                                 check_csv=check_valid_rows_csv, check_json=_check_valid_rows_json)


@pytest.fixture(scope="session")
def workdir(tmp_path_factory):
    """A session-wide scratch directory; each example makes its own sub-directory."""
    return tmp_path_factory.mktemp("fuzz")
