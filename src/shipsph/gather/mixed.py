"""The two fluid passes in mixed precision (``numerics.precision = "mixed"``): the float32
block and its strip loops.

Pair geometry, kernel values and the per-strip partial sums are float32; the state, every
particle total and everything after the passes stay float64. On AVX2 a float32 vector holds
8 lanes against 4, and the passes are bound by arithmetic, not memory (benchmarks/README.md).

Precision is kept by a local origin: each particle carries its offset from the corner of
the cell it was sorted into, o = r - (origin + ijk cell), and the cell index; a pair's
separation is rebuilt as

    r_ji = (ijk_j - ijk_i) cell + (o_j - o_i)

from numbers below one cell, so its relative error is ~1e-7 of a cell anywhere in the domain,
however far from the origin (an absolute float32 coordinate loses 1e-7 of the distance to
the origin: 2e-4 dx on a 20 m domain at dx = 1 cm). The offsets depend on the global grid
only, so the float32 block, like the float64 state, is the same on any number of ranks.
Density enters as rho - rho0 (its differences keep their digits), pressure and velocities as
they are. Partial sums run over one strip of the scan window (at most ~70 candidates) and
are added into float64 totals.

The pair physics is ``physics.pairs`` and the per-particle totals ``physics.totals``, the
same source as the double loops of ``gather.double`` (METHOD.md 1.3-1.5); this module is the
float32 block and the loop.
"""

from __future__ import annotations

import numpy as np

from shipsph.backend import device, parallel, prange
from shipsph.kernels import GAUSSIAN, WENDLAND, gaussian, wendland
from shipsph.neighbours.window import FRAME_CELL, FRAME_OX, FRAME_OY, FRAME_OZ, cell_window, strip_range
from shipsph.physics.pairs import gradient_terms, rate_terms
from shipsph.physics.totals import store_fluid_rates, store_gradient
from shipsph.physics.params import ALPHA_HC0_RHO0, DELTA_HC0, F_SCALE, INV_H2, KID, R2, RHO0

# rows of the float32 block
OX, OY, OZ, IX, IY, IZ, DRHO0, VOL, U, V, W, P, GRX, GRY, GRZ = range(15)
N_ROWS = 15
_ZERO = np.float32(0.0)
_ONE = np.float32(1.0)


@parallel
def _pack(n, data, vol, p, cell, shape, frame, rho0, out):
    nx, ny = shape[0], shape[1]
    ox, oy, oz, size = frame[FRAME_OX], frame[FRAME_OY], frame[FRAME_OZ], frame[FRAME_CELL]
    for i in prange(n):
        c = cell[i]
        ix = c % nx
        t = c // nx
        iy = t % ny
        iz = t // ny
        out[OX, i] = np.float32(data[0, i] - (ox + ix * size))
        out[OY, i] = np.float32(data[1, i] - (oy + iy * size))
        out[OZ, i] = np.float32(data[2, i] - (oz + iz * size))
        out[IX, i] = np.float32(ix)
        out[IY, i] = np.float32(iy)
        out[IZ, i] = np.float32(iz)
        out[DRHO0, i] = np.float32(data[6, i] - rho0)
        out[VOL, i] = np.float32(vol[i])
        out[U, i] = np.float32(data[3, i])
        out[V, i] = np.float32(data[4, i])
        out[W, i] = np.float32(data[5, i])
        out[P, i] = np.float32(p[i])


def pack_mixed(data, vol, p, cells, prm, out, n: int) -> None:
    """Fill rows OX..P of the float32 block ``out`` (N_ROWS, capacity) for the first ``n``
    particles (targets and neighbours alike) from the float64 state of this stage."""
    g = cells.grid
    frame = np.array([*g.origin, g.cell], dtype=np.float64)
    _pack(n, data, vol, p, cells.cell, g.shape_array, frame, float(prm[RHO0]), out)


def pack_gradient(grad, out, n: int) -> None:
    """Copy the renormalised density gradient (3, >= n) into rows GRX..GRZ (after the
    halos and mirror images got theirs)."""
    out[GRX:GRZ + 1, :n] = grad[:, :n]


@device
def _kernel_f32(kid, r2, inv_h2, cf):
    """F in float32; ``kid`` is a compile-time constant of the caller (a closure integer, so
    the branch is folded away; a dispatcher in the closure would defeat numba's cache key)."""
    if kid == WENDLAND:
        return wendland.f32(r2, inv_h2, cf)
    return gaussian.f32(r2, inv_h2, cf)


@device
def _separation(d32, j, oxi, oyi, ozi, ixi, cy, cz, cell):
    """r_j - r_i from the local-origin offsets: cy, cz are the strip's row offsets
    (jy - iy) cell, (jz - iz) cell; the x cell of j varies along the strip."""
    dx = (d32[IX, j] - ixi) * cell + (d32[OX, j] - oxi)
    dy = cy + (d32[OY, j] - oyi)
    dz = cz + (d32[OZ, j] - ozi)
    return dx, dy, dz


def _make_gradients32(kid):
    @parallel
    def gradients32(targets, data, d32, cell, start, shape, frame, prm, grad, lmin, bmat):
        inv_h2, cf, r2max = np.float32(prm[INV_H2]), np.float32(prm[F_SCALE]), np.float32(prm[R2])
        size = np.float32(frame[FRAME_CELL])
        nx, ny = shape[0], shape[1]
        for t in prange(targets.size):
            i = targets[t]
            xi, yi, zi = data[0, i], data[1, i], data[2, i]
            oxi, oyi, ozi, ixi = d32[OX, i], d32[OY, i], d32[OZ, i], d32[IX, i]
            iyi, izi, rhoi = d32[IY, i], d32[IZ, i], d32[DRHO0, i]
            x0, x1, y0, y1, z0, z1 = cell_window(cell[i], shape)
            bxx = bxy = bxz = byy = byz = bzz = 0.0
            gx = gy = gz = 0.0
            for jz in range(z0, z1):
                cz = (np.float32(jz) - izi) * size
                for jy in range(y0, y1):
                    a, b = strip_range(xi, yi, zi, jy, jz, x0, x1, frame, start, nx, ny)
                    if a == b:
                        continue
                    cy = (np.float32(jy) - iyi) * size
                    sxx = sxy = sxz = syy = syz = szz = _ZERO
                    sgx = sgy = sgz = _ZERO
                    for j in range(np.uint64(a), np.uint64(b)):
                        dx, dy, dz = _separation(d32, j, oxi, oyi, ozi, ixi, cy, cz, size)
                        r2 = dx * dx + dy * dy + dz * dz
                        f = _kernel_f32(kid, r2, inv_h2, cf)
                        fv = f * d32[VOL, j] if (r2 < r2max and r2 > _ZERO) else _ZERO
                        txx, txy, txz, tyy, tyz, tzz, tgx, tgy, tgz = gradient_terms(fv, dx, dy, dz,
                                                                                     d32[DRHO0, j] - rhoi)
                        sxx += txx
                        sxy += txy
                        sxz += txz
                        syy += tyy
                        syz += tyz
                        szz += tzz
                        sgx += tgx
                        sgy += tgy
                        sgz += tgz
                    bxx += sxx
                    bxy += sxy
                    bxz += sxz
                    byy += syy
                    byz += syz
                    bzz += szz
                    gx += sgx
                    gy += sgy
                    gz += sgz
            store_gradient(i, prm, bxx, bxy, bxz, byy, byz, bzz, gx, gy, gz, grad, lmin, bmat)

    return gradients32


def _make_fluid_rates32(kid):
    @parallel
    def fluid_rates32(targets, data, d32, cell, start, shape, frame, prm, drho_out, gradp, visc):
        inv_h2, cf, r2max = np.float32(prm[INV_H2]), np.float32(prm[F_SCALE]), np.float32(prm[R2])
        size = np.float32(frame[FRAME_CELL])
        dhc0, ahc0r0 = prm[DELTA_HC0], prm[ALPHA_HC0_RHO0]
        nx, ny = shape[0], shape[1]
        for t in prange(targets.size):
            i = targets[t]
            xi, yi, zi, rhoi64 = data[0, i], data[1, i], data[2, i], data[6, i]
            oxi, oyi, ozi, ixi = d32[OX, i], d32[OY, i], d32[OZ, i], d32[IX, i]
            iyi, izi, rhoi = d32[IY, i], d32[IZ, i], d32[DRHO0, i]
            ui, vi, wi, pi_ = d32[U, i], d32[V, i], d32[W, i], d32[P, i]
            gix, giy, giz = d32[GRX, i], d32[GRY, i], d32[GRZ, i]
            x0, x1, y0, y1, z0, z1 = cell_window(cell[i], shape)
            div = dd = 0.0
            px = py = pz = 0.0
            vx = vy = vz = 0.0
            for jz in range(z0, z1):
                cz = (np.float32(jz) - izi) * size
                for jy in range(y0, y1):
                    a, b = strip_range(xi, yi, zi, jy, jz, x0, x1, frame, start, nx, ny)
                    if a == b:
                        continue
                    cy = (np.float32(jy) - iyi) * size
                    sdiv = sdd = _ZERO
                    spx = spy = spz = _ZERO
                    svx = svy = svz = _ZERO
                    for j in range(np.uint64(a), np.uint64(b)):
                        dx, dy, dz = _separation(d32, j, oxi, oyi, ozi, ixi, cy, cz, size)
                        r2 = dx * dx + dy * dy + dz * dz
                        inside = r2 < r2max and r2 > _ZERO
                        f = _kernel_f32(kid, r2, inv_h2, cf)
                        fv = f * d32[VOL, j] if inside else _ZERO
                        inv_r2 = _ONE / r2 if inside else _ZERO
                        tdiv, tdd, tpx, tpy, tpz, tvx, tvy, tvz = rate_terms(
                            fv, inv_r2, dx, dy, dz, d32[U, j] - ui, d32[V, j] - vi, d32[W, j] - wi,
                            d32[DRHO0, j] - rhoi, gix + d32[GRX, j], giy + d32[GRY, j], giz + d32[GRZ, j],
                            d32[P, j] + pi_)
                        sdiv += tdiv
                        sdd += tdd
                        spx += tpx
                        spy += tpy
                        spz += tpz
                        svx += tvx
                        svy += tvy
                        svz += tvz
                    div += sdiv
                    dd += sdd
                    px += spx
                    py += spy
                    pz += spz
                    vx += svx
                    vy += svy
                    vz += svz
            store_fluid_rates(i, rhoi64, div, dd, px, py, pz, vx, vy, vz, dhc0, ahc0r0, drho_out, gradp, visc)

    return fluid_rates32


# one compiled pair of passes per kernel: the kernel is a compile-time choice, not a branch in
# the inner loop (a run-time dispatch cost 10 % of the mixed passes, benchmarks/README.md)
_GRADIENTS32 = {GAUSSIAN: _make_gradients32(GAUSSIAN), WENDLAND: _make_gradients32(WENDLAND)}
_FLUID_RATES32 = {GAUSSIAN: _make_fluid_rates32(GAUSSIAN), WENDLAND: _make_fluid_rates32(WENDLAND)}
_NO_MATRIX = np.zeros((6, 0))


def compute_gradients_mixed(data, d32, cells, prm, grad, lmin, targets, bmat=None, moved=None) -> None:
    """Pass 1 (``gather.compute_gradients``) in mixed precision for ``targets``; ``d32``
    filled by ``pack_mixed`` for this stage."""
    frame = cells.grid.scan_frame(float(np.sqrt(prm[R2])), moved)
    _GRADIENTS32[int(prm[KID])](targets, data, d32, cells.cell, cells.start, cells.grid.shape_array, frame, prm, grad, lmin,
                 _NO_MATRIX if bmat is None else bmat)


def compute_fluid_rates_mixed(data, d32, cells, prm, drho, gradp, visc, targets, moved=None) -> None:
    """Pass 2 (``gather.compute_fluid_rates``) in mixed precision; rows GRX..GRZ of ``d32``
    hold every particle's density gradient (``pack_gradient``)."""
    frame = cells.grid.scan_frame(float(np.sqrt(prm[R2])), moved)
    _FLUID_RATES32[int(prm[KID])](targets, data, d32, cells.cell, cells.start, cells.grid.shape_array, frame, prm, drho, gradp,
                   visc)
