"""Vorticity by the renormalised curl (METHOD.md 5):

    omega_i = sum_j F_ij V_j (L_i r_ji) x (u_j - u_i)

computed as omega_a = eps_abc (L_i G_i)_bc with the velocity-gradient sum
G_i = sum_j F_ij V_j r_ji (x) (u_j - u_i), so it is exact for any linear velocity field on
any (truncated) support: a solid-body rotation gives 2 Omega to round-off, surface
particles included. In 2D (x-z plane) only omega_y is non-zero. Output times only.
"""

from __future__ import annotations

import numpy as np

from shipsph.particles import owned

from shipsph.backend import parallel, prange
from shipsph.kernels import kernel_wf
from shipsph.neighbours.window import cell_window
from shipsph.physics.linalg import sym_inverse_guarded
from shipsph.physics.params import DET_MIN, DIM, INV_H2, KC, KID, LMIN_MIN, R2


@parallel
def _curl(targets, data, vol, cell, start, shape, prm, out):
    kid = int(prm[KID])
    inv_h2, kc, r2max = prm[INV_H2], prm[KC], prm[R2]
    dim = int(prm[DIM])
    nx, ny = shape[0], shape[1]
    for t in prange(targets.size):
        i = targets[t]
        xi, yi, zi = data[0, i], data[1, i], data[2, i]
        ui, vi, wi = data[3, i], data[4, i], data[5, i]
        x0, x1, y0, y1, z0, z1 = cell_window(cell[i], shape)
        bxx = bxy = bxz = byy = byz = bzz = 0.0
        gxu = gxv = gxw = gyu = gyv = gyw = gzu = gzv = gzw = 0.0
        for jz in range(z0, z1):
            for jy in range(y0, y1):
                row = nx * (jy + ny * jz)
                for j in range(start[row + x0], start[row + x1 + 1]):
                    dx = data[0, j] - xi
                    dy = data[1, j] - yi
                    dz = data[2, j] - zi
                    r2 = dx * dx + dy * dy + dz * dz
                    w, f = kernel_wf(kid, r2, inv_h2, kc)
                    fv = f * vol[j] if (r2 < r2max and r2 > 0.0) else 0.0
                    bxx += fv * dx * dx
                    bxy += fv * dx * dy
                    bxz += fv * dx * dz
                    byy += fv * dy * dy
                    byz += fv * dy * dz
                    bzz += fv * dz * dz
                    du, dv, dw = (data[3, j] - ui) * fv, (data[4, j] - vi) * fv, (data[5, j] - wi) * fv
                    gxu += dx * du
                    gxv += dx * dv
                    gxw += dx * dw
                    gyu += dy * du
                    gyv += dy * dv
                    gyw += dy * dw
                    gzu += dz * du
                    gzv += dz * dv
                    gzw += dz * dw
        lxx, lxy, lxz, lyy, lyz, lzz, lm = sym_inverse_guarded(dim, bxx, bxy, bxz, byy, byz, bzz,
                                                                prm[DET_MIN], prm[LMIN_MIN])
        # (L G)_bc = d u_c / d x_b
        dyw = lxy * gxw + lyy * gyw + lyz * gzw
        dzv = lxz * gxv + lyz * gyv + lzz * gzv
        dzu = lxz * gxu + lyz * gyu + lzz * gzu
        dxw = lxx * gxw + lxy * gyw + lxz * gzw
        dxv = lxx * gxv + lxy * gyv + lxz * gzv
        dyu = lxy * gxu + lyy * gyu + lyz * gzu
        out[0, i] = dyw - dzv
        out[1, i] = dzu - dxw
        out[2, i] = dxv - dyu


def vorticity(model) -> np.ndarray:
    """(3, n) vorticity [1/s] of the model's particles now (their current order)."""
    from shipsph.physics import pack_params

    m = model
    m.prepare()
    st = m.store
    n = st.n
    vol = st.data[7, :n] / st.data[6, :n]
    out = np.zeros((3, st.data.shape[1]))
    prm = pack_params(m.scheme, gravity=m.gravity(m.time))
    keep = np.flatnonzero(owned(st.kinds))  # fluid and buffers; ghosts and halos are dropped below
    _curl(keep, st.data, vol, m.cells.cell, m.cells.start, m.grid.shape_array, prm, out)
    m.drop_ghosts()
    return np.ascontiguousarray(out[:, keep]) if keep.size != n else out[:, :n].copy()
