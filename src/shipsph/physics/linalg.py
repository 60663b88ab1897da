"""Closed-form symmetric 2x2 / 3x3 inverse and smallest eigenvalue (scalar, compiled)."""

from __future__ import annotations

import math

from shipsph.backend import device


@device
def sym_inverse_guarded(dim, bxx, bxy, bxz, byy, byz, bzz, det_min, lmin_min):
    """L = B^-1 for symmetric B, or the identity where B is ill-conditioned.

    In 2D the matrix lives in the x-z plane (y entries ignored, L_yy = 1).
    Returns (lxx, lxy, lxz, lyy, lyz, lzz, lambda_min).
    """
    if dim == 2:
        det = bxx * bzz - bxz * bxz
        tr = bxx + bzz
        disc = math.sqrt(max(0.25 * (bxx - bzz) ** 2 + bxz * bxz, 0.0))
        lmin = 0.5 * tr - disc
        if det < det_min or lmin < lmin_min:
            return 1.0, 0.0, 0.0, 1.0, 0.0, 1.0, lmin
        inv = 1.0 / det
        return bzz * inv, 0.0, -bxz * inv, 1.0, 0.0, bxx * inv, lmin
    # adjugate / determinant
    c_xx = byy * bzz - byz * byz
    c_xy = bxz * byz - bxy * bzz
    c_xz = bxy * byz - bxz * byy
    det = bxx * c_xx + bxy * c_xy + bxz * c_xz
    lmin = sym3_lambda_min(bxx, bxy, bxz, byy, byz, bzz)
    if det < det_min or lmin < lmin_min:
        return 1.0, 0.0, 0.0, 1.0, 0.0, 1.0, lmin
    inv = 1.0 / det
    c_yy = bxx * bzz - bxz * bxz
    c_yz = bxy * bxz - bxx * byz
    c_zz = bxx * byy - bxy * bxy
    return c_xx * inv, c_xy * inv, c_xz * inv, c_yy * inv, c_yz * inv, c_zz * inv, lmin


@device
def sym3_lambda_min(a11, a12, a13, a22, a23, a33):
    """Smallest eigenvalue of a symmetric 3x3 matrix (trigonometric method)."""
    p1 = a12 * a12 + a13 * a13 + a23 * a23
    q = (a11 + a22 + a33) / 3.0
    if p1 <= 1e-30 * (q * q + 1e-300):
        return min(a11, min(a22, a33))
    b11, b22, b33 = a11 - q, a22 - q, a33 - q
    p2 = b11 * b11 + b22 * b22 + b33 * b33 + 2.0 * p1
    p = math.sqrt(p2 / 6.0)
    detb = (
        b11 * (b22 * b33 - a23 * a23)
        - a12 * (a12 * b33 - a23 * a13)
        + a13 * (a12 * a23 - b22 * a13)
    )
    r = detb / (2.0 * p * p * p)
    r = min(1.0, max(-1.0, r))
    phi = math.acos(r) / 3.0
    return q + 2.0 * p * math.cos(phi + 2.0 * math.pi / 3.0)
