"""Symmetry plane y = y0 by mirror ghosts (METHOD.md 2.7, option b): exact free slip.

At the start of a step every fluid particle closer to the plane than the search radius
gets an image (x, 2 y0 - y, z) with v -> -v, appended to the store as kind GHOST with the
global id ``-(id + 1)`` (unique, deterministic, and independent of how many particles a
run has created so far or on which rank). Ghosts are neighbours only: the passes
skip them, and their rates are the mirrored rates of their sources, so RK4 keeps every
ghost the exact mirror image of its source through all stages (negation is exact). They
are dropped at the end of the step.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from shipsph.particles import GHOST


def ghost_id(gid: np.ndarray) -> np.ndarray:
    """The image's id of a particle id and back (an involution: -(id + 1))."""
    return -(gid + 1)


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
        store.add(pos, vel, live[6, src], live[7, src], kind=GHOST, gid=ghost_id(store.ids[src]))
        store.next_gid = next_gid  # ghost ids are images, not new particles

    def half_walls(self, walls, reach: float, scale: float = 1.0):
        """The wall elements of a full (mirror-symmetric) geometry that a half domain y >= y0
        needs: those within ``reach`` (the search radius) behind the plane stay, since a
        particle near the plane integrates over the wall under its mirror images too; the
        elements lying in the plane itself (a half-hull's centre-plane lid) go, the images
        stand for the water there. ``scale``: the geometry's size, for the in-plane tolerance."""
        y = walls.pos[1] - self.y0
        in_plane = (np.abs(y) < 1e-9 * scale) & (np.abs(walls.normal[1]) > 0.99)
        return walls.subset((y > -reach) & ~in_plane)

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
        pos = np.searchsorted(ids[real][order], ghost_id(ids[ghosts]))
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
