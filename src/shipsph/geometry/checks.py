"""Mesh checks: degenerate facets, open and non-manifold edges, orientation, units.

``inspect_mesh`` measures; ``MeshReport.problems`` words what it found for a user;
``require_watertight`` raises a ``GeometryError`` naming the mesh and the first faults.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from shipsph.geometry.errors import GeometryError
from shipsph.geometry.inside import winding_number
from shipsph.geometry.mesh import TriangleMesh


@dataclass(frozen=True)
class MeshReport:
    n_faces: int
    area: float
    signed_volume: float  # > 0 for a closed mesh with outward normals
    bbox_lo: np.ndarray
    bbox_hi: np.ndarray
    degenerate_faces: np.ndarray  # indices of zero-area facets
    open_edges: int  # edges used by one facet
    nonmanifold_edges: int  # edges used by more than two facets
    misoriented_edges: int  # interior edges traversed in the same direction by both facets

    @property
    def closed(self) -> bool:
        return self.open_edges == 0 and self.nonmanifold_edges == 0

    @property
    def extent(self) -> np.ndarray:
        return self.bbox_hi - self.bbox_lo

    def problems(self) -> list[str]:
        out = []
        if self.degenerate_faces.size:
            out.append(f"{self.degenerate_faces.size} zero-area facet(s) (first: {self.degenerate_faces[:5].tolist()})")
        if self.open_edges:
            out.append(f"{self.open_edges} open edge(s): the surface has holes or unwelded seams")
        if self.nonmanifold_edges:
            out.append(f"{self.nonmanifold_edges} non-manifold edge(s) shared by more than two facets")
        if self.misoriented_edges:
            out.append(f"{self.misoriented_edges} edge(s) with inconsistent facet orientation (some normals flipped)")
        if self.closed and not self.misoriented_edges and self.signed_volume < 0:
            out.append("the normals point inward (negative enclosed volume): the whole mesh is flipped")
        return out


def inspect_mesh(mesh: TriangleMesh, rel_area_tol: float = 1e-12) -> MeshReport:
    v, f = mesh.vertices, np.asarray(mesh.faces, dtype=np.int64)
    lo, hi = v.min(axis=0), v.max(axis=0)
    diag2 = float(np.sum((hi - lo) ** 2)) or 1.0
    areas = mesh.areas
    degenerate = np.flatnonzero(~(areas > rel_area_tol * diag2))
    c = mesh.corners
    signed_volume = float(np.einsum("ij,ij->i", c[:, 0], np.cross(c[:, 1], c[:, 2])).sum() / 6.0)
    # directed edges (a -> b) of every facet; an undirected edge key (min, max)
    a = f[:, [0, 1, 2]].ravel()
    b = f[:, [1, 2, 0]].ravel()
    good = np.repeat(areas > rel_area_tol * diag2, 3)
    a, b = a[good], b[good]
    nv = max(int(v.shape[0]), 1)
    key = np.minimum(a, b) * nv + np.maximum(a, b)
    forward = a < b
    uniq, inv, counts = np.unique(key, return_inverse=True, return_counts=True)
    n_forward = np.bincount(inv, weights=forward, minlength=uniq.size)
    open_edges = int(np.sum(counts == 1))
    nonmanifold = int(np.sum(counts > 2))
    pair = counts == 2
    misoriented = int(np.sum(pair & (n_forward != 1)))
    return MeshReport(int(f.shape[0]), float(areas.sum()), signed_volume, lo, hi, degenerate, open_edges,
                      nonmanifold, misoriented)


def require_watertight(mesh: TriangleMesh, name: str) -> MeshReport:
    """The checks a hull must pass before particles are placed around it."""
    rep = inspect_mesh(mesh)
    probs = rep.problems()
    if probs:
        raise GeometryError(f"{name}: " + "; ".join(probs) + ". Repair the mesh (weld vertices, fill holes, "
                            "orient all facets outward) before using it as a closed hull.")
    return rep


def check_units(extent_m: float, expected_m: float, name: str) -> None:
    """Refuse a mesh whose size is off from the expected one by a units-like factor."""
    ratio = extent_m / expected_m
    for factor, unit in ((1000.0, "mm"), (100.0, "cm"), (0.001, "km")):
        if 0.3 * factor < ratio < 3.0 * factor:
            raise GeometryError(f"{name}: its length {extent_m:g} is {ratio:.0f}x the expected {expected_m:g} m; "
                                f"the file looks like it is in {unit}. Give the length to scale it to "
                                "(geometry.length, in metres).")
    if not 0.05 < ratio < 20.0:
        raise GeometryError(f"{name}: its length {extent_m:g} m does not fit the expected {expected_m:g} m "
                            f"(ratio {ratio:.3g}); check the units and the scale.")


#: a mesh with open edges is a hull only while its gaps are seams, not holes: the net vector
#: area of its facets (zero for a closed surface; minus the holes' area otherwise) at most this
#: fraction of its area (the KCS: 3.7e-5; one facet in 600 missing from a Wigley: 1.6e-3), and
#: the winding number still telling inside from outside on a probe grid over its box (at most
#: AMBIGUOUS_LIMIT of it with 0.25 < w < 0.75)
OPEN_AREA_LIMIT = 1e-4
AMBIGUOUS_LIMIT = 0.005


@dataclass(frozen=True)
class GapReport:
    """What an open hull mesh's gaps do to the generalised winding number on a probe grid over
    its box: the probes, how many are ambiguous, and the largest |w - round(w)|."""

    open_edges: int
    open_area: float  # |sum of the facets' vector areas| over their area
    probes: int
    ambiguous: int
    max_deviation: float

    def note(self, name: str) -> str:
        return (f"{name}: {self.open_edges} open edge(s) (unwelded seams or T-junctions between patches, net open "
                f"area {self.open_area:.1e} of the surface) left as they are; inside and outside come from the "
                f"generalised winding number, which the gaps move by at most {self.max_deviation:.3f} on a "
                f"{self.probes}-point probe grid ({self.ambiguous} ambiguous)")


def require_hull(mesh: TriangleMesh, name: str, probes_per_axis: int = 16) -> tuple[MeshReport, GapReport | None]:
    """The checks a hull must pass before particles are placed around it. A closed mesh passes
    as ``require_watertight``; a mesh whose only fault is open edges (a real CAD triangulation:
    patches meshed independently) passes too when the generalised winding number still
    classifies a probe grid over its box (at most AMBIGUOUS_LIMIT ambiguous), with a GapReport
    to warn with; anything else is refused."""
    rep = inspect_mesh(mesh)
    others = [p for p in rep.problems() if "open edge" not in p]
    if others or not rep.open_edges:
        return require_watertight(mesh, name), None
    axes = [np.linspace(a, b, probes_per_axis + 2)[1:-1] for a, b in zip(rep.bbox_lo, rep.bbox_hi)]
    pts = np.stack([g.ravel() for g in np.meshgrid(*axes, indexing="ij")], axis=1)
    w = winding_number(pts, mesh)
    open_area = float(np.linalg.norm(mesh.total_flux_vector())) / rep.area
    gaps = GapReport(rep.open_edges, open_area, len(pts), int(np.sum((w > 0.25) & (w < 0.75))),
                     float(np.max(np.abs(w - np.round(w)))))
    if gaps.ambiguous > AMBIGUOUS_LIMIT * len(pts) or open_area > OPEN_AREA_LIMIT or rep.signed_volume <= 0:
        raise GeometryError(f"{name}: {rep.open_edges} open edge(s), and the holes are too large to tell inside "
                            f"from outside (net open area {open_area:.1e} of the surface, at most {OPEN_AREA_LIMIT:g} "
                            f"admitted; {gaps.ambiguous} of {len(pts)} probe points with a winding number between "
                            f"0.25 and 0.75; signed volume {rep.signed_volume:.4g}). Close the holes (weld the "
                            "seams, fill the gaps) before using it as a hull.")
    return rep, gaps

