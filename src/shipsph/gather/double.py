"""The two fluid passes in double precision: gathers over the pruned x-strips of the scan window.

Each particle writes only its own outputs (no pair symmetry, no atomics). The inner loop is
branch-free: pairs beyond the support (or j = i) are masked, not skipped. The pair physics is
``physics.pairs``, the per-particle totals ``physics.totals``; this module is the loop.

Each pass is compiled twice from one source: the plain loop, and a *blocking* variant for
pairs that cross a hull's centre-plane profile (``geometry.profile``, METHOD 2.4 R3 for half
hulls). ``gather.passes`` runs the variant only on the few particles that have a pair through
the profile (``gather.blocking``): the extra test in the inner loop would otherwise slow every
particle.

A blocked partner is not dropped: it becomes a *ghost* that keeps its place and volume (the
support stays closed, so B_i and the zeroth-order consistency of the pressure sum are those of
the unblocked particle) but carries particle i's own state, extrapolated hydrostatically as
the wall pressure of the normal-flux method is (seed eq. 10): p_g = p_i + rho_i g.r_ji,
rho_g = rho_i + rho_i g.r_ji / c0^2 (the linear EOS), and no density-diffusion flux; its
velocity is i's own mirrored in the plane, (u_i, -v_i, w_i), what i's image would have, so
that a particle moving onto the hull is compressed by its ghosts as by its image (with
u_g = u_i the ghost region gave no resistance to an approach: a negative stiffness that
blew up the Wigley's knife edges). Nothing of another particle then crosses the hull, and
still water stays exactly balanced. The profile's edge blends image and ghost over dx/2 (the
profile's ``weight``). Two alternatives measured worse (docs/design-notes.md): dropping the
pair leaves the support open along the keel's shadow, where the symmetric pressure sum pulls
the particle onto the hull; extrapolating with the particle's own density gradient renormalised
over the visible pairs, B_vis^-1, amplifies its noise where the visible support is thin and
blew up the Wigley at rest within 0.2 s.
"""

from __future__ import annotations

import numpy as np

from shipsph.backend import device, parallel, prange
from shipsph.geometry.profile import pair_block_weight
from shipsph.kernels import kernel_wf
from shipsph.neighbours.window import cell_window, strip_range
from shipsph.physics.pairs import gradient_terms, rate_terms
from shipsph.physics.params import ALPHA_HC0_RHO0, C0, DELTA_HC0, GX, GY, GZ, INV_H2, KC, KID, R2
from shipsph.physics.totals import store_fluid_rates, store_gradient


@device
def _pair(data, j, xi, yi, zi, kid, inv_h2, kc, r2max, blocking, mask, pframe):
    """The head both passes share for partner j: r_ji, |r_ji|^2, F_ij, whether the pair
    counts (inside the support, not i itself) and - when ``blocking``, a compile-time constant
    of the caller - how far it is blocked by the centre-plane profile (1: a ghost partner)."""
    dx = data[0, j] - xi
    dy = data[1, j] - yi
    dz = data[2, j] - zi
    r2 = dx * dx + dy * dy + dz * dz
    w, f = kernel_wf(kid, r2, inv_h2, kc)
    inside = r2 < r2max and r2 > 0.0
    hidden = 0.0
    if blocking and inside:
        hidden = pair_block_weight(xi, yi, zi, data[0, j], data[1, j], data[2, j], mask, pframe)
    return dx, dy, dz, r2, f, inside, hidden


def _make_gradients(blocking: bool):
    """Pass 1, compiled with or without the centre-plane test (a compile-time constant)."""

    @parallel
    def gradients(targets, data, vol, cell, start, shape, frame, prm, grad, lmin, bmat, mask, pframe):
        kid = int(prm[KID])
        inv_h2, kc, r2max = prm[INV_H2], prm[KC], prm[R2]
        gxx, gyy, gzz, inv_c02 = prm[GX], prm[GY], prm[GZ], 1.0 / (prm[C0] * prm[C0])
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
                        dx, dy, dz, r2, f, inside, hidden = _pair(data, j, xi, yi, zi, kid, inv_h2, kc, r2max,
                                                                  blocking, mask, pframe)
                        fv = f * vol[j] if inside else 0.0
                        drho = data[6, j] - rhoi
                        if blocking and hidden > 0.0:  # a ghost: i's density, hydrostatically extrapolated
                            ghost = rhoi * (gxx * dx + gyy * dy + gzz * dz) * inv_c02
                            drho = ghost if hidden >= 1.0 else (1.0 - hidden) * drho + hidden * ghost
                        txx, txy, txz, tyy, tyz, tzz, tgx, tgy, tgz = gradient_terms(fv, dx, dy, dz, drho)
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
        gxx, gyy, gzz = prm[GX], prm[GY], prm[GZ]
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
                        dx, dy, dz, r2, f, inside, hidden = _pair(data, j, xi, yi, zi, kid, inv_h2, kc, r2max,
                                                                  blocking, mask, pframe)
                        fv = f * vol[j] if inside else 0.0
                        inv_r2 = 1.0 / r2 if inside else 0.0
                        du, dv, dw = data[3, j] - ui, data[4, j] - vi, data[5, j] - wi
                        drho, psum = data[6, j] - rhoi, p[j] + pi_
                        gsx, gsy, gsz = gix + grad[0, j], giy + grad[1, j], giz + grad[2, j]
                        if blocking and hidden > 0.0:  # a ghost: i's state, hydrostatically extrapolated
                            ghost = pi_ + pi_ + rhoi * (gxx * dx + gyy * dy + gzz * dz)
                            if hidden >= 1.0:  # selected, not blended: blind to j's state bit for bit
                                du = dw = drho = gsx = gsy = gsz = 0.0
                                dv = -(vi + vi)
                                psum = ghost
                            else:
                                keep = 1.0 - hidden
                                du, dv, dw, drho = keep * du, keep * dv - hidden * (vi + vi), keep * dw, keep * drho
                                gsx, gsy, gsz = keep * gsx, keep * gsy, keep * gsz
                                psum = keep * psum + hidden * ghost
                        tdiv, tdd, tpx, tpy, tpz, tvx, tvy, tvz = rate_terms(
                            fv, inv_r2, dx, dy, dz, du, dv, dw, drho, gsx, gsy, gsz, psum)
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
