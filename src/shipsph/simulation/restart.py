"""The model's full state <-> checkpoint arrays, independent of particle order.

Particles are written sorted by global id, so the file is the same whatever order (or,
later, whichever MPI rank) held them. Restoring needs no re-sort for correctness: every
step begins by sorting on the unique key (cell, global id), so a restored run visits
particles in exactly the order of the uninterrupted run and reproduces it bit for bit.
"""

from __future__ import annotations

import contextlib
import copy
from dataclasses import dataclass

import numpy as np

from shipsph.io import CheckpointError

WALL_FIELDS = ("pos", "normal", "area", "vel", "corners", "size", "body", "quad")


def model_arrays(model) -> tuple[dict, dict]:
    st = model.store
    order = np.argsort(st.ids, kind="stable")
    arrays = {"data": st.live[:, order], "gid": st.ids[order], "kind": st.kinds[order]}
    for name in WALL_FIELDS:
        arrays[f"wall_{name}"] = getattr(model.walls, name)
    s = model.stats
    attrs = {"time": model.time, "step": model.step_count, "last_dt": model.last_dt,
             "next_gid": st.next_gid, "clamp_events": s.clamp_events, "skin_retries": s.skin_retries,
             "steps": s.steps, "dim": model.scheme.dim, "n_particles": st.n}
    if model.openings is not None:
        attrs.update(model.openings.state_attrs())
    return arrays, attrs


def restore_model(model, arrays: dict, attrs: dict, source: str = "checkpoint") -> None:
    st = model.store
    data, gid, kind = arrays["data"], arrays["gid"], arrays["kind"]
    if data.shape[0] != st.data.shape[0] or int(attrs["dim"]) != model.scheme.dim:
        raise CheckpointError(f"{source}: written for a different model ({data.shape[0]} fields, "
                              f"{attrs['dim']}D), this case has {st.data.shape[0]} fields in {model.scheme.dim}D.")
    st.n = 0
    st.reserve(gid.size)
    st.data[:, : gid.size] = data
    st.gid[: gid.size] = gid
    st.kind[: gid.size] = kind
    st.n = gid.size
    st.next_gid = int(attrs["next_gid"])
    walls = model.walls
    if arrays["wall_area"].size != walls.n:
        raise CheckpointError(f"{source}: {arrays['wall_area'].size} wall elements, this case builds {walls.n}; "
                              "the geometry changed since the checkpoint was written.")
    for name in WALL_FIELDS:
        setattr(walls, name, np.ascontiguousarray(arrays[f"wall_{name}"]))
    walls.sort_into(model.grid)
    model.time = float(attrs["time"])
    model.step_count = int(attrs["step"])
    model.last_dt = float(attrs["last_dt"])
    model.stats.clamp_events = int(attrs["clamp_events"])
    model.stats.skin_retries = int(attrs["skin_retries"])
    model.stats.steps = int(attrs["steps"])
    if model.openings is not None:
        model.openings.restore_attrs(attrs)


@dataclass
class SavedState:
    """The model's state before a step, in memory (the particles and every counter a
    checkpoint holds): what the run falls back to after a blow-up, and what it checkpoints
    when its last step was cut short by t_end."""

    store: object
    time: float
    step: int
    last_dt: float
    stats: object
    totals: np.ndarray | None


def capture(model) -> SavedState:
    o = model.openings
    return SavedState(model.store.copy(), model.time, model.step_count, model.last_dt, copy.copy(model.stats),
                      None if o is None else o.totals.copy())


@contextlib.contextmanager
def swapped_in(model, saved: SavedState):
    """The model holds ``saved`` inside the block (to measure or write it), its own state after."""
    o = model.openings
    own = SavedState(model.store, model.time, model.step_count, model.last_dt, model.stats,
                     None if o is None else o.totals)
    _put(model, saved)
    try:
        yield model
    finally:
        _put(model, own)


def _put(model, s: SavedState) -> None:
    model.store, model.time, model.step_count, model.last_dt, model.stats = s.store, s.time, s.step, s.last_dt, s.stats
    if model.openings is not None:
        model.openings.totals = s.totals
