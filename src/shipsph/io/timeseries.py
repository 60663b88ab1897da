"""CSV time series (diagnostics.csv): one header, one row per output, flushed per row."""

from __future__ import annotations

import math
from pathlib import Path


class CsvWriter:
    def __init__(self, path, columns):
        self.path = Path(path)
        self.columns = list(columns)
        self._fh = self.path.open("w", buffering=1)
        self._fh.write(",".join(self.columns) + "\n")

    def write(self, row: dict) -> None:
        missing = [c for c in self.columns if c not in row]
        if missing:
            raise KeyError(f"diagnostics row lacks columns {missing}")
        self._fh.write(",".join(_fmt(row[c]) for c in self.columns) + "\n")
        self._fh.flush()

    def close(self) -> None:
        self._fh.close()


def _fmt(v) -> str:
    if isinstance(v, (int,)) and not isinstance(v, bool):
        return str(v)
    v = float(v)
    return repr(v) if math.isfinite(v) else str(v)
