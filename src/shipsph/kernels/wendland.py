"""Wendland C2 kernel, support R = 2h (METHOD.md section 1.2).

    W(r) = a_d (1 - q/2)^4 (2q + 1),   F(r) = 5 a_d (1 - q/2)^3 / h^2,   q = r/h <= 2
    a_2 = 7 / (4 pi h^2),  a_3 = 21 / (16 pi h^3)
"""

from __future__ import annotations

import math

import numpy as np

from shipsph.backend import device

SUPPORT = 2.0


def normalisation(h: float, dim: int) -> float:
    if dim == 2:
        return 7.0 / (4.0 * math.pi * h * h)
    if dim == 3:
        return 21.0 / (16.0 * math.pi * h**3)
    raise ValueError(f"dimension must be 2 or 3, got {dim}")


@device
def w_f(r2, inv_h2, c):
    q = math.sqrt(r2 * inv_h2)
    t = max(1.0 - 0.5 * q, 0.0)
    t3 = t * t * t
    return c * t3 * t * (2.0 * q + 1.0), 5.0 * c * t3 * inv_h2


_ONE32, _HALF32 = np.float32(1.0), np.float32(0.5)
_ZERO32 = np.float32(0.0)


@device
def f32(r2, inv_h2, c5):
    """F in float32 from r2, 1/h^2 and c5 = 5 C / h^2 (all float32)."""
    q = math.sqrt(r2 * inv_h2)
    t = max(_ONE32 - _HALF32 * q, _ZERO32)
    return c5 * t * t * t
