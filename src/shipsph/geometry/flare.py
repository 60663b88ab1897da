"""The seed's flared channel wall (seed eq. 11) as a function y_w(x, z), its inside test and
its wall mesh.

The ruled surface S(t, u) = u alpha(t) + (1 - u) beta(t) of seed eq. 11 holds, at every
station s = (x - 5H) / (20H) in [0, 1], the straight line (METHOD 7)

    y_w(z; s) = 5 H s + z s (sqrt(2)/2) / (1 - s (1 - sqrt(2)/2)),

vertical at s = 0 and flared 45 degrees over the water at s = 1. Upstream of x = 5H the wall
is the plane y = 0 (s = 0), downstream of 25H the section of s = 1 continues (the plane
y = 5H + z): one wall along the whole channel, water on y > y_w. A function, not a closed
mesh, is the body here: the wall runs through the inflow and outflow buffers, which a closed
solid's winding number could not cut.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from shipsph.geometry.mesh import QuadMesh

R2 = math.sqrt(2.0) / 2.0
FLARE_START, FLARE_END = 5.0, 25.0  # the ruled part, in H


def flare_station(x, H: float):
    """s = (x - 5H) / (20H), clipped to [0, 1]."""
    return np.clip((np.asarray(x, dtype=float) - FLARE_START * H) / ((FLARE_END - FLARE_START) * H), 0.0, 1.0)


def flare_y(s, z, H: float):
    """y_w(z; s) [m] of the section at station s (METHOD 7)."""
    s = np.asarray(s, dtype=float)
    return 5.0 * H * s + np.asarray(z, dtype=float) * s * R2 / (1.0 - s * (1.0 - R2))


def _slopes(x, z, H: float):
    """(dy_w/dx, dy_w/dz) of the 3D wall."""
    s = flare_station(x, H)
    q = 1.0 - s * (1.0 - R2)
    ruled = (np.asarray(x) > FLARE_START * H) & (np.asarray(x) < FLARE_END * H)
    dy_ds = 5.0 * H + np.asarray(z, dtype=float) * R2 / q**2
    return np.where(ruled, dy_ds / ((FLARE_END - FLARE_START) * H), 0.0), s * R2 / q


@dataclass(frozen=True)
class FlareChannel:
    """The channel of seed section 3: depth H [m], the flare wall (water on y > y_w), a flat
    bottom and a vertical far wall at y = ``width`` [m]; walls ``wall_height`` [m] high."""

    depth: float
    width: float
    wall_height: float

    def wall_y(self, x, z):
        return flare_y(flare_station(x, self.depth), z, self.depth)

    def distance(self, points) -> np.ndarray:
        """The distance of points (n, 3) from the flare wall along its normal [m], positive on
        the water side (exact on its planes, to second order in dx on the ruled part)."""
        p = np.asarray(points, dtype=float)
        yx, yz = _slopes(p[:, 0], p[:, 2], self.depth)
        return (p[:, 1] - self.wall_y(p[:, 0], p[:, 2])) / np.sqrt(1.0 + yx**2 + yz**2)

    def outside(self, points) -> np.ndarray:
        """Points on the water side of the flare wall (every lattice point outside, as
        ``fill_box_around`` keeps them: on average the right amount of water)."""
        return self.distance(points) > 0.0

    def inside(self, x: float, y, z) -> np.ndarray:
        """True in the wall's solid at station x [m] (a transverse cut's body)."""
        return np.asarray(y) < self.wall_y(x, z)

    def mesh(self, x0: float, x1: float, max_edge: float) -> QuadMesh:
        """The flare wall, the bottom from its foot to the far wall and the far wall for
        x0 <= x <= x1, as cells of at most ``max_edge``; normals out of the water."""
        H, W, top = self.depth, self.width, self.wall_height
        breaks = [x0] + [b * H for b in (FLARE_START, FLARE_END) if x0 < b * H < x1] + [x1]
        # the wall's arc length per unit x (largest at the top of s = 1) and per unit z (sqrt(2) at s = 1)
        stretch_x = math.sqrt(1.0 + ((5.0 * H + top / R2) / ((FLARE_END - FLARE_START) * H)) ** 2)
        xs = np.unique(np.concatenate([np.linspace(a, b, max(1, math.ceil((b - a) * stretch_x / max_edge)) + 1)
                                       for a, b in zip(breaks[:-1], breaks[1:])]))
        ruled = x1 > FLARE_START * H
        zs = np.linspace(0.0, top, max(1, math.ceil(top * (math.sqrt(2.0) if ruled else 1.0) / max_edge)) + 1)
        X, Z = np.meshgrid(xs, zs, indexing="ij")
        flare = np.stack([X, self.wall_y(X, Z), Z], axis=-1)  # (x, z): normal e_x x e_z = -y
        foot = self.wall_y(xs, 0.0)
        v = np.linspace(0.0, 1.0, max(1, math.ceil((W - float(foot.min())) / max_edge)) + 1)
        V, Xb = np.meshgrid(v, xs, indexing="ij")
        fb = self.wall_y(Xb, 0.0)
        bottom = np.stack([Xb, fb + V * (W - fb), np.zeros_like(Xb)], axis=-1)  # (y, x): normal -z
        # the far wall is vertical: its own z spacing (the flare's is sqrt(2) finer for its 45-degree end)
        Zf, Xf = np.meshgrid(np.linspace(0.0, top, max(1, math.ceil(top / max_edge)) + 1), xs, indexing="ij")
        far = np.stack([Xf, np.full_like(Xf, W), Zf], axis=-1)  # (z, x): normal +y
        return QuadMesh.concatenate([QuadMesh.from_grid(g) for g in (flare, bottom, far)])
