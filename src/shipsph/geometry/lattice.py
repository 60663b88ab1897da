"""Cartesian particle lattices."""

from __future__ import annotations

import math

import numpy as np

from shipsph import memory


def lattice_box(lo, hi, dx: float, dim: int) -> np.ndarray:
    """Points of spacing dx filling [lo, hi], the first/last layers dx/2 inside each face.

    Returns (n, 3); in 2D the y coordinate is 0 (the x-z plane).
    """
    lo = np.asarray(lo, dtype=float)
    hi = np.asarray(hi, dtype=float)
    counts = [1 if dim == 2 and a == 1 else max(0, int(np.floor((hi[a] - lo[a]) / dx + 1e-9))) for a in range(3)]
    memory.require(math.prod(counts), memory.BYTES_PER_PARTICLE, "particles")  # before anything is allocated
    axes = []
    for a in range(3):
        if dim == 2 and a == 1:
            axes.append(np.zeros(1))
            continue
        axes.append(lo[a] + dx * (np.arange(counts[a]) + 0.5))
    g = np.meshgrid(*axes, indexing="ij")
    return np.stack([c.ravel() for c in g], axis=1)


#: coarse over fine spacing of a layered lattice, as (p, q): dx_c = p/q dx, and the two lattices
#: meet every p dx = q dx_c (METHOD 6). "3:2" (the seed's) puts the coarse layer at h/dx = 0.89
#: (about 80 neighbours with the Gaussian); "4:3" at h/dx = 1.0 (113): fewer savings, a coarse
#: layer nearer the fine one's accuracy (validation/README.md, multi-resolution)
LAYER_RATIOS = {"3:2": (3, 2), "4:3": (4, 3)}


class Layers:
    """Two horizontal lattices at constant h (METHOD 6, seed 5.2): spacing ``dx`` at and above
    ``z_interface`` [m], ``p/q dx`` below it (``ratio`` a key of LAYER_RATIOS). ``period`` =
    p dx = q dx_c: lengths that are multiples of it hold both lattices exactly, and a shift by
    it maps each onto itself."""

    def __init__(self, dx: float, z_interface: float, ratio: str = "3:2",
                 placement: tuple[float, float, float] | None = None):
        p, q = LAYER_RATIOS[ratio]
        self.dx, self.z_interface, self.ratio = float(dx), float(z_interface), ratio
        self.dx_coarse = p * self.dx / q
        self.period = p * self.dx
        # (z_surface, z_bottom, depth) of ``below_surface``: what places the interface at another dx
        self.placement = placement

    @classmethod
    def below_surface(cls, dx: float, z_surface: float, z_bottom: float, depth: float,
                      ratio: str = "3:2") -> "Layers":
        """The interface ``depth`` [m] (or a little more) below ``z_surface``, on the period
        grid counted from ``z_bottom`` so both lattices meet the bottom at half a spacing."""
        period = LAYER_RATIOS[ratio][0] * dx
        levels = math.floor((z_surface - depth - z_bottom) / period + 1e-9)
        if levels < 1:
            raise ValueError(f"an interface {depth:g} m below the surface leaves less than one coarse period "
                             f"({period:g} m) of water above the bottom")
        return cls(dx, z_bottom + levels * period, ratio, placement=(z_surface, z_bottom, depth))

    def commensurate(self, length: float) -> bool:
        return abs(length / self.period - round(length / self.period)) < 1e-6


def is_coarse(volume: np.ndarray, dx: float, dim: int) -> np.ndarray:
    """Which particles of volume m/rho0 [m^3, m^2 in 2D] belong to a coarse layer of a lattice
    whose fine spacing is dx, for any ratio of LAYER_RATIOS: above the geometric mean of dx^d and
    the smallest coarse volume (the volumes differ by (p/q)^d, the densities by ~1 %). The layer
    is carried by the mass alone, so this needs no other state (docs/design-notes.md)."""
    smallest = min(p / q for p, q in LAYER_RATIOS.values())
    return np.asarray(volume) > dx**dim * smallest ** (0.5 * dim)


def layered_lattice_box(lo, hi, layers: Layers | None, dx: float, dim: int) -> tuple[np.ndarray, np.ndarray | float]:
    """(points (n, 3), spacing) filling [lo, hi]: ``lattice_box`` at dx when ``layers`` is None
    (spacing the float dx), else the fine lattice above the interface and the coarse one below
    it, both from the same corner ``lo`` (spacing per point)."""
    if layers is None:
        return lattice_box(lo, hi, dx, dim), dx
    lo, hi = np.asarray(lo, dtype=float), np.asarray(hi, dtype=float)
    z_i = min(max(layers.z_interface, lo[2]), hi[2])
    fine = lattice_box([lo[0], lo[1], z_i], hi, layers.dx, dim) if hi[2] > z_i else np.zeros((0, 3))
    coarse = lattice_box(lo, [hi[0], hi[1], z_i], layers.dx_coarse, dim) if z_i > lo[2] else np.zeros((0, 3))
    pts = np.concatenate([coarse, fine])
    return pts, np.concatenate([np.full(len(coarse), layers.dx_coarse), np.full(len(fine), layers.dx)])
