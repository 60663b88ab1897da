"""Truncated Gaussian kernel, support R = 3h (the INSEAN default; METHOD.md section 1.2).

    W(r) = C_d [exp(-q^2) - exp(-9)],  q = r/h <= 3
    F(r) = -W'(r)/r = 2 C_d exp(-q^2) / h^2

The ``exp(-9)`` shift makes W continuous at 3h; C_d normalises over the truncated ball.
Both depend on r^2 only, so the pair loop needs no square root.

``exp_neg`` replaces ``math.exp`` in the pair loop: without Intel SVML, LLVM cannot
vectorise a call to exp, and the whole loop stays scalar. The polynomial form below
(exp(-x/32) by a degree-8 polynomial centred on [-9/32, 0], then five squarings) is pure
arithmetic, so the loop vectorises; its relative error is below 4e-14 on [0, 9] (the
float64 rounding of the squarings), and arguments beyond the support are clipped to 9
(those pairs are masked anyway). Measured 2.5x faster pass 1 on the 3D lattice benchmark
than math.exp; the centred degree-8 form replaced a Taylor series of degree 11 (same error,
three fused multiply-adds fewer per pair).
"""

from __future__ import annotations

import math

import numpy as np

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


# exp(u - 9/64) on |u| <= 9/64: degree-8 Chebyshev interpolant in monomial form (u = y + 9/64)
_EXP_C = (0.8688150562628435, 0.8688150562628287, 0.43440752813144035, 0.14480250938707093,
          0.036200627339796836, 0.007240123729620072, 0.001206687683998065, 0.00017249598064704403,
          2.155903387849196e-05)


@device
def exp_neg(x):
    """exp(-x) for 0 <= x <= 9 (x is clipped to 9), vectorisable: exp(-x/32) by a degree-8
    polynomial centred on the interval (Estrin's scheme), then five squarings."""
    u = min(x, 9.0) * -0.03125 + 0.140625
    # Estrin's scheme: a dependency chain of depth 4 instead of Horner's 8 (3.5 % faster pass 1)
    u2 = u * u
    u4 = u2 * u2
    b0 = (_EXP_C[0] + _EXP_C[1] * u) + (_EXP_C[2] + _EXP_C[3] * u) * u2
    b1 = (_EXP_C[4] + _EXP_C[5] * u) + (_EXP_C[6] + _EXP_C[7] * u) * u2
    p = b0 + (b1 + _EXP_C[8] * u4) * u4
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


# float32 twins for the mixed-precision passes: every constant is a float32, so numba keeps
# the arithmetic in single precision (a float64 literal would promote the whole expression).
# exp(y - 9/16) on |y| <= 9/16, degree-7 Chebyshev interpolant in monomial form, then three
# squarings: float32 needs fewer digits than float64, and every squaring doubles the relative
# error, so a wider interval with fewer squarings is both shorter and more accurate in float32
# (1.4e-6 against 3.3e-6 for the float64 scheme evaluated in float32)
_EXP_C32 = tuple(np.float32(c) for c in (
    0.5697828236156187, 0.56978282417376, 0.28489152510701576, 0.09496382759031975,
    0.023739170900367795, 0.004747923381987976, 0.0008003519766307495, 0.00011417489829489167))
_NINE32, _SCALE32, _SHIFT32 = np.float32(9.0), np.float32(-0.125), np.float32(0.5625)


@device
def exp_neg32(x):
    """exp(-x) for 0 <= x <= 9 in float32 (x clipped to 9; relative error below 1.5e-6):
    exp(-x/8) by a degree-7 polynomial (Estrin's scheme), then three squarings."""
    c = _EXP_C32
    u = min(x, _NINE32) * _SCALE32 + _SHIFT32
    u2 = u * u
    u4 = u2 * u2
    b0 = (c[0] + c[1] * u) + (c[2] + c[3] * u) * u2
    b1 = (c[4] + c[5] * u) + (c[6] + c[7] * u) * u2
    p = b0 + b1 * u4
    p = p * p
    p = p * p
    return p * p


@device
def f32(r2, inv_h2, c2):
    """F in float32 from r2, 1/h^2 and c2 = 2 C / h^2 (all float32)."""
    return c2 * exp_neg32(r2 * inv_h2)
