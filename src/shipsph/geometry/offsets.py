"""Hull offsets: the half-breadth y = f(x, z) of a closed hull mesh on a grid of stations and
waterlines, what thin-ship theory (Michell) integrates.

Each triangle on the y >= 0 side is rasterised onto the (x, z) grid points its projection
covers, and a point keeps the largest y of the surface above it: the outer side of the hull
at that station and waterline (0 where the line x, z = const misses the hull, above the keel
line or beyond the stem and stern).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from shipsph.backend import serial
from shipsph.geometry.mesh import TriangleMesh


@dataclass(frozen=True)
class Offsets:
    """Half-breadths ``f`` (nx, nz) [m] at stations ``x`` (nx,) and waterlines ``z`` (nz,),
    both increasing; the waterline is z = 0 and the keel at z = z[0]."""

    x: np.ndarray
    z: np.ndarray
    f: np.ndarray

    def shifted(self, dx: float) -> "Offsets":
        """The same hull moved by dx along x."""
        return Offsets(self.x + dx, self.z, self.f)

    @property
    def volume(self) -> float:
        """Displaced volume 2 int int f dx dz (trapezoidal)."""
        return float(2.0 * np.trapezoid(np.trapezoid(self.f, self.z, axis=1), self.x))


@serial
def _raster(tri, x0, dxg, nx, z0, dzg, nz, out):
    for t in range(tri.shape[0]):
        ax, ay, az = tri[t, 0, 0], tri[t, 0, 1], tri[t, 0, 2]
        bx, by, bz = tri[t, 1, 0], tri[t, 1, 1], tri[t, 1, 2]
        cx, cy, cz = tri[t, 2, 0], tri[t, 2, 1], tri[t, 2, 2]
        if ay <= 0.0 and by <= 0.0 and cy <= 0.0:
            continue
        det = (bx - ax) * (cz - az) - (cx - ax) * (bz - az)
        if det == 0.0:  # seen edge-on from the side: covers no area of the (x, z) plane
            continue
        i0 = max(0, int(np.ceil((min(ax, bx, cx) - x0) / dxg)))
        i1 = min(nx - 1, int(np.floor((max(ax, bx, cx) - x0) / dxg)))
        k0 = max(0, int(np.ceil((min(az, bz, cz) - z0) / dzg)))
        k1 = min(nz - 1, int(np.floor((max(az, bz, cz) - z0) / dzg)))
        tol = 1e-12 * abs(det)
        for i in range(i0, i1 + 1):
            px = x0 + i * dxg
            for k in range(k0, k1 + 1):
                pz = z0 + k * dzg
                # barycentric coordinates of (px, pz) in the projected triangle
                u = ((px - ax) * (cz - az) - (cx - ax) * (pz - az)) / det
                v = ((bx - ax) * (pz - az) - (px - ax) * (bz - az)) / det
                if u >= -tol and v >= -tol and u + v <= 1.0 + tol:
                    y = ay + u * (by - ay) + v * (cy - ay)
                    if y > out[i, k]:
                        out[i, k] = y


def hull_offsets(mesh: TriangleMesh, nx: int = 201, nz: int = 41) -> Offsets:
    """Half-breadths of ``mesh`` (floated with its waterline at z = 0, the keel below) on
    nx uniform stations over its length below the waterline and nz waterlines from the keel
    to z = 0."""
    tri = np.ascontiguousarray(mesh.corners, dtype=np.float64)
    wet = tri[:, :, 2].min(axis=1) < 0.0
    lo = tri[wet].reshape(-1, 3).min(axis=0)
    hi = tri[wet].reshape(-1, 3).max(axis=0)
    x = np.linspace(lo[0], hi[0], nx)
    z = np.linspace(lo[2], 0.0, nz)
    out = np.zeros((nx, nz))
    _raster(tri, float(x[0]), float(x[1] - x[0]), nx, float(z[0]), float(z[1] - z[0]), nz, out)
    return Offsets(x, z, out)


def wigley_offsets(length: float, beam: float, draft: float, nx: int = 201, nz: int = 41) -> Offsets:
    """The Wigley hull's exact half-breadths y = (B/2)(1 - (2x/L)^2)(1 - (z/T)^2) on the grid."""
    x = np.linspace(-0.5 * length, 0.5 * length, nx)
    z = np.linspace(-draft, 0.0, nz)
    f = 0.5 * beam * (1.0 - (2.0 * x[:, None] / length) ** 2) * (1.0 - (z[None, :] / draft) ** 2)
    return Offsets(x, z, f)
