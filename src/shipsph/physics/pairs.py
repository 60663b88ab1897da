"""What one fluid pair adds to particle i's sums (METHOD.md 1.3-1.5): the one source of the
pair physics for every loop that walks neighbours (``shipsph.gather``: the double and the
mixed-precision strip loops today, a pair list or a GPU thread tomorrow).

Each function takes the pair's geometry and differences and returns the terms the caller adds
into its accumulators; the caller owns the loop, the masking (``fv`` = F_ij V_j, zero for a
pair outside the support or i itself) and the precision: the functions are written without
literal constants so that float32 arguments keep float32 arithmetic (a float64 literal would
promote the whole expression; ``d + d`` is the exact ``2 d`` in either precision).
Sign convention (METHOD.md 0.1): r_ji = r_j - r_i = (dx, dy, dz), grad_i W_ij = F_ij r_ji.
"""

from __future__ import annotations

from shipsph.backend import device


@device
def gradient_terms(fv, dx, dy, dz, drho):
    """Pass 1: the pair's terms of B_i = sum_j F_ij V_j r_ji (x) r_ji (xx, xy, xz, yy, yz, zz)
    and of sum_j (rho_j - rho_i) F_ij V_j r_ji; ``drho`` = rho_j - rho_i."""
    g = drho * fv
    return (fv * dx * dx, fv * dx * dy, fv * dx * dz, fv * dy * dy, fv * dy * dz, fv * dz * dz,
            g * dx, g * dy, g * dz)


@device
def rate_terms(fv, inv_r2, dx, dy, dz, du, dv, dw, drho, gsx, gsy, gsz, psum):
    """Pass 2: the pair's terms of

        div   sum_j (u_j - u_i).r_ji F_ij V_j
        D     sum_j [2 (rho_j - rho_i) - (grad_i + grad_j).r_ji] F_ij V_j     (the delta term)
        p     sum_j (p_j + p_i) F_ij V_j r_ji                                 (3 components)
        visc  sum_j pi_ij F_ij V_j r_ji,  pi_ij = (u_j - u_i).r_ji / |r_ji|^2  (3 components)

    from (du, dv, dw) = u_j - u_i, ``drho`` = rho_j - rho_i, (gsx, gsy, gsz) = grad_i + grad_j,
    ``psum`` = p_j + p_i and ``inv_r2`` = 1 / |r_ji|^2 (zero where ``fv`` is masked)."""
    ur = du * dx + dv * dy + dw * dz
    d = (drho + drho - (gsx * dx + gsy * dy + gsz * dz)) * fv
    ps = psum * fv
    pv = ur * inv_r2 * fv
    return ur * fv, d, ps * dx, ps * dy, ps * dz, pv * dx, pv * dy, pv * dz
