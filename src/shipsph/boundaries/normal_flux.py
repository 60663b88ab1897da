"""Boundary-integral (normal-flux) wall terms and the geometric gamma (METHOD.md 2.1-2.4).

For particle i and wall elements k within the support:

    div part     sum_k (u_k - u_i).n_k W_ik S_k                 (seed eq. 4)
    grad p part  sum_k (p_k + p_i) n_k W_ik S_k                 (seed eq. 4)
    wall p       p_k = p_i + rho_i c0 (u_i - u_k).n_k + rho_i (g - a_k).(r_k - r_i)   (seed eq. 10;
                 a_k the wall's acceleration, zero for fixed walls, METHOD 2.1)
    gamma_i      1 + sum_k [(r_k - r_i).n_k] G(|r_k - r_i|) S_k,
                 G(s) = (M(s) - 1) / (Omega_d s^d), M(s) the kernel mass within s (R1)

The gamma quadrature is singular like the solid angle (G ~ -1/(Omega_d s^d)), so
elements closer than two element sizes are sub-sampled uniformly (4^L sub-triangles,
2^L sub-segments) until the sub-element size is below half the distance to the wall.
gamma divides the pressure gradient only, never the divergence (METHOD.md 2.4 R1).

Visibility (R3): element k is ignored by particle i when (r_k - r_i).n_k < -vis,
i.e. when i lies behind the element's plane (thin hull parts).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from shipsph.neighbours.window import cell_window, strip_range
from shipsph.backend import device, parallel, prange, serial
from shipsph.geometry.profile import CentrePlaneProfile, pair_block_weight
from shipsph.kernels import Kernel, kernel_wf
from shipsph.physics.linalg import sym3_add_outer, sym3_spectral_filter
from shipsph.physics.params import C0, DIM, GX, GY, GZ, INV_H2, KC, KID, R2

MAX_SUBDIVISION_LEVEL = 5
# The impedance filter's smoothstep (eigenvalue over the largest) of numerics.wall_impedance =
# "filtered". Along the towed Wigley's length the normals' x-components stay within ~0.2, so
# the weak ratio is their variance, of order 1e-2 (an estimate, not measured per particle); a
# wall, a corner's second wall and a thin plate's two faces give ratios near 1. At T/dx 2 these
# bounds remove 82 % of the x-friction (0.05-0.2 and 0.1-0.3: 83 % and 84 %; validation/README.md).
IMPEDANCE_FILTER = (0.02, 0.1)
_NO_PROFILE = CentrePlaneProfile.none()


@dataclass(frozen=True)
class WallOptions:
    """gamma: divide grad p by the geometric gamma (R1; False = the seed as written).
    visibility: R3 distance [m] (None disables the test). gamma_min: lower clip.
    mirror_y0: a half domain's symmetry plane y = y0 (-inf: none). An element behind it
    (a half hull's far side, within reach where the hull is thinner than the support) is
    wetted by the images' water, so its wall pressure takes the normal velocity of the
    particle's image, (u_i, -v_i, w_i), not the particle's own: seen through a thin bow the
    far face would otherwise read the stream's approach to the near face, doubled, as an
    impact (rho c0 2 U sin(theta), several rho U^2).
    impedance_filter: (r0, r1); r1 > 0 keeps the impedance part of grad p,
    I_i = sum_k rho_i c0 (u_i - u_k).n_k n_k W_ik S_k, only along the strong eigendirections of
    the walls' normal tensor M_i = sum_k n_k n_k^T W_ik S_k (weight: a smoothstep of
    lambda / lambda_max from r0 to r1). I = M u where one velocity reads every element, so on a
    flat wall (M of rank one), in a corner and beside a thin plate I is unchanged; along a
    curved wall the normals' spread gives M small eigenvalues along the wall, and the part of I
    in them is the friction of the per-element form (water moving along the wall approaches
    the elements ahead and leaves those behind). The continuity flux keeps every element."""

    gamma: bool = True
    visibility: float | None = None
    gamma_min: float = 0.05
    mirror_y0: float = -math.inf
    impedance_filter: tuple[float, float] = (0.0, 0.0)


class GammaTable:
    """Kernel mass M(s) tabulated on [0, R] for G(s)."""

    def __init__(self, kernel: Kernel, n: int = 4097):
        s, m = kernel.mass_within_table(n)
        self.mass = np.ascontiguousarray(m)
        self.inv_ds = 1.0 / (s[1] - s[0])
        self.omega = 2.0 * math.pi if kernel.dim == 2 else 4.0 * math.pi


@device
def _g_of_s(s, mass, inv_ds, omega, dim):
    x = s * inv_ds
    k = int(x)
    if k >= mass.size - 1:
        return 0.0
    fr = x - k
    m = mass[k] * (1.0 - fr) + mass[k + 1] * fr
    sd = s * s if dim == 2 else s * s * s
    return (m - 1.0) / (omega * max(sd, 1e-300))


@device
def _gamma_element(dim, xi, yi, zi, k, wpos, wn, area, corners, size, quad, dn, s, mass, inv_ds, omega):
    """Contribution of element k to gamma_i - 1, sub-sampled when i is close to it."""
    # The level thresholds carry a relative tolerance: lattice particles sit exactly at
    # d = dx/2 from elements of size dx/2, and a level chosen by round-off would differ
    # between mirror-image particles (2e-4 in gamma), breaking symmetric flows.
    if s > 2.0 * size[k] * (1.0 - 1e-9):
        return dn * _g_of_s(s, mass, inv_ds, omega, dim) * area[k]
    d = max(abs(dn), 0.02 * size[k])
    lev = int(math.ceil(math.log2(max(2.0 * size[k] / d, 1.0)) - 1e-9))
    lev = min(max(lev, 1), MAX_SUBDIVISION_LEVEL)
    m = 1 << lev
    ax, ay, az = corners[0, k], corners[1, k], corners[2, k]
    e1x, e1y, e1z = corners[3, k] - ax, corners[4, k] - ay, corners[5, k] - az
    acc = 0.0
    if dim == 2:
        for a in range(m):
            t = (a + 0.5) / m
            cx, cy, cz = ax + t * e1x - xi, ay + t * e1y - yi, az + t * e1z - zi
            sc = math.sqrt(cx * cx + cy * cy + cz * cz)
            acc += _g_of_s(sc, mass, inv_ds, omega, dim)
        return dn * acc * area[k] / m
    e2x, e2y, e2z = corners[6, k] - ax, corners[7, k] - ay, corners[8, k] - az
    if quad[k]:  # parallelogram: the m x m midpoints
        for a in range(m):
            for b in range(m):
                ta = (a + 0.5) / m
                tb = (b + 0.5) / m
                cx = ax + ta * e1x + tb * e2x - xi
                cy = ay + ta * e1y + tb * e2y - yi
                cz = az + ta * e1z + tb * e2z - zi
                acc += _g_of_s(math.sqrt(cx * cx + cy * cy + cz * cz), mass, inv_ds, omega, dim)
        return dn * acc * area[k] / (m * m)
    for a in range(m):
        for b in range(m - a):
            for up in range(2):
                if up == 1 and a + b > m - 2:
                    continue
                o = (1.0 + up) / 3.0
                ta = (a + o) / m
                tb = (b + o) / m
                cx = ax + ta * e1x + tb * e2x - xi
                cy = ay + ta * e1y + tb * e2y - yi
                cz = az + ta * e1z + tb * e2z - zi
                sc = math.sqrt(cx * cx + cy * cy + cz * cz)
                acc += _g_of_s(sc, mass, inv_ds, omega, dim)
    return dn * acc * area[k] / (m * m)


@parallel
def _wall_terms(
    targets, data, p, cell, shape, frame, prm, wpos, wn, wvel, wacc, area, corners, size, quad, wstart,
    mass, inv_ds, omega, use_gamma, vis, gamma_min, y_mirror, drho, gradp, gamma, mask, pframe, imp_r0, imp_r1,
):
    kid = int(prm[KID])
    inv_h2, kc, r2max, c0 = prm[INV_H2], prm[KC], prm[R2], prm[C0]
    dim = int(prm[DIM])
    gxx, gyy, gzz = prm[GX], prm[GY], prm[GZ]
    nx, ny = shape[0], shape[1]
    filtered = imp_r1 > 0.0
    for t in prange(targets.size):
        i = targets[t]
        xi, yi, zi = data[0, i], data[1, i], data[2, i]
        ui, vi, wi, rhoi = data[3, i], data[4, i], data[5, i], data[6, i]
        pi_ = p[i]
        x0, x1, y0, y1, z0, z1 = cell_window(cell[i], shape)
        divw = 0.0
        px = py = pz = 0.0
        gam = 0.0
        # impedance_filter: the impedance's share of grad p, I = sum_k rho c0 un_k n_k w S_k, and
        # the walls' normal tensor M = sum_k n_k n_k^T w S_k it is made of
        ix = iy = iz = 0.0
        mxx = mxy = mxz = myy = myz = mzz = 0.0
        for jz in range(z0, z1):
            for jy in range(y0, y1):
                a, b = strip_range(xi, yi, zi, jy, jz, x0, x1, frame, wstart, nx, ny)
                for k in range(np.uint64(a), np.uint64(b)):  # unsigned: no wrap-around check (3 % faster)
                    rx = wpos[0, k] - xi
                    ry = wpos[1, k] - yi
                    rz = wpos[2, k] - zi
                    r2 = rx * rx + ry * ry + rz * rz
                    nkx, nky, nkz = wn[0, k], wn[1, k], wn[2, k]
                    dn = rx * nkx + ry * nky + rz * nkz
                    if r2 >= r2max or dn < -vis:
                        continue
                    w, f = kernel_wf(kid, r2, inv_h2, kc)
                    un = (ui - wvel[0, k]) * nkx + (vi - wvel[1, k]) * nky + (wi - wvel[2, k]) * nkz
                    # Behind the symmetry plane the water is the images', moving with (u_i, -v_i,
                    # w_i): un - 2 v_i n_y. The wall pressure reads it there (WallOptions.mirror_y0;
                    # a select, not a branch: a cell's sorted elements alternate sides). With the
                    # centre-plane blocking (geometry.profile, weight hid) the far-side elements
                    # bound the ghosts of the fluid passes (gather.double), which move the same
                    # way, so the flux reads it too; the geometry stays.
                    hid = pair_block_weight(xi, yi, zi, wpos[0, k], wpos[1, k], wpos[2, k], mask, pframe)
                    image = (vi + vi) * nky
                    unp = un - image * max(hid, 1.0 * (wpos[1, k] < y_mirror))
                    un -= image * hid
                    sw = w * area[k]
                    hyd = rhoi * ((gxx - wacc[0, k]) * rx + (gyy - wacc[1, k]) * ry + (gzz - wacc[2, k]) * rz)
                    if filtered:
                        pk = pi_ + hyd
                        si = rhoi * c0 * unp * sw
                        ix += si * nkx
                        iy += si * nky
                        iz += si * nkz
                        mxx, mxy, mxz, myy, myz, mzz = sym3_add_outer(mxx, mxy, mxz, myy, myz, mzz, nkx, nky, nkz, sw)
                    else:  # the seed's, summed in its order (bitwise as before the filter)
                        pk = pi_ + rhoi * c0 * unp + hyd
                    divw -= un * sw
                    ps = (pk + pi_) * sw
                    px += ps * nkx
                    py += ps * nky
                    pz += ps * nkz
                    if use_gamma:
                        gam += _gamma_element(
                            dim, xi, yi, zi, k, wpos, wn, area, corners, size, quad, dn,
                            math.sqrt(r2), mass, inv_ds, omega,
                        )
        if filtered:
            fx, fy, fz = sym3_spectral_filter(mxx, mxy, mxz, myy, myz, mzz, ix, iy, iz, imp_r0, imp_r1)
            px += fx
            py += fy
            pz += fz
        drho[i] -= rhoi * divw
        gradp[0, i] += px
        gradp[1, i] += py
        gradp[2, i] += pz
        gamma[i] = min(1.0, max(gamma_min, 1.0 + gam)) if use_gamma else 1.0


def add_wall_terms(data, p, cells, prm, walls, table: GammaTable, opts: WallOptions, drho, gradp, gamma, n=None,
                   targets=None, profile=None):
    """Add the wall parts of continuity and grad p for ``targets`` (default: the first
    ``n``); write their gamma (ones when R1 is off). ``profile``: a CentrePlaneProfile
    whose far-side elements (behind a half hull's centre plane, seen through the hull) keep
    their geometry but pass no normal flux: they bound the fluid passes' ghosts.
    The strips are pruned at exactly R from the particle: the elements never leave the
    cell boxes they were sorted into (``WallElements.sort_into``)."""
    n = data.shape[1] if n is None else n
    targets = np.arange(n, dtype=np.int64) if targets is None else targets
    if walls.n == 0:
        gamma[targets] = 1.0
        return
    vis = np.inf if opts.visibility is None else float(opts.visibility)
    pr = _NO_PROFILE if profile is None else profile
    _wall_terms(
        targets, data, p, cells.cell, cells.grid.shape_array, cells.grid.scan_frame(math.sqrt(prm[R2]), 0.0), prm, walls.pos, walls.normal, walls.vel,
        walls.acc, walls.area, walls.corners, walls.size, walls.quad, walls.cells.start, table.mass, table.inv_ds,
        table.omega, bool(opts.gamma), vis, float(opts.gamma_min), float(opts.mirror_y0), drho, gradp, gamma,
        pr.weight, pr.frame, float(opts.impedance_filter[0]), float(opts.impedance_filter[1]),
    )


@device
def _gamma_within(dim, xi, yi, zi, k, wpos, wn, area, corners, size, quad, r2max, mass, inv_ds, omega):
    """Element k's part of gamma at a point (zero beyond the support)."""
    rx, ry, rz = wpos[0, k] - xi, wpos[1, k] - yi, wpos[2, k] - zi
    r2 = rx * rx + ry * ry + rz * rz
    if r2 >= r2max:
        return 0.0
    dn = rx * wn[0, k] + ry * wn[1, k] + rz * wn[2, k]
    return _gamma_element(dim, xi, yi, zi, k, wpos, wn, area, corners, size, quad, dn, math.sqrt(r2), mass, inv_ds,
                          omega)


@serial
def _gamma_points(pts, wpos, wn, area, corners, size, quad, dim, r2max, mass, inv_ds, omega, out):
    for i in range(pts.shape[1]):
        xi, yi, zi = pts[0, i], pts[1, i], pts[2, i]
        g = 0.0
        for k in range(area.size):
            g += _gamma_within(dim, xi, yi, zi, k, wpos, wn, area, corners, size, quad, r2max, mass, inv_ds, omega)
        out[i] = 1.0 + g


@parallel
def _gamma_points_cells(pts, pcell, shape, wstart, wpos, wn, area, corners, size, quad, dim, r2max, mass, inv_ds,
                        omega, out):
    for q in prange(pts.shape[1]):
        xi, yi, zi = pts[0, q], pts[1, q], pts[2, q]
        x0, x1, y0, y1, z0, z1 = cell_window(pcell[q], shape)
        nx, ny = shape[0], shape[1]
        g = 0.0
        for jz in range(z0, z1):
            for jy in range(y0, y1):
                row = nx * (jy + ny * jz)
                for k in range(wstart[row + x0], wstart[row + x1 + 1]):
                    g += _gamma_within(dim, xi, yi, zi, k, wpos, wn, area, corners, size, quad, r2max, mass, inv_ds,
                                       omega)
        out[q] = 1.0 + g


def gamma_near(points: np.ndarray, walls, kernel: Kernel, table: GammaTable | None = None) -> np.ndarray:
    """``gamma_at`` through the walls' cell list (``walls.sort_into(grid)`` done): the same
    elements in the same order (equal to round-off, 2e-15, tests/test_walls.py), for the cost of
    the elements within reach instead of all of them (the free-surface scan of a towing run
    samples ~10^5 points against ~10^5 hull and tank elements)."""
    grid = walls.cells.grid
    if kernel.radius > grid.search_radius * (1 + 1e-12):
        raise ValueError("the kernel's support exceeds the walls' cell grid")
    table = table or GammaTable(kernel)
    pts = np.ascontiguousarray(points, dtype=float)
    out = np.empty(pts.shape[1])
    _gamma_points_cells(pts, grid.cell_ids(pts), grid.shape_array, walls.cells.start, walls.pos, walls.normal,
                        walls.area, walls.corners, walls.size, walls.quad, kernel.dim, kernel.radius**2, table.mass,
                        table.inv_ds, table.omega, out)
    return out


def gamma_at(points: np.ndarray, walls, kernel: Kernel) -> np.ndarray:
    """Geometric gamma at arbitrary points (3, n) by brute force over all elements
    (no clipping): for tests, diagnostics and the free-surface colour function."""
    table = GammaTable(kernel)
    out = np.empty(points.shape[1])
    _gamma_points(
        np.ascontiguousarray(points, dtype=float), walls.pos, walls.normal, walls.area, walls.corners,
        walls.size, walls.quad, kernel.dim, kernel.radius**2, table.mass, table.inv_ds, table.omega, out,
    )
    return out


def flat_wall_gamma(d, kernel: Kernel) -> np.ndarray:
    """Kernel mass on the fluid side of an infinite flat wall at distance d (METHOD.md 2.4):
    3D: 1 - 2 pi int_d^R W(s) s (s - d) ds;  2D: 1 - int_d^R W(s) 2 s arccos(d/s) ds."""
    d = np.atleast_1d(np.asarray(d, dtype=float))
    out = np.empty_like(d)
    for i, di in enumerate(d):
        s = np.linspace(max(di, 0.0), kernel.radius, 20001)
        if kernel.dim == 3:
            f = 2.0 * math.pi * kernel.w(s) * s * (s - di)
        else:
            f = kernel.w(s) * 2.0 * s * np.arccos(np.clip(di / np.maximum(s, 1e-300), -1, 1))
        out[i] = 1.0 - np.trapezoid(f, s)
    return out
