"""Linear equation of state p = c0^2 (rho - rho0) (METHOD.md 1.1) and hydrostatics."""

from __future__ import annotations

import numpy as np


def pressure_from_density(rho: np.ndarray, c0: float, rho0: float, out=None) -> np.ndarray:
    """p = c0^2 (rho - rho0) [Pa]."""
    out = np.subtract(rho, rho0, out=out)
    out *= c0 * c0
    return out


def hydrostatic_density(z: np.ndarray, z_fs: float, g: float, c0: float, rho0: float) -> np.ndarray:
    """rho = rho0 (1 + g (z_fs - z) / c0^2): exact hydrostatics for the linear EOS (METHOD 1.8)."""
    return rho0 * (1.0 + g * (z_fs - np.asarray(z)) / (c0 * c0))
