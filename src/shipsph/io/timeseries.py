"""CSV time series (diagnostics.csv): one header, one row per output, flushed per row."""

from __future__ import annotations

import math
from pathlib import Path

from shipsph.files import write_text_atomic


class CsvWriter:
    """keep_rows: continue an existing file after its first ``keep_rows`` data rows
    (a resumed run); its columns must be ``columns`` or some of them (the others are then nan
    in its rows); ``last_kept`` is then its last row kept."""

    def __init__(self, path, columns, keep_rows: int | None = None):
        self.path = Path(path)
        self.columns = list(columns)
        self.last_kept: dict | None = None  # the last row kept of the file continued (column -> text)
        header = ",".join(self.columns) + "\n"
        if keep_rows is None or not self.path.is_file():
            self._fh = self.path.open("w", buffering=1)
            self._fh.write(header)
            return
        lines = self.path.read_text().splitlines(keepends=True)
        if not lines:
            raise ValueError(f"{self.path}: empty; cannot continue it")
        if lines[0] != header:
            lines = self._widened(lines)
        write_text_atomic(self.path, "".join(lines[: 1 + keep_rows]))
        if keep_rows > 0 and len(lines) > 1:
            self.last_kept = dict(zip(self.columns, lines[min(keep_rows, len(lines) - 1)].rstrip("\n").split(",")))
        self._fh = self.path.open("a", buffering=1)

    def _widened(self, lines: list[str]) -> list[str]:
        """The rows of a file written with fewer columns (a run resumed by a newer version that
        records more), in this run's columns, the new ones nan in the old rows. A file with a
        column this run does not write cannot be continued."""
        old = lines[0].rstrip("\n").split(",")
        dropped = [c for c in old if c not in self.columns]
        if dropped:
            raise ValueError(f"{self.path}: has columns this run does not write ({', '.join(dropped)}); "
                             "cannot continue it")
        out = [",".join(self.columns) + "\n"]
        for line in lines[1:]:
            row = dict(zip(old, line.rstrip("\n").split(",")))
            out.append(",".join(row.get(c, "nan") for c in self.columns) + "\n")
        return out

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
