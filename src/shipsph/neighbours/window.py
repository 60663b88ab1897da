"""The scan window of a cell: the one place that decodes cell ids for the gather loops."""

from __future__ import annotations

from shipsph.backend import device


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
