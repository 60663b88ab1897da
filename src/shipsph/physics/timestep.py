"""Adaptive time step (METHOD.md 1.7).

    dt = min( CFL h/c0,  0.25 min_i sqrt(h/|a_i|),  0.125 h^2/nu )

with h the Gaussian-equivalent smoothing length (R/3) and nu = alpha h c0 / (2 (d+2))
the equivalent viscosity of the artificial term.
"""

from __future__ import annotations

import math

import numpy as np


def time_step(h_ref: float, c0: float, cfl: float, alpha: float, dim: int, accel: np.ndarray | None) -> float:
    """accel: (3, n) accelerations [m/s^2] of the current state, or None."""
    dt = cfl * h_ref / c0
    if accel is not None and accel.size:
        a_max = float(np.sqrt(np.max(np.einsum("kn,kn->n", accel, accel))))
        if a_max > 0.0:
            dt = min(dt, 0.25 * math.sqrt(h_ref / a_max))
    if alpha > 0.0:
        nu = alpha * h_ref * c0 / (2.0 * (dim + 2))
        dt = min(dt, 0.125 * h_ref * h_ref / nu)
    return dt
