"""The two gather passes of one RK stage (METHOD.md 1.3-1.5).

Pass 1 (``compute_gradients``): renormalisation matrix B_i, its guarded inverse L_i and
the renormalised density gradient <grad rho>^L_i = L_i sum_j (rho_j - rho_i) F_ij V_j r_ji.

Pass 2 (``compute_fluid_rates``): the particle-particle part of
    continuity   drho_i = -rho_i sum_j (u_j - u_i).r_ji F_ij V_j + delta h c0 D_i
                 D_i    = sum_j [2 (rho_j - rho_i) - (grad_i + grad_j).r_ji] F_ij V_j
    momentum     gradp_i = sum_j (p_j + p_i) F_ij V_j r_ji
    viscosity    visc_i = (alpha h c0 rho0 / rho_i) sum_j pi_ij F_ij V_j r_ji,
                 pi_ij = (u_j - u_i).r_ji / |r_ji|^2
Wall (boundary-integral) terms are added by ``shipsph.boundaries``; ``finish_rates``
combines everything into d(x, u, rho)/dt.

Both passes are gathers over the x-strips of neighbour cells, each strip cut to the cells
whose box comes within the pruning radius (``neighbours.window.pruned_strip``): each
particle writes only its own outputs (no pair symmetry, no atomics). The inner loop is
branch-free: pairs beyond the support (or j = i) are masked, not skipped.

Each pass is compiled twice from one source: the plain loop, and a *blocking* variant that
also drops pairs crossing a hull's centre-plane profile (``geometry.profile``, METHOD 2.4
R3 for half hulls). The model runs the variant on the few particles flagged near the
profile only: the extra test in the inner loop would otherwise slow every particle.
Sign convention (METHOD.md 0.1): r_ji = r_j - r_i, grad_i W_ij = F_ij r_ji, F >= 0.
"""

from __future__ import annotations

import numpy as np

from shipsph.geometry.profile import CentrePlaneProfile, pair_blocked
from shipsph.neighbours.window import cell_window, strip_range
from shipsph.backend import device, parallel, prange
from shipsph.kernels import kernel_wf
from shipsph.physics.mixed import compute_fluid_rates_mixed, compute_gradients_mixed
from shipsph.physics.totals import store_fluid_rates, store_gradient
from shipsph.physics.params import (
    ALPHA_HC0_RHO0,
    DELTA_HC0,
    INV_H2,
    KC,
    KID,
    R2,
)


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
                        bxx += fv * dx * dx
                        bxy += fv * dx * dy
                        bxz += fv * dx * dz
                        byy += fv * dy * dy
                        byz += fv * dy * dz
                        bzz += fv * dz * dz
                        drho = (data[6, j] - rhoi) * fv
                        gx += drho * dx
                        gy += drho * dy
                        gz += drho * dz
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
                        du = data[3, j] - ui
                        dv = data[4, j] - vi
                        dw = data[5, j] - wi
                        ur = du * dx + dv * dy + dw * dz
                        div += ur * fv
                        dd += (
                            2.0 * (data[6, j] - rhoi)
                            - ((gix + grad[0, j]) * dx + (giy + grad[1, j]) * dy + (giz + grad[2, j]) * dz)
                        ) * fv
                        ps = (p[j] + pi_) * fv
                        px += ps * dx
                        py += ps * dy
                        pz += ps * dz
                        pv = ur * inv_r2 * fv
                        vx += pv * dx
                        vy += pv * dy
                        vz += pv * dz
            store_fluid_rates(i, rhoi, div, dd, px, py, pz, vx, vy, vz, dhc0, ahc0r0, drho_out, gradp, visc)

    return fluid_rates


_GRADIENTS = {False: _make_gradients(False), True: _make_gradients(True)}
_FLUID_RATES = {False: _make_fluid_rates(False), True: _make_fluid_rates(True)}
_NO_MATRIX = np.zeros((6, 0))
_NO_PROFILE = CentrePlaneProfile.none()


def _variants(data, targets, profile):
    """(blocking, targets, profile) for each compiled variant to run: the plain loop for
    every target, or, with a profile, the plain loop away from it and the blocking one near it."""
    if profile is None or profile.empty:
        return [(False, targets, _NO_PROFILE)]
    plain, near = profile.split(data, targets)
    return [(False, plain, _NO_PROFILE), (True, near, profile)]


def scan_frame(cells, prm, moved: float | None = None) -> np.ndarray:
    """The pruning frame of the fluid passes: pairs within the kernel support R, with the
    particles ``moved`` at most this far since the cell list was built (None: the skin bound)."""
    return cells.grid.scan_frame(float(np.sqrt(prm[R2])), moved)



def target_indices(n: int, targets=None) -> np.ndarray:
    """The particles a pass computes: ``targets`` (int64 indices) or the first ``n``.
    Ghosts (mirror images, later MPI halos) sit among the sorted particles as neighbours
    only and are left out of ``targets``."""
    return np.arange(n, dtype=np.int64) if targets is None else targets


def compute_gradients(data, vol, cells, prm, grad, lmin, n=None, bmat=None, targets=None, profile=None,
                      moved=None, mixed=None) -> None:
    """Pass 1 for ``targets`` (default: the first ``n`` particles, all by default).

    data: (>=7, N) block (x, y, z, u, v, w, rho); vol: (N,) volumes m/rho [m^d];
    cells: CellList of the sorted particles; grad (3, N) and lmin (N,) are written, and
    the raw matrix B (6, N) into ``bmat`` when given. ``profile``: a CentrePlaneProfile
    whose crossing pairs are dropped (the blocking variant), None for the plain loop.
    ``moved``: the largest displacement of any particle since ``cells`` was built (the
    model measures it each stage; None assumes the skin bound, always safe).
    ``mixed``: the float32 block of ``physics.mixed.pack_mixed`` to run the plain loop in
    mixed precision (None: double); the blocking variant always runs in double.
    """
    n = data.shape[1] if n is None else n
    bmat = _NO_MATRIX if bmat is None else bmat
    frame = scan_frame(cells, prm, moved)
    for blocking, tg, pr in _variants(data, target_indices(n, targets), profile):
        if mixed is not None and not blocking:
            compute_gradients_mixed(data, mixed, cells, prm, grad, lmin, tg, bmat=bmat, moved=moved)
            continue
        _GRADIENTS[blocking](tg, data, vol, cells.cell, cells.start, cells.grid.shape_array, frame, prm, grad, lmin,
                             bmat, pr.mask, pr.frame)


def compute_fluid_rates(data, vol, p, grad, cells, prm, drho, gradp, visc, n=None, targets=None,
                        profile=None, moved=None, mixed=None) -> None:
    """Pass 2 (particle-particle terms) for ``targets`` (default: the first ``n``); ``profile``,
    ``moved`` and ``mixed`` as in ``compute_gradients`` (with ``mixed``, its gradient rows
    must hold ``grad``: ``physics.mixed.pack_gradient``)."""
    n = data.shape[1] if n is None else n
    frame = scan_frame(cells, prm, moved)
    for blocking, tg, pr in _variants(data, target_indices(n, targets), profile):
        if mixed is not None and not blocking:
            compute_fluid_rates_mixed(data, mixed, cells, prm, drho, gradp, visc, tg, moved=moved)
            continue
        _FLUID_RATES[blocking](tg, data, vol, p, grad, cells.cell, cells.start, cells.grid.shape_array, frame, prm,
                               drho, gradp, visc, pr.mask, pr.frame)


def finish_rates(state, gradp, visc, drho, gamma, gravity, out) -> None:
    """d(x, y, z, u, v, w, rho)/dt into ``out`` (7, n):

        dr/dt = u,   du/dt = -gradp / (gamma rho) + g + visc,   drho/dt = drho
    gamma = 1 away from walls (METHOD.md 2.4 R1; all ones reproduces the seed literally).
    """
    rho = state[6]
    out[0:3] = state[3:6]
    inv = 1.0 / (gamma * rho)
    for a in range(3):
        np.multiply(gradp[a], -inv, out=out[3 + a])
        out[3 + a] += visc[a]
        out[3 + a] += gravity[a]
    out[6] = drho



def renormalisation_matrix(data, vol, cells, prm, n=None) -> np.ndarray:
    """B_i = sum_j F_ij V_j r_ji (x) r_ji as (6, n) rows xx, xy, xz, yy, yz, zz (METHOD 1.3)."""
    n = data.shape[1] if n is None else n
    out = np.zeros((6, n))
    compute_gradients(data, vol, cells, prm, np.zeros((3, n)), np.zeros(n), n=n, bmat=out)
    return out
