"""Geometry: STL in and out, mesh checks, hull particulars, generators, inside tests, filling."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest

from shipsph.geometry import (
    GeometryError,
    TriangleMesh,
    check_units,
    distance_to_mesh,
    fill_box_around,
    flare_wall,
    inside_by_rays,
    inspect_mesh,
    particulars,
    place_hull,
    read_mesh,
    read_stl,
    require_inside_tank,
    require_watertight,
    scale_to_length,
    wigley_hull,
    wigley_volume,
    wigley_wetted_surface,
    winding_number,
    write_stl,
)

HULLS = Path(__file__).resolve().parents[1] / ".." / "shared" / "validation-data" / "hulls"
DTMB = HULLS / "dtmb5415_fullscale_navaltoolbox.stl"
KCS = HULLS / "KCS_model_scale1to37.89_mm_gmsh.stl"


def _source_particulars():
    """The DTMB 5415 particulars at T = 6.15 m as SOURCE.md lists them (SIMMAN)."""
    text = (HULLS / "SOURCE.md").read_text()
    line = text[text.index("expects at draft"):]
    num = lambda key: float(re.search(key + r"\s*([\d\s.]+?)\s*m", line).group(1).replace(" ", ""))  # noqa: E731
    return {"draft": float(re.search(r"T = ([\d.]+) m", line).group(1)), "bwl": num("Bwl"), "lwl": num("Lwl"),
            "volume": num("∇"), "wetted_surface": num(r"S")}


@pytest.fixture(scope="module")
def dtmb():
    return read_mesh(DTMB)


def test_dtmb5415_reproduces_its_particulars_within_one_percent(dtmb):
    ref = _source_particulars()
    assert ref["lwl"] == 142.18 and ref["volume"] == 8424.0  # the parser read the right numbers
    p = particulars(dtmb, ref["draft"], baseline=0.0)
    for key in ("lwl", "bwl", "volume", "wetted_surface"):
        assert getattr(p, key) == pytest.approx(ref[key], rel=0.01), key
    assert p.block_coefficient == pytest.approx(0.506, rel=0.01)
    rep = inspect_mesh(dtmb)
    assert rep.closed and rep.misoriented_edges == 0 and rep.n_faces == 3436
    assert rep.signed_volume == pytest.approx(20739.0, rel=1e-4)


def test_wigley_generator_matches_analytic_volume_and_wetted_surface():
    L, B, T = 2.0, 0.2, 0.125
    mesh = wigley_hull(L, B, T, freeboard=0.1, nx=80, nz=24)
    rep = require_watertight(mesh, "wigley")
    p = particulars(mesh, T, baseline=-T)
    assert p.volume == pytest.approx(wigley_volume(L, B, T), rel=0.005)
    assert p.wetted_surface == pytest.approx(wigley_wetted_surface(L, B, T), rel=0.005)
    assert p.lwl == pytest.approx(L) and p.bwl == pytest.approx(B)
    assert p.waterplane_area == pytest.approx(2.0 / 3.0 * L * B, rel=0.005)
    assert rep.signed_volume > p.volume  # the freeboard adds volume above the waterline
    # the quadrature reference itself: the wetted surface of a flat plate (B -> 0) is 2 L T
    assert wigley_wetted_surface(L, 1e-9, T) == pytest.approx(2 * L * T, rel=1e-12)


@pytest.mark.parametrize("make", [lambda: wigley_hull(nx=30, nz=10), lambda: read_mesh(DTMB)])
def test_closed_meshes_have_zero_total_flux_and_refinement_keeps_the_area(make):
    mesh = make()
    scale = mesh.areas.sum()
    assert np.abs(mesh.total_flux_vector()).max() < 1e-12 * scale
    fine = mesh.refined(0.25 * mesh.longest_edges.max())
    assert fine.areas.sum() == pytest.approx(scale, rel=1e-12)
    assert np.abs(fine.total_flux_vector()).max() < 1e-12 * scale
    assert fine.longest_edges.max() <= 0.25 * mesh.longest_edges.max() * (1 + 1e-12)


def test_stl_round_trip_ascii_and_binary(tmp_path):
    mesh = wigley_hull(nx=12, nz=4)
    for binary in (True, False):
        path = tmp_path / f"w_{binary}.stl"
        write_stl(path, mesh, binary=binary)
        again = read_mesh(path)
        assert again.faces.shape == mesh.faces.shape
        tol = 1e-6 if binary else 1e-11  # binary STL stores float32
        assert np.allclose(np.sort(again.corners.reshape(-1, 3), axis=0), np.sort(mesh.corners.reshape(-1, 3), axis=0),
                           atol=tol * 1.0)
        assert inspect_mesh(again).closed


def _row_points(mesh, n, seed):
    """Random points on random lattice rows (the form the ray caster takes)."""
    rng = np.random.default_rng(seed)
    lo, hi = mesh.bounds
    ext = hi - lo
    h = ext[1:] / 41.7
    y0z0 = lo[1:] - 0.1 * ext[1:] + rng.random(2) * h
    ny, nz = np.ceil(1.2 * ext[1:] / h).astype(int)
    ys, zs = y0z0[0] + h[0] * np.arange(ny), y0z0[1] + h[1] * np.arange(nz)
    j, k = rng.integers(0, ny, n), rng.integers(0, nz, n)
    x = lo[0] - 0.1 * ext[0] + 1.2 * ext[0] * rng.random(n)
    return np.stack([x, ys[j], zs[k]], axis=1), ys, zs, j + ny * k


@pytest.mark.parametrize("make", [lambda: wigley_hull(nx=40, nz=12), lambda: read_mesh(DTMB)])
def test_ray_casting_agrees_with_the_winding_number(make):
    mesh = make()
    pts, ys, zs, row = _row_points(mesh, 20000, 3)
    inside = inside_by_rays(pts, mesh, ys, zs, row)
    w = winding_number(pts, mesh)
    assert 0.1 < inside.mean() < 0.9
    assert np.array_equal(inside, w > 0.5)
    assert np.abs(w[inside] - 1).max() < 1e-9 and np.abs(w[~inside]).max() < 1e-9


def test_winding_number_tolerates_the_open_seams_of_a_real_cad_triangulation():
    mesh = read_mesh(KCS, weld_tol=1e-7)
    rep = inspect_mesh(mesh)
    assert rep.open_edges > 500  # SOURCE.md: about 1 080 unwelded seam edges
    with pytest.raises(GeometryError, match="open edge"):
        require_watertight(mesh, "KCS")
    lo, hi = mesh.bounds
    mid = 0.5 * (lo + hi)
    pts = np.array([[mid[0], 0.0, mid[2]], [mid[0], 0.0, hi[2] + 100.0], [lo[0] - 100.0, 0.0, mid[2]]])
    w = winding_number(pts, mesh)
    assert abs(w[0] - 1) < 0.02 and abs(w[1]) < 0.02 and abs(w[2]) < 0.02


def test_distance_to_mesh_is_exact_on_a_box():
    from shipsph.geometry import box_tank

    box = box_tank(1.0, 1.0, 1.0, 0.5)
    pts = np.array([[0.5, 0.5, 0.1], [0.5, 0.02, 0.5], [1.3, 0.5, 0.5], [0.5, 0.5, 0.5]])
    d = distance_to_mesh(pts, box, 0.35)
    assert d[0] == pytest.approx(0.1) and d[1] == pytest.approx(0.02) and d[2] == pytest.approx(0.3)
    assert np.isinf(d[3])


def test_fill_around_a_wigley_hull_holds_the_water_the_hull_does_not_displace():
    L, B, T = 1.0, 0.1, 0.0625
    dx = T / 5
    hull = place_hull(wigley_hull(L, B, T, 0.04, nx=60, nz=16), T, waterline_z=2 * T, x_centre=0.75 * L)
    n_full = np.prod(np.floor(np.array([1.5 * L, 0.25 * L, 2 * T]) / dx + 1e-9))
    volume, wetted = 0.5 * wigley_volume(L, B, T), 0.5 * wigley_wetted_surface(L, B, T)
    pts = fill_box_around([0.0, 0.0, 0.0], [1.5 * L, 0.25 * L, 3 * T], dx, 2 * T, (hull,))
    assert pts[:, 2].max() < 2 * T and pts[:, 1].min() == pytest.approx(0.5 * dx)
    assert not np.any(winding_number(pts, hull) > 0.5)
    # the default keeps every point outside: the lattice hole is the half hull's volume (the box
    # holds y > 0) to within a layer 0.05 dx thick over its wetted surface (measured 0.04 dx)
    hole = (n_full - len(pts)) * dx**3
    assert abs(hole - volume) < 0.05 * wetted * dx
    # a clearance of dx/2 empties a layer dx/2 thick as well: 35 % more water missing than displaced
    pts = fill_box_around([0.0, 0.0, 0.0], [1.5 * L, 0.25 * L, 3 * T], dx, 2 * T, (hull,), clearance=0.5)
    assert np.nanmin(distance_to_mesh(pts, hull, dx)) >= 0.5 * dx
    hole = (n_full - len(pts)) * dx**3
    assert hole == pytest.approx(volume + wetted * 0.5 * dx, rel=0.05)


def test_transformations():
    mesh = wigley_hull(1.0, 0.1, 0.0625, 0.03, nx=20, nz=6)
    big = scale_to_length(mesh, 5.72)
    lo, hi = big.bounds
    assert hi[0] - lo[0] == pytest.approx(5.72)
    assert inspect_mesh(big).signed_volume == pytest.approx(inspect_mesh(mesh).signed_volume * 5.72**3)
    mirrored = mesh.scaled((1.0, -1.0, 1.0))
    assert inspect_mesh(mirrored).signed_volume > 0  # re-wound: normals still outward
    turned = mesh.rotated("z", 90.0)
    assert turned.bounds[1][1] == pytest.approx(0.5) and inspect_mesh(turned).signed_volume > 0
    placed = place_hull(mesh, 0.0625, waterline_z=1.0, x_centre=3.0)
    lo, hi = placed.bounds
    assert lo[2] == pytest.approx(1.0 - 0.0625) and 0.5 * (lo[0] + hi[0]) == pytest.approx(3.0)


def _with_open_hole(mesh):
    return TriangleMesh(mesh.vertices, mesh.faces[1:])


def _with_one_face_flipped(mesh):
    f = mesh.faces.copy()
    f[0] = f[0, ::-1]
    return TriangleMesh(mesh.vertices, f)


def _with_zero_area_face(mesh):
    f = np.concatenate([mesh.faces, [[0, 0, 1]]])
    return TriangleMesh(mesh.vertices, f)


@pytest.mark.parametrize("spoil,message", [
    (_with_open_hole, "open edge"),
    (_with_one_face_flipped, "inconsistent facet orientation"),
    (lambda m: m.flipped(), "whole mesh is flipped"),
    (_with_zero_area_face, "zero-area facet"),
])
def test_bad_geometry_gives_a_clear_message(spoil, message):
    with pytest.raises(GeometryError, match=message):
        require_watertight(spoil(wigley_hull(nx=16, nz=6)), "my_hull.stl")


def test_bad_files_units_and_placement(tmp_path):
    with pytest.raises(GeometryError, match="mesh file not found"):
        read_stl(tmp_path / "none.stl")
    junk = tmp_path / "junk.stl"
    junk.write_bytes(b"\x00\x01garbage" * 20)
    with pytest.raises(GeometryError, match="not an STL file"):
        read_stl(junk)
    cut = tmp_path / "cut.stl"
    write_stl(cut, wigley_hull(nx=8, nz=4), binary=False)
    cut.write_text("\n".join(cut.read_text().splitlines()[:-4]))  # drops the last vertex line
    with pytest.raises(GeometryError, match="not a multiple of 3"):
        read_stl(cut)
    with pytest.raises(GeometryError, match="looks like it is in mm"):
        check_units(142_000.0, 142.0, "dtmb.stl")
    with pytest.raises(GeometryError, match="does not fit in the tank"):
        require_inside_tank(wigley_hull(), [0, -1, 0], [0.6, 1, 1])
    with pytest.raises(GeometryError, match="whole hull"):
        place_hull(wigley_hull(freeboard=0.01), 0.5, 0.0, 0.0)


def test_flare_wall_is_the_ruled_surface_of_seed_eq_11():
    H = 0.1
    wall = flare_wall(H, nt=10, nu=20)
    lo, hi = wall.bounds
    assert lo[0] == pytest.approx(5 * H) and hi[0] == pytest.approx(25 * H)
    assert hi[2] == pytest.approx(5 * H) and hi[1] == pytest.approx(np.sqrt(2) / 2 * 5 * H + 5 * H)
    # a ruled surface: the straight line between alpha(t) and beta(t) lies on it
    t = 3.0
    a = np.array([5 * H, 0, H * t])
    b = np.array([25 * H, np.sqrt(2) / 2 * H * t + 5 * H, np.sqrt(2) / 2 * H * t])
    pts = np.array([a + u * (b - a) for u in (0.1, 0.5, 0.9)])
    assert np.all(distance_to_mesh(pts, wall, 0.01 * H) < 1e-9)
    assert wall.normals[:, 1].mean() < 0  # out of the water, which is on the +y side
