"""The two fluid passes in double precision: gathers over the pruned x-strips of the scan window.

Each particle writes only its own outputs (no pair symmetry, no atomics). The inner loop is
branch-free: pairs beyond the support (or j = i) are masked, not skipped. The pair physics is
``physics.pairs``, the per-particle totals ``physics.totals``; this module is the loop.

Each pass is compiled twice from one source: the plain loop, and a *blocking* variant that
also drops pairs crossing a hull's centre-plane profile (``geometry.profile``, METHOD 2.4
R3 for half hulls). ``gather.passes`` runs the variant on the few particles flagged near the
profile only: the extra test in the inner loop would otherwise slow every particle.
"""

from __future__ import annotations

import numpy as np

from shipsph.backend import device, parallel, prange
from shipsph.geometry.profile import pair_blocked
from shipsph.kernels import kernel_wf
from shipsph.neighbours.window import cell_window, strip_range
from shipsph.physics.pairs import gradient_terms, rate_terms
from shipsph.physics.params import ALPHA_HC0_RHO0, DELTA_HC0, INV_H2, KC, KID, R2
from shipsph.physics.totals import store_fluid_rates, store_gradient


@device
def _pair(data, j, xi, yi, zi, kid, inv_h2, kc, r2max, blocking, mask, pframe):
    """The head both passes share for partner j: r_ji, |r_ji|^2, F_ij and whether the pair
    counts (inside the support, not i itself, and - when ``blocking``, a compile-time constant
    of the caller - not through the centre-plane profile)."""
    dx = data[0, j] - xi
    dy = data[1, j] - yi
    dz = data[2, j] - zi
    r2 = dx * dx + dy * dy + dz * dz
    w, f = kernel_wf(kid, r2, inv_h2, kc)
    inside = r2 < r2max and r2 > 0.0
    if blocking:
        inside = inside and not pair_blocked(xi, yi, zi, data[0, j], data[1, j], data[2, j], mask, pframe)
    return dx, dy, dz, r2, f, inside


def _make_gradients(blocking: bool):
    """Pass 1, compiled with or without the centre-plane test (a compile-time constant)."""

    @parallel
    def gradients(targets, data, vol, cell, start, shape, frame, prm, grad, lmin, bmat, mask, pframe):
        kid = int(prm[KID])
        inv_h2, kc, r2max = prm[INV_H2], prm[KC], prm[R2]
        nx, ny = shape[0], shape[1]
        for t in prange(targets.size):
            i = targets[t]
            xi, yi, zi, rhoi = data[0, i], data[1, i], data[2, i], data[6, i]
            x0, x1, y0, y1, z0, z1 = cell_window(cell[i], shape)
            bxx = bxy = bxz = byy = byz = bzz = 0.0
            gx = gy = gz = 0.0
            for jz in range(z0, z1):
                for jy in range(y0, y1):
                    a, b = strip_range(xi, yi, zi, jy, jz, x0, x1, frame, start, nx, ny)
                    for j in range(np.uint64(a), np.uint64(b)):
                        dx, dy, dz, r2, f, inside = _pair(data, j, xi, yi, zi, kid, inv_h2, kc, r2max,
                                                          blocking, mask, pframe)
                        fv = f * vol[j] if inside else 0.0
                        txx, txy, txz, tyy, tyz, tzz, tgx, tgy, tgz = gradient_terms(fv, dx, dy, dz, data[6, j] - rhoi)
                        bxx += txx
                        bxy += txy
                        bxz += txz
                        byy += tyy
                        byz += tyz
                        bzz += tzz
                        gx += tgx
                        gy += tgy
                        gz += tgz
            store_gradient(i, prm, bxx, bxy, bxz, byy, byz, bzz, gx, gy, gz, grad, lmin, bmat)

    return gradients


def _make_fluid_rates(blocking: bool):
    """Pass 2, compiled with or without the centre-plane test (a compile-time constant)."""

    @parallel
    def fluid_rates(targets, data, vol, p, grad, cell, start, shape, frame, prm, drho_out, gradp, visc, mask, pframe):
        kid = int(prm[KID])
        inv_h2, kc, r2max = prm[INV_H2], prm[KC], prm[R2]
        dhc0, ahc0r0 = prm[DELTA_HC0], prm[ALPHA_HC0_RHO0]
        nx, ny = shape[0], shape[1]
        for t in prange(targets.size):
            i = targets[t]
            xi, yi, zi = data[0, i], data[1, i], data[2, i]
            ui, vi, wi, rhoi = data[3, i], data[4, i], data[5, i], data[6, i]
            pi_ = p[i]
            gix, giy, giz = grad[0, i], grad[1, i], grad[2, i]
            x0, x1, y0, y1, z0, z1 = cell_window(cell[i], shape)
            div = dd = 0.0
            px = py = pz = 0.0
            vx = vy = vz = 0.0
            for jz in range(z0, z1):
                for jy in range(y0, y1):
                    a, b = strip_range(xi, yi, zi, jy, jz, x0, x1, frame, start, nx, ny)
                    for j in range(np.uint64(a), np.uint64(b)):
                        dx, dy, dz, r2, f, inside = _pair(data, j, xi, yi, zi, kid, inv_h2, kc, r2max,
                                                          blocking, mask, pframe)
                        fv = f * vol[j] if inside else 0.0
                        inv_r2 = 1.0 / r2 if inside else 0.0
                        tdiv, tdd, tpx, tpy, tpz, tvx, tvy, tvz = rate_terms(
                            fv, inv_r2, dx, dy, dz, data[3, j] - ui, data[4, j] - vi, data[5, j] - wi,
                            data[6, j] - rhoi, gix + grad[0, j], giy + grad[1, j], giz + grad[2, j], p[j] + pi_)
                        div += tdiv
                        dd += tdd
                        px += tpx
                        py += tpy
                        pz += tpz
                        vx += tvx
                        vy += tvy
                        vz += tvz
            store_fluid_rates(i, rhoi, div, dd, px, py, pz, vx, vy, vz, dhc0, ahc0r0, drho_out, gradp, visc)

    return fluid_rates


GRADIENTS = {False: _make_gradients(False), True: _make_gradients(True)}
FLUID_RATES = {False: _make_fluid_rates(False), True: _make_fluid_rates(True)}
