"""Shared test fixtures.

Reference data live in ``../shared/`` beside the repository (report, errata,
EN 15302 cases, real profiles).  The installed package never reads them; tests do.
"""

import os
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import pytest  # noqa: E402

REPO = Path(__file__).resolve().parents[1]
SHARED = REPO.parent / "shared"


@pytest.fixture(scope="session")
def shared_dir() -> Path:
    """Path of ``../shared``; in CI its absence is a failure, elsewhere a skip."""
    if not SHARED.is_dir():
        msg = f"reference data directory {SHARED} not found (expected ../shared beside the checkout)"
        if os.environ.get("CI"):
            pytest.fail(msg)
        pytest.skip(msg)
    return SHARED
