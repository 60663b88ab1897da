"""Checkpoint files: the full solver state in one HDF5 file, written atomically.

The file holds named arrays (``/arrays/<name>``) and scalar attributes (``/``). The
simulation layer decides what goes in (particles sorted by global id, walls, time, step,
counters), so the format does not depend on how particles are distributed over threads
or MPI ranks. A file is valid when it opens, carries ``format = FORMAT`` and
``complete = 1`` (the last thing written before the atomic rename).
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np

from shipsph.files import atomic_path

FORMAT = "shipsph-checkpoint"
VERSION = 1
_NAME = re.compile(r"checkpoint_(\d{9})\.h5$")


class CheckpointError(ValueError):
    """A checkpoint file that cannot be used; the message names the file and the reason."""


def checkpoint_name(step: int) -> str:
    return f"checkpoint_{step:09d}.h5"


def write_checkpoint(path, arrays: dict, attrs: dict) -> None:
    """Write ``arrays`` (name -> ndarray) and ``attrs`` (name -> scalar/str) atomically."""
    with atomic_path(path) as tmp:
        import h5py  # where it is used: `check` and `cases` need no HDF5 (0.2 s of start-up)
        with h5py.File(tmp, "w") as f:
            f.attrs["format"] = FORMAT
            f.attrs["version"] = VERSION
            for key, value in attrs.items():
                f.attrs[key] = value
            grp = f.create_group("arrays")
            for name, arr in arrays.items():
                grp.create_dataset(name, data=np.asarray(arr))
            f.attrs["complete"] = 1


def read_checkpoint(path) -> tuple[dict, dict]:
    """(arrays, attrs) of a valid checkpoint; CheckpointError otherwise."""
    path = Path(path)
    if not path.is_file():
        raise CheckpointError(f"{path}: checkpoint file not found.")
    try:
        import h5py  # where it is used: `check` and `cases` need no HDF5 (0.2 s of start-up)
        with h5py.File(path, "r") as f:
            attrs = {k: _plain(v) for k, v in f.attrs.items()}
            if attrs.get("format") != FORMAT:
                raise CheckpointError(f"{path}: not a shipsph checkpoint (format {attrs.get('format')!r}).")
            if attrs.get("complete") != 1:
                raise CheckpointError(f"{path}: incomplete checkpoint (the run stopped while writing it).")
            if attrs.get("version") != VERSION:
                raise CheckpointError(f"{path}: checkpoint version {attrs.get('version')}, this shipsph reads {VERSION}.")
            arrays = {k: v[...] for k, v in f["arrays"].items()}
    except OSError as exc:
        raise CheckpointError(f"{path}: unreadable checkpoint ({exc}).") from None
    return arrays, attrs


def list_checkpoints(folder) -> list[Path]:
    """Checkpoint files in ``folder``, oldest step first."""
    folder = Path(folder)
    if not folder.is_dir():
        return []
    found = [(int(m.group(1)), p) for p in folder.iterdir() if (m := _NAME.match(p.name))]
    return [p for _, p in sorted(found)]


def newest_valid_checkpoint(folder, skipped: list | None = None) -> Path | None:
    """The newest checkpoint in ``folder`` that reads back whole (older ones are the fallback);
    the newer ones that do not are appended to ``skipped`` as (path, reason)."""
    for path in reversed(list_checkpoints(folder)):
        try:
            read_checkpoint(path)
        except CheckpointError as exc:
            if skipped is not None:
                skipped.append((path, str(exc)))
            continue
        return path
    return None


def _plain(v):
    if isinstance(v, bytes):
        return v.decode()
    if isinstance(v, np.generic):
        return v.item()
    return v
