"""Cartesian particle lattices."""

from __future__ import annotations

import numpy as np


def lattice_box(lo, hi, dx: float, dim: int) -> np.ndarray:
    """Points of spacing dx filling [lo, hi], the first/last layers dx/2 inside each face.

    Returns (n, 3); in 2D the y coordinate is 0 (the x-z plane).
    """
    lo = np.asarray(lo, dtype=float)
    hi = np.asarray(hi, dtype=float)
    axes = []
    for a in range(3):
        if dim == 2 and a == 1:
            axes.append(np.zeros(1))
            continue
        n = int(np.floor((hi[a] - lo[a]) / dx + 1e-9))
        axes.append(lo[a] + dx * (np.arange(n) + 0.5))
    g = np.meshgrid(*axes, indexing="ij")
    return np.stack([c.ravel() for c in g], axis=1)
