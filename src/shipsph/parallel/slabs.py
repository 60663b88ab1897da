"""Slab decomposition along x by whole cell planes of the global grid (METHOD.md 8.1, 8.3).

Rank r owns the particles whose cell plane ix lies in [bounds[r], bounds[r+1]). Its halo
is the ``reach`` planes on each side (one search radius), received from the two
neighbours; every rank owns at least ``reach`` planes so that a halo never reaches past
a neighbour. The bounds are the same on every rank (computed from allgathered numbers),
so ownership is a pure function of position.
"""

from __future__ import annotations

import numpy as np


class Slabs:
    def __init__(self, n_planes: int, size: int, rank: int, reach: int, bounds=None):
        self.n_planes, self.size, self.rank, self.reach = int(n_planes), int(size), int(rank), int(reach)
        self.min_planes = max(self.reach, 2)
        if self.size * self.min_planes > self.n_planes:
            raise ValueError(f"{self.size} ranks need at least {self.size * self.min_planes} cell planes along x; "
                             f"the grid has {self.n_planes}: use fewer ranks or a finer grid.")
        if bounds is None:
            bounds = np.linspace(0, self.n_planes, self.size + 1).round().astype(np.int64)
        self.bounds = np.asarray(bounds, dtype=np.int64)

    @property
    def lo(self) -> int:
        return int(self.bounds[self.rank])

    @property
    def hi(self) -> int:
        return int(self.bounds[self.rank + 1])

    def owner(self, ix: np.ndarray) -> np.ndarray:
        return np.searchsorted(self.bounds, ix, side="right") - 1

    def neighbours(self) -> list[int]:
        return [r for r in (self.rank - 1, self.rank + 1) if 0 <= r < self.size]

    def halo_send_mask(self, ix: np.ndarray, to: int) -> np.ndarray:
        """Owned particles (by plane ix) the neighbour ``to`` needs as its halo."""
        if to == self.rank - 1:
            return ix < self.lo + self.reach
        return ix >= self.hi - self.reach

    def balanced(self, plane_counts: np.ndarray) -> "Slabs":
        """Bounds splitting the particles evenly (for the start), each slab >= min_planes."""
        c = np.cumsum(plane_counts, dtype=np.float64)
        total = c[-1] if c.size else 0.0
        b = [0]
        for r in range(1, self.size):
            target = total * r / self.size
            k = int(np.searchsorted(c, target, side="left")) + 1
            k = max(k, b[-1] + self.min_planes)
            k = min(k, self.n_planes - (self.size - r) * self.min_planes)
            b.append(k)
        b.append(self.n_planes)
        return Slabs(self.n_planes, self.size, self.rank, self.reach, b)

    def loads(self, plane_counts: np.ndarray) -> np.ndarray:
        c = np.concatenate([[0], np.cumsum(plane_counts)])
        return c[self.bounds[1:]] - c[self.bounds[:-1]]

    def diffused(self, plane_counts: np.ndarray, threshold: float) -> "Slabs":
        """One call of the diffusive balancer (seed 2.3): for each interface, even ones then
        odd ones, when one side is above (1 + threshold) x the mean load the heavier rank
        hands whole planes at its edge to its lighter neighbour, about half the difference.
        Only neighbours exchange particles (through the migration that follows); every rank
        computes the same bounds from the same global plane histogram."""
        counts = np.asarray(plane_counts, dtype=np.float64)
        b = self.bounds.copy()
        mean = counts.sum() / self.size
        for parity in (0, 1):
            for i in range(parity, self.size - 1, 2):  # the interface b[i + 1] between ranks i and i + 1
                loads = Slabs(self.n_planes, self.size, self.rank, self.reach, b).loads(counts)
                left, right = i, i + 1
                if max(loads[left], loads[right]) <= (1.0 + threshold) * mean:
                    continue
                donor = left if loads[left] > loads[right] else right
                excess = 0.5 * abs(loads[left] - loads[right])
                room = (b[donor + 1] - b[donor]) - self.min_planes
                moved, k = 0.0, 0
                while k < room:
                    plane = b[i + 1] - 1 - k if donor == left else b[i + 1] + k
                    if moved + 0.5 * counts[plane] > excess:
                        break
                    moved += counts[plane]
                    k += 1
                b[i + 1] += -k if donor == left else k
        return Slabs(self.n_planes, self.size, self.rank, self.reach, b)
