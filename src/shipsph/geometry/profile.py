"""A hull's centre-plane profile: what lies between a half domain and its mirror images.

With a symmetry plane y = y0 (METHOD.md 2.7) only y >= y0 is simulated and the water on the
other side of a hull is the mirror images. Where the hull is thinner than the kernel support
(keel, stem, stern), a particle on one side would see the images of its neighbours *through*
the hull (METHOD.md 2.4 R3, fluid part), and far-side wall elements (kept within a search
radius behind the plane) as if they bounded its own water. For a symmetric hull the test is
exact in the plane: the segment from a particle (y > y0) to a partner behind the plane
crosses y = y0 at one point, and the pair is blocked when that point lies inside the
profile, the hull's section by the plane.

The profile is rasterised once (winding number of the closed hull at y = y0) on a grid of
spacing ``dx / 4``; ``near`` is the profile dilated by the search radius, which flags the
particles whose sums can meet a blocked pair (a quarter of the fluid beside a Wigley at
T/dx = 4, the whole band under the keel); ``gather.blocking`` then finds the few that have
one, and only they take the slower blocking variant of the loops. ``weight`` ramps the
blocking from 0 at the profile's edge to 1 half a dx inside it.

The wall clamp and the penetration count always use the profile. The SUMS use it only with
``numerics.centre_plane_blocking`` (off by default; a blocked partner becomes a ghost,
``gather.double``): at rest it is no better than keeping the pairs, in a stream it is worse
(docs/design-notes.md).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from shipsph.backend import device
from shipsph.geometry.inside import inside_by_rays, winding_number

# frame layout: raster origin x, z, spacing, plane y0
PROFILE_OX, PROFILE_OZ, PROFILE_DR, PROFILE_Y0 = 0, 1, 2, 3


@device
def _crossing_cell(xi, yi, zi, xj, yj, zj, shape0, shape1, frame):
    """The raster cell (ix, iz) where the segment from (xi, yi, zi), in front of the plane,
    to a partner behind it crosses the plane; (-1, -1) for a partner in front of the plane
    or a crossing off the raster (``shape0`` x ``shape1`` cells on ``frame``)."""
    y0 = frame[PROFILE_Y0]
    if yj >= y0 or shape0 == 0:
        return -1, -1
    t = (yi - y0) / (yi - yj)
    inv = 1.0 / frame[PROFILE_DR]
    ix = int(math.floor((xi + t * (xj - xi) - frame[PROFILE_OX]) * inv))
    iz = int(math.floor((zi + t * (zj - zi) - frame[PROFILE_OZ]) * inv))
    if ix < 0 or iz < 0 or ix >= shape0 or iz >= shape1:
        return -1, -1
    return ix, iz


@device
def pair_blocked(xi, yi, zi, xj, yj, zj, mask, frame):
    """True when the segment from (xi, yi, zi), in front of the plane, to a partner behind
    it crosses the plane inside the profile ``mask`` (uint8 (nx, nz) on ``frame``)."""
    ix, iz = _crossing_cell(xi, yi, zi, xj, yj, zj, mask.shape[0], mask.shape[1], frame)
    return ix >= 0 and mask[ix, iz] != 0


@device
def pair_block_weight(xi, yi, zi, xj, yj, zj, weight, frame):
    """How far the pair from (xi, yi, zi) to a partner behind the plane is blocked, 0 to 1:
    ``weight`` (float (nx, nz) on ``frame``) at the point where its segment crosses the plane
    (0 outside the profile, rising to 1 over the ramp inside its edge)."""
    ix, iz = _crossing_cell(xi, yi, zi, xj, yj, zj, weight.shape[0], weight.shape[1], frame)
    return weight[ix, iz] if ix >= 0 else 0.0


def _inside_on_plane(pts: np.ndarray, mesh, y0: float, zs: np.ndarray) -> np.ndarray:
    """Points (n, 3) on the plane y = y0, in rows z = zs[k] along x, inside the closed mesh.

    By the parity of ray crossings along each row (milliseconds), cast at y0 and a hair to
    either side; a row where the three disagree (a ray through an edge or a vertex on the
    plane, as a half hull's centreline has) is decided by the generalised winding number,
    which is exact but costs points x triangles (11 s for the default Wigley's raster)."""
    rows = np.rint((pts[:, 2] - zs[0]) / (zs[1] - zs[0] if zs.size > 1 else 1.0)).astype(np.int64)
    eps = 1e-9 * max(float(np.ptp(mesh.vertices[:, 1])), 1e-300)
    votes = [inside_by_rays(pts, mesh, np.array([y0 + e]), zs, rows) for e in (0.0, eps, -eps)]
    inside = votes[0]
    unsure = np.isin(rows, np.unique(rows[(votes[0] != votes[1]) | (votes[0] != votes[2])]))
    if unsure.any():
        inside[unsure] = winding_number(pts[unsure], mesh) > 0.5
    return inside


@dataclass(frozen=True)
class CentrePlaneProfile:
    """mask: uint8 (nx, nz), 1 inside the hull's section by the plane; near: the mask dilated
    by ``radius``; frame: (origin x, origin z, spacing, y0); weight: float (nx, nz), how far a
    pair crossing there is blocked: 0 outside the mask, rising to 1 over ``ramp`` [m] inside
    its edge, so that a partner does not switch from image to ghost as a particle moves by a
    hair along the keel (a knife edge on the Wigley, where the water sits)."""

    mask: np.ndarray
    near: np.ndarray
    frame: np.ndarray
    radius: float
    weight: np.ndarray | None = None

    def __post_init__(self):
        if self.weight is None:
            object.__setattr__(self, "weight", self.mask.astype(np.float64))

    @classmethod
    def of_hull(cls, mesh, spacing: float, radius: float, y0: float = 0.0, ramp: float = 0.0) -> "CentrePlaneProfile":
        """Rasterise the closed, outward ``mesh`` at y = y0 with cell ``spacing``; ``radius``:
        the largest pair distance the loops use (the search radius); ``ramp``: the depth
        inside the profile's edge over which the blocking weight rises to 1 (0: a step)."""
        lo, hi = mesh.bounds
        pad = radius + 2.0 * spacing
        xs = np.arange(lo[0] - pad, hi[0] + pad + spacing, spacing)
        zs = np.arange(lo[2] - pad, hi[2] + pad + spacing, spacing)
        cx, cz = np.meshgrid(xs + 0.5 * spacing, zs + 0.5 * spacing, indexing="ij")
        pts = np.stack([cx.ravel(), np.full(cx.size, y0), cz.ravel()], axis=1)
        mask = _inside_on_plane(pts, mesh, y0, zs + 0.5 * spacing).reshape(cx.shape)
        weight = mask.astype(np.float64)
        if ramp > 0.0:
            weight = np.clip(_depth_inside(mask) * spacing / ramp, 0.0, 1.0)
        return cls(mask.astype(np.uint8), _dilate(mask, radius / spacing + 1.0).astype(np.uint8),
                   np.array([xs[0], zs[0], spacing, y0], dtype=np.float64), float(radius), weight)

    @property
    def empty(self) -> bool:
        return not self.mask.any()

    def near_points(self, pos: np.ndarray) -> np.ndarray:
        """Mask of points (3, n) whose support can hold a pair blocked by the profile: within
        the radius of the plane and of the profile."""
        f = self.frame
        ix = np.floor((pos[0] - f[PROFILE_OX]) / f[PROFILE_DR]).astype(np.int64)
        iz = np.floor((pos[2] - f[PROFILE_OZ]) / f[PROFILE_DR]).astype(np.int64)
        ok = (ix >= 0) & (iz >= 0) & (ix < self.near.shape[0]) & (iz < self.near.shape[1])
        ok &= pos[1] - f[PROFILE_Y0] < self.radius
        out = np.zeros(pos.shape[1], dtype=bool)
        out[ok] = self.near[ix[ok], iz[ok]] != 0
        return out

    def split(self, pos: np.ndarray, targets: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(targets away from the profile, targets near it) for points ``pos`` (3, N)."""
        near = self.near_points(pos[:, targets])
        return targets[~near], targets[near]

    @staticmethod
    def none() -> "CentrePlaneProfile":
        """No profile: nothing is blocked (the compiled loops' default argument)."""
        z = np.zeros((0, 0), dtype=np.uint8)
        return CentrePlaneProfile(z, z, np.array([0.0, 0.0, 1.0, 0.0]), 0.0, np.zeros((0, 0)))


def _depth_inside(mask: np.ndarray) -> np.ndarray:
    """Distance [raster cells] from each cell of ``mask`` to the edge of the mask (half a cell
    less than to the nearest cell outside); 0 outside. Brute force over the edge cells, in
    chunks: the raster of a hull is ~10^5 cells with ~10^3 on the edge."""
    out = np.zeros(mask.shape)
    inside = np.argwhere(mask)
    outside = np.argwhere(~mask)
    if inside.size == 0 or outside.size == 0:
        return out + np.where(mask, np.inf, 0.0)
    # only the outside cells that touch the mask can be nearest
    pad = np.pad(mask, 1)
    touch = np.zeros_like(mask)
    for a, b in ((0, 1), (2, 1), (1, 0), (1, 2), (0, 0), (0, 2), (2, 0), (2, 2)):
        touch |= pad[a:a + mask.shape[0], b:b + mask.shape[1]]
    edge = np.argwhere(touch & ~mask).astype(np.float64)
    for k in range(0, len(inside), 4096):
        c = inside[k:k + 4096].astype(np.float64)
        d2 = ((c[:, None, :] - edge[None, :, :]) ** 2).sum(axis=2).min(axis=1)
        out[inside[k:k + 4096, 0], inside[k:k + 4096, 1]] = np.sqrt(d2) - 0.5
    return out


def _dilate(mask: np.ndarray, cells: float) -> np.ndarray:
    """Binary dilation of a 2D mask by a disc of radius ``cells`` raster cells."""
    out = mask.copy()
    r = int(math.ceil(cells))
    nx, nz = mask.shape
    for a in range(-r, r + 1):
        for b in range(-r, r + 1):
            if a * a + b * b > cells * cells:
                continue
            src = mask[max(0, -a):nx - max(0, a), max(0, -b):nz - max(0, b)]
            out[max(0, a):nx - max(0, -a), max(0, b):nz - max(0, -b)] |= src
    return out
