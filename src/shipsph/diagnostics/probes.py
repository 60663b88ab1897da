"""Point diagnostics: surge front of a dam break, water level in a column."""

from __future__ import annotations

import numpy as np

from shipsph.neighbours import build_cell_list, count_neighbours


def surge_front(store, grid, radius: float, min_neighbours: int = 5) -> float:
    """Max x of the particles having at least ``min_neighbours`` neighbours within
    ``radius`` (METHOD.md 9.2: ignores isolated droplets ahead of the front)."""
    if store.n == 0:
        return float("nan")
    perm, cells = build_cell_list(grid, store.positions, store.ids)
    pos = store.positions[:, perm]
    count = count_neighbours(pos, cells, radius)
    ok = count >= min_neighbours
    return float(pos[0, ok].max()) if ok.any() else float("nan")


def column_top(store, x_lo: float, x_hi: float, dx: float) -> float:
    """Free-surface height in the column x_lo <= x < x_hi: the top particle's z + dx/2."""
    x, z = store["x"], store["z"]
    sel = (x >= x_lo) & (x < x_hi)
    return float(z[sel].max() + 0.5 * dx) if sel.any() else float("nan")
