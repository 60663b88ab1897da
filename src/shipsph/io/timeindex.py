"""A time index of snapshot files (ParaView ``.series`` or ``.pvd``), rewritten atomically
after every change; the formats differ only in how the list is written and read."""

from __future__ import annotations

from pathlib import Path


class TimeIndex:
    def __init__(self, path):
        self.path = Path(path)
        self.files: list[dict] = []

    def add(self, filename: str, time: float) -> None:
        self.files.append({"name": filename, "time": float(time)})
        self._write()

    def keep_until(self, time: float) -> None:
        """Drop entries after ``time`` (a resumed run rewrites them)."""
        self.files = [f for f in self.files if f["time"] <= time]
        self._write()

    def load(self) -> None:
        if self.path.is_file():
            self.files = self._read()

    def _read(self) -> list[dict]:
        raise NotImplementedError

    def _write(self) -> None:
        raise NotImplementedError
