"""A half hull's centre-plane profile blocks the pairs through the hull (METHOD 2.4 R3): the
partners behind it become ghosts with the particle's own state."""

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


def _passes(data, vol, cells, prm, targets, profile, c02=400.0):
    m = data.shape[1]
    grad, lmin, bmat = np.zeros((3, m)), np.zeros(m), np.zeros((6, m))
    compute_gradients(data, vol, cells, prm, grad, lmin, bmat=bmat, targets=targets, profile=profile)
    p = c02 * (data[6] - 1000.0)
    drho, gp, visc = np.zeros(m), np.zeros((3, m)), np.zeros((3, m))
    compute_fluid_rates(data, vol, p, grad, cells, prm, drho, gp, visc, targets=targets, profile=profile)
    return {"B": bmat, "grad": grad, "drho": drho, "gradp": gp, "visc": visc}


G = np.array([0.0, 0.0, -9.81])


def _behind_plane_fixture():
    """A lattice through the plane y = 0 under gravity, a profile covering the whole plane,
    and the targets in front of it (away from the lattice's own edges)."""
    pos = lattice_box([0.0, -0.2, 0.0], [0.4, 0.2, 0.4], DX, 3).T
    data, vol, cells, _, radius = _lattice_state(pos)
    prm = pack_params(SchemeParams(make_kernel("gaussian", 1.33 * DX, 3), 1000.0, 20.0), gravity=G)
    big = CentrePlaneProfile.of_hull(box_mesh([-1.0, -DX, -1.0], [1.4, DX, 1.4]), 0.25 * DX, cells.grid.search_radius)
    inner = np.all((data[[0, 2]] > 0.1) & (data[[0, 2]] < 0.3), axis=0)
    front = np.flatnonzero((data[1] > 0) & inner)
    return data, vol, cells, prm, radius, big, front


def test_ghosts_carry_the_particles_own_hydrostatic_state():
    """Both passes through the profile equal the plain loop with every particle behind the
    plane replaced, for target i, by i's own state extrapolated hydrostatically:
    rho_g = rho_i (1 + g.r_ji / c0^2), p_g = c0^2 (rho_g - rho0) = p_i + rho_i g.r_ji, the velocity
    of i's own image u_g = (u_i, -v_i, w_i), and a density gradient that zeroes the pair's
    diffusion, G_g = 2 rho_i g / c0^2 - G_i.
    B (and lambda_min) are the whole support's: the ghosts keep their places and volumes."""
    data, vol, cells, prm, radius, big, front = _behind_plane_fixture()
    blocked = _passes(data, vol, cells, prm, front, big)
    plain = _passes(data, vol, cells, prm, front, None)
    behind = np.flatnonzero(data[1] < 0)
    near = front[data[1, front] < 0.5 * radius][::7]
    assert near.size >= 5
    m = data.shape[1]
    c02 = 400.0
    for i in near:
        d = data.copy()
        r = d[0:3, behind] - d[0:3, i:i + 1]
        d[6, behind] = d[6, i] * (1.0 + G @ r / c02)
        d[3:6, behind] = (d[3:6, i] * [1.0, -1.0, 1.0])[:, None]  # i's image's velocity
        tg = np.array([i], dtype=np.int64)
        grad, lmin, bmat = np.zeros((3, m)), np.zeros(m), np.zeros((6, m))
        compute_gradients(d, vol, cells, prm, grad, lmin, bmat=bmat, targets=tg)
        grad = blocked["grad"].copy()  # the visible neighbours' own gradients
        grad[:, behind] = (2.0 * d[6, i] / c02 * G - grad[:, i])[:, None]
        p = c02 * (d[6] - 1000.0)
        drho, gp, visc = np.zeros(m), np.zeros((3, m)), np.zeros((3, m))
        compute_fluid_rates(d, vol, p, grad, cells, prm, drho, gp, visc, targets=tg)
        for name, ref in (("B", bmat), ("drho", drho), ("gradp", gp), ("visc", visc)):
            np.testing.assert_allclose(blocked[name][..., i], ref[..., i],
                                       atol=1e-10 * np.abs(blocked[name][..., front]).max(), err_msg=name)
        np.testing.assert_allclose(blocked["B"][:, i], plain["B"][:, i], atol=1e-12)
    # the gradient against pass 1 of the ghost state (checked before its use above)
    for i in near:
        d = data.copy()
        r = d[0:3, behind] - d[0:3, i:i + 1]
        d[6, behind] = d[6, i] * (1.0 + G @ r / c02)
        grad, lmin = np.zeros((3, m)), np.zeros(m)
        compute_gradients(d, vol, cells, prm, grad, lmin, targets=np.array([i], dtype=np.int64))
        np.testing.assert_allclose(blocked["grad"][:, i], grad[:, i], atol=1e-10 * np.abs(blocked["grad"]).max())


def test_nothing_crosses_the_profile():
    """The rates of every particle in front of the profile are blind to the state (velocity,
    density, pressure, density gradient) of the particles behind it, bit for bit; without
    the profile the same change moves the rates of those within the support of the plane."""
    data, vol, cells, prm, radius, big, front = _behind_plane_fixture()
    behind = data[1] < 0
    other = data.copy()
    rng = np.random.default_rng(7)
    other[3:6, behind] += rng.normal(0.0, 0.5, (3, int(behind.sum())))
    other[6, behind] += rng.normal(0.0, 5.0, int(behind.sum()))
    near = data[1, front] < radius
    assert near.sum() > 20
    for profile, same in ((big, True), (None, False)):
        a = _passes(data, vol, cells, prm, front, profile)
        b = _passes(other, vol, cells, prm, front, profile)
        for name in ("grad", "drho", "gradp", "visc"):
            x, y = a[name][..., front], b[name][..., front]
            if same:
                np.testing.assert_array_equal(x, y, err_msg=name)
            else:
                assert np.abs(x[..., near] - y[..., near]).max() > 1e-3 * np.abs(x).max(), name


def test_still_water_through_the_profile_stays_balanced():
    """Hydrostatic water through a profile: the ghosts carry what the images would (to the
    EOS's g H / c0^2, here 4e-6), so the blocking sums equal the plain ones."""
    data, vol, cells, _, radius, big, front = _behind_plane_fixture()
    c0 = 1000.0
    prm = pack_params(SchemeParams(make_kernel("gaussian", 1.33 * DX, 3), 1000.0, c0), gravity=G)
    data[3:6] = 0.0
    data[6] = 1000.0 * (1.0 + 9.81 * (0.4 - data[2]) / c0**2)
    a = _passes(data, vol, cells, prm, front, big, c0**2)
    b = _passes(data, vol, cells, prm, front, None, c0**2)
    for name in ("grad", "gradp", "drho"):
        np.testing.assert_allclose(a[name][..., front], b[name][..., front], atol=1e-4 * np.abs(b[name]).max(),
                                   err_msg=name)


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


def _beside_a_thin_plate():
    """A plate thinner than the support across the symmetry plane y = 0 (a thin half hull) and
    one moving particle beside it: ``terms(opts, profile)`` gives its wall terms (density
    rate, grad p, gamma)."""
    from shipsph.boundaries import add_wall_terms, walls_from_mesh
    from shipsph.boundaries.normal_flux import GammaTable

    t = 0.5 * DX
    plate = box_mesh([0.2, -t, 0.2], [0.6, t, 0.5])
    k = make_kernel("gaussian", 1.33 * DX, 3)
    walls = walls_from_mesh(plate, 0.5 * DX, fluid_inside=False)
    grid = CellGrid.covering([0.0, -0.2, 0.0], [0.8, 0.2, 0.7], k.radius * 1.2, 3, reach=2)
    walls.sort_into(grid)
    data = np.zeros((8, 1))
    data[0:3, 0] = [0.4 + 0.1 * DX, t + 0.6 * DX, 0.35 + 0.1 * DX]
    data[3:6, 0] = [0.05, -0.1, 0.02]
    data[6, 0] = 1000.5
    _, cells = build_cell_list(grid, data[0:3], np.zeros(1, dtype=np.int64))
    prm = pack_params(SchemeParams(k, 1000.0, 20.0, gravity=(0, 0, -9.81)))
    p = np.array([200.0])

    def terms(opts, profile=None):
        drho, gradp, gamma = np.zeros(1), np.zeros((3, 1)), np.zeros(1)
        add_wall_terms(data, p, cells, prm, walls, GammaTable(k), opts, drho, gradp, gamma, profile=profile)
        return drho[0], gradp[:, 0].copy(), gamma[0]

    return plate, walls, grid, data, terms


def test_far_side_elements_bound_the_ghosts_without_a_flux():
    """A particle beside a thin half hull keeps the far-side elements' geometry (gamma, the
    pressure term's weights), and their flux is that of its ghosts, which move as its image
    (u, -v, w): with the profile its wall terms are those of the plain loop with the far face
    moving at u_i - (u_i, -v_i, w_i) = (0, 2 v_i, 0)."""
    from shipsph.boundaries import WallOptions

    plate, walls, grid, data, terms = _beside_a_thin_plate()
    profile = CentrePlaneProfile.of_hull(plate, 0.25 * DX, grid.search_radius)
    ghost = terms(WallOptions(), profile)
    plain = terms(WallOptions())
    far = walls.pos[1] < 0
    assert far.sum() > 10
    walls.vel[:, far] = np.array([[0.0], [2.0 * data[4, 0]], [0.0]])
    moving = terms(WallOptions())
    np.testing.assert_allclose(ghost[0], moving[0], rtol=1e-12)
    np.testing.assert_allclose(ghost[1], moving[1], rtol=1e-12)
    assert ghost[2] == moving[2] == plain[2]
    assert abs(ghost[0] - plain[0]) > 1e-3 * abs(plain[0])  # the far face sees the image's flux


def test_far_side_wall_pressure_reads_the_image_velocity():
    """numerics.far_side_pressure = 'image': an element behind the symmetry plane is wetted by
    the images' water, so its wall pressure (seed eq. 10) takes the image's normal velocity
    (u, -v, w) while the divergence keeps the particle's own flux term (the constant-field
    identity): the pressure part equals the plain loop's with the far face moving at
    (0, 2 v_i, 0), the density part the unmoved plain loop's, and nothing changes without a
    plane or for a particle with v = 0."""
    from shipsph.boundaries import WallOptions

    _, walls, _, data, terms = _beside_a_thin_plate()
    image = terms(WallOptions(mirror_y0=0.0))
    plain = terms(WallOptions())
    far = walls.pos[1] < 0
    assert far.sum() > 10
    walls.vel[:, far] = np.array([[0.0], [2.0 * data[4, 0]], [0.0]])
    moving = terms(WallOptions())
    walls.vel[:, far] = 0.0
    np.testing.assert_allclose(image[1], moving[1], rtol=1e-12)
    assert image[0] == plain[0] and image[2] == plain[2]
    assert np.abs(image[1] - plain[1]).max() > 1e-2 * np.abs(plain[1]).max()  # the far face's impact term
    data[4, 0] = 0.0
    np.testing.assert_array_equal(terms(WallOptions(mirror_y0=0.0))[1], terms(WallOptions())[1])
