"""Shared fixtures and paths."""

from __future__ import annotations

from pathlib import Path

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
