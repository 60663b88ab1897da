"""Shared fixtures and paths."""

from __future__ import annotations

import os
from pathlib import Path

# Under pytest-xdist (`make test` runs one worker per core) each worker gets its share of the
# cores, so the workers' threads do not oversubscribe them. Set before anything imports numba;
# results do not depend on the thread count (tests/test_mpi.py checks that bit for bit).
if os.environ.get("PYTEST_XDIST_WORKER") and "NUMBA_NUM_THREADS" not in os.environ:
    _cores = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count() or 1
    _workers = int(os.environ.get("PYTEST_XDIST_WORKER_COUNT", "1"))
    os.environ["NUMBA_NUM_THREADS"] = str(max(1, _cores // _workers))

import pytest

ROOT = Path(__file__).resolve().parents[1]
VALIDATION_DATA = ROOT.parent / "shared" / "validation-data"


def read_csv(path: Path):
    """Numeric CSV with '#' comment lines and one header line -> (header, rows)."""
    import numpy as np

    lines = [ln for ln in path.read_text().splitlines() if ln.strip() and not ln.startswith("#")]
    header = lines[0].split(",")
    data = np.array([[float(v) for v in ln.split(",")] for ln in lines[1:]])
    return header, data


@pytest.fixture(scope="session")
def validation_data() -> Path:
    if not VALIDATION_DATA.is_dir():
        pytest.fail(f"validation data folder not found at {VALIDATION_DATA} (shared/ must sit beside the checkout)")
    return VALIDATION_DATA
