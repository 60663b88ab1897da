"""The scan window of a cell: the one place that decodes cell ids for the gather loops.

Two ways to walk the window:

* ``cell_window`` gives the full (2 reach + 1)^d box of cells, one contiguous x-strip of
  sorted particles per (y, z) row;
* ``strip_range`` (``row_gap`` + ``pruned_strip``) shortens each strip to the cells whose box comes within
  the pruning radius of the particle (a frame from ``CellGrid.scan_frame``), and skip rows
  that cannot hold a neighbour. In 3D with cells of R (1 + skin) / 2 this scans ~780
  candidates per particle instead of ~1 700 (strips stay contiguous, so loops still vectorise).
"""

from __future__ import annotations

import math

from shipsph.backend import device

# frame layout (CellGrid.scan_frame): origin x, y, z, cell size, pruning radius squared
FRAME_OX, FRAME_OY, FRAME_OZ, FRAME_CELL, FRAME_R2 = 0, 1, 2, 3, 4


@device
def cell_window(c, shape):
    """Cell c = ix + nx (iy + ny iz) on a grid ``shape`` = (nx, ny, nz, reach):
    returns (x0, x1, y0, y1, z0, z1), the x range inclusive (one contiguous strip of sorted
    particles per (y, z) row) and the y, z ranges half-open, clipped to the grid."""
    nx, ny, nz, reach = shape[0], shape[1], shape[2], shape[3]
    ix = c % nx
    t = c // nx
    iy = t % ny
    iz = t // ny
    return (max(ix - reach, 0), min(ix + reach, nx - 1), max(iy - reach, 0), min(iy + reach + 1, ny),
            max(iz - reach, 0), min(iz + reach + 1, nz))


@device
def row_gap(v, k, origin, cell):
    """Distance from coordinate v to cell k's interval [origin + k cell, origin + (k+1) cell]."""
    lo = origin + k * cell
    return max(0.0, lo - v, v - lo - cell)


@device
def pruned_strip(xi, d2, x0, x1, frame):
    """The x-cells [a, b] (inclusive; empty when b < a) of a row at squared y-z distance
    d2 from the particle whose boxes come within the frame's pruning radius, clipped to the
    window's strip [x0, x1]."""
    r2 = frame[FRAME_R2]
    if d2 >= r2:
        return x0, x0 - 1
    half = math.sqrt(r2 - d2)
    inv = 1.0 / frame[FRAME_CELL]
    a = int(math.floor((xi - half - frame[FRAME_OX]) * inv))
    b = int(math.floor((xi + half - frame[FRAME_OX]) * inv))
    return max(a, x0), min(b, x1)


@device
def strip_range(xi, yi, zi, jy, jz, x0, x1, frame, start, nx, ny):
    """The index range [a, b) of row (jy, jz)'s pruned strip in a cell list's ``start`` array
    (a == b when the row holds no candidate). The one loop header every pruned gather uses."""
    cell = frame[FRAME_CELL]
    ez = row_gap(zi, jz, frame[FRAME_OZ], cell)
    ey = row_gap(yi, jy, frame[FRAME_OY], cell)
    sa, sb = pruned_strip(xi, ey * ey + ez * ez, x0, x1, frame)
    if sb < sa:
        return start[0], start[0]
    row = nx * (jy + ny * jz)
    return start[row + sa], start[row + sb + 1]
