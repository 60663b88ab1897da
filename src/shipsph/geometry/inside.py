"""Point-in-solid classification and distances to a triangle mesh (numba).

* ``inside_by_rays``: lattice-friendly ray casting along +x. Every triangle is rasterised
  once onto the (y, z) positions of the query rows; a crossing is counted with a
  consistent tie rule on shared edges and vertices, and a point is inside when an odd
  number of crossings lie at smaller x (needs a closed mesh; orientation is irrelevant).
* ``winding_number``: the generalised winding number (sum of signed solid angles / 4 pi,
  van Oosterom & Strackee 1983): ~1 inside, ~0 outside, and graceful on meshes with small
  gaps (real CAD triangulations). O(points x triangles): a reference and a fallback.
* ``distance_to_mesh``: the exact unsigned distance to the nearest triangle, for points
  within ``max_distance`` (inf beyond), with the triangles binned on a grid.
"""

from __future__ import annotations

import math

import numpy as np

from shipsph.backend import device, parallel, prange, serial
from shipsph.geometry.mesh import TriangleMesh


@device
def _covers(py, pz, ay, az, by, bz):
    """Edge (a -> b) test with a tie rule: a point exactly on the edge belongs to the
    triangle on one side only (the 'top-left' convention of rasterisers)."""
    e = (by - ay) * (pz - az) - (bz - az) * (py - ay)
    if e != 0.0:
        return e > 0.0
    dy, dz = by - ay, bz - az
    return dz < 0.0 or (dz == 0.0 and dy > 0.0)


@serial
def _row_crossings(tri, ys, zs, out_row, out_x, count_only):
    """For triangles tri (nt, 3, 3) and rows (ys[j], zs[k]) (row id j + len(ys) k): writes
    (row, x) of every crossing; returns the number of crossings."""
    ny, nz = ys.size, zs.size
    y0, dyr = ys[0], (ys[1] - ys[0]) if ny > 1 else 1.0
    z0, dzr = zs[0], (zs[1] - zs[0]) if nz > 1 else 1.0
    m = 0
    for t in range(tri.shape[0]):
        ay, az = tri[t, 0, 1], tri[t, 0, 2]
        by, bz = tri[t, 1, 1], tri[t, 1, 2]
        cy, cz = tri[t, 2, 1], tri[t, 2, 2]
        area = (by - ay) * (cz - az) - (bz - az) * (cy - ay)
        if area == 0.0:
            continue  # parallel to the rays: never crossed
        if area < 0.0:  # make (a, b, c) counter-clockwise in (y, z)
            by, bz, cy, cz = cy, cz, by, bz
            ax_, bx_, cx_ = tri[t, 0, 0], tri[t, 2, 0], tri[t, 1, 0]
            area = -area
        else:
            ax_, bx_, cx_ = tri[t, 0, 0], tri[t, 1, 0], tri[t, 2, 0]
        j0 = max(0, int(math.ceil((min(ay, by, cy) - y0) / dyr)))
        j1 = min(ny - 1, int(math.floor((max(ay, by, cy) - y0) / dyr)))
        k0 = max(0, int(math.ceil((min(az, bz, cz) - z0) / dzr)))
        k1 = min(nz - 1, int(math.floor((max(az, bz, cz) - z0) / dzr)))
        for k in range(k0, k1 + 1):
            pz = zs[k]
            for j in range(j0, j1 + 1):
                py = ys[j]
                if not (_covers(py, pz, ay, az, by, bz) and _covers(py, pz, by, bz, cy, cz)
                        and _covers(py, pz, cy, cz, ay, az)):
                    continue
                if not count_only:
                    wa = ((by - py) * (cz - pz) - (bz - pz) * (cy - py)) / area
                    wb = ((cy - py) * (az - pz) - (cz - pz) * (ay - py)) / area
                    out_row[m] = j + ny * k
                    out_x[m] = wa * ax_ + wb * bx_ + (1.0 - wa - wb) * cx_
                m += 1
    return m


@parallel
def _classify(px, prow, start, xs, inside):
    for i in prange(px.size):
        r = prow[i]
        c = 0
        for q in range(start[r], start[r + 1]):
            if xs[q] < px[i]:
                c += 1
        inside[i] = c % 2 == 1


def inside_by_rays(points: np.ndarray, mesh: TriangleMesh, ys: np.ndarray, zs: np.ndarray,
                   row: np.ndarray) -> np.ndarray:
    """points (n, 3) lying on rows (ys[j], zs[k]) given by ``row`` = j + len(ys) k, with ys
    and zs uniformly spaced; returns a boolean mask (True inside the closed mesh)."""
    tri = np.ascontiguousarray(mesh.corners, dtype=np.float64)
    ys = np.ascontiguousarray(ys, dtype=np.float64)
    zs = np.ascontiguousarray(zs, dtype=np.float64)
    dummy_r, dummy_x = np.zeros(0, np.int64), np.zeros(0)
    m = _row_crossings(tri, ys, zs, dummy_r, dummy_x, True)
    rows, xs = np.empty(m, np.int64), np.empty(m)
    _row_crossings(tri, ys, zs, rows, xs, False)
    order = np.lexsort((xs, rows))
    rows, xs = rows[order], xs[order]
    start = np.searchsorted(rows, np.arange(ys.size * zs.size + 1)).astype(np.int64)
    inside = np.zeros(points.shape[0], dtype=np.bool_)
    _classify(np.ascontiguousarray(points[:, 0]), np.ascontiguousarray(row, dtype=np.int64), start, xs, inside)
    return inside


def inside_with_gaps(points: np.ndarray, mesh: TriangleMesh, ys: np.ndarray, zs: np.ndarray, row: np.ndarray,
                     rel_shift: float = 1e-4) -> np.ndarray:
    """``inside_by_rays`` for a mesh with small gaps (a CAD triangulation's unwelded seams): a
    ray that slips through a seam flips the parity of its row beyond it, so each row is cast
    five times, along its line and ``rel_shift`` x the mesh's extent to either side in y and
    z, and every point the casts disagree on (a slipped ray, or a point that close to the
    surface) is decided by the generalised winding number. Gaps wider than the shift can
    fool all five; ``checks.require_hull`` refuses meshes whose gaps are that large."""
    eps = rel_shift * float(np.ptp(mesh.vertices, axis=0).max())
    votes = [inside_by_rays(points, mesh, ys + dy, zs + dz, row)
             for dy, dz in ((0.0, 0.0), (eps, 0.0), (-eps, 0.0), (0.0, eps), (0.0, -eps))]
    inside = votes[0].copy()
    unsure = np.flatnonzero(np.any([v != inside for v in votes[1:]], axis=0))
    if unsure.size:
        inside[unsure] = winding_number(points[unsure], mesh) > 0.5
    return inside


@parallel
def _winding(p, tri, out):
    for i in prange(p.shape[0]):
        s = 0.0
        for t in range(tri.shape[0]):
            ax, ay, az = tri[t, 0, 0] - p[i, 0], tri[t, 0, 1] - p[i, 1], tri[t, 0, 2] - p[i, 2]
            bx, by, bz = tri[t, 1, 0] - p[i, 0], tri[t, 1, 1] - p[i, 1], tri[t, 1, 2] - p[i, 2]
            cx, cy, cz = tri[t, 2, 0] - p[i, 0], tri[t, 2, 1] - p[i, 1], tri[t, 2, 2] - p[i, 2]
            la = math.sqrt(ax * ax + ay * ay + az * az)
            lb = math.sqrt(bx * bx + by * by + bz * bz)
            lc = math.sqrt(cx * cx + cy * cy + cz * cz)
            det = ax * (by * cz - bz * cy) - ay * (bx * cz - bz * cx) + az * (bx * cy - by * cx)
            den = la * lb * lc + (ax * bx + ay * by + az * bz) * lc + (bx * cx + by * cy + bz * cz) * la \
                + (cx * ax + cy * ay + cz * az) * lb
            s += 2.0 * math.atan2(det, den)
        out[i] = s / (4.0 * math.pi)


def winding_number(points: np.ndarray, mesh: TriangleMesh) -> np.ndarray:
    """Generalised winding number of each point (n, 3) w.r.t. an outward mesh."""
    out = np.empty(points.shape[0])
    _winding(np.ascontiguousarray(points, dtype=np.float64), np.ascontiguousarray(mesh.corners, dtype=np.float64), out)
    return out


@device
def _point_triangle_d2(px, py, pz, t):
    """Squared distance from p to triangle t (3, 3) (Ericson, Real-Time Collision Detection 5.1.5)."""
    ax, ay, az = t[0, 0], t[0, 1], t[0, 2]
    abx, aby, abz = t[1, 0] - ax, t[1, 1] - ay, t[1, 2] - az
    acx, acy, acz = t[2, 0] - ax, t[2, 1] - ay, t[2, 2] - az
    apx, apy, apz = px - ax, py - ay, pz - az
    d1 = abx * apx + aby * apy + abz * apz
    d2 = acx * apx + acy * apy + acz * apz
    if d1 <= 0.0 and d2 <= 0.0:
        qx, qy, qz = ax, ay, az
    else:
        bpx, bpy, bpz = px - t[1, 0], py - t[1, 1], pz - t[1, 2]
        d3 = abx * bpx + aby * bpy + abz * bpz
        d4 = acx * bpx + acy * bpy + acz * bpz
        cpx, cpy, cpz = px - t[2, 0], py - t[2, 1], pz - t[2, 2]
        d5 = abx * cpx + aby * cpy + abz * cpz
        d6 = acx * cpx + acy * cpy + acz * cpz
        vc = d1 * d4 - d3 * d2
        vb = d5 * d2 - d1 * d6
        va = d3 * d6 - d5 * d4
        if d3 >= 0.0 and d4 <= d3:
            qx, qy, qz = t[1, 0], t[1, 1], t[1, 2]
        elif d6 >= 0.0 and d5 <= d6:
            qx, qy, qz = t[2, 0], t[2, 1], t[2, 2]
        elif vc <= 0.0 and d1 >= 0.0 and d3 <= 0.0:
            v = d1 / (d1 - d3)
            qx, qy, qz = ax + v * abx, ay + v * aby, az + v * abz
        elif vb <= 0.0 and d2 >= 0.0 and d6 <= 0.0:
            w = d2 / (d2 - d6)
            qx, qy, qz = ax + w * acx, ay + w * acy, az + w * acz
        elif va <= 0.0 and (d4 - d3) >= 0.0 and (d5 - d6) >= 0.0:
            w = (d4 - d3) / ((d4 - d3) + (d5 - d6))
            qx = t[1, 0] + w * (t[2, 0] - t[1, 0])
            qy = t[1, 1] + w * (t[2, 1] - t[1, 1])
            qz = t[1, 2] + w * (t[2, 2] - t[1, 2])
        else:
            den = 1.0 / (va + vb + vc)
            v = vb * den
            w = vc * den
            qx, qy, qz = ax + abx * v + acx * w, ay + aby * v + acy * w, az + abz * v + acz * w
    return (px - qx) ** 2 + (py - qy) ** 2 + (pz - qz) ** 2


@parallel
def _distances(p, cell_of_point, start, tri_idx, tri, out):
    for i in prange(p.shape[0]):
        c = cell_of_point[i]
        best = np.inf
        if c >= 0:
            for q in range(start[c], start[c + 1]):
                d2 = _point_triangle_d2(p[i, 0], p[i, 1], p[i, 2], tri[tri_idx[q]])
                if d2 < best:
                    best = d2
        out[i] = math.sqrt(best)


@serial
def _bin_triangles(tlo, thi, shape, cells, owners, fill):
    """Cells (flattened) covered by each triangle's box [tlo, thi]; counts when not ``fill``."""
    m = 0
    for t in range(tlo.shape[0]):
        for k in range(tlo[t, 2], thi[t, 2] + 1):
            for j in range(tlo[t, 1], thi[t, 1] + 1):
                for i in range(tlo[t, 0], thi[t, 0] + 1):
                    if fill:
                        cells[m] = i + shape[0] * (j + shape[1] * k)
                        owners[m] = t
                    m += 1
    return m


def distance_to_mesh(points: np.ndarray, mesh: TriangleMesh, max_distance: float) -> np.ndarray:
    """Unsigned distance of each point to the mesh where it is < max_distance (else inf)."""
    tri = np.ascontiguousarray(mesh.corners, dtype=np.float64)
    lo = tri.min(axis=(0, 1)) - max_distance
    hi = tri.max(axis=(0, 1)) + max_distance
    size = max(max_distance, float((hi - lo).max()) / 256.0)  # at most 256 cells a side
    shape = np.maximum(np.ceil((hi - lo) / size).astype(np.int64), 1)
    # every triangle goes into each cell its bbox (grown by max_distance) touches
    tlo = np.floor((tri.min(axis=1) - max_distance - lo) / size).astype(np.int64).clip(0, shape - 1)
    thi = np.floor((tri.max(axis=1) + max_distance - lo) / size).astype(np.int64).clip(0, shape - 1)
    none_i, none_f = np.zeros(0, np.int64), np.zeros(0, np.int64)
    m = _bin_triangles(tlo, thi, shape, none_i, none_f, False)
    cells, owners = np.empty(m, np.int64), np.empty(m, np.int64)
    _bin_triangles(tlo, thi, shape, cells, owners, True)
    order = np.argsort(cells, kind="stable")
    cells, owners = cells[order], owners[order]
    start = np.searchsorted(cells, np.arange(int(np.prod(shape)) + 1)).astype(np.int64)
    ijk = np.floor((points - lo) / size).astype(np.int64)
    ok = np.all((ijk >= 0) & (ijk < shape), axis=1)
    cp = np.where(ok, ijk[:, 0] + shape[0] * (ijk[:, 1] + shape[1] * ijk[:, 2]), -1)
    out = np.empty(points.shape[0])
    _distances(np.ascontiguousarray(points, dtype=np.float64), cp.astype(np.int64), start, owners, tri, out)
    out[out >= max_distance] = np.inf
    return out
