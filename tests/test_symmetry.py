"""The symmetry plane by mirror ghosts: a half domain reproduces the symmetric full domain."""

from __future__ import annotations

import numpy as np

from shipsph.boundaries import WallOptions, walls_from_mesh
from shipsph.geometry import box_tank, lattice_box
from shipsph.kernels import make_kernel
from shipsph.model import Model, ModelOptions
from shipsph.neighbours import CellGrid
from shipsph.particles import ParticleStore
from shipsph.physics import SchemeParams, hydrostatic_density

G, RHO0 = 9.81, 1000.0


def _dam_break(half: bool, a_over_dx: int = 6):
    a = 0.1
    dx = a / a_over_dx
    width = 2 * a  # the far walls stay beyond the support of every particle near y = 0
    lo_y = 0.0 if half else -0.5 * width
    pos = lattice_box([0, lo_y, 0], [a, 0.5 * width, 2 * a], dx, 3)
    kernel = make_kernel("gaussian", 1.33 * dx, 3)
    c0 = 20 * np.sqrt(G * a)
    scheme = SchemeParams(kernel, RHO0, c0, gravity=(0.0, 0.0, -G))
    store = ParticleStore(len(pos))
    rho = hydrostatic_density(pos[:, 2], 2 * a, G, c0, RHO0)
    store.add(pos, 0.0, rho, rho * dx**3)
    mesh = box_tank(3 * a, width, 3 * a, 0.5 * dx).translated([0, -0.5 * width, 0])
    walls = walls_from_mesh(mesh, 0.5 * dx)
    grid = CellGrid.covering([0, lo_y, 0], [3 * a, 0.5 * width, 3 * a], kernel.radius * 1.2, 3, reach=2)
    model = Model(store, scheme, walls, WallOptions(), grid, ModelOptions(dx=dx, symmetry_plane=half))
    return model


def _mirror_index(pos):
    key = {tuple(np.round(p, 9)): i for i, p in enumerate(pos)}
    return np.array([key[(round(p[0], 9), round(-p[1], 9), round(p[2], 9))] for p in pos])


def test_half_domain_with_mirror_ghosts_matches_the_full_domain():
    """25 steps of a 3D dam break: the y > 0 half of the full tank and the half tank with
    the mirror plane agree to round-off (the sums run in a different order)."""
    full, half = _dam_break(False), _dam_break(True)
    start_y = full.store.live[1].copy()  # gids follow the initial lattice
    mirror = _mirror_index(full.store.live[:3].T)
    for _ in range(25):
        dt_full, dt_half = full.step(), half.step()
        assert abs(dt_full - dt_half) <= 1e-12 * dt_full
    assert 2 * half.store.n == full.store.n and not np.any(half.store.kinds)  # ghosts gone after a step
    f = full.store.live[:, np.argsort(full.store.ids)]
    h = half.store.live[:, np.argsort(half.store.ids)]
    scale = np.abs(f).max(axis=1, keepdims=True) + 1e-30
    err_half = (np.abs(f[:, start_y > 0] - h) / scale).max()
    image = f[:, mirror].copy()
    image[1], image[4] = -image[1], -image[4]
    err_sym = (np.abs(f - image) / scale).max()
    assert err_sym < 1e-10, err_sym  # the full run itself stays symmetric
    assert err_half < 1e-10, err_half
    assert np.abs(h[3]).max() > 0.1  # the water really moved
