"""Cell lists against brute force; neighbour counts at h/dx = 1.33."""

from __future__ import annotations

import numpy as np
import pytest

from shipsph.kernels import make_kernel
from shipsph.neighbours import CellGrid, brute_force_pairs, build_cell_list, count_neighbours

DX = 0.1


@pytest.mark.parametrize("reach", [1, 2, 3])
@pytest.mark.parametrize("dim", [2, 3])
def test_cell_list_equals_brute_force(dim, reach):
    rng = np.random.default_rng(1)
    n = 900 if dim == 3 else 500
    pos = rng.uniform(0, 1.0, (3, n))
    if dim == 2:
        pos[1] = 0.0
    radius = 0.13
    grid = CellGrid.covering([0, 0, 0], [1, 1 if dim == 3 else 0, 1], radius * 1.1, dim, reach=reach)
    gid = rng.permutation(n).astype(np.int64)
    perm, cells = build_cell_list(grid, pos, gid)
    sorted_pos = pos[:, perm]
    # sorted by cell, then by global id inside a cell
    key = cells.cell * n + gid[perm]
    assert np.all(np.diff(key) > 0)
    got = count_neighbours(sorted_pos, cells, radius)
    i, _ = brute_force_pairs(sorted_pos, radius)
    want = np.bincount(i, minlength=n)
    np.testing.assert_array_equal(got, want)


@pytest.mark.parametrize("dim,lattice_count,nominal", [(3, 250, 266), (2, 44, 50)])
def test_neighbour_counts_at_h_over_dx_133(dim, lattice_count, nominal):
    """On the lattice a particle has 250 (3D) / 44 (2D) neighbours within R = 3h; the mean
    count around arbitrary points is the seed's (4/3) pi (R/dx)^3 = 266 (pi (R/dx)^2 = 50)."""
    k = make_kernel("gaussian", 1.33 * DX, dim)
    m = 16
    g = (np.arange(m) + 0.5) * DX
    axes = [g, g if dim == 3 else np.zeros(1), g]
    lat = np.stack([a.ravel() for a in np.meshgrid(*axes, indexing="ij")])
    centre = np.argmin(np.sum((lat - 0.8) ** 2 * np.array([[1], [1 if dim == 3 else 0], [1]]), axis=0))
    d = lat - lat[:, centre : centre + 1]
    r = np.sqrt(np.sum(d * d, axis=0))
    assert int(np.sum((r < k.radius) & (r > 0))) == lattice_count
    rng = np.random.default_rng(3)
    probes = 0.8 + DX * rng.uniform(-0.5, 0.5, (3, 4000))
    if dim == 2:
        probes[1] = 0.0
    counts = [np.sum(np.sum((lat - p[:, None]) ** 2, axis=0) < k.radius**2) for p in probes.T]
    assert np.mean(counts) == pytest.approx(nominal, rel=0.01)


@pytest.mark.parametrize("dim", [2, 3])
def test_verlet_list_equals_brute_force(dim):
    from shipsph.neighbours import build_neighbour_list

    rng = np.random.default_rng(7)
    n = 700
    pos = rng.uniform(0, 1.0, (3, n))
    if dim == 2:
        pos[1] = 0.0
    radius = 0.15
    grid = CellGrid.covering([0, 0, 0], [1, 1 if dim == 3 else 0, 1], radius, dim, reach=2)
    perm, cells = build_cell_list(grid, pos, np.arange(n, dtype=np.int64))
    sp = pos[:, perm]
    nl = build_neighbour_list(sp, cells, radius)
    i, j = brute_force_pairs(sp, radius)
    want = {a: sorted(j[i == a].tolist()) for a in range(n)}
    for a in range(n):
        got = nl.index[nl.start[a]:nl.end[a]].tolist()
        assert got == sorted(got)  # the sorted (cell, id) order is kept
        assert got == want[a]


def test_pruning_at_the_measured_displacement_finds_every_pair():
    """After the particles moved by up to d since the cell list was built, strips pruned at
    R + d (what the model passes each RK stage) see every pair within R: B equals the
    brute-force sum. Pruned at R alone (d = 0) pairs go missing, so the test has teeth."""
    from shipsph.gather import compute_gradients
    from shipsph.physics import SchemeParams, pack_params

    k = make_kernel("gaussian", 1.33 * DX, 3)
    skin = 0.2
    rng = np.random.default_rng(11)
    g = (np.arange(10) + 0.5) * DX
    lat = np.stack([a.ravel() for a in np.meshgrid(g, g, g, indexing="ij")])
    lat += rng.uniform(-0.2, 0.2, lat.shape) * DX
    n = lat.shape[1]
    grid = CellGrid.covering([0, 0, 0], [1, 1, 1], k.radius * (1 + skin), 3, reach=2)
    perm, cells = build_cell_list(grid, lat, np.arange(n, dtype=np.int64))
    d = 0.5 * skin * k.radius
    step = rng.normal(size=(3, n))
    step *= d * rng.uniform(0.5, 1.0, n) / np.linalg.norm(step, axis=0)
    data = np.zeros((7, n))
    data[0:3] = lat[:, perm] + step
    data[6] = 1000.0
    vol = np.full(n, DX**3)
    prm = pack_params(SchemeParams(k, 1000.0, 10.0))
    moved = float(np.linalg.norm(step, axis=0).max())

    def bmat(moved_by):
        out = np.zeros((6, n))
        compute_gradients(data, vol, cells, prm, np.zeros((3, n)), np.zeros(n), bmat=out, moved=moved_by)
        return out

    r = data[0:3, None, :] - data[0:3, :, None]  # r[:, i, j] = r_j - r_i
    r2 = np.einsum("kij,kij->ij", r, r)
    f = np.where((r2 < k.radius**2) & (r2 > 0), k.f(np.sqrt(r2)), 0.0) * DX**3
    want = np.stack([np.einsum("ij,ij->i", f, r[a] * r[b]) for a, b in ((0, 0), (0, 1), (0, 2), (1, 1), (1, 2), (2, 2))])
    np.testing.assert_allclose(bmat(moved), want, rtol=1e-12, atol=1e-14)
    np.testing.assert_allclose(bmat(None), want, rtol=1e-12, atol=1e-14)
    assert np.abs(bmat(0.0) - want).max() > 1e-6  # pruned at R alone, moved pairs are lost (5e-4 here)
    with pytest.raises(ValueError, match="skin bound"):
        grid.scan_frame(k.radius, 1.01 * d)
