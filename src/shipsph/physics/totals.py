"""What each gather pass writes for particle i from its float64 totals (METHOD.md 1.3-1.5):
one source for the double loops (``gather.double``) and the mixed ones (``gather.mixed``)."""

from __future__ import annotations

from shipsph.backend import device
from shipsph.physics.linalg import sym_inverse_guarded
from shipsph.physics.params import DET_MIN, DIM, LMIN_MIN


@device
def store_gradient(i, prm, bxx, bxy, bxz, byy, byz, bzz, gx, gy, gz, grad, lmin, bmat):
    """Pass 1: L_i = B_i^-1 (guarded), <grad rho>^L_i = L_i g_i, lambda_min; the raw B into
    ``bmat`` when it has columns (diagnostics, tests)."""
    lxx, lxy, lxz, lyy, lyz, lzz, lm = sym_inverse_guarded(
        int(prm[DIM]), bxx, bxy, bxz, byy, byz, bzz, prm[DET_MIN], prm[LMIN_MIN]
    )
    grad[0, i] = lxx * gx + lxy * gy + lxz * gz
    grad[1, i] = lxy * gx + lyy * gy + lyz * gz
    grad[2, i] = lxz * gx + lyz * gy + lzz * gz
    lmin[i] = lm
    if bmat.shape[1] > 0:
        bmat[0, i], bmat[1, i], bmat[2, i] = bxx, bxy, bxz
        bmat[3, i], bmat[4, i], bmat[5, i] = byy, byz, bzz


@device
def store_fluid_rates(i, rhoi, div, dd, px, py, pz, vx, vy, vz, dhc0, ahc0r0, drho_out, gradp, visc):
    """Pass 2: drho_i = -rho_i div + delta h c0 D_i, the pressure sum, and the viscous
    acceleration (alpha h c0 rho0 / rho_i) sum pi_ij F_ij V_j r_ji."""
    drho_out[i] = -rhoi * div + dhc0 * dd
    gradp[0, i] = px
    gradp[1, i] = py
    gradp[2, i] = pz
    s = ahc0r0 / rhoi
    visc[0, i] = s * vx
    visc[1, i] = s * vy
    visc[2, i] = s * vz
