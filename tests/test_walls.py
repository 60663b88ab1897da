"""Wall elements, the geometric gamma and the boundary-integral terms (METHOD.md 2)."""

from __future__ import annotations

import numpy as np
import pytest

from shipsph.boundaries import flat_wall_gamma, gamma_at, walls_from_mesh
from shipsph.geometry import SegmentMesh, TriangleMesh, box_tank, rectangle_tank
from shipsph.kernels import make_kernel

DX = 0.02


def test_closed_box_fluxes_cancel_and_areas_add_up():
    tank = box_tank(0.3, 0.2, 0.25, DX / 2)
    lid = TriangleMesh(
        np.array([[0, 0, 0.25], [0.3, 0, 0.25], [0.3, 0.2, 0.25], [0, 0.2, 0.25]]),
        np.array([[0, 1, 2], [0, 2, 3]]),
    )
    closed = TriangleMesh.concatenate([tank, lid])
    walls = walls_from_mesh(closed, DX / 2)
    area = 2 * (0.3 * 0.2 + 0.3 * 0.25 + 0.2 * 0.25)
    assert walls.area.sum() == pytest.approx(area, rel=1e-12)
    assert np.abs(walls.total_flux_vector()).max() < 1e-13
    assert walls.size.max() <= DX / 2 * (1 + 1e-12)


def test_refinement_keeps_area_and_bounds_edges():
    tri = TriangleMesh(np.array([[0, 0, 0], [1.0, 0, 0], [0.2, 0.7, 0.1]]), np.array([[0, 1, 2]]))
    fine = tri.refined(0.05)
    assert fine.areas.sum() == pytest.approx(tri.areas.sum(), rel=1e-12)
    assert fine.longest_edges.max() <= 0.05
    np.testing.assert_allclose(fine.normals, np.broadcast_to(tri.normals, fine.normals.shape), atol=1e-12)


def test_tank_normals_point_out_of_the_water():
    w2 = walls_from_mesh(rectangle_tank(1.0, 0.5), DX / 2)
    w3 = walls_from_mesh(box_tank(1.0, 0.6, 0.5, DX / 2), DX / 2)
    for w, inside in ((w2, np.array([0.5, 0.0, 0.25])), (w3, np.array([0.5, 0.3, 0.25]))):
        assert np.all(((w.pos - inside[:, None]) * w.normal).sum(axis=0) > 0)


@pytest.mark.parametrize("name", ["gaussian", "wendland"])
@pytest.mark.parametrize("dim", [2, 3])
def test_gamma_quadrature_matches_flat_wall(name, dim):
    """gamma by boundary quadrature (with sub-sampling) vs the analytic flat-wall value,
    within 1 % for d >= 0.1 h (METHOD.md 9.0)."""
    k = make_kernel(name, 1.33 * DX if name == "gaussian" else 2.0 * DX, dim)
    L = 3 * k.radius
    if dim == 2:
        mesh = SegmentMesh(np.array([[-L, 0, 0], [L, 0, 0.0]]), np.array([[0, 1]]))  # normal -z
    else:
        mesh = TriangleMesh(np.array([[-L, -L, 0], [L, -L, 0], [L, L, 0], [-L, L, 0.0]]),
                            np.array([[0, 2, 1], [0, 3, 2]]))
    walls = walls_from_mesh(mesh, DX / 2)
    assert np.allclose(walls.normal[2], -1.0)
    d = np.array([0.1, 0.25, 0.5, 0.75, 1.0, 1.5, 2.0]) * k.h
    pts = np.zeros((3, d.size))
    pts[0] = 0.123 * DX  # off the element pattern
    pts[2] = d
    got = gamma_at(pts, walls, k)
    want = flat_wall_gamma(d, k)
    np.testing.assert_allclose(got, want, rtol=0.01)
    if name == "gaussian":
        # METHOD.md 2.4 quotes (1 + erf(d/h))/2 "to 1e-4": that is exact for the untruncated
        # Gaussian; the kernel truncated at 3h (and renormalised) differs by up to 6e-4.
        from math import erf

        np.testing.assert_allclose(want, [0.5 * (1 + erf(v / k.h)) for v in d], atol=1e-3)


def test_wall_terms_balance_hydrostatic_pressure_in_the_continuum_limit():
    """At rest over a flat floor, the wall term of grad p supplies the weight (sign check of
    seed eq. 10): a particle above the floor is pushed up (-n = +z)."""
    from shipsph.boundaries import WallOptions, add_wall_terms
    from shipsph.boundaries.normal_flux import GammaTable
    from shipsph.neighbours import CellGrid, build_cell_list
    from shipsph.physics import SchemeParams, pack_params

    k = make_kernel("gaussian", 1.33 * DX, 2)
    walls = walls_from_mesh(rectangle_tank(1.0, 0.5), DX / 2)
    grid = CellGrid.covering([0, 0, 0], [1, 0, 0.5], k.radius, 2)
    walls.sort_into(grid)
    data = np.zeros((7, 1))
    data[0, 0], data[2, 0], data[6, 0] = 0.5, DX / 2, 1000.0
    _, cells = build_cell_list(grid, data[0:3], np.zeros(1, dtype=np.int64))
    prm = pack_params(SchemeParams(k, 1000.0, 20.0, gravity=(0, 0, -9.81)))
    drho, gradp, gamma = np.zeros(1), np.zeros((3, 1)), np.zeros(1)
    p = np.array([1000.0 * 9.81 * 0.3])
    add_wall_terms(data, p, cells, prm, walls, GammaTable(k), WallOptions(visibility=DX), drho, gradp, gamma)
    assert gradp[2, 0] < 0  # -grad p / rho points up
    assert gradp[0, 0] == pytest.approx(0.0, abs=1e-9 * abs(gradp[2, 0]))
    assert 0.6 < gamma[0] < 0.8  # flat-wall value at d = dx/2 = 0.376 h is 0.70
    data[5, 0] = -0.1  # approaching the floor: compression (drho > 0)
    drho[:] = 0
    add_wall_terms(data, p, cells, prm, walls, GammaTable(k), WallOptions(visibility=DX), drho, gradp, gamma)
    assert drho[0] > 0


@pytest.mark.parametrize("gamma,expected", [(False, (-0.83, 0.31, 0.11, 0.002)), (True, (-0.76, 0.38, 0.12, 0.002))])
def test_initial_near_wall_accelerations_match_the_method_prototype(gamma, expected):
    """METHOD.md 9.0: H/dx = 20 of hydrostatic water over a flat wall, lattice rows at dx/2,
    3dx/2, ...: initial vertical accelerations of rows 1-4 (in g), with and without gamma;
    gamma of row 1 = 0.703."""
    from shipsph import cases

    sim = cases.build("hydrostatic2d", [f"numerics.gamma={'true' if gamma else 'false'}", "startup.pack_iterations=0"])
    m = sim.model
    m.prepare()
    k = np.empty_like(m.state)
    m.rates(0.0, m.state, k)
    x, z, dx = m.store["x"], m.store["z"], 0.05
    mid = np.abs(x - 1.0) < 0.3  # away from the side walls
    for row, want in enumerate(expected):
        sel = mid & (np.abs(z - (row + 0.5) * dx) < 1e-9)
        assert np.mean(k[5][sel]) / 9.81 == pytest.approx(want, abs=0.006)
    if gamma:
        assert np.mean(m.gamma[: m.store.n][mid & (np.abs(z - 0.5 * dx) < 1e-9)]) == pytest.approx(0.703, abs=0.002)


@pytest.mark.parametrize("name", ["gaussian", "wendland"])
def test_parallelogram_elements_match_the_flat_wall_like_triangles(name):
    """Box tanks use one square node per (dx/2)^2 instead of four triangles: gamma by the
    quadrature still within 1 % of the flat-wall value, and the plain sum of W S over the
    nodes within 0.5 % of the integral of W over the plane (METHOD 2.5 check 6)."""
    from shipsph.geometry import QuadMesh, box_tank_quads

    k = make_kernel(name, 1.33 * DX if name == "gaussian" else 2.0 * DX, 3)
    L = 3 * k.radius
    plate = QuadMesh(np.array([[-L, -L, 0], [-L, L, 0], [L, L, 0], [L, -L, 0.0]]), np.array([[0, 1, 2, 3]]))
    walls = walls_from_mesh(plate, DX / 2)
    assert np.allclose(walls.normal[2], -1.0) and np.all(walls.quad == 1)
    assert walls.n == int(round((2 * L / (DX / 2)) ** 2)) or walls.n == int(np.ceil(2 * L / (DX / 2))) ** 2
    d = np.array([0.1, 0.25, 0.5, 0.75, 1.0, 1.5, 2.0]) * k.h
    pts = np.zeros((3, d.size))
    pts[0], pts[1], pts[2] = 0.123 * DX, 0.311 * DX, d
    np.testing.assert_allclose(gamma_at(pts, walls, k), flat_wall_gamma(d, k), rtol=0.01)
    # sum_k W_ik S_k vs 2 pi int_d^R W(s) s ds for a particle at dx/2
    s = np.linspace(0.5 * DX, k.radius, 20001)
    exact = np.trapezoid(2 * np.pi * k.w(s) * s, s)
    p = np.array([0.123 * DX, 0.311 * DX, 0.5 * DX])
    r = np.linalg.norm(walls.pos - p[:, None], axis=0)
    got = np.sum(k.w(r) * walls.area * (r < k.radius))
    assert got == pytest.approx(exact, rel=0.005)
    tank = walls_from_mesh(box_tank_quads(0.3, 0.2, 0.25, DX / 2), DX / 2)
    assert tank.area.sum() == pytest.approx(0.3 * 0.2 + 2 * 0.25 * (0.3 + 0.2), rel=1e-12)
    assert np.abs(tank.total_flux_vector() - [0, 0, -0.3 * 0.2]).max() < 1e-13


def test_gamma_through_the_cell_list_equals_the_brute_force_one():
    """gamma_near (the free-surface scan's) against gamma_at over every element: points in the
    water, against the walls (where the sub-sampled quadrature acts) and outside the grid."""
    from shipsph import cases
    from shipsph.boundaries import gamma_at, gamma_near

    m = cases.build("hydrostatic3d", ["startup.pack_iterations=0", "geometry.depth_over_dx=8"]).model
    rng = np.random.default_rng(3)
    lo = np.asarray(m.grid.origin)
    hi = lo + np.asarray(m.grid.shape) * m.grid.cell
    pts = lo[:, None] - 0.5 * m.grid.cell + (hi - lo + m.grid.cell)[:, None] * rng.random((3, 3000))
    near = m.walls.pos[:, rng.integers(0, m.walls.n, 3000)] + 0.4 * m.options.dx * rng.standard_normal((3, 3000))
    pts = np.hstack([pts, near])
    a, b = gamma_at(pts, m.walls, m.kernel), gamma_near(pts, m.walls, m.kernel, m.gamma_table)
    assert (a < 0.9).sum() > 1000  # many points feel a wall
    assert np.max(np.abs(a - b)) < 1e-13


def test_the_penetration_count_reads_the_nearest_face_not_an_overhang():
    """A body whose top overhangs its sloping sides (a V-shaped prism; the Wigley's deck over
    its flank): water beside the slope lies behind the top face's plane, within the support
    and under one of its elements, yet outside the body. Only a particle behind the plane of
    its nearest element counts as inside (the old any-element test flagged the first case)."""
    from shipsph.boundaries import count_inside_walls
    from shipsph.neighbours.cells import CellGrid

    a, lx = 0.1, 0.4  # section: (y, z) = (-a, 0), (a, 0), (0, -a), apex down; x from 0 to lx
    v = np.array([[x, y, z] for x in (0.0, lx) for (y, z) in ((-a, 0.0), (a, 0.0), (0.0, -a))])
    faces = np.array([[0, 2, 1], [3, 4, 5],  # the ends
                      [0, 1, 4], [0, 4, 3],  # top, z = 0
                      [1, 2, 5], [1, 5, 4],  # +y slope
                      [2, 0, 3], [2, 3, 5]])  # -y slope
    prism = TriangleMesh(v, faces)
    c = prism.corners
    vol = np.einsum("ij,ij->i", c[:, 0], np.cross(c[:, 1], c[:, 2])).sum() / 6
    prism = prism if vol > 0 else prism.flipped()
    walls = walls_from_mesh(prism, DX / 2, fluid_inside=False)
    k = make_kernel("gaussian", 1.33 * DX, 3)
    grid = CellGrid.covering([-0.1, -0.3, -0.3], [0.5, 0.3, 0.2], k.radius * 1.2, 3, reach=2)
    walls.sort_into(grid)
    s = 1 / np.sqrt(2)
    beside = [0.2 + 0.1 * DX, 0.7 * a + 0.5 * DX * s, -0.3 * a - 0.5 * DX * s]  # 0.5 dx off the +y slope
    inside = [0.2 + 0.1 * DX, 0.0, -0.3 * a]
    for point, expected in ((beside, 0), (inside, 1)):
        data = np.zeros((8, 1))
        data[0:3, 0] = point
        cell = grid.cell_ids(data[0:3])
        d_top = -point[2]  # depth below the top's plane: within the support, behind that plane
        assert 0 < d_top < k.radius
        assert count_inside_walls(data, cell, grid, walls, k.radius) == expected


def test_spectral_filter_keeps_the_strong_eigendirections():
    """sym3_spectral_filter against numpy's eigendecomposition, and exact on a rank-one tensor
    (one flat wall, or a thin plate's two faces)."""
    from shipsph.physics.linalg import sym3_spectral_filter

    rng = np.random.default_rng(7)
    r0, r1 = 0.02, 0.1
    for trial in range(60):
        b = rng.normal(size=(3, 3)) * rng.random(3)  # columns of different strength
        a = b @ b.T
        v = rng.normal(size=3)
        lam, e = np.linalg.eigh(a)
        x = np.clip((lam / lam.max() - r0) / (r1 - r0), 0, 1)
        expected = e @ (x * x * (3 - 2 * x) * (e.T @ v))
        got = sym3_spectral_filter(a[0, 0], a[0, 1], a[0, 2], a[1, 1], a[1, 2], a[2, 2], *v, r0, r1)
        np.testing.assert_allclose(got, expected, atol=1e-12 * np.abs(v).max())
    n = np.array([0.2, -0.97, 0.1])
    a = 3.0 * np.outer(n, n)
    v = a @ np.array([1.0, 2.0, -3.0])
    got = sym3_spectral_filter(a[0, 0], a[0, 1], a[0, 2], a[1, 1], a[1, 2], a[2, 2], *v, r0, r1)
    np.testing.assert_allclose(got, v, atol=1e-14 * np.abs(v).max())


def _cylinder_impedance(velocity, filtered: bool, radius: float = 0.6):
    """grad p's wall part on one particle dx/2 outside a 2D cylinder of ``radius`` (its top),
    moving with ``velocity`` (u, w), no pressure, no gravity: the impedance term alone."""
    from shipsph.boundaries import IMPEDANCE_FILTER, WallOptions, add_wall_terms, body_forces
    from shipsph.boundaries.normal_flux import GammaTable
    from shipsph.neighbours import CellGrid, build_cell_list
    from shipsph.physics import SchemeParams, pack_params

    k = make_kernel("gaussian", 1.33 * DX, 2)
    n = 1200
    theta = 0.5 * np.pi - 2 * np.pi * np.arange(n) / n  # clockwise in (x, z): normals into the body
    pts = np.stack([1.0 + radius * np.cos(theta), np.zeros(n), 1.0 + radius * np.sin(theta)], axis=1)
    walls = walls_from_mesh(SegmentMesh(pts, np.stack([np.arange(n), (np.arange(n) + 1) % n], axis=1)), DX / 2)
    top = np.argmax(walls.pos[2])
    assert walls.normal[2, top] == pytest.approx(-1.0, abs=1e-3)  # into the cylinder
    grid = CellGrid.covering([0, 0, 0], [2, 0, 2], k.radius, 2)
    walls.sort_into(grid)
    data = np.zeros((7, 1))
    data[0, 0], data[2, 0], data[6, 0] = 1.0, 1.0 + radius + DX / 2, 1000.0
    data[3, 0], data[5, 0] = velocity
    _, cells = build_cell_list(grid, data[0:3], np.zeros(1, dtype=np.int64))
    prm = pack_params(SchemeParams(k, 1000.0, 20.0, gravity=(0, 0, 0)))
    drho, gradp, gamma = np.zeros(1), np.zeros((3, 1)), np.zeros(1)
    opts = WallOptions(gamma=False, impedance_filter=IMPEDANCE_FILTER if filtered else (0.0, 0.0))
    add_wall_terms(data, np.zeros(1), cells, prm, walls, GammaTable(k), opts, drho, gradp, gamma)
    # the momentum exchange on the body is the same sum (no gamma here), filtered alike
    force = body_forces(data, np.zeros(1), np.ones(1), cells, prm, walls, None, np.arange(1),
                        impedance_filter=opts.impedance_filter)
    np.testing.assert_allclose(force.sum(axis=0), gradp[:, 0], rtol=1e-12, atol=1e-12 * np.abs(gradp).max())
    return gradp[:, 0], drho[0]


def test_filtered_impedance_exerts_no_friction_along_a_curved_wall():
    """The per-element impedance rho c0 (u - u_k).n_k (seed eq. 10) reads water moving along a
    curved wall as approaching the elements ahead and leaving those behind: -grad p / rho opposes
    the motion. Through the normal tensor's filter (numerics.wall_impedance = "filtered") that
    friction is gone; the approach to the wall is resisted as before, and the continuity flux
    is the same."""
    along, drho = _cylinder_impedance((1.0, 0.0), filtered=False)
    assert along[0] > 0.0  # -grad p / rho < 0: against u = +x
    along_f, drho_f = _cylinder_impedance((1.0, 0.0), filtered=True)
    assert abs(along_f[0]) < 1e-9 * abs(along[0])
    assert drho_f == drho
    into, _ = _cylinder_impedance((0.0, -1.0), filtered=False)  # towards the cylinder
    into_f, _ = _cylinder_impedance((0.0, -1.0), filtered=True)
    assert into[2] < 0.0  # pushed back out (-grad p / rho along +z)
    assert into_f[2] == pytest.approx(into[2], rel=1e-12)
    assert abs(into_f[0]) < 1e-9 * abs(into_f[2])


def test_filtered_impedance_is_the_seeds_term_on_flat_walls_and_in_corners():
    """A tank's flat walls, their corners included (the two walls' normals are both strong
    eigendirections): the two impedance forms give the same rates, the water moving in every
    direction; only where a second wall is barely in reach does the filter weigh it."""
    from shipsph import cases

    rates = []
    for mode in ("element", "filtered"):
        sim = cases.build("hydrostatic2d", ["geometry.depth_over_dx=10", f"numerics.wall_impedance={mode}"])
        m = sim.model
        m.state[3:6] += 0.01 * np.random.default_rng(0).standard_normal(m.state[3:6].shape)
        m.prepare()
        r = np.empty_like(m.state)
        m.rates(m.time, m.state, r)
        rates.append(r)
    x, z = m.state[0], m.state[2]
    d_side = np.minimum(x - x.min(), x.max() - x)
    one_wall = d_side > m.kernel.radius + DX
    tight_corner = (d_side < 0.6 * DX) & (z - z.min() < 0.6 * DX)
    assert one_wall.sum() > 50 and tight_corner.sum() == 2
    scale = np.abs(rates[0][3:6]).max()
    for sel in (one_wall, tight_corner):
        np.testing.assert_allclose(rates[1][:, sel], rates[0][:, sel], rtol=0, atol=1e-11 * scale)
    assert np.abs(rates[1] - rates[0]).max() < 0.05 * scale


def test_filtered_impedance_keeps_the_image_velocity_on_a_thin_plates_far_face():
    """A plate thinner than the support across a symmetry plane (a thin hull's stem): the far
    face is wetted by the images' water, (u, -v, w). Its two faces' normals are opposite, so
    the normal tensor has rank one and the filter changes nothing."""
    from shipsph.boundaries import IMPEDANCE_FILTER, WallOptions, add_wall_terms
    from shipsph.boundaries.normal_flux import GammaTable
    from shipsph.geometry import box_mesh
    from shipsph.neighbours import CellGrid, build_cell_list
    from shipsph.physics import SchemeParams, pack_params

    k = make_kernel("gaussian", 1.33 * DX, 3)
    t = 0.25 * DX  # half thickness
    walls = walls_from_mesh(box_mesh([0.2, -t, 0.2], [0.8, t, 0.8]), DX / 2)
    grid = CellGrid.covering([0, -0.5, 0], [1, 0.5, 1], k.radius, 3)
    walls.sort_into(grid)
    data = np.zeros((7, 1))
    data[0:3, 0] = 0.5, t + DX / 2, 0.5
    data[3:7, 0] = 0.7, -0.2, 0.1, 1000.0
    _, cells = build_cell_list(grid, data[0:3], np.zeros(1, dtype=np.int64))
    prm = pack_params(SchemeParams(k, 1000.0, 20.0, gravity=(0, 0, 0)))
    out = []
    for filt in ((0.0, 0.0), IMPEDANCE_FILTER):
        drho, gradp, gamma = np.zeros(1), np.zeros((3, 1)), np.zeros(1)
        add_wall_terms(data, np.zeros(1), cells, prm, walls, GammaTable(k),
                       WallOptions(gamma=False, mirror_y0=0.0, impedance_filter=filt), drho, gradp, gamma)
        out.append(gradp[:, 0].copy())
    np.testing.assert_allclose(out[1], out[0], rtol=0, atol=1e-10 * np.abs(out[0]).max())
