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


@device
def _rotate(c, s, a, b):
    return c * a - s * b, s * a + c * b


@device
def _jacobi_rotation(app, aqq, apq, arp, arq):
    """The Jacobi rotation that zeroes a_pq (Numerical Recipes 11.1), r the third index:
    (c, s) and the rotated a_pp, a_qq, a_rp, a_rq."""
    if apq == 0.0:
        return 1.0, 0.0, app, aqq, arp, arq
    theta = (aqq - app) / (apq + apq)
    t = 1.0 / (abs(theta) + math.sqrt(theta * theta + 1.0))
    if theta < 0.0:
        t = -t
    c = 1.0 / math.sqrt(t * t + 1.0)
    s = t * c
    arp, arq = _rotate(c, s, arp, arq)
    return c, s, app - t * apq, aqq + t * apq, arp, arq


@device
def sym3_add_outer(axx, axy, axz, ayy, ayz, azz, x, y, z, w):
    """The symmetric 3x3 (axx, axy, axz, ayy, ayz, azz) plus w (x, y, z)(x, y, z)^T."""
    return (axx + x * x * w, axy + x * y * w, axz + x * z * w,
            ayy + y * y * w, ayz + y * z * w, azz + z * z * w)


@device
def sym3_spectral_filter(a00, a01, a02, a11, a12, a22, vx, vy, vz, r0, r1):
    """sum_a s(lambda_a / lambda_max) (e_a.v) e_a for the symmetric positive semi-definite A:
    v kept along A's strong eigendirections and dropped along its weak ones, s the smoothstep
    from 0 at r0 to 1 at r1. Cyclic Jacobi (eight sweeps reach round-off on a 3x3); exact on a
    rank-one A (v along its range is returned as it is, to round-off)."""
    v00 = v11 = v22 = 1.0
    v01 = v02 = v10 = v12 = v20 = v21 = 0.0
    scale = abs(a00) + abs(a11) + abs(a22)
    if scale <= 0.0:
        return 0.0, 0.0, 0.0
    for _ in range(8):
        if abs(a01) + abs(a02) + abs(a12) <= 1e-15 * scale:
            break
        # (p, q) = (0, 1), r = 2
        c, s, a00, a11, a02, a12 = _jacobi_rotation(a00, a11, a01, a02, a12)
        a01 = 0.0
        v00, v01 = _rotate(c, s, v00, v01)
        v10, v11 = _rotate(c, s, v10, v11)
        v20, v21 = _rotate(c, s, v20, v21)
        # (0, 2), r = 1
        c, s, a00, a22, a01, a12 = _jacobi_rotation(a00, a22, a02, a01, a12)
        a02 = 0.0
        v00, v02 = _rotate(c, s, v00, v02)
        v10, v12 = _rotate(c, s, v10, v12)
        v20, v22 = _rotate(c, s, v20, v22)
        # (1, 2), r = 0
        c, s, a11, a22, a01, a02 = _jacobi_rotation(a11, a22, a12, a01, a02)
        a12 = 0.0
        v01, v02 = _rotate(c, s, v01, v02)
        v11, v12 = _rotate(c, s, v11, v12)
        v21, v22 = _rotate(c, s, v21, v22)
    lmax = max(a00, max(a11, a22))
    ox = oy = oz = 0.0
    for col in range(3):
        if col == 0:
            lam, ex, ey, ez = a00, v00, v10, v20
        elif col == 1:
            lam, ex, ey, ez = a11, v01, v11, v21
        else:
            lam, ex, ey, ez = a22, v02, v12, v22
        x = min(1.0, max(0.0, (lam / lmax - r0) / (r1 - r0)))
        w = x * x * (3.0 - 2.0 * x) * (ex * vx + ey * vy + ez * vz)
        ox += w * ex
        oy += w * ey
        oz += w * ez
    return ox, oy, oz
