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


def pressure_at(store, kernel, c0: float, rho0: float, point) -> float:
    """Shepard interpolation of p = c0^2 (rho - rho0) at ``point`` [Pa]:
    sum_j p_j W_j V_j / sum_j W_j V_j over the particles within the support (NaN if none)."""
    d = store.positions - np.asarray(point, dtype=float)[:, None]
    r = np.sqrt(np.einsum("kn,kn->n", d, d))
    near = r < kernel.radius
    if not near.any():
        return float("nan")
    rho = store["rho"][near]
    wv = kernel.w(r[near]) * store["m"][near] / rho
    return float(np.dot(wv, c0 * c0 * (rho - rho0)) / wv.sum())


def centre_of_mass(store) -> np.ndarray:
    m = store["m"]
    return store.positions @ m / m.sum()
