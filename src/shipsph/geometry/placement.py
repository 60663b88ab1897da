"""Placing a hull in a towing tank: scale to a length, set the draft, put it in the water.

Conventions: x along the ship (towards the bow or stern as the file has it), z up, the
still-water level at z = ``waterline_z`` in the tank frame. The draft is measured from
the keel baseline (the lowest point of the hull unless a baseline is given: the DTMB 5415
sonar dome hangs 3 m below its baseline).
"""

from __future__ import annotations

import numpy as np

from shipsph.geometry.errors import GeometryError
from shipsph.geometry.mesh import TriangleMesh


def scale_to_length(mesh: TriangleMesh, length: float, current_length: float | None = None) -> TriangleMesh:
    """Scale uniformly so that ``current_length`` (default: the x extent) becomes ``length``."""
    lo, hi = mesh.bounds
    cur = float(hi[0] - lo[0]) if current_length is None else float(current_length)
    if cur <= 0:
        raise GeometryError("the hull has no extent along x; cannot scale it to a length.")
    return mesh.scaled(length / cur)


def place_hull(mesh: TriangleMesh, draft: float, waterline_z: float, x_centre: float, baseline: float | None = None,
               name: str = "hull", submerged: bool = False) -> TriangleMesh:
    """Translate so that the baseline sits ``draft`` below ``waterline_z`` and the hull's x
    extent is centred on ``x_centre``; y is left alone (the centre plane stays y = 0).
    A draft beyond the body's height is refused unless ``submerged``."""
    lo, hi = mesh.bounds
    base = float(lo[2]) if baseline is None else float(baseline)
    if draft <= 0:
        raise GeometryError(f"{name}: draft {draft} m must be positive.")
    if draft >= hi[2] - base and not submerged:
        raise GeometryError(f"{name}: draft {draft:g} m puts the whole hull (height {hi[2] - base:g} m above the "
                            "baseline) under water; it needs freeboard above the waterline (or geometry.submerged = true).")
    return mesh.translated([x_centre - 0.5 * (lo[0] + hi[0]), 0.0, waterline_z - draft - base])


def require_inside_tank(mesh: TriangleMesh, lo, hi, name: str = "hull", clearance: float = 0.0) -> None:
    """The hull must lie inside the tank box [lo, hi] (in x and y; z may rise above the walls)."""
    mlo, mhi = mesh.bounds
    lo, hi = np.asarray(lo, dtype=float), np.asarray(hi, dtype=float)
    bad = []
    for a, axis in ((0, "x"), (1, "y")):
        if mlo[a] < lo[a] + clearance or mhi[a] > hi[a] - clearance:
            bad.append(f"{axis} {mlo[a]:.4g} ... {mhi[a]:.4g} m vs the tank {lo[a]:.4g} ... {hi[a]:.4g} m")
    if mlo[2] < lo[2] + clearance:
        bad.append(f"keel z = {mlo[2]:.4g} m below the tank bottom {lo[2]:.4g} m (+ {clearance:g} m clearance)")
    if bad:
        raise GeometryError(f"{name} does not fit in the tank: " + "; ".join(bad) + ". Enlarge the tank or "
                            "move/scale the hull.")


