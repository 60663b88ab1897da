"""Mixed precision (numerics.precision = "mixed", gather.mixed) against double precision.

Given a jittered lattice with random density and velocity, When both passes run in double
and in mixed precision, Then every particle total agrees to float32 round-off - also far
from the grid origin, where float32 absolute coordinates would not."""

from __future__ import annotations

import numpy as np
import pytest

from helpers import lattice_setup
from shipsph import cases
from shipsph.neighbours import CellGrid, build_cell_list
from shipsph.gather import N_ROWS, compute_fluid_rates, compute_gradients, pack_gradient, pack_mixed

DX = 0.1
TOLERANCE = 5e-6  # relative to the largest value of each total (measured 1e-7 to 1.4e-6; float32 eps 6e-8)


def _passes(st, cells, sp, prm, mixed: bool):
    n = st.n
    vol = st["m"] / st["rho"]
    p = sp.c0**2 * (st["rho"] - sp.rho0)
    d32 = None
    if mixed:
        d32 = np.zeros((N_ROWS, n), dtype=np.float32)
        pack_mixed(st.state, vol, p, cells, prm, d32, n)
    grad, lmin, bmat = np.zeros((3, n)), np.zeros(n), np.zeros((6, n))
    compute_gradients(st.state, vol, cells, prm, grad, lmin, bmat=bmat, mixed=d32)
    if mixed:
        pack_gradient(grad, d32, n)
    drho, gradp, visc = np.zeros(n), np.zeros((3, n)), np.zeros((3, n))
    compute_fluid_rates(st.state, vol, p, grad, cells, prm, drho, gradp, visc, mixed=d32)
    return {"B": bmat, "grad_rho": grad, "drho": drho, "gradp": gradp, "visc": visc, "lmin": lmin}


def _random_state(dim, shift=0.0, kernel="gaussian"):
    st, cells, k, sp, prm = lattice_setup(8 if dim == 3 else 16, dim, DX, kernel=kernel,
                                          h_over_dx=1.33 if kernel == "gaussian" else 2.0, jitter=0.2, seed=3)
    rng = np.random.default_rng(3)
    st["rho"][:] = 1000.0 * (1 + 0.01 * rng.standard_normal(st.n))
    st.velocities[...] = rng.standard_normal((3, st.n)) * np.array([[1], [1 if dim == 3 else 0], [1]])
    if shift:  # the same cloud far from the origin, on a grid that covers it there
        st.positions[0] += shift
        g = cells.grid
        grid = CellGrid((g.origin[0] + shift, *g.origin[1:]), g.cell, g.shape, g.reach)
        perm, cells = build_cell_list(grid, st.positions, st.ids)
        st.permute(perm)
    return st, cells, sp, prm


def _relative_errors(a, b):
    return {k: float(np.abs(a[k] - b[k]).max() / np.abs(b[k]).max()) for k in b if k != "lmin"}


@pytest.mark.parametrize("dim,kernel", [(2, "gaussian"), (3, "gaussian"), (3, "wendland")])
def test_mixed_passes_agree_with_double(dim, kernel):
    st, cells, sp, prm = _random_state(dim, kernel=kernel)
    double = _passes(st, cells, sp, prm, mixed=False)
    mixed = _passes(st, cells, sp, prm, mixed=True)
    err = _relative_errors(mixed, double)
    assert max(err.values()) < TOLERANCE, err
    assert max(err.values()) > 0.0  # it did run in float32
    np.testing.assert_allclose(mixed["lmin"], double["lmin"], rtol=1e-4)


def test_mixed_precision_does_not_degrade_far_from_the_origin():
    """1 km from the origin a float32 coordinate has a resolution of 6e-5 m (6e-4 dx here): the
    local-origin offsets keep the error where it is near the origin."""
    st, cells, sp, prm = _random_state(3)
    near = _relative_errors(_passes(st, cells, sp, prm, mixed=True), _passes(st, cells, sp, prm, mixed=False))
    st, cells, sp, prm = _random_state(3, shift=1000.0)
    far = _relative_errors(_passes(st, cells, sp, prm, mixed=True), _passes(st, cells, sp, prm, mixed=False))
    assert max(far.values()) < TOLERANCE, far
    for k in near:
        assert far[k] < 10 * near[k] + 1e-7, (k, near[k], far[k])


def test_mixed_run_follows_the_double_run():
    """A short 3D dam break: mixed and double states after 10 steps differ by round-off only."""
    states = {}
    for precision in ("double", "mixed"):
        sim = cases.build("dambreak3d", ["geometry.a_over_dx=8", f"numerics.precision={precision}",
                                         "run.progress=false"])
        m = sim.model
        assert (m.d32.shape[1] > 0) == (precision == "mixed")
        for _ in range(10):
            m.step()
        states[precision] = m.gather()[0]
    d, x = states["double"], states["mixed"]
    scale_u = np.abs(d[3:6]).max()
    assert np.abs(x[0:3] - d[0:3]).max() < 1e-6 * sim.model.options.dx * 1e3
    assert np.abs(x[3:6] - d[3:6]).max() < 1e-4 * scale_u
    assert np.abs(x[6] - d[6]).max() / 1000.0 < 1e-6
    assert not np.array_equal(x, d)
