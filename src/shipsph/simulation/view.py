"""The whole run as one serial model, for everything that measures or writes it.

On one rank or many, outputs are computed on a replica of the model (``Model.replica``)
that holds every rank's particles in global-id order, on rank 0: sums over particles then
run in the same order on any number of ranks (the same digits), and measuring (which sorts
particles and refreshes derived fields) never touches the model that runs.
"""

from __future__ import annotations

from shipsph.particles import ParticleStore
from shipsph.simulation.restart import SavedState, swapped_in


class GlobalView:
    """A new replica at every call, dropped by the caller: it is built between steps, when the
    RK4 stage buffers (larger than a replica) are free, so it adds nothing to a run's peak memory."""

    def __init__(self, model, comm):
        self.model, self.comm = model, comm

    def __call__(self, saved: SavedState | None = None):
        """The replica holding the run's state now (or ``saved``) on rank 0, None on the other
        ranks. Collective under MPI."""
        if saved is not None:
            with swapped_in(self.model, saved):
                return self()
        m = self.model
        state = m.global_state()
        got = m.gather()
        if got is None:
            return None
        data, gid, kind = got
        r = m.replica(ParticleStore(max(gid.size, 1)))
        r.store.append_columns(data, gid, kind)
        r.load_state(state)
        return r
