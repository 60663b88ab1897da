"""A half hull's centre-plane profile blocks the pairs through the hull (METHOD 2.4 R3)."""

from __future__ import annotations

import numpy as np
import pytest

from shipsph.geometry import box_mesh, lattice_box
from shipsph.geometry.profile import CentrePlaneProfile
from shipsph.kernels import make_kernel
from shipsph.neighbours import CellGrid, build_cell_list
from shipsph.gather import compute_fluid_rates, compute_gradients
from shipsph.physics import SchemeParams, pack_params

DX = 0.02


def _plate(x0=0.2, x1=0.6, z0=0.2, z1=0.5):
    """A plate 2 dx thick through the plane y = 0."""
    return box_mesh([x0, -DX, z0], [x1, DX, z1])


def test_profile_raster_and_near_flags():
    radius = 4 * DX
    pr = CentrePlaneProfile.of_hull(_plate(), 0.25 * DX, radius)
    pts = np.array([[0.4, 0.0, 0.3], [0.1, 0.0, 0.3], [0.4, 0.0, 0.1],  # profile: in, out, out
                    [0.4, 0.5 * radius, 0.3], [0.15, 0.01, 0.3], [0.4, 1.5 * radius, 0.3], [0.05, 0.01, 0.3]]).T
    # near: within the radius of the plane and of the profile
    assert pr.near_points(pts).tolist() == [True, False, False, True, True, False, False]
    f = pr.frame
    ix = np.floor((pts[0, :3] - f[0]) / f[2]).astype(int)
    iz = np.floor((pts[2, :3] - f[1]) / f[2]).astype(int)
    assert pr.mask[ix, iz].tolist() == [1, 0, 0]
    # the raster reproduces the plate's area within one raster cell along its edges
    area = pr.mask.sum() * f[2] ** 2
    assert abs(area - 0.4 * 0.3) < 2 * (0.4 + 0.3) * f[2]


def _lattice_state(pos):
    kernel = make_kernel("gaussian", 1.33 * DX, 3)
    scheme = SchemeParams(kernel, 1000.0, 20.0)
    grid = CellGrid.covering(pos.min(axis=1), pos.max(axis=1), kernel.radius * 1.2, 3, reach=2)
    perm, cells = build_cell_list(grid, pos, np.arange(pos.shape[1], dtype=np.int64))
    rng = np.random.default_rng(3)
    data = np.zeros((8, pos.shape[1]))
    data[0:3] = pos[:, perm]
    data[3:6] = rng.normal(0.0, 0.1, (3, pos.shape[1]))
    data[6] = 1000.0 + rng.normal(0.0, 1.0, pos.shape[1])
    vol = np.full(pos.shape[1], DX**3)
    return data, vol, cells, pack_params(scheme, gravity=np.zeros(3)), kernel.radius


def _passes(data, vol, cells, prm, targets, profile):
    m = data.shape[1]
    grad, lmin, bmat = np.zeros((3, m)), np.zeros(m), np.zeros((6, m))
    compute_gradients(data, vol, cells, prm, grad, lmin, bmat=bmat, targets=targets, profile=profile)
    p = 400.0 * (data[6] - 1000.0)
    drho, gp, visc = np.zeros(m), np.zeros((3, m)), np.zeros((3, m))
    compute_fluid_rates(data, vol, p, grad, cells, prm, drho, gp, visc, targets=targets, profile=profile)
    return {"B": bmat, "grad": grad, "drho": drho, "gradp": gp, "visc": visc}


def test_blocked_pairs_are_those_through_the_profile():
    """With a profile covering the whole plane, a particle in front of it sums exactly as if
    nothing lay behind the plane (the particles there given zero volume); without one it
    sees them."""
    pos = lattice_box([0.0, -0.2, 0.0], [0.4, 0.2, 0.4], DX, 3).T
    data, vol, cells, prm, radius = _lattice_state(pos)
    big = CentrePlaneProfile.of_hull(box_mesh([-1.0, -DX, -1.0], [1.4, DX, 1.4]), 0.25 * DX, cells.grid.search_radius)
    inner = np.all((data[[0, 2]] > 0.1) & (data[[0, 2]] < 0.3), axis=0)
    front = np.flatnonzero((data[1] > 0) & inner)
    blocked = _passes(data, vol, cells, prm, front, big)
    plain = _passes(data, vol, cells, prm, front, None)
    ref = _passes(data, np.where(data[1] > 0, vol, 0.0), cells, prm, front, None)
    near = data[1, front] < radius
    far = data[1, front] > 2.0 * radius  # drho also reads the neighbours' density gradients
    assert near.sum() > 20 and far.sum() > 20
    for name in ("B", "grad", "drho", "gradp", "visc"):
        a, b, c = blocked[name][..., front], ref[name][..., front], plain[name][..., front]
        scale = np.abs(b).max()
        np.testing.assert_allclose(a, b, atol=1e-12 * scale, err_msg=name)
        # away from the plane the profile changes nothing; near it the plain loop sees behind it
        np.testing.assert_allclose(c[..., far], a[..., far], atol=1e-12 * scale, err_msg=name)
        assert np.abs(c[..., near] - a[..., near]).max() > 1e-3 * scale, name


def test_a_pair_crossing_beside_the_profile_is_kept():
    """A profile away from the particles blocks nothing: the blocking variant equals the plain loop."""
    pos = lattice_box([0.0, -0.2, 0.0], [0.4, 0.2, 0.4], DX, 3).T
    far = CentrePlaneProfile.of_hull(_plate(x0=0.8, x1=1.0), 0.25 * DX, 4 * 1.33 * DX * 1.2)
    data, vol, cells, prm, _ = _lattice_state(pos)
    front = np.flatnonzero(data[1] > 0)
    a = _passes(data, vol, cells, prm, front, far)
    b = _passes(data, vol, cells, prm, front, None)
    for name in a:
        np.testing.assert_array_equal(a[name], b[name])


def test_the_clamp_ignores_the_far_side_of_a_thin_half_hull():
    """A particle beside a plate thinner than dx is within d_back of the plate's far face too:
    without the profile that face would clamp it across the symmetry plane."""
    from shipsph.boundaries import clamp_to_walls, walls_from_mesh

    t = 0.1 * DX  # half thickness
    plate = box_mesh([0.2, -t, 0.2], [0.6, t, 0.5])
    walls = walls_from_mesh(plate, 0.5 * DX, fluid_inside=False)
    grid = CellGrid.covering([0.0, -0.2, 0.0], [0.8, 0.2, 0.7], 4 * 1.33 * DX * 1.2, 3, reach=2)
    walls.sort_into(grid)
    profile = CentrePlaneProfile.of_hull(plate, 0.25 * DX, grid.search_radius)
    moved = {}
    for name, pr in (("plain", None), ("profile", profile)):
        data = np.zeros((8, 1))
        data[0:3, 0] = [0.4 + 0.1 * DX, 0.3 * DX, 0.35 + 0.1 * DX]
        data[4, 0] = -0.1  # approaching the plate
        events = clamp_to_walls(data, grid.cell_ids(data[0:3]), grid, walls, 0.25 * DX, 0.5 * DX, profile=pr)
        moved[name] = (events, data[1, 0], data[4, 0])
    assert moved["plain"][1] < 0.0  # pushed through the plate and across the plane
    events, y, v = moved["profile"]
    assert events == 1 and y == pytest.approx(t + 0.25 * DX) and v == 0.0  # onto d_min from the near face
