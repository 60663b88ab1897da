"""Neighbour counts through the cell list (diagnostics and tests)."""

from __future__ import annotations

import numpy as np

from shipsph.neighbours.window import cell_window
from shipsph.backend import parallel, prange


@parallel
def _count(n, pos, cell, start, shape, r2max, out):
    nx, ny = shape[0], shape[1]
    for i in prange(n):
        x0, x1, y0, y1, z0, z1 = cell_window(cell[i], shape)
        k = 0
        for jz in range(z0, z1):
            for jy in range(y0, y1):
                row = nx * (jy + ny * jz)
                for j in range(start[row + x0], start[row + x1 + 1]):
                    dx = pos[0, j] - pos[0, i]
                    dy = pos[1, j] - pos[1, i]
                    dz = pos[2, j] - pos[2, i]
                    r2 = dx * dx + dy * dy + dz * dz
                    if r2 < r2max and j != i:
                        k += 1
        out[i] = k


def count_neighbours(pos: np.ndarray, cells, radius: float) -> np.ndarray:
    """Number of j != i with |r_i - r_j| < radius, for points sorted as in ``cells``.

    radius must not exceed ``cells.grid.search_radius``.
    """
    if radius > cells.grid.search_radius * (1 + 1e-12):
        raise ValueError("radius larger than the grid's search radius")
    n = pos.shape[1]
    out = np.zeros(n, dtype=np.int64)
    _count(n, np.ascontiguousarray(pos), cells.cell, cells.start, cells.grid.shape_array, radius * radius, out)
    return out
