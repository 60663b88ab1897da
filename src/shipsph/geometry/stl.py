"""STL files (ASCII and binary) with numpy; OBJ/PLY through the optional ``meshio``.

``read_mesh`` returns a welded ``TriangleMesh`` (vertices closer than ``weld_tol`` times
the bounding-box diagonal are merged), so that topology checks (open edges, orientation)
see the surface as connected. Every failure raises ``GeometryError`` naming the file and
what is wrong with it.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from shipsph.files import write_bytes_atomic
from shipsph.geometry.errors import GeometryError
from shipsph.geometry.mesh import TriangleMesh

_BINARY_RECORD = np.dtype([("normal", "<f4", 3), ("v", "<f4", (3, 3)), ("attr", "<u2")])


def read_stl(path) -> TriangleMesh:
    """Read an ASCII or binary STL file (detected from its size, not its first bytes:
    many binary files begin with the word 'solid')."""
    path = Path(path)
    if not path.is_file():
        raise GeometryError(f"{path}: mesh file not found.")
    raw = path.read_bytes()
    if len(raw) >= 84:
        n = int(np.frombuffer(raw[80:84], dtype="<u4")[0])
        if 84 + 50 * n == len(raw):
            rec = np.frombuffer(raw, dtype=_BINARY_RECORD, count=n, offset=84)
            corners = rec["v"].astype(np.float64)
            return _from_corners(corners, path)
    text = raw.decode("ascii", errors="replace")
    if not text.lstrip().lower().startswith("solid"):
        raise GeometryError(f"{path}: not an STL file (neither binary with a consistent facet count nor ASCII "
                            "starting with 'solid').")
    tokens = text.split()
    low = [t.lower() for t in tokens]
    idx = [i for i, t in enumerate(low) if t == "vertex"]
    if not idx:
        raise GeometryError(f"{path}: ASCII STL without any 'vertex' line.")
    if len(idx) % 3:
        raise GeometryError(f"{path}: ASCII STL with {len(idx)} vertices, not a multiple of 3 (a truncated facet?).")
    try:
        v = np.array([[float(tokens[i + 1]), float(tokens[i + 2]), float(tokens[i + 3])] for i in idx])
    except (ValueError, IndexError):
        raise GeometryError(f"{path}: ASCII STL with a malformed 'vertex' line (expected three numbers).") from None
    return _from_corners(v.reshape(-1, 3, 3), path)


def write_stl(path, mesh: TriangleMesh, binary: bool = True) -> None:
    """Write ``mesh`` as STL (binary by default)."""
    c = mesh.corners
    n = mesh.normals
    if binary:
        rec = np.zeros(len(c), dtype=_BINARY_RECORD)
        rec["normal"], rec["v"] = n, c
        data = b"shipsph binary STL".ljust(80, b" ") + np.uint32(len(c)).tobytes() + rec.tobytes()
    else:
        lines = ["solid shipsph"]
        for nn, tri in zip(n, c):
            lines.append(f"  facet normal {nn[0]:.9e} {nn[1]:.9e} {nn[2]:.9e}\n    outer loop")
            lines += [f"      vertex {p[0]:.12e} {p[1]:.12e} {p[2]:.12e}" for p in tri]
            lines.append("    endloop\n  endfacet")
        lines.append("endsolid shipsph\n")
        data = "\n".join(lines).encode()
    write_bytes_atomic(path, data)


def read_mesh(path, weld_tol: float = 1e-9) -> TriangleMesh:
    """STL natively; .obj/.ply/.off/... with meshio when it is installed."""
    path = Path(path)
    if path.suffix.lower() == ".stl":
        mesh = read_stl(path)
    else:
        try:
            import meshio
        except ImportError:
            raise GeometryError(f"{path}: reading {path.suffix} files needs meshio (pip install meshio); "
                                "STL is read without it.") from None
        try:
            m = meshio.read(path)
        except Exception as exc:  # meshio raises many kinds
            raise GeometryError(f"{path}: meshio could not read it ({exc}).") from None
        tri = [c.data for c in m.cells if c.type == "triangle"]
        if not tri:
            raise GeometryError(f"{path}: no triangles in the file.")
        mesh = TriangleMesh(np.asarray(m.points, dtype=float)[:, :3], np.concatenate(tri).astype(np.int64))
    return weld(mesh, weld_tol)


def weld(mesh: TriangleMesh, rel_tol: float = 1e-9) -> TriangleMesh:
    """Merge vertices closer than rel_tol x the bounding-box diagonal; drop unused ones."""
    v = mesh.vertices
    if v.size == 0:
        return mesh
    diag = float(np.linalg.norm(v.max(0) - v.min(0))) or 1.0
    q = np.round((v - v.min(0)) / (rel_tol * diag)).astype(np.int64)
    # np.unique(q, axis=0, return_index=True, return_inverse=True), 8x faster: rows in
    # lexicographic order, each group's first occurrence (lexsort is stable)
    order = np.lexsort(q.T[::-1])
    qs = q[order]
    new = np.ones(len(q), dtype=bool)
    new[1:] = np.any(qs[1:] != qs[:-1], axis=1)
    inverse = np.empty(len(q), dtype=np.int64)
    inverse[order] = np.cumsum(new) - 1
    return TriangleMesh(v[order[new]], inverse[mesh.faces])


def _from_corners(corners: np.ndarray, path: Path) -> TriangleMesh:
    if corners.shape[0] == 0:
        raise GeometryError(f"{path}: the STL holds no facets.")
    if not np.all(np.isfinite(corners)):
        raise GeometryError(f"{path}: non-finite vertex coordinates.")
    nf = corners.shape[0]
    return TriangleMesh(corners.reshape(-1, 3).copy(), np.arange(3 * nf, dtype=np.int64).reshape(nf, 3))
