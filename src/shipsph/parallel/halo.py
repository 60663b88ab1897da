"""Particles over slabs: migration, halos and the per-stage halo refresh (METHOD.md 8.2).

At the start of a step every rank (1) sends the owned particles that left its slab to
the neighbour now owning them, (2) sends the particles in its first and last ``reach``
cell planes to the neighbours, which append them as HALO (neighbours only). After the
sort by (cell, id) both sides list the exchanged particles in global-id order, so the
refreshes that follow are plain column copies in matching order: after pass 1 the
renormalised density gradient, after each stage's rates the rates themselves. A halo then
advances with exactly its owner's RK4 arithmetic and stays a bitwise copy of it, and the
summation order of every gather is the serial one: the result does not depend on the
number of ranks.
"""

from __future__ import annotations

import numpy as np

from shipsph.particles import HALO, owned


class DistributedParticles:
    def __init__(self, comm, slabs):
        self.comm = comm
        self.slabs = slabs
        self.send_idx: dict[int, np.ndarray] = {}
        self.recv_idx: dict[int, np.ndarray] = {}
        self.migrated = 0

    def planes(self, store, grid) -> np.ndarray:
        return grid.cell_coords(store.positions)[0]

    def migrate(self, store, grid) -> None:
        """Hand owned particles that crossed a slab boundary to their new owner."""
        ix = self.planes(store, grid)
        owner = self.slabs.owner(ix)
        me = self.comm.rank
        leaving = owner != me
        nbrs = self.slabs.neighbours()
        if np.any(leaving & ~np.isin(owner, nbrs)):
            far = store.ids[leaving & ~np.isin(owner, nbrs)][:5].tolist()
            raise RuntimeError(f"particles {far} moved past a neighbouring slab in one step (rank {me})")
        sends = {r: store.columns(np.flatnonzero(owner == r)) for r in nbrs}
        got = self.comm.exchange(sends)
        self.migrated += int(leaving.sum())
        store.keep(~leaving)
        for r in nbrs:
            data, gid, kind = got[r]
            store.append_columns(data, gid, kind)

    def make_halos(self, store, grid) -> None:
        ix = self.planes(store, grid)
        mine = owned(store.kinds)
        sends = {r: store.columns(np.flatnonzero(mine & self.slabs.halo_send_mask(ix, r)))
                 for r in self.slabs.neighbours()}
        got = self.comm.exchange(sends)
        for r in self.slabs.neighbours():
            data, gid, _ = got[r]
            store.append_columns(data, gid, HALO)

    def build_maps(self, store, grid) -> None:
        """After the sort: the columns to send to and receive from each neighbour, by id."""
        ix = self.planes(store, grid)
        kinds, ids = store.kinds, store.ids
        s = self.slabs
        self.send_idx, self.recv_idx = {}, {}
        for r in s.neighbours():
            send = np.flatnonzero(owned(kinds) & s.halo_send_mask(ix, r))
            side = ix < s.lo if r == s.rank - 1 else ix >= s.hi
            recv = np.flatnonzero((kinds == HALO) & side)
            self.send_idx[r] = send[np.argsort(ids[send], kind="stable")]
            self.recv_idx[r] = recv[np.argsort(ids[recv], kind="stable")]

    def refresh(self, block: np.ndarray) -> None:
        """Overwrite the halo columns of ``block`` (rows x particles) with the owners' values."""
        rows = block.shape[0]
        got = self.comm.exchange_arrays({r: block[:, idx] for r, idx in self.send_idx.items()},
                                        {r: (rows, idx.size) for r, idx in self.recv_idx.items()})
        for r, arr in got.items():
            block[:, self.recv_idx[r]] = arr
