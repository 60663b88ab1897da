"""Small builders used by several tests: lattices with their cell lists and parameters."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from shipsph.geometry import lattice_box
from shipsph.io import list_checkpoints, read_checkpoint, read_vtkhdf
from shipsph.kernels import make_kernel
from shipsph.neighbours import CellGrid, build_cell_list
from shipsph.particles import ParticleStore
from shipsph.physics import SchemeParams, pack_params


def lattice_setup(n_side: int, dim: int, dx: float = 0.1, kernel: str = "gaussian", h_over_dx: float = 1.33,
                  jitter: float = 0.0, seed: int = 0):
    """A cube (square) of lattice particles, sorted, with its cell list and packed params."""
    hi = [n_side * dx, n_side * dx if dim == 3 else 0.0, n_side * dx]
    pos = lattice_box([0, 0, 0], hi, dx, dim)
    rng = np.random.default_rng(seed)
    if jitter:
        pos = pos + jitter * dx * rng.uniform(-1, 1, pos.shape) * (np.array([1, 1 if dim == 3 else 0, 1]))
    k = make_kernel(kernel, h_over_dx * dx, dim)
    st = ParticleStore(len(pos))
    st.add(pos, 0.0, 1000.0, 1000.0 * dx**dim)
    grid = CellGrid.covering([0, 0, 0], hi, k.radius, dim, reach=2)
    perm, cells = build_cell_list(grid, st.positions, st.ids)
    st.permute(perm)
    sp = SchemeParams(k, 1000.0, 20.0, gravity=(0.0, 0.0, 0.0))
    return st, cells, k, sp, pack_params(sp)


def interior_mask(st, n_side: int, dx: float, dim: int, margin: float) -> np.ndarray:
    """Particles at least ``margin`` from every face of the lattice box."""
    L = n_side * dx
    ok = np.ones(st.n, dtype=bool)
    for a in (0, 1, 2) if dim == 3 else (0, 2):
        c = st.positions[a]
        ok &= (c > margin) & (c < L - margin)
    return ok


def same_outputs(a: Path, b: Path):
    """Two run folders hold bitwise-equal diagnostics, snapshots (matched by global id) and last checkpoints."""
    assert (a / "diagnostics.csv").read_text() == (b / "diagnostics.csv").read_text()
    sa = json.loads((a / "particles.vtkhdf.series").read_text())
    sb = json.loads((b / "particles.vtkhdf.series").read_text())
    assert sa == sb
    for entry in sa["files"]:
        pa, fa, ta = read_vtkhdf(a / entry["name"])
        pb, fb, tb = read_vtkhdf(b / entry["name"])
        oa, ob = np.argsort(fa["global_id"]), np.argsort(fb["global_id"])
        assert ta == tb
        assert np.array_equal(pa[oa], pb[ob]), entry["name"]
        for k in fa:
            assert np.array_equal(fa[k][oa], fb[k][ob], equal_nan=True), (entry["name"], k)  # NaN: buffer lambda_min
    ca, _ = read_checkpoint(list_checkpoints(a / "checkpoints")[-1])
    cb, _ = read_checkpoint(list_checkpoints(b / "checkpoints")[-1])
    for k in ca:
        assert np.array_equal(ca[k], cb[k]), k
