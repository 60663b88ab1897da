"""Overturning, the plunging jet and its closure in a 2D (or 2D+t) free surface.

The particles are drawn on an occupancy grid of spacing dx/2, each filling the cells within
dx of it (the holes of a lattice stretched by the flow close; an air gap wider than about
2 dx between particle centres stays open). Air
cells connected to the top of the grid are the atmosphere; air cells enclosed by water are a
cavity. Fluid cells connected to the bottom of the grid are the bulk (a detached droplet is
not). Then, column by column:

* **overturned**: a column that holds bulk fluid above at least ``min_gap`` of atmosphere above
  bulk fluid, away from
  the body (cells within ``body_margin`` of it are left out: the sheet running up a flare is
  not a jet). A detected overturning is a multivalued free surface.
* **the jet tip**: the overturned column furthest from the body (largest x); its **gap** is
  the height of air between the jet's surface and the water surface below it, the **jet
  height** the drop from the crest (the highest surface over the jet and as far again
  inward) to the tip, and the **plunge height** the crest's height above the water under the
  tip (jet height + gap: it does not change as the tip falls). The plunging-jet height H_pj
  of a run is the plunge height at the last overturned snapshot before closure: the vertical
  size of the plunging jet the seed measures (seed Fig. 6, H_pj = 0.5 H).
* **closure**: an enclosed air region of at least ``min_cavity`` appears (the jet tip has
  touched the surface below it and trapped air).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from shipsph.backend import serial

FLUID, AIR, ATMOSPHERE, SOLID = 1, 0, 2, 3


@serial
def _paint(x, z, x0, z0, cell, nx, nz, radius, grid):
    reach = int(math.ceil(radius / cell))
    r2 = radius * radius
    for p in range(x.size):
        ci = int((x[p] - x0) / cell)
        ck = int((z[p] - z0) / cell)
        for i in range(max(ci - reach, 0), min(ci + reach + 1, nx)):
            cx = x0 + (i + 0.5) * cell - x[p]
            for k in range(max(ck - reach, 0), min(ck + reach + 1, nz)):
                cz = z0 + (k + 0.5) * cell - z[p]
                if cx * cx + cz * cz <= r2 and grid[i, k] == AIR:
                    grid[i, k] = FLUID


@serial
def _flood(grid, from_value, to_value, start_row_k, connect8, stack):
    """Cells == from_value connected to row k = start_row_k become to_value (in place)."""
    nx, nz = grid.shape
    top = 0
    for i in range(nx):
        if grid[i, start_row_k] == from_value:
            grid[i, start_row_k] = to_value
            stack[top, 0] = i
            stack[top, 1] = start_row_k
            top += 1
    while top > 0:
        top -= 1
        i, k = stack[top, 0], stack[top, 1]
        for di in range(-1, 2):
            for dk in range(-1, 2):
                if di == 0 and dk == 0:
                    continue
                if not connect8 and di != 0 and dk != 0:
                    continue
                a, b = i + di, k + dk
                if 0 <= a < nx and 0 <= b < nz and grid[a, b] == from_value:
                    grid[a, b] = to_value
                    stack[top, 0] = a
                    stack[top, 1] = b
                    top += 1


@serial
def _largest_component(grid, value, stack):
    """The number of cells of the largest 4-connected region of cells == value."""
    nx, nz = grid.shape
    seen = np.zeros((nx, nz), dtype=np.uint8)
    best = 0
    for i0 in range(nx):
        for k0 in range(nz):
            if grid[i0, k0] != value or seen[i0, k0]:
                continue
            seen[i0, k0] = 1
            stack[0, 0] = i0
            stack[0, 1] = k0
            top = 1
            size = 0
            while top > 0:
                top -= 1
                i, k = stack[top, 0], stack[top, 1]
                size += 1
                for d in range(4):
                    a = i + (1 if d == 0 else -1 if d == 1 else 0)
                    b = k + (1 if d == 2 else -1 if d == 3 else 0)
                    if 0 <= a < nx and 0 <= b < nz and grid[a, b] == value and not seen[a, b]:
                        seen[a, b] = 1
                        stack[top, 0] = a
                        stack[top, 1] = b
                        top += 1
            best = max(best, size)
    return best


def _dilate(mask: np.ndarray, cells: int) -> np.ndarray:
    """``mask`` grown by ``cells`` steps of 4-connectivity."""
    out = mask.copy()
    for _ in range(cells):
        grown = out.copy()
        grown[1:] |= out[:-1]
        grown[:-1] |= out[1:]
        grown[:, 1:] |= out[:, :-1]
        grown[:, :-1] |= out[:, 1:]
        out = grown
    return out


@dataclass(frozen=True)
class BreakingState:
    """What one snapshot shows: ``overturned`` (a multivalued free surface), the jet tip's
    (x, z) [m], its ``gap`` [m] above the surface below it, the ``crest_z`` [m] over the
    overturned columns (NaN when not overturned), the enclosed air ``cavity_area`` [m^2], the
    number of overturned columns, and the wave's peak (``peak_x``, ``peak_z`` [m]): the highest
    bulk-water surface away from the body, whether or not it overturns (what a coarse run that
    does not break still shows)."""

    overturned: bool
    tip_x: float
    tip_z: float
    gap: float
    cavity_area: float
    columns: int
    crest_z: float = math.nan
    peak_x: float = math.nan
    peak_z: float = math.nan

    @property
    def jet_height(self) -> float:
        """The drop from the crest to the jet tip [m]."""
        return self.crest_z - self.tip_z

    @property
    def plunge_height(self) -> float:
        """The height of the crest above the water under the jet's tip [m]: what the jet falls."""
        return self.crest_z - (self.tip_z - self.gap)


def breaking_state(x, z, dx: float, *, lo, hi, solid=None, body_margin: float = 2.0,
                   min_cavity: float = 4.0, min_gap: float = 3.0) -> BreakingState:
    """The overturning state of the particles at (x, z) [m] in the box lo = (x0, z0), hi = (x1, z1).
    ``solid(xc, zc) -> bool array``: cells inside bodies (never air); body_margin [dx]: the band
    beside them left out of the overturning test; min_cavity [dx^2]: the smallest enclosed air
    region that counts as a closed cavity (the lattice's own holes are a fraction of dx^2);
    min_gap [dx]: the least height of air between the jet's surface and the surface below it
    (a crest roughened by a particle or two is not overturned)."""
    cell = 0.5 * dx
    # the paint reaches dx beyond each particle, a free surface lies dx/2 beyond it: an air gap
    # between two surfaces is the painted gap + dx, a surface is half a spacing inside the paint
    min_gap_cells = max(1, int(math.ceil((min_gap - 1.0) * dx / cell - 1e-9)))
    min_jet_cells = 2  # a jet at least a particle spacing thick
    x0, z0 = float(lo[0]), float(lo[1])
    nx = max(1, int(math.ceil((float(hi[0]) - x0) / cell)))
    nz = max(1, int(math.ceil((float(hi[1]) - z0) / cell)))
    grid = np.zeros((nx, nz), dtype=np.int8)
    xc = x0 + (np.arange(nx) + 0.5) * cell
    zc = z0 + (np.arange(nz) + 0.5) * cell
    near_body = np.zeros((nx, nz), dtype=bool)
    if solid is not None:
        X, Z = np.meshgrid(xc, zc, indexing="ij")
        inside = np.asarray(solid(X, Z), dtype=bool)
        # the water stands off a wall by up to a spacing: the cells within dx of the body are
        # the body's too (no enclosed air strip along it), and those within body_margin are
        # left out of the overturning test (a sheet running up a flare is not a jet)
        grown = _dilate(inside, int(math.ceil(dx / cell)))
        grid[grown] = SOLID
        near_body = _dilate(grown, int(math.ceil(body_margin * dx / cell)))
    xs = np.ascontiguousarray(x, dtype=float)
    zs = np.ascontiguousarray(z, dtype=float)
    _paint(xs, zs, x0, z0, cell, nx, nz, dx, grid)
    stack = np.empty((nx * nz + 8, 2), dtype=np.int64)
    _flood(grid, AIR, ATMOSPHERE, nz - 1, False, stack)  # air reached from the top
    cavity_area = float(_largest_component(grid, AIR, stack)) * cell * cell  # holes in the lattice are a cell or two
    bulk = grid.copy()
    _flood(bulk, FLUID, 9, 0, True, stack)  # fluid reached from the bottom
    is_bulk = (bulk == 9) & ~near_body
    is_atm = grid == ATMOSPHERE
    tops = np.full(nx, -np.inf)  # each column's highest bulk fluid surface
    overturned = []
    tip_x = tip_z = gap = crest = math.nan
    for i in range(nx):
        b, a = is_bulk[i], is_atm[i]
        if not b.any():
            continue
        k_fluid = np.flatnonzero(b)
        tops[i] = zc[k_fluid[-1]] + 0.5 * cell - 0.5 * dx
        # scanning up: bulk fluid, then atmosphere, then bulk fluid again
        above = np.flatnonzero(a[k_fluid[0]:]) + k_fluid[0]
        if above.size == 0:
            continue
        k_air = above[0]
        upper = k_fluid[k_fluid > k_air]
        if upper.size < min_jet_cells or upper[0] - k_air < min_gap_cells:
            continue
        overturned.append(i)
        if not math.isfinite(tip_x) or xc[i] > tip_x:
            tip_x = xc[i]
            tip_z = zc[upper[0]] - 0.5 * cell + 0.5 * dx
            gap = (upper[0] - k_air) * cell + dx
    columns = len(overturned)
    if columns:  # the crest the jet leaves: the highest surface over the jet and as far again inward
        i0, i1 = min(overturned), max(overturned)
        crest = float(tops[max(0, i0 - (i1 - i0 + 1)): i1 + 1].max())
    cavity = cavity_area if cavity_area >= min_cavity * dx * dx else 0.0
    wet = np.isfinite(tops)
    peak = int(np.argmax(np.where(wet, tops, -np.inf))) if wet.any() else -1
    peak_x, peak_z = (float(xc[peak]), float(tops[peak])) if peak >= 0 else (math.nan, math.nan)
    if columns == 0:
        return BreakingState(False, math.nan, math.nan, math.nan, cavity, 0, peak_x=peak_x, peak_z=peak_z)
    return BreakingState(True, float(tip_x), float(tip_z), float(gap), cavity, columns, float(crest), peak_x, peak_z)


@dataclass(frozen=True)
class BreakingHistory:
    """The run's breaking from its snapshots' states: whether it overturned, when it first
    did, the plunging-jet height H_pj (the plunge height at the last overturned snapshot
    before closure, or the largest one without closure), the closure time, the tip where
    H_pj was measured and the largest tip gap."""

    overturning: bool
    overturning_time: float
    plunging_jet_height: float
    closure_time: float
    tip_x: float
    tip_z: float
    largest_gap: float


def breaking_history(times, states) -> BreakingHistory:
    over = [i for i, s in enumerate(states) if s.overturned]
    if not over:
        return BreakingHistory(False, math.nan, math.nan, math.nan, math.nan, math.nan, math.nan)
    first = over[0]
    closure = next((i for i in range(first, len(states)) if states[i].cavity_area > 0.0), None)
    before = [i for i in over if closure is None or i < closure] or [first]
    if closure is not None:
        at = before[-1]
    else:
        at = max(before, key=lambda i: states[i].plunge_height)
    return BreakingHistory(True, float(times[first]), float(states[at].plunge_height),
                           math.nan if closure is None else float(times[closure]),
                           states[at].tip_x, states[at].tip_z, float(max(states[i].gap for i in before)))
