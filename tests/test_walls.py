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
