"""Surface meshes: triangles in 3D, segments in the x-z plane in 2D.

Orientation convention: face normals point *outward of the solid region the mesh
bounds*, as in a CAD/STL file. For a tank the "solid" is the wall material around the
water, so the normals of a tank mesh point out of the water; for a hull they point into
the water. The wall builder flips them as needed (METHOD.md 2.5: wall normals point out
of the fluid).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np

from shipsph import memory


class _PlanarFaces:
    """What segment, triangle and parallelogram meshes share: corners, centroids,
    translation, and (3D) unit normals from ``cross``, the edge cross product. Subclasses
    define ``areas`` and ``cross`` (or their own ``normals``)."""

    vertices: np.ndarray
    faces: np.ndarray

    dim = 3

    @cached_property
    def corners(self) -> np.ndarray:
        """(nf, corners per face, 3 coords); computed once (meshes are immutable: every
        transformation makes a new one), read-only."""
        c = self.vertices[self.faces]
        c.flags.writeable = False
        return c

    @property
    def normals(self) -> np.ndarray:
        x = self.cross
        return x / np.linalg.norm(x, axis=1, keepdims=True)

    @property
    def centroids(self) -> np.ndarray:
        return self.corners.mean(axis=1)

    def translated(self, offset):
        return type(self)(self.vertices + np.asarray(offset, dtype=float), self.faces)


@dataclass(frozen=True)
class TriangleMesh(_PlanarFaces):
    """vertices (nv, 3) [m], faces (nf, 3) vertex indices, counter-clockwise seen from
    the side the normal points to."""

    vertices: np.ndarray
    faces: np.ndarray

    @property
    def cross(self) -> np.ndarray:
        c = self.corners
        return np.cross(c[:, 1] - c[:, 0], c[:, 2] - c[:, 0])

    @property
    def areas(self) -> np.ndarray:
        return 0.5 * np.linalg.norm(self.cross, axis=1)

    @property
    def longest_edges(self) -> np.ndarray:
        c = self.corners
        e = np.stack([c[:, 1] - c[:, 0], c[:, 2] - c[:, 1], c[:, 0] - c[:, 2]], axis=1)
        return np.linalg.norm(e, axis=2).max(axis=1)

    def refined(self, max_edge: float) -> "TriangleMesh":
        """Split every triangle into 4 (edge midpoints) until its longest edge <= max_edge.

        Each triangle is split independently (the result is a triangle soup, which is all
        the wall quadrature needs); the number of levels is chosen per triangle.
        """
        corners = self.corners
        longest = self.longest_edges
        levels = np.maximum(0, np.ceil(np.log2(np.maximum(longest / max_edge, 1.0)) - 1e-12))
        memory.require(int(np.sum(4.0 ** np.minimum(levels, 40))), memory.BYTES_PER_WALL_ELEMENT, "wall elements")
        out = []
        for lev in np.unique(levels).astype(int):
            c = corners[levels == lev]
            for _ in range(lev):
                a, b, d = c[:, 0], c[:, 1], c[:, 2]
                ab, bd, da = 0.5 * (a + b), 0.5 * (b + d), 0.5 * (d + a)
                c = np.concatenate(
                    [
                        np.stack([a, ab, da], 1),
                        np.stack([ab, b, bd], 1),
                        np.stack([da, bd, d], 1),
                        np.stack([ab, bd, da], 1),
                    ]
                )
            out.append(c)
        tri = np.concatenate(out) if out else corners[:0]
        return TriangleMesh(tri.reshape(-1, 3), np.arange(tri.shape[0] * 3).reshape(-1, 3))

    def scaled(self, factor, about=(0.0, 0.0, 0.0)) -> "TriangleMesh":
        """Scale by a factor (or three per-axis factors) about a point; a negative
        product of factors mirrors the mesh, so the faces are re-wound to keep normals outward."""
        f = np.broadcast_to(np.asarray(factor, dtype=float), (3,))
        o = np.asarray(about, dtype=float)
        faces = self.faces[:, ::-1] if np.prod(f) < 0 else self.faces
        return TriangleMesh((self.vertices - o) * f + o, np.ascontiguousarray(faces))

    def rotated(self, axis: str, degrees: float, about=(0.0, 0.0, 0.0)) -> "TriangleMesh":
        """Rotate by ``degrees`` about the x, y or z axis through ``about`` (right-handed)."""
        a = np.deg2rad(degrees)
        c, s = np.cos(a), np.sin(a)
        i, j = {"x": (1, 2), "y": (2, 0), "z": (0, 1)}[axis]
        rot = np.eye(3)
        rot[i, i], rot[i, j], rot[j, i], rot[j, j] = c, -s, s, c
        o = np.asarray(about, dtype=float)
        return TriangleMesh((self.vertices - o) @ rot.T + o, self.faces)

    @property
    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        return self.vertices.min(axis=0), self.vertices.max(axis=0)

    def flipped(self) -> "TriangleMesh":
        """The same surface with every normal reversed."""
        return TriangleMesh(self.vertices, np.ascontiguousarray(self.faces[:, ::-1]))

    def total_flux_vector(self) -> np.ndarray:
        """sum_k n_k S_k (zero for a closed surface)."""
        return 0.5 * self.cross.sum(axis=0)

    @staticmethod
    def concatenate(meshes) -> "TriangleMesh":
        verts, faces, off = [], [], 0
        for m in meshes:
            verts.append(m.vertices)
            faces.append(m.faces + off)
            off += m.vertices.shape[0]
        return TriangleMesh(np.concatenate(verts), np.concatenate(faces))


@dataclass(frozen=True)
class QuadMesh(_PlanarFaces):
    """Planar parallelograms: vertices (nv, 3), faces (nf, 4) counter-clockwise (a, b, c, d)
    with c = b + d - a. On flat walls one parallelogram node replaces the four triangles of a
    square: box tanks need 4 nodes per dx^2 instead of 16 (the midpoint rule on a plane)."""

    vertices: np.ndarray
    faces: np.ndarray

    @property
    def cross(self) -> np.ndarray:
        c = self.corners
        return np.cross(c[:, 1] - c[:, 0], c[:, 3] - c[:, 0])

    @property
    def areas(self) -> np.ndarray:
        return np.linalg.norm(self.cross, axis=1)

    @property
    def longest_edges(self) -> np.ndarray:
        """The longer diagonal: the element's extent for the gamma sub-sampling."""
        c = self.corners
        return np.maximum(np.linalg.norm(c[:, 2] - c[:, 0], axis=1), np.linalg.norm(c[:, 3] - c[:, 1], axis=1))

    @property
    def sides(self) -> np.ndarray:
        c = self.corners
        return np.maximum(np.linalg.norm(c[:, 1] - c[:, 0], axis=1), np.linalg.norm(c[:, 3] - c[:, 0], axis=1))

    @staticmethod
    def from_grid(points: np.ndarray) -> "QuadMesh":
        """The cells of a structured grid of points (n1, n2, 3) on a curved surface, each as the
        parallelogram with the cell's centroid and its exact vector area (edges the means of
        opposite sides: (d1 - d2)/2 x (d1 + d2)/2 = d1 x d2 / 2 for the diagonals d1, d2);
        normal e1 x e2 along the grid's first then second index."""
        p = np.asarray(points, dtype=float)
        a, b, c, d = p[:-1, :-1], p[1:, :-1], p[1:, 1:], p[:-1, 1:]
        e1 = 0.5 * ((b - a) + (c - d))
        e2 = 0.5 * ((d - a) + (c - b))
        o = 0.25 * (a + b + c + d) - 0.5 * (e1 + e2)
        quad = np.stack([o, o + e1, o + e1 + e2, o + e2], axis=-2).reshape(-1, 4, 3)
        return QuadMesh(quad.reshape(-1, 3), np.arange(quad.shape[0] * 4).reshape(-1, 4))

    @staticmethod
    def concatenate(meshes) -> "QuadMesh":
        verts = [m.vertices for m in meshes]
        offsets = np.cumsum([0] + [v.shape[0] for v in verts[:-1]])
        return QuadMesh(np.concatenate(verts), np.concatenate([m.faces + o for m, o in zip(meshes, offsets)]))

    def refined(self, max_edge: float) -> "QuadMesh":
        """Split every parallelogram into k x k until both sides are <= max_edge."""
        c = self.corners
        e1, e2 = c[:, 1] - c[:, 0], c[:, 3] - c[:, 0]
        k1 = np.maximum(1, np.ceil(np.linalg.norm(e1, axis=1) / max_edge - 1e-12))
        k2 = np.maximum(1, np.ceil(np.linalg.norm(e2, axis=1) / max_edge - 1e-12))
        memory.require(int(np.sum(k1 * k2)), memory.BYTES_PER_WALL_ELEMENT, "wall elements")
        k1, k2 = k1.astype(np.int64), k2.astype(np.int64)
        # faces in their order, each as its k1 x k2 squares; the faces that share (k1, k2) are
        # split together (a loop per face cost 10 s for the 110 000 squares of a small 3D tank)
        start = np.concatenate([[0], np.cumsum(k1 * k2)])
        q = np.empty((int(start[-1]), 4, 3))
        for n1, n2 in sorted(set(zip(k1.tolist(), k2.tolist()))):
            f = np.flatnonzero((k1 == n1) & (k2 == n2))
            i, j = np.meshgrid(np.arange(n1), np.arange(n2), indexing="ij")
            a, u, v = c[f, 0][:, None, :], e1[f][:, None, :], e2[f][:, None, :]
            p00 = a + (i.ravel()[None, :, None] / n1) * u + (j.ravel()[None, :, None] / n2) * v
            rows = (start[f][:, None] + np.arange(n1 * n2)[None, :]).ravel()
            q[rows] = np.stack([p00, p00 + u / n1, p00 + u / n1 + v / n2, p00 + v / n2], axis=2).reshape(-1, 4, 3)
        return QuadMesh(q.reshape(-1, 3), np.arange(q.shape[0] * 4).reshape(-1, 4))


@dataclass(frozen=True)
class SegmentMesh(_PlanarFaces):
    """2D boundary in the x-z plane: vertices (nv, 3) with y = 0, faces (nf, 2).

    The normal of segment (a, b) is the direction (b - a) rotated clockwise in the
    (x, z) plane: walking along a segment, the normal points to the right.
    """

    vertices: np.ndarray
    faces: np.ndarray

    dim = 2

    @property
    def areas(self) -> np.ndarray:
        c = self.corners
        return np.linalg.norm(c[:, 1] - c[:, 0], axis=1)

    @property
    def normals(self) -> np.ndarray:
        c = self.corners
        t = c[:, 1] - c[:, 0]
        n = np.stack([t[:, 2], np.zeros(len(t)), -t[:, 0]], axis=1)
        return n / np.linalg.norm(n, axis=1, keepdims=True)

    @property
    def longest_edges(self) -> np.ndarray:
        return self.areas

    def pieces(self, max_edge: float) -> np.ndarray:
        """Into how many equal pieces ``refined`` splits each segment."""
        return np.maximum(1, np.ceil(self.areas / max_edge - 1e-12)).astype(int)

    def refined(self, max_edge: float) -> "SegmentMesh":
        c = self.corners
        pieces = self.pieces(max_edge)
        memory.require(int(np.sum(pieces)), memory.BYTES_PER_WALL_ELEMENT, "wall elements")
        out = []
        for a, b, k in zip(c[:, 0], c[:, 1], pieces):
            s = np.linspace(0.0, 1.0, k + 1)[:, None]
            p = a + s * (b - a)
            out.append(np.stack([p[:-1], p[1:]], axis=1))
        seg = np.concatenate(out)
        return SegmentMesh(seg.reshape(-1, 3), np.arange(seg.shape[0] * 2).reshape(-1, 2))
