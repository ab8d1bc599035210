"""Fixtures of the CLI tests: ``cli_probe`` runs ``dfhunt ARGS`` in a fresh interpreter."""

import json
import subprocess
import sys

import pytest

#: Runs ``dfhunt.cli.main(argv)`` and prints, last, its exit status and every imported module.
PROBE = r"""
import json, sys
from dfhunt.cli import main
try:
    status = main(sys.argv[1:])
except SystemExit as exc:
    status = exc.code
print("\n" + json.dumps({"status": status, "modules": sorted(sys.modules)}))
"""


def _probe(args, cwd=None, timeout=300):
    """Exit status, imported modules and stderr of ``dfhunt ARGS`` in a fresh interpreter."""
    proc = subprocess.run([sys.executable, "-c", PROBE, *args], capture_output=True, text=True,
                          timeout=timeout, cwd=cwd)
    assert proc.stdout.strip(), proc.stderr
    data = json.loads(proc.stdout.strip().splitlines()[-1])
    return data["status"], set(data["modules"]), proc.stderr


@pytest.fixture(scope="session")
def cli_probe():
    """``cli_probe(args, cwd=None, timeout=300) -> (status, modules, stderr)``."""
    return _probe
