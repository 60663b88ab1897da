"""Symmetry plane y = y0 by mirror ghosts (METHOD.md 2.7, option b): exact free slip.

At the start of a step every fluid particle closer to the plane than the search radius
gets an image (x, 2 y0 - y, z) with v -> -v, appended to the store as kind GHOST with the
global id ``base + id`` (unique, deterministic). Ghosts are neighbours only: the passes
skip them, and their rates are the mirrored rates of their sources, so RK4 keeps every
ghost the exact mirror image of its source through all stages (negation is exact). They
are dropped at the end of the step.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from shipsph.particles import GHOST


@dataclass(frozen=True)
class MirrorPlane:
    y0: float = 0.0

    def add_ghosts(self, store, band: float) -> None:
        """Append the images of the particles within ``band`` of the plane."""
        live = store.live
        src = np.flatnonzero((store.kinds != GHOST) & (live[1] - self.y0 < band))
        if src.size == 0:
            return
        pos = live[0:3, src].T.copy()
        pos[:, 1] = 2.0 * self.y0 - pos[:, 1]
        vel = live[3:6, src].T.copy()
        vel[:, 1] = -vel[:, 1]
        next_gid = store.next_gid
        store.add(pos, vel, live[6, src], live[7, src], kind=GHOST, gid=next_gid + store.ids[src])
        store.next_gid = next_gid  # ghost ids are images, not new particles

    @staticmethod
    def sources(store) -> tuple[np.ndarray, np.ndarray]:
        """(ghost indices, their sources' indices) in the current (sorted) order."""
        kinds = store.kinds
        ghosts = np.flatnonzero(kinds == GHOST)
        if ghosts.size == 0:
            return ghosts, ghosts
        real = np.flatnonzero(kinds != GHOST)
        ids = store.ids
        order = np.argsort(ids[real])
        pos = np.searchsorted(ids[real][order], ids[ghosts] - store.next_gid)
        return ghosts, real[order[pos]]

    @staticmethod
    def mirror_columns(block: np.ndarray, ghosts: np.ndarray, src: np.ndarray, flip_rows, shift=None) -> None:
        """block[:, ghosts] = block[:, src] with the rows in ``flip_rows`` negated
        (and row ``shift[0]`` reflected about ``shift[1]``: y -> 2 y0 - y)."""
        block[:, ghosts] = block[:, src]
        for r in flip_rows:
            block[r, ghosts] = -block[r, ghosts]
        if shift is not None:
            r, y0 = shift
            block[r, ghosts] = 2.0 * y0 - block[r, src]
