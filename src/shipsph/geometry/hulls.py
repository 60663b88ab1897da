"""Hull and channel generators: the Wigley hull, the seed's ruled flare wall (seed eq. 11),
towing-tank channels.

Hull meshes follow the CAD convention (closed, normals outward of the hull, into the
water); channel and wall meshes follow the tank convention (normals out of the water).
"""

from __future__ import annotations

import math

import numpy as np

from shipsph.geometry.mesh import TriangleMesh
from shipsph.geometry.stl import weld


def wigley_half_breadth(x, z, length: float, beam: float, draft: float):
    """y(x, z) = (B/2)(1 - (2x/L)^2)(1 - (z/T)^2) below the waterline z = 0, wall-sided above."""
    zz = np.minimum(z, 0.0)
    return 0.5 * beam * (1.0 - (2.0 * x / length) ** 2) * (1.0 - (zz / draft) ** 2)


def _quads_to_triangles(P: np.ndarray) -> np.ndarray:
    """A (ni, nk, 3) grid of points -> triangles, each quad split along the diagonal that
    keeps both triangles off a degenerate (collinear or zero-thickness) configuration."""
    a, b, c, d = P[:-1, :-1], P[1:, :-1], P[1:, 1:], P[:-1, 1:]
    t1 = np.stack([a, b, c], axis=2), np.stack([a, c, d], axis=2)
    t2 = np.stack([a, b, d], axis=2), np.stack([b, c, d], axis=2)

    def min_area(pair):
        return np.minimum(*(np.linalg.norm(np.cross(t[..., 1, :] - t[..., 0, :], t[..., 2, :] - t[..., 0, :]),
                                           axis=-1) for t in pair))

    use1 = (min_area(t1) >= min_area(t2))[..., None, None]
    first = np.where(use1, t1[0], t2[0]).reshape(-1, 3, 3)
    second = np.where(use1, t1[1], t2[1]).reshape(-1, 3, 3)
    return np.concatenate([first, second])


def wigley_hull(length: float = 1.0, beam: float = 0.1, draft: float = 0.0625, freeboard: float = 0.05,
                nx: int = 80, nz: int = 24, clustered: bool = True, ny_deck: int = 1) -> TriangleMesh:
    """Closed Wigley hull, x in [-L/2, L/2], keel at z = -T, waterline z = 0, deck z = freeboard;
    normals outward. nx panels along the length, nz below the waterline (plus a proportional
    number above); ``clustered``: cosine spacing towards the stem, stern and waterline (an
    accurate geometry with few panels), else uniform (panels already of wall-element size);
    ny_deck panels across the deck."""
    s = np.linspace(-1.0, 1.0, nx + 1)
    x = 0.5 * length * (np.sin(0.5 * math.pi * s) if clustered else s)
    u = np.linspace(0.0, 1.0, nz + 1)
    zb = np.sort(-draft * (1.0 - (np.sin(0.5 * math.pi * u) if clustered else u)))
    nfb = max(1, int(math.ceil(freeboard / draft * nz))) if freeboard > 0 else 0
    z = np.concatenate([zb, np.linspace(0.0, freeboard, nfb + 1)[1:]]) if nfb else zb
    X, Z = np.meshgrid(x, z, indexing="ij")
    Y = wigley_half_breadth(X, Z, length, beam, draft)
    port = np.stack([X, Y, Z], axis=-1)  # (ni, nk, 3); (x, z) order gives normals towards -y: flip below
    starboard = np.stack([X, -Y, Z], axis=-1)
    tris = [_quads_to_triangles(port)[:, ::-1], _quads_to_triangles(starboard)]
    if freeboard > 0:
        top_p, top_s = port[:, -1], starboard[:, -1]
        w = np.linspace(0.0, 1.0, ny_deck + 1)[None, :, None]
        deck = top_s[:, None, :] * (1.0 - w) + top_p[:, None, :] * w  # (ni, ny_deck + 1, 3)
        tris.append(_quads_to_triangles(deck))  # (x, then starboard -> port): normals +z
    tri = np.concatenate(tris)
    area = np.linalg.norm(np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]), axis=1)
    tri = tri[area > 1e-14 * length * length]
    mesh = weld(TriangleMesh(tri.reshape(-1, 3), np.arange(3 * len(tri)).reshape(-1, 3)))
    c = mesh.corners
    vol = np.einsum("ij,ij->i", c[:, 0], np.cross(c[:, 1], c[:, 2])).sum() / 6.0
    if vol < 0:  # orientation is fixed by construction; this guards the construction
        raise AssertionError("wigley_hull built inward normals")
    return mesh


def wigley_volume(length: float, beam: float, draft: float) -> float:
    """Displaced volume at the design draft: (4/9) L B T."""
    return 4.0 / 9.0 * length * beam * draft


def wigley_wetted_surface(length: float, beam: float, draft: float, n: int = 400) -> float:
    """Wetted surface at the design draft, 2 int int sqrt(1 + y_x^2 + y_z^2) dx dz, by
    Gauss-Legendre quadrature (n x n points; the integrand is smooth)."""
    t, w = np.polynomial.legendre.leggauss(n)
    x = 0.5 * length * t
    z = -0.5 * draft * (1.0 + t)
    X, Z = np.meshgrid(x, z, indexing="ij")
    yx = 0.5 * beam * (-8.0 * X / length**2) * (1.0 - (Z / draft) ** 2)
    yz = 0.5 * beam * (1.0 - (2.0 * X / length) ** 2) * (-2.0 * Z / draft**2)
    f = np.sqrt(1.0 + yx**2 + yz**2)
    return float(2.0 * (0.5 * length) * (0.5 * draft) * np.einsum("i,j,ij->", w, w, f))


def flare_wall(depth: float, nt: int = 40, nu: int = 80, t_max: float = 5.0) -> TriangleMesh:
    """The seed's ruled surface (seed eq. 11) S(t, u) = u alpha(t) + (1 - u) beta(t),
    u in [0, 1], t in [0, t_max], with H = ``depth``:

        alpha(t) = (5H, 0, H t),   beta(t) = (25H, (sqrt(2)/2) H t + 5H, (sqrt(2)/2) H t)

    (a wall that closes in on the stream over 5H <= x <= 25H with a 45-degree flare at its
    downstream end). Normals point towards -y: the water is on the +y side of the wall, the
    wall deflects the stream (tank convention, normals out of the water)."""
    H = depth
    t = np.linspace(0.0, t_max, nt + 1)
    u = np.linspace(0.0, 1.0, nu + 1)
    U, T = np.meshgrid(u, t, indexing="ij")
    r2 = math.sqrt(2.0) / 2.0
    ax, ay, az = 5 * H, 0.0 * T, H * T
    bx, by, bz = 25 * H, r2 * H * T + 5 * H, r2 * H * T
    P = np.stack([U * ax + (1 - U) * bx, U * ay + (1 - U) * by, U * az + (1 - U) * bz], axis=-1)
    tri = _quads_to_triangles(P)
    n = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    if n[:, 1].sum() > 0:
        tri = tri[:, ::-1]
    return TriangleMesh(tri.reshape(-1, 3), np.arange(3 * len(tri)).reshape(-1, 3))
