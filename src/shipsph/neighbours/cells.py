"""Cell grid and cell lists.

The grid is aligned to a global origin and has cubic cells of side
``R (1 + skin) / reach``; a particle scans ``reach`` cells on each side. One cell list
built at the start of a time step thus stays valid for all four RK stages as long as no
particle moves more than ``skin R / 2`` during the step (the model checks this and
retries the step with a smaller dt otherwise). ``reach = 2`` (half-size cells, 5 x 5
strips of 5 cells) scans a (3 R)^3 box with a 20 % skin instead of (3.6 R)^3 with
``reach = 1``: 1.7x fewer candidate pairs.

Particles are sorted by (cell, global id): the summation order of every gather loop is
then a function of the global state only, identical on 1 or N ranks and thread counts.
Cells are numbered ``c = ix + nx (iy + ny iz)``, so the three x-adjacent cells of a row
are one contiguous strip of the sorted arrays (ARCHITECTURE.md section 6).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class CellGrid:
    """A global grid: ``origin`` (3,) [m], cubic ``cell`` size [m], ``shape`` (nx, ny, nz),
    and the number of cells ``reach`` scanned on each side of a particle's cell.

    In 2D (x-z plane) ny = 1.
    """

    origin: tuple
    cell: float
    shape: tuple
    reach: int = 1

    @property
    def search_radius(self) -> float:
        """The largest interaction radius the grid serves."""
        return self.cell * self.reach

    @classmethod
    def covering(cls, lo, hi, radius: float, dim: int, reach: int = 1, margin_cells: int = 1) -> "CellGrid":
        """The grid serving interaction radius ``radius`` over the box [lo, hi] (plus a
        margin of ``margin_cells`` search radii on every side)."""
        cell = radius / reach
        margin_cells = margin_cells * reach
        lo = np.asarray(lo, dtype=float)
        hi = np.asarray(hi, dtype=float)
        origin = lo - margin_cells * cell
        n = np.ceil((hi - origin) / cell).astype(int) + margin_cells
        n = np.maximum(n, 1)
        if dim == 2:
            origin[1] = -0.5 * cell
            n[1] = 1
        return cls(tuple(float(v) for v in origin), float(cell), tuple(int(v) for v in n), int(reach))

    @property
    def n_cells(self) -> int:
        nx, ny, nz = self.shape
        return nx * ny * nz

    @property
    def shape_array(self) -> np.ndarray:
        """(nx, ny, nz, reach) as int64, the form compiled loops receive."""
        return np.asarray((*self.shape, self.reach), dtype=np.int64)

    def scan_frame(self, radius: float, moved: float | None = None) -> np.ndarray:
        """(origin x, y, z, cell, r_p^2) for ``pruned_strip``, serving pairs within ``radius``.

        The pruning measures from a particle's *current* position to its partners' cell
        boxes at build time; a partner that has since moved by up to ``moved`` is then still
        found with r_p = radius + moved. ``moved`` is the largest displacement of any point
        since the cell list was built (0 for the points it was built from, for example the
        static wall elements); None takes the most the model's skin check allows,
        (search_radius - radius) / 2, i.e. r_p = 1.1 R with a 20 % skin. The model passes the
        measured value: ~20 % fewer candidates than the bound (benchmarks/README.md)."""
        if radius > self.search_radius * (1 + 1e-12):
            raise ValueError(f"radius {radius} exceeds the grid's search radius {self.search_radius}")
        bound = 0.5 * (self.search_radius - radius)
        if moved is None:
            moved = bound
        elif not 0.0 <= moved <= bound * (1 + 1e-12) + 1e-15 * self.cell:
            raise ValueError(f"displacement {moved} since the cell list was built exceeds the skin bound {bound}")
        rp = radius + moved + 1e-9 * self.cell  # the margin covers round-off in the cell boxes
        return np.array([*self.origin, self.cell, rp * rp], dtype=np.float64)

    def cell_coords(self, pos: np.ndarray) -> np.ndarray:
        """Integer cell coordinates (3, n), clamped to the grid."""
        o = np.asarray(self.origin)[:, None]
        ijk = np.floor((pos - o) / self.cell).astype(np.int64)
        for a in range(3):
            np.clip(ijk[a], 0, self.shape[a] - 1, out=ijk[a])
        return ijk

    def cell_ids(self, pos: np.ndarray) -> np.ndarray:
        ijk = self.cell_coords(pos)
        nx, ny, _ = self.shape
        return ijk[0] + nx * (ijk[1] + ny * ijk[2])

    def outside(self, pos: np.ndarray) -> np.ndarray:
        """Mask of points outside the grid box (they would be clamped to edge cells)."""
        o = np.asarray(self.origin)[:, None]
        ext = (np.asarray(self.shape) * self.cell)[:, None]
        rel = pos - o
        return np.any((rel < 0.0) | (rel >= ext), axis=0)


@dataclass
class CellList:
    """Sorted cell membership: particle i of the sorted arrays lives in ``cell[i]``;
    cell c holds the particles ``start[c]:start[c+1]``."""

    grid: CellGrid
    cell: np.ndarray  # int64 (n,)
    start: np.ndarray  # int64 (n_cells + 1,)


def build_cell_list(grid: CellGrid, pos: np.ndarray, gid: np.ndarray):
    """Sort points by (cell, gid). Returns (perm, CellList) with perm the new->old map."""
    cell = grid.cell_ids(pos)
    gmin = int(gid.min()) if gid.size else 0
    span = int(gid.max()) - gmin + 1 if gid.size else 1
    key = cell * span + (gid - gmin)  # int64, unique; cells * ids stays far below 2**63
    perm = np.argsort(key, kind="stable")
    cell = cell[perm]
    counts = np.bincount(cell, minlength=grid.n_cells)
    start = np.zeros(grid.n_cells + 1, dtype=np.int64)
    np.cumsum(counts, out=start[1:])
    return perm, CellList(grid, cell, start)


def brute_force_pairs(pos: np.ndarray, radius: float):
    """All ordered pairs (i, j), i != j, with |r_i - r_j| < radius (O(N^2); tests only)."""
    d = pos[:, :, None] - pos[:, None, :]
    r2 = np.einsum("knm,knm->nm", d, d)
    i, j = np.nonzero((r2 < radius * radius) & ~np.eye(pos.shape[1], dtype=bool))
    return i, j
