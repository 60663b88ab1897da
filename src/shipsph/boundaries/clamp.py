"""Normal-only wall clamp (METHOD.md 2.4 R2) and the penetration count.

After each full step, for every particle with wall elements in its support, the signed
distance to each element plane d = (r_k - r_i).n_k is checked on elements whose
tangential offset is below their size (the element "under" the particle). If
d < d_min the particle is moved along -n_k to d_min and an approaching normal velocity
component (relative to the wall) is removed. Tangential velocity is untouched: free slip
is preserved. Elements are visited in their sorted order, so the result is deterministic.
"""

from __future__ import annotations

import math

import numpy as np

from shipsph.backend import parallel, prange
from shipsph.geometry.profile import CentrePlaneProfile, pair_blocked
from shipsph.neighbours.window import cell_window

_NO_PROFILE = CentrePlaneProfile.none()


@parallel
def _clamp(n, data, cell, shape, wpos, wn, wvel, area, wstart, dim, r2max, d_min, d_back, events, mask, pframe):
    nx, ny = shape[0], shape[1]
    for i in prange(n):
        x0, x1, y0, y1, z0, z1 = cell_window(cell[i], shape)
        hit = 0
        for jz in range(z0, z1):
            for jy in range(y0, y1):
                row = nx * (jy + ny * jz)
                for k in range(wstart[row + x0], wstart[row + x1 + 1]):
                    rx = wpos[0, k] - data[0, i]
                    ry = wpos[1, k] - data[1, i]
                    rz = wpos[2, k] - data[2, i]
                    r2 = rx * rx + ry * ry + rz * rz
                    if r2 >= r2max:
                        continue
                    nkx, nky, nkz = wn[0, k], wn[1, k], wn[2, k]
                    d = rx * nkx + ry * nky + rz * nkz
                    if d >= d_min or d < -d_back:
                        continue
                    if pair_blocked(data[0, i], data[1, i], data[2, i], wpos[0, k], wpos[1, k], wpos[2, k], mask, pframe):
                        continue  # the far side of a half hull (geometry.profile)
                    tx, ty, tz = rx - d * nkx, ry - d * nky, rz - d * nkz
                    foot = area[k] if dim == 2 else math.sqrt(area[k])
                    if tx * tx + ty * ty + tz * tz >= foot * foot:
                        continue
                    shift = d_min - d
                    data[0, i] -= shift * nkx
                    data[1, i] -= shift * nky
                    data[2, i] -= shift * nkz
                    un = (data[3, i] - wvel[0, k]) * nkx + (data[4, i] - wvel[1, k]) * nky + (data[5, i] - wvel[2, k]) * nkz
                    if un > 0.0:
                        data[3, i] -= un * nkx
                        data[4, i] -= un * nky
                        data[5, i] -= un * nkz
                    hit = 1
        events[i] = hit


def clamp_to_walls(data, cell, grid, walls, d_min: float, d_back: float, n=None, profile=None) -> int:
    """Apply the clamp in place to the first n particles; returns the number of particles moved.
    ``profile``: a CentrePlaneProfile; elements behind it are not the particle's walls.

    cell: cell ids of the current positions on ``grid`` (the grid ``walls`` is sorted on).
    d_back: elements further than this behind the particle are ignored (thin-body side).
    """
    n = data.shape[1] if n is None else n
    if walls.n == 0 or n == 0:
        return 0
    events = np.zeros(n, dtype=np.int8)
    r = grid.search_radius
    pr = _NO_PROFILE if profile is None else profile
    _clamp(n, data, cell, grid.shape_array, walls.pos, walls.normal, walls.vel, walls.area,
           walls.cells.start, walls.dim, r * r, d_min, d_back, events, pr.mask, pr.frame)
    return int(events.sum())


@parallel
def _behind_nearest(n, data, cell, shape, wpos, wn, area, wstart, dim, r2max, d_back, inside, mask, pframe):
    """inside[i] = 1 when particle i lies behind the plane of its nearest element (by
    centroid, the first in sorted order on a tie), less than d_back behind it and under it."""
    nx, ny = shape[0], shape[1]
    for i in prange(n):
        x0, x1, y0, y1, z0, z1 = cell_window(cell[i], shape)
        best, kbest = r2max, -1
        for jz in range(z0, z1):
            for jy in range(y0, y1):
                row = nx * (jy + ny * jz)
                for k in range(wstart[row + x0], wstart[row + x1 + 1]):
                    rx = wpos[0, k] - data[0, i]
                    ry = wpos[1, k] - data[1, i]
                    rz = wpos[2, k] - data[2, i]
                    r2 = rx * rx + ry * ry + rz * rz
                    if r2 >= best:
                        continue
                    if pair_blocked(data[0, i], data[1, i], data[2, i], wpos[0, k], wpos[1, k], wpos[2, k], mask, pframe):
                        continue  # the far side of a half hull (geometry.profile)
                    best, kbest = r2, k
        inside[i] = 0
        if kbest < 0:
            continue
        k = kbest
        rx, ry, rz = wpos[0, k] - data[0, i], wpos[1, k] - data[1, i], wpos[2, k] - data[2, i]
        d = rx * wn[0, k] + ry * wn[1, k] + rz * wn[2, k]
        if d >= 0.0 or d < -d_back:
            continue
        tx, ty, tz = rx - d * wn[0, k], ry - d * wn[1, k], rz - d * wn[2, k]
        foot = area[k] if dim == 2 else math.sqrt(area[k])
        if tx * tx + ty * ty + tz * tz < foot * foot:
            inside[i] = 1


def count_inside_walls(data, cell, grid, walls, d_back: float, n=None, profile=None) -> int:
    """Penetrations: particles behind the plane of their *nearest* wall element (d < 0, at
    most d_back, under it; ``profile`` as in ``clamp_to_walls``). Any element plane would
    also flag water outside a body, under an overhang (the Wigley's deck panels over its
    flank, which narrows below the deck: 36 false alarms at T/dx = 3); the nearest face
    tells a particle's side of a closed surface (the exact test for hulls is the winding
    number, ``inside_hull``)."""
    n = data.shape[1] if n is None else n
    if walls.n == 0 or n == 0:
        return 0
    inside = np.zeros(n, dtype=np.int8)
    pr = _NO_PROFILE if profile is None else profile
    _behind_nearest(n, data, cell, grid.shape_array, walls.pos, walls.normal, walls.area, walls.cells.start,
                    walls.dim, grid.search_radius**2, d_back, inside, pr.mask, pr.frame)
    return int(inside.sum())
