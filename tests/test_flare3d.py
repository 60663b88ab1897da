"""The seed's flared channel in 3D (cases/flare3d.py, geometry/flare.py): the wall is seed eq. 11
continued by its end sections, its mesh covers wall, bottom and far wall with the right areas
and normals, every lattice (buffers too) lies on the water side, and a short run measures its
transverse cuts."""

from __future__ import annotations

import csv
import json
import math
import subprocess
import sys

import numpy as np
import pytest

from shipsph.geometry import FlareChannel, QuadMesh, flare_wall
from shipsph.geometry.flare import R2

H = 1.0


def test_the_wall_is_the_ruled_surface_of_seed_eq_11_between_its_end_planes():
    fc = FlareChannel(H, 10.0, 3.0)
    # the straight line between alpha(t) = (5H, 0, Ht) and beta(t) = (25H, R2 H t + 5H, R2 H t)
    for t in (0.5, 1.0, 2.0):
        a, b = np.array([5 * H, 0.0, H * t]), np.array([25 * H, R2 * H * t + 5 * H, R2 * H * t])
        pts = np.array([a + u * (b - a) for u in np.linspace(0.0, 1.0, 7)])
        assert np.allclose(fc.wall_y(pts[:, 0], pts[:, 2]), pts[:, 1], atol=1e-12)
        assert np.allclose(fc.distance(pts), 0.0, atol=1e-12)
    # the mesh generator of the same surface agrees
    tri = flare_wall(H, nt=10, nu=20)
    c = tri.centroids
    assert np.max(np.abs(fc.distance(c))) < 0.02 * H  # flat triangles on a gently curved surface
    z = np.linspace(0.0, 3.0, 7)
    assert np.allclose(fc.wall_y(np.full(7, -1.0), z), 0.0)  # upstream: the plane y = 0
    assert np.allclose(fc.wall_y(np.full(7, 40.0), z), 5.0 * H + z)  # downstream: the 45-degree plane
    # the normal distance: exact on the downstream plane, whose normal is (0, 1, -1)/sqrt(2)
    p = np.array([[30.0, 5.0 + 0.5 + 0.3, 0.5 - 0.3]])  # 0.3 sqrt(2) along the normal from (5.5, 0.5)
    assert fc.distance(p)[0] == pytest.approx(0.3 * math.sqrt(2.0), abs=1e-12)
    assert fc.outside(np.array([[12.0, 8.0, 0.5], [12.0, 0.5, 0.5]])).tolist() == [True, False]


def test_the_2dt_section_is_the_3d_wall_at_its_station():
    from shipsph.cases.breaking import FlareSection

    U = 2.0 * math.sqrt(9.81 * H)
    sec, fc = FlareSection(H, U), FlareChannel(H, 10.0, 3.0)
    z = np.linspace(0.0, 2.0, 9)
    for t in (0.0, 1.0, 2.5, 3.0, 5.0):
        assert np.allclose(sec.y_wall(t, z), fc.wall_y(np.full(z.size, 5.0 * H + U * t), z))


def test_a_grid_of_warped_cells_keeps_the_exact_vector_area():
    """QuadMesh.from_grid: the cells' vector areas sum to the boundary loop's (1/2) sum r x dr,
    and every cell's centroid is its corners' mean."""
    rng = np.random.default_rng(5)
    u, v = np.meshgrid(np.linspace(0, 1, 6), np.linspace(0, 2, 9), indexing="ij")
    P = np.stack([u, v, np.sin(u) * np.cos(v)], axis=-1) + 0.02 * rng.standard_normal((6, 9, 3))
    q = QuadMesh.from_grid(P)
    loop = np.concatenate([P[:, 0], P[-1, 1:], P[-2::-1, -1], P[0, -2:0:-1]])
    exact = 0.5 * np.cross(loop, np.roll(loop, -1, axis=0)).sum(axis=0)
    assert np.allclose(q.cross.sum(axis=0), exact, atol=1e-12)
    mean = 0.25 * (P[:-1, :-1] + P[1:, :-1] + P[1:, 1:] + P[:-1, 1:]).reshape(-1, 3)
    assert np.allclose(q.centroids, mean, atol=1e-12)


def test_the_channel_mesh_has_the_walls_areas_and_normals_out_of_the_water():
    fc = FlareChannel(H, 10.0, 3.0)
    m = fc.mesh(-0.5, 30.5, 0.1)
    c, n, a = m.centroids, m.normals, m.areas
    assert m.sides.max() <= 0.1 * (1 + 1e-9)
    on_wall = np.abs(fc.distance(c)) < 1e-3
    bottom, far = c[:, 2] < 1e-12, np.abs(c[:, 1] - 10.0) < 1e-12
    assert np.all(on_wall | bottom | far)
    assert np.all(n[on_wall, 1] < 0) and np.all(n[bottom, 2] == -1.0) and np.all(n[far, 1] == 1.0)
    # bottom: 5.5 x 10 upstream, the foot y = (x - 5)/4 along the flare, 5.5 x 5 downstream
    assert a[bottom].sum() == pytest.approx(5.5 * 10 + 20 * 7.5 + 5.5 * 5, rel=1e-12)
    assert a[far].sum() == pytest.approx(31.0 * 3.0, rel=1e-12)
    # the wall: the integral of sqrt(1 + y_x^2 + y_z^2) dx dz on a fine grid
    x, z = np.meshgrid(np.linspace(-0.5, 30.5, 3101), np.linspace(0.0, 3.0, 301), indexing="ij")
    yx = np.gradient(fc.wall_y(x, z), x[:, 0], axis=0)
    yz = np.gradient(fc.wall_y(x, z), z[0], axis=1)
    area = np.trapezoid(np.trapezoid(np.sqrt(1 + yx**2 + yz**2), z[0], axis=1), x[:, 0])
    assert a[on_wall].sum() == pytest.approx(area, rel=2e-3)


def _build(*extra):
    from shipsph.cases.registry import build

    return build("flare3d", ["geometry.depth_over_dx=4", "geometry.length=8", "geometry.width=7",
                             "geometry.wall_height=2", "startup.pack_iterations=0", "numerics.threads=1", *extra])


def test_every_lattice_lies_on_the_water_side_and_fills_the_channel():
    from shipsph.particles import FLUID, INFLOW, OUTFLOW

    sim = _build()
    st, fc = sim.model.store, sim.cuts.channel
    pos = st.positions.T
    assert np.all(fc.distance(pos) > 0.0)
    kinds = st.kinds
    assert {FLUID, INFLOW, OUTFLOW} <= set(np.unique(kinds).tolist())
    out = kinds == OUTFLOW
    assert pos[out, 1].min() > fc.wall_y(8.0, 0.0) > 0.5  # the outflow buffer is cut by the flare
    # the fluid's volume: the channel's cross-section integrated along 0 <= x <= 8, every lattice
    # point outside the wall standing for dx^3 (fill_box_around's rule)
    x = np.linspace(0.0, 8.0, 801)
    section = np.trapezoid(np.array([[7.0 - fc.wall_y(xi, zi) for zi in np.linspace(0, 1, 101)] for xi in x]),
                           dx=0.01, axis=1)
    volume = np.trapezoid(section, x)
    assert np.count_nonzero(kinds == FLUID) * 0.25**3 == pytest.approx(volume, rel=0.02)


def test_a_short_run_measures_the_transverse_cuts(tmp_path):
    """30 steps, which end with ``post`` and the breaking report: the cuts' table and figure,
    the breaking keys in summary.json, no particle through the flare."""
    out = tmp_path / "f3"
    cmd = [sys.executable, "-m", "shipsph.cli.main", "run", "flare3d", "--set", "geometry.depth_over_dx=4",
           "--set", "geometry.length=8", "--set", "geometry.width=7", "--set", "geometry.wall_height=2",
           "--set", "geometry.cut_time=3", "--set", "run.max_steps=30", "--set", "run.output_interval=0.05",
           "--set", "run.progress=false", "--set", "numerics.threads=1", "--out", str(out)]
    res = subprocess.run(cmd, capture_output=True, text=True)
    assert res.returncode == 0, res.stderr[-3000:]
    rows = list(csv.DictReader((out / "diagnostics.csv").open()))
    assert all(int(float(r["inside_walls"])) == 0 for r in rows)
    assert float(rows[-1]["stations_overturned"]) == 0.0
    s = json.loads((out / "post" / "summary.json").read_text())  # the run ends with post and report.md
    report = (out / "post" / "report.md").read_text()
    assert "does not overturn" in report and "H/dx = 4" in report and "`flare_cuts.png`" in report
    assert s["overturning"] is False and s["stations_overturned"] == 0
    assert 0.9 < s["peak_z_max_over_H"] < 1.3  # the still level, barely disturbed after 30 steps
    cuts = list(csv.DictReader((out / "post" / "flare_cuts.csv").open()))
    assert [float(r["x_over_H"]) for r in cuts] == [6.0, 6.5, 7.0]  # every H/2 from 6 H to a H short of the end
    assert float(cuts[0]["t_2dt_sqrt_g_over_H"]) == pytest.approx(0.5)  # (x - 5H) / U at Fr_H = 2
    assert (out / "post" / "flare_cuts.png").is_file() and (out / "post" / "elevation.png").is_file()


def test_the_advisor_takes_the_3d_channel_to_the_2dt_flare():
    from shipsph.cases.advisor import case_dx, quick_case
    from shipsph.cases.registry import load_config

    cfg = load_config("flare3d", ["geometry.depth=0.5", "geometry.depth_over_dx=20"])
    q = quick_case(cfg)
    assert q.case == "flare2dt" and q.geometry.depth == 0.5 and q.geometry.depth_over_dx == 30
    assert case_dx(cfg) == pytest.approx(0.025)


def test_a_cut_time_within_the_ramp_is_refused():
    from shipsph.config import ConfigError

    with pytest.raises(ConfigError, match="geometry.cut_time"):
        _build("geometry.cut_time=1.5")


def test_a_layered_flared_channel_cuts_both_lattices_by_the_wall():
    from shipsph.particles import FLUID, OUTFLOW

    sim = _build("geometry.layered=true", "geometry.depth_over_dx=6", "geometry.interface_depth=0.5")
    st, fc, layers = sim.model.store, sim.cuts.channel, sim.model.layers
    assert layers is not None and layers.commensurate(fc.width)
    assert np.all(fc.distance(st.positions.T) > 0.0)
    fluid = st.kinds == FLUID
    spacing = (st["m"] / st["rho"]) ** (1.0 / 3.0)
    z = st["z"]
    assert np.allclose(spacing[fluid & (z > layers.z_interface)], layers.dx, rtol=1e-9)
    assert np.allclose(spacing[fluid & (z < layers.z_interface)], layers.dx_coarse, rtol=1e-9)
    assert np.count_nonzero(st.kinds == OUTFLOW) > 0
    assert "coarse_above" in sim.probes  # the layers' mixing columns
