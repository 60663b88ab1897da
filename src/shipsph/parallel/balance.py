"""The diffusive load balancer of the slab decomposition (seed section 2.3, METHOD.md 8).

Every ``every`` steps the interfaces between neighbouring slabs move by whole cell planes
towards the less loaded rank (``Slabs.diffused``); the particles follow at the next
migration. The load of a cell plane is its particle count, or with ``by == "time"`` its
particles times the compute seconds per particle its owner measured since the last call
(near walls a particle costs several times more than in the bulk). The decomposition then
depends on timings; the answer does not (it is the same on any decomposition).
"""

from __future__ import annotations

import time

import numpy as np

from shipsph.parallel.slabs import Slabs


def plane_histogram(comm, plane_of: np.ndarray, n_planes: int, weight: float = 1.0) -> np.ndarray:
    """Particles per x cell plane (``plane_of``: each owned particle's plane) times ``weight``,
    summed over the ranks (collective)."""
    return comm.allreduce(np.bincount(plane_of, minlength=n_planes) * float(weight), "sum")


def initial_slabs(comm, plane_of: np.ndarray, n_planes: int, reach: int) -> Slabs:
    """Slabs balanced by particle count, from the planes of the particles every rank holds."""
    return Slabs(n_planes, comm.size, comm.rank, reach).balanced(np.bincount(plane_of, minlength=n_planes))


class LoadBalancer:
    """every: steps between calls (0: never); threshold: a rank's load may exceed the mean by
    this fraction; by: "particles" or "time" (measured compute seconds)."""

    def __init__(self, every: int = 0, threshold: float = 0.1, by: str = "particles"):
        if by not in ("particles", "time"):
            raise ValueError(f"balance by 'particles' or 'time', not {by!r}")
        self.every, self.threshold, self.by = int(every), float(threshold), by
        self.seconds = 0.0  # wall time spent balancing
        self._compute_mark = 0.0

    def due(self, step: int) -> bool:
        return self.every > 0 and step % self.every == 0

    def balance(self, comm, slabs: Slabs, plane_of: np.ndarray, compute_seconds: float) -> Slabs:
        """One call (collective): the new slabs. ``compute_seconds``: this rank's total compute
        time so far (halo waits excluded), used when balancing by time."""
        t0 = time.perf_counter()
        weight = 1.0
        if self.by == "time":
            spent, self._compute_mark = compute_seconds - self._compute_mark, compute_seconds
            n = plane_of.size
            ready = comm.allreduce(int(spent > 0.0 and n > 0), "min")
            weight = spent / max(n, 1) if ready else 1.0
        new = slabs.diffused(plane_histogram(comm, plane_of, slabs.n_planes, weight), self.threshold)
        self.seconds += time.perf_counter() - t0
        return new
