"""Truncated Gaussian kernel, support R = 3h (the INSEAN default; METHOD.md section 1.2).

    W(r) = C_d [exp(-q^2) - exp(-9)],  q = r/h <= 3
    F(r) = -W'(r)/r = 2 C_d exp(-q^2) / h^2

The ``exp(-9)`` shift makes W continuous at 3h; C_d normalises over the truncated ball.
Both depend on r^2 only, so the pair loop needs no square root.

``exp_neg`` replaces ``math.exp`` in the pair loop: without Intel SVML, LLVM cannot
vectorise a call to exp, and the whole loop stays scalar. The polynomial form below
(Taylor series of exp(-x/32) to degree 11, then five squarings) is pure arithmetic, so
the loop vectorises; its relative error is below 3e-14 on [0, 9], and arguments beyond
the support are clipped to 9 (those pairs are masked anyway). Measured 2.5x faster
pass 1 on the 3D lattice benchmark.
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
def exp_neg(x):
    """exp(-x) for 0 <= x <= 9 (x is clipped to 9), vectorisable."""
    y = -min(x, 9.0) * 0.03125
    p = 1.0 / 39916800.0
    p = p * y + 1.0 / 3628800.0
    p = p * y + 1.0 / 362880.0
    p = p * y + 1.0 / 40320.0
    p = p * y + 1.0 / 5040.0
    p = p * y + 1.0 / 720.0
    p = p * y + 1.0 / 120.0
    p = p * y + 1.0 / 24.0
    p = p * y + 1.0 / 6.0
    p = p * y + 0.5
    p = p * y + 1.0
    p = p * y + 1.0
    p = p * p
    p = p * p
    p = p * p
    p = p * p
    return p * p


@device
def w_f(r2, inv_h2, c):
    """(W, F) at squared distance r2; beyond the support the caller masks (r2 < R^2)."""
    e = exp_neg(r2 * inv_h2)
    return c * (e - E9), 2.0 * c * e * inv_h2
