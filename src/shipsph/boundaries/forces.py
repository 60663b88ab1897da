"""Forces on bodies (METHOD.md 2.6), two ways.

``wall_pressure_forces`` (the default): the wall pressure at every element is the
Shepard interpolation over the particles in its support,

    pbar_k = sum_i (p_i + rho_i g.(r_k - r_i)) W_ik V_i / sum_i W_ik V_i,
    F_b    = sum_{k in b} pbar_k n_k S_k                       (n_k into the body)

exact for hydrostatics next to flat walls and robust to the kernel deficit at the free
surface and in corners (elements with no particle in reach are dry: pbar = 0).

``body_forces``: the momentum exchange of the boundary integral,

    F_b = sum_i V_i sum_{k in b} (p_k + p_i) W_ik S_k n_k,

the opposite of the wall part of the fluid momentum in the seed's formulation. METHOD
2.6 writes it with a factor 1/gamma_i "with R1"; that factor overestimates a flat-wall
force by 2 ln 2 = 1.39 (sum_i V_i W_ik / gamma_i = int_0^inf w(d) / gamma(d) dd = ln 2
instead of 1/2 for the Gaussian) because with R1 the fluid-fluid terms no longer cancel
in pairs, so the wall part alone is not the force on the wall. It is left out here.
Both gathers write per element / per particle and sum in a fixed order: deterministic.
"""

from __future__ import annotations

import numpy as np

from shipsph.backend import parallel, prange
from shipsph.kernels import kernel_wf
from shipsph.neighbours.window import cell_window
from shipsph.physics.linalg import sym3_add_outer, sym3_spectral_filter
from shipsph.physics.params import C0, GX, GY, GZ, INV_H2, KC, KID, R2


@parallel
def _body_forces(targets, data, p, vol, cell, shape, prm, wpos, wn, wvel, wacc, area, body, wstart, vis, y_mirror,
                 imp_r0, imp_r1, imp, out):
    kid = int(prm[KID])
    inv_h2, kc, r2max, c0 = prm[INV_H2], prm[KC], prm[R2], prm[C0]
    gxx, gyy, gzz = prm[GX], prm[GY], prm[GZ]
    nx, ny = shape[0], shape[1]
    filtered = imp_r1 > 0.0
    nb = out.shape[1]
    for t in prange(targets.size):
        i = targets[t]
        xi, yi, zi = data[0, i], data[1, i], data[2, i]
        ui, vi, wi, rhoi = data[3, i], data[4, i], data[5, i], data[6, i]
        pi_ = p[i]
        s = vol[i]
        x0, x1, y0, y1, z0, z1 = cell_window(cell[i], shape)
        mxx = mxy = mxz = myy = myz = mzz = 0.0
        for jz in range(z0, z1):
            for jy in range(y0, y1):
                row = nx * (jy + ny * jz)
                for k in range(wstart[row + x0], wstart[row + x1 + 1]):
                    rx, ry, rz = wpos[0, k] - xi, wpos[1, k] - yi, wpos[2, k] - zi
                    r2 = rx * rx + ry * ry + rz * rz
                    nkx, nky, nkz = wn[0, k], wn[1, k], wn[2, k]
                    if r2 >= r2max or rx * nkx + ry * nky + rz * nkz < -vis:
                        continue
                    w, f = kernel_wf(kid, r2, inv_h2, kc)
                    un = (ui - wvel[0, k]) * nkx + (vi - wvel[1, k]) * nky + (wi - wvel[2, k]) * nkz
                    un -= (vi + vi) * nky * (wpos[1, k] < y_mirror)  # the images' (WallOptions.mirror_y0)
                    hyd = rhoi * ((gxx - wacc[0, k]) * rx + (gyy - wacc[1, k]) * ry + (gzz - wacc[2, k]) * rz)
                    sw = w * area[k]
                    b = body[k]
                    if filtered:  # the impedance apart, filtered below as the dynamics filter it
                        pk = pi_ + hyd
                        ci = s * rhoi * c0 * un * sw
                        imp[t, b, 0] += ci * nkx
                        imp[t, b, 1] += ci * nky
                        imp[t, b, 2] += ci * nkz
                        mxx, mxy, mxz, myy, myz, mzz = sym3_add_outer(mxx, mxy, mxz, myy, myz, mzz, nkx, nky, nkz, sw)
                    else:
                        pk = pi_ + rhoi * c0 * un + hyd
                    c = s * (pk + pi_) * w * area[k]  # not * sw: the seed's order, bitwise as before the filter
                    out[t, b, 0] += c * nkx
                    out[t, b, 1] += c * nky
                    out[t, b, 2] += c * nkz
        if filtered:
            # the filter is linear in I: each body gets the projection of its own share
            for b in range(nb):
                fx, fy, fz = sym3_spectral_filter(mxx, mxy, mxz, myy, myz, mzz, imp[t, b, 0], imp[t, b, 1],
                                                  imp[t, b, 2], imp_r0, imp_r1)
                out[t, b, 0] += fx
                out[t, b, 1] += fy
                out[t, b, 2] += fz


def body_forces(data, p, vol, cells, prm, walls, visibility: float | None, targets,
                mirror_y0: float = -np.inf, impedance_filter=(0.0, 0.0)) -> np.ndarray:
    """(n_bodies, 3) momentum-exchange force [N] on every body (body 0 is the tank), with the
    wall pressure of the dynamics (``WallOptions.mirror_y0`` and ``impedance_filter``)."""
    nb = walls.n_bodies
    out = np.zeros((targets.size, nb, 3))
    if walls.n:
        vis = np.inf if visibility is None else float(visibility)
        r0, r1 = (float(v) for v in impedance_filter)
        imp = np.zeros_like(out) if r1 > 0.0 else np.zeros((1, nb, 3))
        _body_forces(targets, data, p, vol, cells.cell, cells.grid.shape_array, prm, walls.pos, walls.normal,
                     walls.vel, walls.acc, walls.area, walls.body, walls.cells.start, vis, float(mirror_y0), r0, r1,
                     imp, out)
    return out.sum(axis=0)


@parallel
def _element_sums(data, p, vol, pstart, shape, prm, wpos, wn, wacc, wcell, vis, num_out, den_out):
    """Per wall element: num = sum_i (p_i + rho_i (g - a_k).(r_k - r_i)) W_ik V_i, den = sum_i W_ik V_i."""
    kid = int(prm[KID])
    inv_h2, kc, r2max = prm[INV_H2], prm[KC], prm[R2]
    gxx, gyy, gzz = prm[GX], prm[GY], prm[GZ]
    nx, ny = shape[0], shape[1]
    for k in prange(wpos.shape[1]):
        xk, yk, zk = wpos[0, k], wpos[1, k], wpos[2, k]
        bx, by, bz = gxx - wacc[0, k], gyy - wacc[1, k], gzz - wacc[2, k]
        x0, x1, y0, y1, z0, z1 = cell_window(wcell[k], shape)
        num = den = 0.0
        for jz in range(z0, z1):
            for jy in range(y0, y1):
                row = nx * (jy + ny * jz)
                for j in range(pstart[row + x0], pstart[row + x1 + 1]):
                    rx, ry, rz = xk - data[0, j], yk - data[1, j], zk - data[2, j]
                    r2 = rx * rx + ry * ry + rz * rz
                    if r2 >= r2max or rx * wn[0, k] + ry * wn[1, k] + rz * wn[2, k] < -vis:
                        continue
                    w, f = kernel_wf(kid, r2, inv_h2, kc)
                    wv = w * vol[j]
                    num += (p[j] + data[6, j] * (bx * rx + by * ry + bz * rz)) * wv
                    den += wv
        num_out[k] = num
        den_out[k] = den


def _shepard_sums(data, p, vol, cells, prm, walls, visibility):
    num, den = np.zeros(walls.n), np.zeros(walls.n)
    if walls.n:
        vis = np.inf if visibility is None else float(visibility)
        _element_sums(data, p, vol, cells.start, cells.grid.shape_array, prm, walls.pos, walls.normal,
                      walls.acc, walls.cells.cell, vis, num, den)
    return num, den


def wall_pressure(data, p, vol, cells, prm, walls, visibility: float | None) -> np.ndarray:
    """Shepard-interpolated pressure pbar_k [Pa] at every wall element (0 where dry)."""
    num, den = _shepard_sums(data, p, vol, cells, prm, walls, visibility)
    return np.divide(num, den, out=np.zeros_like(num), where=den > 0.0)


def wall_wetness(data, vol, cells, prm, walls, visibility: float | None) -> np.ndarray:
    """sum_i W_ik V_i at every wall element: 1/2 under water next to a flat wall, about 1/4
    at the waterline, 0 on dry wall."""
    return _shepard_sums(data, np.zeros(vol.size), vol, cells, prm, walls, visibility)[1]


def wall_pressure_forces(pbar: np.ndarray, walls, weight=None) -> np.ndarray:
    """(n_bodies, 3): F_b = sum_{k in b} w_k pbar_k n_k S_k (w_k = 1 by default; a half
    domain counts the elements beyond its symmetry plane with w_k = 0)."""
    f = walls.normal * (pbar * walls.area * (1.0 if weight is None else weight))
    out = np.zeros((walls.n_bodies, 3))
    for b in range(walls.n_bodies):
        out[b] = f[:, walls.body == b].sum(axis=1)
    return out
