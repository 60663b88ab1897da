"""Which particles meet a pair through a half hull's centre-plane profile (METHOD 2.4 R3).

The profile's ``near`` raster flags every particle whose support *can* reach the profile
(a quarter of the fluid beside a Wigley at T/dx = 4: the whole band under the keel), but
only a tenth of those has a partner behind the plane whose segment crosses inside it. The
exact test here visits, for each flagged particle, only the partners behind the plane (a
comparison for every other candidate, no kernel), so the slower blocking variant of the
passes (``gather.double``) runs for the particles that need it and every other particle
keeps the fast loop. It depends on the positions alone: the same on any number of ranks.
"""

from __future__ import annotations

import numpy as np

from shipsph.backend import device, parallel, prange
from shipsph.geometry.profile import PROFILE_Y0, pair_blocked
from shipsph.neighbours.window import cell_window, strip_range
from shipsph.physics.params import R2


@device
def _has_pair_through(i, data, cell, start, shape, frame, r2max, y_plane, mask, pframe):
    """True when particle i has a partner within the support behind the plane whose segment
    crosses inside the profile (the first one found ends the scan)."""
    xi, yi, zi = data[0, i], data[1, i], data[2, i]
    x0, x1, y0, y1, z0, z1 = cell_window(cell[i], shape)
    nx, ny = shape[0], shape[1]
    for jz in range(z0, z1):
        for jy in range(y0, y1):
            a, b = strip_range(xi, yi, zi, jy, jz, x0, x1, frame, start, nx, ny)
            for j in range(a, b):
                yj = data[1, j]
                if yj >= y_plane:
                    continue
                dx, dy, dz = data[0, j] - xi, yj - yi, data[2, j] - zi
                if dx * dx + dy * dy + dz * dz < r2max and pair_blocked(xi, yi, zi, data[0, j], yj, data[2, j],
                                                                          mask, pframe):
                    return True
    return False


@parallel
def _meets_profile(cand, data, cell, start, shape, frame, prm, mask, pframe, out):
    for t in prange(cand.size):
        out[t] = _has_pair_through(cand[t], data, cell, start, shape, frame, prm[R2], pframe[PROFILE_Y0], mask,
                                   pframe)


def split_by_profile(data, cells, prm, frame, targets, profile) -> tuple[np.ndarray, np.ndarray]:
    """(targets with no pair through ``profile``, targets with at least one) for the pruning
    ``frame`` of the passes (``gather.scan_frame``); both keep the order of ``targets``."""
    _, cand = profile.split(data, targets)
    if cand.size == 0:
        return targets, cand
    hit = np.zeros(cand.size, dtype=np.bool_)
    _meets_profile(cand, data, cells.cell, cells.start, cells.grid.shape_array, frame, prm, profile.mask,
                   profile.frame, hit)
    blocked = cand[hit]
    if blocked.size == 0:
        return targets, blocked
    return targets[~np.isin(targets, blocked, assume_unique=True)], blocked
