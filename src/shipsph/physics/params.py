"""Scheme parameters and their packing into the float64 array the loops receive.

Parameters travel as an argument (never as closure constants numba would freeze), so
one compiled loop serves every case (ARCHITECTURE.md section 3).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from shipsph.kernels import Kernel

# indices into the packed parameter array
KID, INV_H2, KC, R2, DIM, RHO0, C0, DELTA_HC0, ALPHA_HC0_RHO0, GX, GY, GZ, DET_MIN, LMIN_MIN, F_SCALE = range(15)
N_PARAMS = 15


@dataclass(frozen=True)
class SchemeParams:
    """delta-SPH coefficients.

    rho0 [kg/m^3]; c0 [m/s]; delta, alpha dimensionless (METHOD.md 0.2: 0.1, 0.02);
    gravity (3,) [m/s^2]; det_min and lmin_min guard the renormalisation matrix
    (METHOD.md 1.3).
    """

    kernel: Kernel
    rho0: float
    c0: float
    delta: float = 0.1
    alpha: float = 0.02
    gravity: tuple = (0.0, 0.0, -9.81)
    det_min: float | None = None
    lmin_min: float = 0.05

    @property
    def dim(self) -> int:
        return self.kernel.dim


def pack_params(sp: SchemeParams, gravity=None) -> np.ndarray:
    """The packed array; ``gravity`` overrides sp.gravity (start-up ramp)."""
    k = sp.kernel
    g = sp.gravity if gravity is None else gravity
    det_min = sp.det_min if sp.det_min is not None else (1e-3 if k.dim == 2 else 1e-4)
    a = np.zeros(N_PARAMS)
    a[KID] = k.kid
    a[INV_H2] = k.inv_h2
    a[KC] = k.c
    a[R2] = k.radius**2
    a[DIM] = k.dim
    a[RHO0] = sp.rho0
    a[C0] = sp.c0
    a[DELTA_HC0] = sp.delta * k.h_ref * sp.c0
    a[ALPHA_HC0_RHO0] = sp.alpha * k.h_ref * sp.c0 * sp.rho0
    a[GX], a[GY], a[GZ] = g
    a[DET_MIN] = det_min
    a[LMIN_MIN] = sp.lmin_min
    a[F_SCALE] = k.f_scale
    return a
