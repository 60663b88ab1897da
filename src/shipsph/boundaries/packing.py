"""Particle packing near walls (Colagrossi, Bouscasse, Antuono & Marrone 2012, CPC 183:1641).

A Cartesian lattice cut by a curved hull is not a consistent SPH distribution: the
zeroth-order consistency vector

    E_i = sum_j grad W_ij V_j + sum_k n_k W_ik S_k            (fluid + boundary integral)

which vanishes for a well-packed distribution, reaches O(0.05/dx) next to the hull. With
the symmetric pressure gradient this is a force 2 p_i E_i: half of rho g near a Wigley
bilge at T/dx = 4, and it sets still water in motion. Packing moves the particles down
the gradient of |E|^2 by a damped shift r_i <- r_i - beta dx^2 E_i until E is small,
before the run starts. The free surface is kept flat and neutral by a mirror image of the
water above the still level (so the surface layer feels no truncation); a symmetry plane
y = 0 is mirrored the same way; the wall clamp keeps particles out of the walls.
"""

from __future__ import annotations

import numpy as np

from shipsph.boundaries.clamp import clamp_to_walls
from shipsph.boundaries.normal_flux import GammaTable, WallOptions, add_wall_terms
from shipsph.neighbours import build_cell_list
from shipsph.gather import compute_fluid_rates
from shipsph.physics import pack_params


FIRST_LAYER_GAMMA = 0.8  # below: the first layer beside a wall (gamma(dx/2) = 0.70 Gaussian, 0.68 Wendland)


def _with_images(pos: np.ndarray, band: float, z_fs: float, symmetry: bool) -> tuple[np.ndarray, np.ndarray]:
    """pos (3, n) followed by its mirror images about y = 0 and z = z_fs within ``band``, and
    the index of the particle each point images."""
    src = np.arange(pos.shape[1])
    if symmetry:
        near = np.flatnonzero(pos[1] < band)
        src = np.concatenate([src, near])
    allp = pos[:, src].copy()
    if symmetry:
        allp[1, pos.shape[1]:] *= -1.0
    top = np.flatnonzero(allp[2] > z_fs - band)
    img = allp[:, top]
    img[2] = 2.0 * z_fs - img[2]
    return np.concatenate([allp, img], axis=1), np.concatenate([src, src[top]])


def consistency_vectors(pos: np.ndarray, vol: float, scheme, walls, grid, z_fs: float, symmetry: bool,
                        table: GammaTable | None = None, visibility: float | None = None,
                        profile=None, gamma_out: np.ndarray | None = None) -> np.ndarray:
    """E_i (3, n) [1/m] for particles at ``pos`` (3, n) of volume ``vol`` (one for all, or one
    each: a layered lattice); ``gamma_out``
    (n,), when given, receives their geometric gamma (1: no wall element within the support)."""
    n = pos.shape[1]
    full, src = _with_images(pos, grid.search_radius, z_fs, symmetry)
    m = full.shape[1]
    ids = np.arange(m, dtype=np.int64)
    perm, cells = build_cell_list(grid, full, ids)
    data = np.zeros((7, m))
    data[0:3] = full[:, perm]
    data[6] = scheme.rho0
    inv = np.empty(m, dtype=np.int64)
    inv[perm] = np.arange(m)
    targets = np.sort(inv[:n])
    prm = pack_params(scheme, gravity=np.zeros(3))
    ones = np.ones(m)
    volume = np.full(m, vol) if np.ndim(vol) == 0 else np.asarray(vol, dtype=float)[src][perm]
    grad = np.zeros((3, m))
    drho, gp, visc = np.zeros(m), np.zeros((3, m)), np.zeros((3, m))
    compute_fluid_rates(data, volume, ones, grad, cells, prm, drho, gp, visc, targets=targets, profile=profile)
    gamma = np.ones(m)
    if walls.n:
        add_wall_terms(data, ones, cells, prm, walls, table or GammaTable(scheme.kernel),
                       WallOptions(gamma=gamma_out is not None, visibility=visibility), drho, gp, gamma,
                       targets=targets, profile=profile)
    if gamma_out is not None:
        gamma_out[:] = gamma[inv[:n]]
    return 0.5 * gp[:, inv[:n]]  # p_j + p_i = 2


def jitter_lattice(p: np.ndarray, dx: float, amplitude: float, gamma: np.ndarray, z_fs: float, dim: int,
                   movable: np.ndarray) -> None:
    """Shift the particles at ``p`` (3, n) in place by a fixed pseudo-random amount, uniform in
    +-amplitude dx per component, to break the lattice before packing.

    A simple cubic lattice is an equilibrium of the symmetric pressure sum, but in still water
    (measured, validation/README.md) its planes slowly shear against each other, starting beside
    the walls: hydrostatic3d's e_kin grows 1.3-1.5x per sqrt(H/g) into a cell of 0.012 sqrt(gH)
    at t = 10 sqrt(H/g), and from a jittered start it only decays. Packing alone keeps the
    lattice wherever E_i is already zero, which is everywhere but the first layers.

    Left in place: the first layer next to a wall (gamma < FIRST_LAYER_GAMMA: 0.70 at dx/2 from
    a flat wall, >= 0.85 one layer further in, also at edges and corners), whose standoff the
    packing sets and whose disorder lets particles reach the clamp distance; and the height of
    the top layer (the surface stays flat). One seed for every rank: the whole fill is packed
    before it is distributed."""
    shake = np.random.default_rng(20121641).uniform(-amplitude * dx, amplitude * dx, p.shape)
    shake[:, ~movable | (gamma < FIRST_LAYER_GAMMA)] = 0.0
    shake[2, p[2] > z_fs - dx] = 0.0
    if dim == 2:
        shake[1] = 0.0
    p += shake


def pack_particles(pos: np.ndarray, dx, scheme, walls, grid, z_fs: float, symmetry: bool = False,
                   iterations: int = 100, beta: float = 0.5, visibility: float | None = None,
                   movable=None, profile=None, block_pairs: bool = False,
                   standoff: float = 0.4, jitter: float = 0.0) -> tuple[np.ndarray, list[float]]:
    """Relax ``pos`` (n, 3); returns the new positions and the history of max |E| dx.
    dx: the particle spacing [m], one for all or one per particle (a layered lattice: every
    shift, bound and volume scales with the particle's own spacing).

    standoff: the packing keeps particles at least this many dx from the walls (its own clamp).
    At the run's clamp distance (0.25 dx) the E descent left 3 % of the particles next to a
    Wigley pressed against that limit, and the run's clamp then caught ~12 of them every step
    (49 382 events at T/dx = 6); at 0.4 dx, nearer the natural standoff of 0.42-0.46 dx
    (METHOD 2.3), the same run has 335, with the same forces and pressures.

    jitter: first shift the particles off the lattice by up to this many dx (``jitter_lattice``).
    movable: optional mask of the particles allowed to move (default: all); profile: a
    half hull's CentrePlaneProfile: the clamp ignores the elements behind it, and with
    ``block_pairs`` the sums drop the pairs through it (as the model does)."""
    p = np.ascontiguousarray(pos.T, dtype=float)
    vol = dx ** scheme.dim
    dx_min = float(np.min(dx))
    table = GammaTable(scheme.kernel)
    history = []
    mov = np.ones(p.shape[1], dtype=bool) if movable is None else np.asarray(movable)
    if jitter > 0.0:
        gamma = np.ones(p.shape[1])
        consistency_vectors(p, vol, scheme, walls, grid, z_fs, symmetry, table, visibility, gamma_out=gamma)
        jitter_lattice(p, dx, jitter, gamma, z_fs, scheme.dim, mov)
    for _ in range(iterations + 1):
        E = consistency_vectors(p, vol, scheme, walls, grid, z_fs, symmetry, table, visibility,
                                profile if block_pairs else None)
        history.append(float(np.abs(E[:, mov]).max() * dx_min) if mov.any() else 0.0)
        if len(history) > iterations:
            break
        step = -beta * dx * dx * E
        np.clip(step, -0.1 * dx, 0.1 * dx, out=step)  # no particle jumps more than dx/10 per sweep
        step[:, ~mov] = 0.0
        if scheme.dim == 2:
            step[1] = 0.0
        p += step
        np.minimum(p[2], z_fs - 0.5 * dx, out=p[2])  # the free surface stays where it was
        if walls.n:
            data = np.zeros((8, p.shape[1]))
            data[0:3] = p
            clamp_to_walls(data, grid.cell_ids(p), grid, walls, standoff * dx_min, 0.5 * dx_min, profile=profile)
            p = np.ascontiguousarray(data[0:3])
        if symmetry:  # last: the wall clamp near a thin stem may push across the plane
            np.maximum(np.abs(p[1]), 0.25 * dx, out=p[1])
    return p.T.copy(), history
