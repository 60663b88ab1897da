"""Fluid filling: a lattice of spacing dx in a box up to the still-water level, minus the
inside of every solid body and a clearance layer around it (METHOD.md 1.8, 2.5)."""

from __future__ import annotations

import numpy as np

from shipsph.geometry.errors import GeometryError
from shipsph.geometry.checks import inspect_mesh
from shipsph.geometry.inside import distance_to_mesh, inside_by_rays, inside_with_gaps
from shipsph.geometry.lattice import lattice_box
from shipsph.geometry.mesh import TriangleMesh


def lattice_rows(lo, dx: float, points: np.ndarray):
    """(ys, zs, row) of lattice points placed by ``lattice_box`` (first layer at lo + dx/2)."""
    lo = np.asarray(lo, dtype=float)
    j = np.rint((points[:, 1] - lo[1]) / dx - 0.5).astype(np.int64)
    k = np.rint((points[:, 2] - lo[2]) / dx - 0.5).astype(np.int64)
    ny, nz = int(j.max()) + 1, int(k.max()) + 1
    ys = lo[1] + dx * (np.arange(ny) + 0.5)
    zs = lo[2] + dx * (np.arange(nz) + 0.5)
    return ys, zs, j + ny * k


def fill_box_around(lo, hi, dx: float, z_fs: float, solids: tuple[TriangleMesh, ...] = (),
                    clearance: float = 0.0) -> np.ndarray:
    """Lattice points (n, 3) of spacing dx in [lo, hi] below z_fs (the first layer dx/2 from
    each face of the box), outside every ``solid`` (closed, or with the small gaps
    ``checks.require_hull`` admits: then by the winding number) and at least ``clearance`` dx
    from its surface.

    Each point stands for a cube dx^3 of water, and on a surface at any angle to the lattice
    the points beyond a distance c fill, on average, exactly the region beyond c: so the
    default c = 0 (every point outside the body) puts the right amount of water around it,
    and the packing and the wall clamp then move the few points that lie very close. A
    clearance of dx/2 (as on a flat face that meets the lattice half-way) leaves a layer
    dx/2 thick empty all over a curved hull: 30-44 % more water missing than the hull
    displaces for a Wigley at T/dx = 4-6, a 3 % Shepard deficit next to it, and a still
    water that sinks along the hull (validation/README.md, "Fixed Wigley hull")."""
    top = min(z_fs, hi[2])
    if top - lo[2] < 0.5 * dx:
        raise GeometryError(f"the still-water level z = {z_fs:g} m leaves no water above the bottom z = {lo[2]:g} m.")
    pts = lattice_box(lo, [hi[0], hi[1], top], dx, 3)
    keep = np.ones(len(pts), dtype=bool)
    for mesh in solids:
        ys, zs, row = lattice_rows(lo, dx, pts)
        if inspect_mesh(mesh).closed:
            keep &= ~inside_by_rays(pts, mesh, ys, zs, row)
        else:  # a CAD triangulation with small gaps (checks.require_hull): a ray may slip through a seam
            keep &= ~inside_with_gaps(pts, mesh, ys, zs, row)
        if clearance > 0:
            # a relative tolerance: the lattice meets flat faces aligned with it at exactly
            # dx/2, and round-off must not remove that first layer
            d_min = clearance * dx * (1.0 - 1e-6)
            keep &= ~(distance_to_mesh(pts, mesh, clearance * dx) < d_min)
    return pts[keep]


def fill_layered_around(lo, hi, layers, dx: float, z_fs: float, solids: tuple[TriangleMesh, ...] = (),
                        clearance: float = 0.0):
    """``fill_box_around`` for a layered lattice (``layers``, geometry.lattice.Layers; None:
    uniform at dx): (points (n, 3), spacing per point, or the float dx when uniform)."""
    if layers is None:
        return fill_box_around(lo, hi, dx, z_fs, solids, clearance), dx
    z_i = layers.z_interface
    coarse = fill_box_around(lo, [hi[0], hi[1], z_i], layers.dx_coarse, z_i, solids, clearance)
    fine = fill_box_around([lo[0], lo[1], z_i], hi, layers.dx, z_fs, solids, clearance)
    spacing = np.concatenate([np.full(len(coarse), layers.dx_coarse), np.full(len(fine), layers.dx)])
    return np.concatenate([coarse, fine]), spacing
