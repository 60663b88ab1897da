"""Diagnostics of a state: the renormalised curl."""

from __future__ import annotations

import numpy as np
import pytest

from shipsph import cases
from shipsph.diagnostics import vorticity

LATTICE = "startup.pack_iterations=0"  # the tanks start packed by default; these tests need the plain lattice


@pytest.mark.parametrize("case,args", [("dambreak3d", ["geometry.a_over_dx=6"]),
                                       ("dambreak2d", ["geometry.a_over_dx=10"])])
def test_curl_of_a_rigid_rotation_is_twice_omega_everywhere(case, args):
    """Solid-body rotation u = Omega x (r - c) on a water column: omega = 2 Omega to
    round-off on every particle, free-surface and corner particles included."""
    sim = cases.build(case, args + ["run.progress=false"])
    st = sim.model.store
    dim = sim.model.scheme.dim
    omega = np.array([0.3, -1.1, 0.7]) if dim == 3 else np.array([0.0, -1.1, 0.0])
    c = st.positions.mean(axis=1)
    st.velocities[...] = np.cross(omega, (st.positions - c[:, None]).T).T
    w = vorticity(sim.model)
    assert w.shape == (3, st.n)
    scale = 2 * np.abs(omega).max()
    assert np.abs(w - 2 * omega[:, None]).max() < 1e-10 * scale


def test_curl_of_a_shear_flow():
    sim = cases.build("dambreak3d", ["geometry.a_over_dx=6", "run.progress=false"])
    st = sim.model.store
    st.velocities[...] = 0.0
    st.velocities[0] = 2.5 * st.positions[2]  # u = 2.5 z: omega_y = du/dz = 2.5
    w = vorticity(sim.model)
    assert np.allclose(w[1], 2.5, atol=1e-10) and np.allclose(w[[0, 2]], 0.0, atol=1e-10)


@pytest.mark.parametrize("case,args", [("hydrostatic2d", ["geometry.depth_over_dx=20", LATTICE]),
                                       ("hydrostatic3d", ["geometry.depth_over_dx=10", "geometry.width=0.5",
                                                          "geometry.length=0.5", LATTICE])])
def test_free_surface_on_a_still_tank_is_exactly_the_top_layer(case, args):
    from shipsph.diagnostics import free_surface

    sim = cases.build(case, args + ["run.progress=false"])
    flag, lam, normal = free_surface(sim.model)
    st = sim.model.store
    z = st["z"]
    top = np.isclose(z, z.max())
    assert np.array_equal(flag, top), (np.flatnonzero(flag & ~top)[:5], np.flatnonzero(top & ~flag)[:5])
    # wall-completed lambda: ~1 next to walls and in the bulk, ~0.5 at the surface
    deep = z < z.max() - 4.5 * sim.model.options.dx
    assert lam[deep].min() > 0.9
    assert np.all(normal[2, top] > 0.9)  # the normal points up


def test_free_surface_of_a_collapsing_column_includes_its_front_face():
    from shipsph.diagnostics import free_surface

    sim = cases.build("dambreak2d", ["geometry.a_over_dx=20", "run.progress=false"])
    flag, lam, normal = free_surface(sim.model)
    st = sim.model.store
    dx = sim.model.options.dx
    x, z = st["x"], st["z"]
    right = np.isclose(x, x.max())
    top = np.isclose(z, z.max())
    assert np.all(flag[right | top])
    interior = (x < x.max() - 4.5 * dx) & (z < z.max() - 4.5 * dx)
    assert not np.any(flag[interior])
    assert np.all(normal[0, right & ~top] > 0.9)


@pytest.mark.parametrize("case,args", [("hydrostatic2d", ["geometry.depth_over_dx=20", LATTICE]),
                                       ("hydrostatic3d", ["geometry.depth_over_dx=10", "geometry.width=0.5",
                                                          "geometry.length=0.5", LATTICE])])
def test_elevation_of_still_water_is_zero_within_a_tenth_of_dx(case, args):
    """The colour-function eta over the whole tank, wall columns included (measured:
    0.008 dx in 2D, 0.031 dx in 3D); without the wall gamma the wall columns are off by ~dx."""
    from shipsph.diagnostics import elevation

    sim = cases.build(case, args + ["run.progress=false"])
    dx = sim.model.options.dx
    g = sim.config.geometry
    xs = np.linspace(0.25 * dx, g.length - 0.25 * dx, 23)
    ys = np.linspace(0.25 * dx, g.width - 0.25 * dx, 7)
    eta = elevation(sim.model, xs, ys, g.depth)
    assert np.all(np.isfinite(eta))
    assert np.abs(eta).max() < 0.1 * dx
    raw = elevation(sim.model, xs, ys, g.depth, wall_gamma=False)
    # the wall bias the gamma division removes: wall columns off by ~dx, corners never reach 1/2
    assert np.isnan(raw).any() or np.nanmax(np.abs(raw)) > 0.5 * dx


def test_elevation_follows_a_tilted_surface():
    """Set the standing wave's initial surface by moving particles: eta tracks it."""
    from shipsph.diagnostics import elevation

    sim = cases.build("hydrostatic2d", ["geometry.depth_over_dx=20", LATTICE, "run.progress=false"])
    st = sim.model.store
    dx = sim.model.options.dx
    L, H = sim.config.geometry.length, sim.config.geometry.depth
    slope = 0.05
    st["z"][...] = st["z"] * (1.0 + slope * (st["x"] - 0.5 * L) / H)  # stretch the column: z_fs = H + slope (x - L/2)
    xs = np.linspace(0.3 * L, 0.7 * L, 9)
    eta = elevation(sim.model, xs, None, H)
    assert np.abs(eta - slope * (xs - 0.5 * L)).max() < 0.25 * dx
