"""Hull particulars at a waterline from a closed, outward-oriented triangle mesh.

The part of the surface below the waterline z_wl is cut out exactly (each facet clipped
by the plane), then, by the divergence theorem with the waterplane as the lid,

    volume     V   = sum_k A_k n_z,k (z_c,k - z_wl)     (the lid adds nothing: z = z_wl there)
    waterplane Awp = -sum_k A_k n_z,k                    (sum of n dS over a closed surface is 0)
    wetted     S   = sum_k A_k

over the clipped facets, exact for planar facets. Lwl and Bwl are the extents of the
waterline (the facet/plane intersection segments).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from shipsph.geometry.mesh import TriangleMesh


@dataclass(frozen=True)
class Particulars:
    draft: float  # [m]
    lwl: float  # waterline length [m]
    bwl: float  # waterline beam [m]
    volume: float  # displaced volume [m^3]
    wetted_surface: float  # [m^2]
    waterplane_area: float  # [m^2]
    lcb: float  # longitudinal centre of buoyancy x [m]
    kb: float  # vertical centre of buoyancy above the baseline [m]

    @property
    def block_coefficient(self) -> float:
        return self.volume / (self.lwl * self.bwl * self.draft)


def clip_below(mesh: TriangleMesh, z_wl: float) -> tuple[np.ndarray, np.ndarray]:
    """(triangles (m, 3, 3) of the surface below z_wl, waterline segments (s, 2, 3))."""
    c = mesh.corners
    z = c[:, :, 2] - z_wl
    below = z < 0.0
    nb = below.sum(axis=1)
    tris = [c[nb == 3]]
    segs = []
    for k in np.flatnonzero((nb == 1) | (nb == 2)):
        poly, cut = [], []
        for i in range(3):
            p, q = c[k, i], c[k, (i + 1) % 3]
            zp, zq = z[k, i], z[k, (i + 1) % 3]
            if zp < 0.0:
                poly.append(p)
            if (zp < 0.0) != (zq < 0.0):
                s = zp / (zp - zq)
                x = p + s * (q - p)
                x[2] = z_wl
                poly.append(x)
                cut.append(x)
        poly = np.array(poly)
        for i in range(1, len(poly) - 1):  # fan: orientation kept (cyclic order preserved)
            tris.append(np.stack([poly[0], poly[i], poly[i + 1]])[None])
        if len(cut) == 2:
            segs.append(np.stack(cut))
    tri = np.concatenate(tris) if tris else np.zeros((0, 3, 3))
    return tri, (np.array(segs) if segs else np.zeros((0, 2, 3)))


def particulars(mesh: TriangleMesh, draft: float, baseline: float = 0.0) -> Particulars:
    """Particulars at the waterline z = baseline + draft (z up, normals outward)."""
    z_wl = baseline + draft
    tri, segs = clip_below(mesh, z_wl)
    cr = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])  # 2 A n
    area = 0.5 * np.linalg.norm(cr, axis=1)
    cz = tri[:, :, 2].mean(axis=1) - z_wl
    nz_a = 0.5 * cr[:, 2]  # A n_z
    volume = float(np.sum(nz_a * cz))
    # first moments by the divergence theorem with quadratic integrands (exact for planar facets):
    # V x_b = int x (z - z_wl) n_z dS, V z_b = int (z - z_wl)^2 / 2 n_z dS; use the 3-point edge-midpoint rule
    mids = 0.5 * (tri + np.roll(tri, -1, axis=1))
    xm, zm = mids[:, :, 0], mids[:, :, 2] - z_wl
    mx = float(np.sum(nz_a * (xm * zm).mean(axis=1)))
    mz = float(np.sum(nz_a * (0.5 * zm**2).mean(axis=1)))
    pts = segs.reshape(-1, 3)
    lwl = float(pts[:, 0].max() - pts[:, 0].min()) if pts.size else 0.0
    bwl = float(pts[:, 1].max() - pts[:, 1].min()) if pts.size else 0.0
    return Particulars(draft=draft, lwl=lwl, bwl=bwl, volume=volume, wetted_surface=float(area.sum()),
                       waterplane_area=float(-nz_a.sum()), lcb=mx / volume if volume else float("nan"),
                       kb=draft + mz / volume if volume else float("nan"))
