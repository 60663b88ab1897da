"""Free-surface detection (Marrone, Colagrossi, Le Touzé & Graziani 2010; METHOD.md 4.1)
with the wall completion that boundary-integral walls need.

Step 1, per particle: the wall-completed matrix
    Bt_i = (sum_j F_ij V_j r_ji (x) r_ji + sum_k (r_k - r_i) (x) n_k W_ik S_k) / gamma_i
(the identity for a wall without free surface) and its smallest eigenvalue lambda_i:
lambda <= 0.2 free surface (isolated), lambda > 0.75 interior, otherwise a candidate.
Step 2, candidates: the outward normal nu_i = -Lt_i [sum_j F_ij V_j r_ji + sum_k W_ik n_k S_k]
and the "umbrella" scan region around T_i = r_i + h n_i (h = 1.33 dx): a candidate is on the
free surface when no neighbour - fluid particle or wet wall element - lies in the region.
Only wet wall elements (sum_i W_ik V_i >= 0.2: below the waterline) complete B and the
normal, and occupy the scan region: the dry wall above the water would otherwise tilt the
normal of the contact-line particles and hide them. Output times only.
"""

from __future__ import annotations

import math

import numpy as np

from shipsph.particles import owned

from shipsph.backend import device, parallel, prange
from shipsph.boundaries import wall_wetness
from shipsph.kernels import kernel_wf
from shipsph.neighbours.window import cell_window
from shipsph.physics.linalg import sym3_lambda_min, sym_inverse_guarded
from shipsph.physics.params import DET_MIN, DIM, INV_H2, KC, KID, LMIN_MIN, R2

ISOLATED, CANDIDATE = 0.2, 0.75
WET = 0.2  # sum_i W_ik V_i of a wall element under water (1/2 deep, 1/4 at the waterline)


@device
def _in_scan_region(dim, rx, ry, rz, nx_, ny_, nz_, h):
    """Is the point at offset r = r_j - r_i inside the umbrella of normal n?"""
    r = math.sqrt(rx * rx + ry * ry + rz * rz)
    tx, ty, tz = rx - h * nx_, ry - h * ny_, rz - h * nz_  # r_j - T_i
    if r >= math.sqrt(2.0) * h:
        return tx * tx + ty * ty + tz * tz < h * h
    if dim == 2:  # |n.(r_j - T)| + |tau.(r_j - T)| < h in the x-z plane, tau = (n_z, -n_x)
        return abs(nx_ * tx + nz_ * tz) + abs(nz_ * tx - nx_ * tz) < h
    return nx_ * rx + ny_ * ry + nz_ * rz > r * math.cos(0.25 * math.pi)


@parallel
def _detect(targets, data, vol, gamma, cell, start, shape, prm, wpos, wn, area, wet, wstart, h_scan, vis,
            lam_out, normal_out, flag_out):
    kid = int(prm[KID])
    inv_h2, kc, r2max = prm[INV_H2], prm[KC], prm[R2]
    dim = int(prm[DIM])
    nx, ny = shape[0], shape[1]
    for t in prange(targets.size):
        i = targets[t]
        xi, yi, zi = data[0, i], data[1, i], data[2, i]
        x0, x1, y0, y1, z0, z1 = cell_window(cell[i], shape)
        bxx = bxy = bxz = byy = byz = bzz = 0.0
        cx = cy = cz = 0.0
        for jz in range(z0, z1):
            for jy in range(y0, y1):
                row = nx * (jy + ny * jz)
                for j in range(start[row + x0], start[row + x1 + 1]):
                    dx, dy, dz = data[0, j] - xi, data[1, j] - yi, data[2, j] - zi
                    r2 = dx * dx + dy * dy + dz * dz
                    w, f = kernel_wf(kid, r2, inv_h2, kc)
                    fv = f * vol[j] if (r2 < r2max and r2 > 0.0) else 0.0
                    bxx += fv * dx * dx
                    bxy += fv * dx * dy
                    bxz += fv * dx * dz
                    byy += fv * dy * dy
                    byz += fv * dy * dz
                    bzz += fv * dz * dz
                    cx += fv * dx
                    cy += fv * dy
                    cz += fv * dz
                for k in range(wstart[row + x0], wstart[row + x1 + 1]):
                    rx, ry, rz = wpos[0, k] - xi, wpos[1, k] - yi, wpos[2, k] - zi
                    r2 = rx * rx + ry * ry + rz * rz
                    if not wet[k] or r2 >= r2max or rx * wn[0, k] + ry * wn[1, k] + rz * wn[2, k] < -vis:
                        continue
                    w, f = kernel_wf(kid, r2, inv_h2, kc)
                    sw = w * area[k]
                    # (r_k - r_i) (x) n_k, symmetrised (the continuum matrix is symmetric)
                    bxx += sw * rx * wn[0, k]
                    byy += sw * ry * wn[1, k]
                    bzz += sw * rz * wn[2, k]
                    bxy += 0.5 * sw * (rx * wn[1, k] + ry * wn[0, k])
                    bxz += 0.5 * sw * (rx * wn[2, k] + rz * wn[0, k])
                    byz += 0.5 * sw * (ry * wn[2, k] + rz * wn[1, k])
                    cx += sw * wn[0, k]
                    cy += sw * wn[1, k]
                    cz += sw * wn[2, k]
        g = gamma[i]
        bxx, bxy, bxz, byy, byz, bzz = bxx / g, bxy / g, bxz / g, byy / g, byz / g, bzz / g
        if dim == 2:
            lam = 0.5 * (bxx + bzz) - math.sqrt(0.25 * (bxx - bzz) ** 2 + bxz * bxz)
        else:
            lam = sym3_lambda_min(bxx, bxy, bxz, byy, byz, bzz)
        lxx, lxy, lxz, lyy, lyz, lzz, lm = sym_inverse_guarded(dim, bxx, bxy, bxz, byy, byz, bzz,
                                                                prm[DET_MIN], prm[LMIN_MIN])
        vx = -(lxx * cx + lxy * cy + lxz * cz)
        vy = -(lxy * cx + lyy * cy + lyz * cz)
        vz = -(lxz * cx + lyz * cy + lzz * cz)
        if dim == 2:
            vy = 0.0
        norm = math.sqrt(vx * vx + vy * vy + vz * vz)
        if norm > 0.0:
            vx, vy, vz = vx / norm, vy / norm, vz / norm
        lam_out[i] = lam
        normal_out[0, i], normal_out[1, i], normal_out[2, i] = vx, vy, vz
        if lam <= ISOLATED:
            flag_out[i] = 1
            continue
        if lam > CANDIDATE or norm == 0.0:
            flag_out[i] = 0
            continue
        covered = False
        for jz in range(z0, z1):
            for jy in range(y0, y1):
                row = nx * (jy + ny * jz)
                for j in range(start[row + x0], start[row + x1 + 1]):
                    rx, ry, rz = data[0, j] - xi, data[1, j] - yi, data[2, j] - zi
                    r2 = rx * rx + ry * ry + rz * rz
                    if j != i and r2 < r2max and _in_scan_region(dim, rx, ry, rz, vx, vy, vz, h_scan):
                        covered = True
                for k in range(wstart[row + x0], wstart[row + x1 + 1]):
                    rx, ry, rz = wpos[0, k] - xi, wpos[1, k] - yi, wpos[2, k] - zi
                    if wet[k] and rx * rx + ry * ry + rz * rz < r2max and \
                            _in_scan_region(dim, rx, ry, rz, vx, vy, vz, h_scan):
                        covered = True
        flag_out[i] = 0 if covered else 1


def free_surface(model) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(flag (n,) bool, lambda (n,), outward normal (3, n)) for the model's particles in
    their current order; uses the model's gamma (refreshed here). Buffer particles are
    not tested (flag False, lambda NaN)."""
    from shipsph.physics import pack_params

    m = model
    m.prepare()
    m.rates(m.time, m.state, np.empty_like(m.state))  # p, V and the geometric gamma for this state
    st, w = m.store, m.walls
    n, cap = st.n, st.data.shape[1]
    vol = st.data[7, :n] / st.data[6, :n]
    lam, normal, flag = np.full(cap, np.nan), np.zeros((3, cap)), np.zeros(cap, dtype=np.int8)
    prm = pack_params(m.scheme, gravity=m.gravity(m.time))
    vis = float(m.shepard_visibility)
    gamma = np.ascontiguousarray(m.gamma[:n]) if m.wall_options.gamma else np.ones(n)
    wet = (wall_wetness(st.data, vol, m.cells, prm, w, vis) >= WET).astype(np.uint8)
    _detect(m.targets, st.data, vol, gamma, m.cells.cell, m.cells.start, m.grid.shape_array, prm,
            w.pos, w.normal, w.area, wet, w.cells.start, 1.33 * m.options.dx, vis, lam, normal, flag)
    keep = np.flatnonzero(owned(st.kinds))  # the particles that stay after drop_ghosts
    m.drop_ghosts()
    return flag[keep].astype(bool), lam[keep], normal[:, keep]
