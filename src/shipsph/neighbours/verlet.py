"""Verlet neighbour lists built from the cell list, once per time step.

The list of particle i holds every j != i closer than ``radius`` = R (1 + skin), in the
(cell, global id) order of the sorted particles, so sums over it have the same order on
any rank or thread count. Stored as CSR with one spare slot per list: list i is ``index[start[i]:end[i]]`` with
``end[i] = start[i+1] - 1``.
The pair loops re-test r < R on the current positions, so the list stays valid for the
four RK stages while no particle moves more than skin R / 2.

Memory: 4 bytes per listed pair; with h/dx = 1.33 and a 20 % skin, ~460 pairs (1.8 kB)
per 3D particle. The passes then evaluate ~460 candidates instead of the ~1700 of the
(3 R)^3 cell box (2.9x faster passes measured; the list build is the open cost, see benchmarks/README.md).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from shipsph.neighbours.window import cell_window
from shipsph.backend import parallel, prange


@parallel
def _count(n, pos, cell, start, shape, r2max, out):
    nx, ny = shape[0], shape[1]
    for i in prange(n):
        xi, yi, zi = pos[0, i], pos[1, i], pos[2, i]
        x0, x1, y0, y1, z0, z1 = cell_window(cell[i], shape)
        k = 0
        for jz in range(z0, z1):
            for jy in range(y0, y1):
                row = nx * (jy + ny * jz)
                for j in range(np.uint64(start[row + x0]), np.uint64(start[row + x1 + 1])):
                    dx = pos[0, j] - xi
                    dy = pos[1, j] - yi
                    dz = pos[2, j] - zi
                    r2 = dx * dx + dy * dy + dz * dz
                    k += 1 if r2 < r2max else 0
        out[i] = k - 1  # minus self


@parallel
def _fill(n, pos, cell, start, shape, r2max, offsets, index):
    # Branch-free compaction: every candidate is written at slot k and k advances only for
    # accepted ones. Each list owns one spare slot after its end, so the last rejected
    # write never touches the next particle's list (which another thread may be filling).
    nx, ny = shape[0], shape[1]
    for i in prange(n):
        xi, yi, zi = pos[0, i], pos[1, i], pos[2, i]
        x0, x1, y0, y1, z0, z1 = cell_window(cell[i], shape)
        k = offsets[i]
        ui = np.uint64(i)  # compare like with like: uint64 vs int64 would promote to float
        for jz in range(z0, z1):
            for jy in range(y0, y1):
                row = nx * (jy + ny * jz)
                for j in range(np.uint64(start[row + x0]), np.uint64(start[row + x1 + 1])):
                    dx = pos[0, j] - xi
                    dy = pos[1, j] - yi
                    dz = pos[2, j] - zi
                    r2 = dx * dx + dy * dy + dz * dz
                    index[k] = j
                    k += 1 if (r2 < r2max and j != ui) else 0


@dataclass
class NeighbourList:
    start: np.ndarray  # (n,) int64, first entry of each list
    end: np.ndarray  # (n,) int64, one past the last entry
    index: np.ndarray  # int32

    @property
    def nbytes(self) -> int:
        return self.start.nbytes + self.end.nbytes + self.index.nbytes

    @property
    def pairs(self) -> int:
        return int((self.end - self.start).sum())


def build_neighbour_list(pos: np.ndarray, cells, radius: float) -> NeighbourList:
    """CSR list of all j != i with |r_i - r_j| < radius (points sorted as ``cells``)."""
    if radius > cells.grid.search_radius * (1 + 1e-12):
        raise ValueError("radius larger than the grid's search radius")
    n = pos.shape[1]
    counts = np.empty(n, dtype=np.int64)
    shape = cells.grid.shape_array
    _count(n, pos, cells.cell, cells.start, shape, radius * radius, counts)
    offsets = np.zeros(n + 1, dtype=np.int64)
    np.cumsum(counts + 1, out=offsets[1:])
    index = np.empty(int(offsets[-1]), dtype=np.int32)
    _fill(n, pos, cells.cell, cells.start, shape, radius * radius, offsets, index)
    return NeighbourList(offsets[:-1].copy(), offsets[:-1] + counts, index)
