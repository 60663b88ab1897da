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
from shipsph.geometry.offsets import hull_offsets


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


#: stations, as fractions of the hull's length in from either end, where the two ends' widest
#: half-breadths are compared; the bow is the finer end at all of them
BOW_STATIONS = (0.02, 0.05, 0.1)


def bow_direction(mesh: TriangleMesh, name: str = "hull") -> tuple[int, str]:
    """Which end of ``mesh`` is the bow: -1 (at -x, shipsph's convention) or +1, and why. A
    stern ends in a full section (a transom, the counter over the propeller) and a bow tapers to
    its stem, flare and bulb included: the bow is the end whose sections' widest half-breadth
    (over the hull's whole height) is smaller at every station of BOW_STATIONS. The waterline
    alone does not tell: a bulb is wide there and a stern's skeg narrow (the KCS at 285 mm).
    Measured: DTMB 5415 (bow at +x in its file) 0.24-0.70 of the stern's, the KCS (bow at -x)
    0.22-0.76. A fore-aft symmetric hull (the Wigley: within 20 % everywhere) keeps -x; one
    that says neither raises, naming the key that decides."""
    top = float(mesh.bounds[1][2])
    off = hull_offsets(mesh.translated([0.0, 0.0, -top - 1e-9 * max(abs(top), 1.0)]), nx=801, nz=41)
    b = off.f.max(axis=1)
    x0, x1 = off.x[0], off.x[-1]
    lo_end = np.interp([x0 + f * (x1 - x0) for f in BOW_STATIONS], off.x, b)
    hi_end = np.interp([x1 - f * (x1 - x0) for f in BOW_STATIONS], off.x, b)
    if not (lo_end.max() > 0 and hi_end.max() > 0):
        raise GeometryError(f"{name}: no sections near its ends; cannot tell the bow from the stern (set geometry.bow).")
    ratio = (hi_end + 1e-12 * b.max()) / (lo_end + 1e-12 * b.max())
    where = ", ".join(f"{f:.0%}" for f in BOW_STATIONS)
    if np.all((ratio > 0.8) & (ratio < 1.25)):
        return -1, f"fore-aft symmetric (widest half-breadths within 20 % at {where} from either end): bow at -x"
    if np.all(ratio < 1.0):
        return 1, (f"the +x end is the finer ({', '.join(f'{r:.2f}' for r in ratio)} of the -x end's widest "
                   f"half-breadth at {where} in from each end): bow at +x")
    if np.all(ratio > 1.0):
        return -1, (f"the -x end is the finer ({', '.join(f'{1 / r:.2f}' for r in ratio)} of the +x end's widest "
                    f"half-breadth at {where} in from each end): bow at -x")
    raise GeometryError(f"{name}: its ends do not tell the bow from the stern (widest half-breadths +x/-x "
                        f"{', '.join(f'{r:.2f}' for r in ratio)} at {where} in from each end); set geometry.bow "
                        "= '-x' or '+x'.")
