"""Truncated Gaussian kernel, support R = 3h (the INSEAN default; METHOD.md section 1.2).

    W(r) = C_d [exp(-q^2) - exp(-9)],  q = r/h <= 3
    F(r) = -W'(r)/r = 2 C_d exp(-q^2) / h^2

The ``exp(-9)`` shift makes W continuous at 3h; C_d normalises over the truncated ball.
Both depend on r^2 only, so the pair loop needs no square root.
"""

from __future__ import annotations

import math

from shipsph.backend import device

SUPPORT = 3.0  # R / h
E9 = math.exp(-9.0)


def normalisation(h: float, dim: int) -> float:
    """Exact C_d for the kernel truncated at 3h (METHOD.md 1.2, checked to 1e-12)."""
    if dim == 2:
        return 1.0 / (math.pi * h * h * (1.0 - 10.0 * E9))
    if dim == 3:
        return 1.0 / (math.pi**1.5 * h**3 * (math.erf(3.0) - 42.0 / math.sqrt(math.pi) * E9))
    raise ValueError(f"dimension must be 2 or 3, got {dim}")


@device
def w_f(r2, inv_h2, c):
    """(W, F) at squared distance r2; zero beyond the support (caller masks r2 < R^2)."""
    e = math.exp(-r2 * inv_h2)
    return c * (e - E9), 2.0 * c * e * inv_h2
