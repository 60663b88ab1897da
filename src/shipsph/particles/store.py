"""Particle store: one packed float64 block ``data[n_fields, capacity]`` + ids and kinds.

Rows 0..6 are the prognostic state (x, y, z, u, v, w, rho) so that an RK4 stage is a
few whole-block operations and MPI packing is ``data[:, idx]``. Row 7 is the mass.
2D runs live in the x-z plane with y = v = 0, so one code path serves both dimensions.
Every particle has a global id (int64, unique for the run) and a kind (int8).
"""

from __future__ import annotations

import numpy as np

FIELDS = ("x", "y", "z", "u", "v", "w", "rho", "m")
N_PROGNOSTIC = 7
_INDEX = {name: i for i, name in enumerate(FIELDS)}

FLUID = 0
GHOST = 1  # a neighbour-only mirror image of a particle (symmetry plane)
HALO = 2  # a neighbour-only copy of a particle owned by another MPI rank
INFLOW = 3  # an inflow-buffer particle: moves with the imposed stream, a neighbour only
OUTFLOW = 4  # an outflow-buffer particle: frozen velocity and density, a neighbour only
KIND_NAMES = {FLUID: "fluid", GHOST: "ghost", HALO: "halo", INFLOW: "inflow", OUTFLOW: "outflow"}


def owned(kinds: np.ndarray) -> np.ndarray:
    """Mask of the particles this store owns (fluid and buffers; not ghosts or halos)."""
    return (kinds != GHOST) & (kinds != HALO)


def field_index(name: str) -> int:
    return _INDEX[name]


class ParticleStore:
    """Growable SoA store. ``n`` particles are live; columns beyond are spare capacity."""

    def __init__(self, capacity: int = 1024):
        capacity = max(int(capacity), 1)
        self.data = np.zeros((len(FIELDS), capacity))
        self.gid = np.zeros(capacity, dtype=np.int64)
        self.kind = np.zeros(capacity, dtype=np.int8)
        self.n = 0
        self.next_gid = 0

    # -- views -------------------------------------------------------------------------
    def __getitem__(self, name: str) -> np.ndarray:
        return self.data[_INDEX[name], : self.n]

    @property
    def live(self) -> np.ndarray:
        """All rows of the live particles (a view)."""
        return self.data[:, : self.n]

    @property
    def state(self) -> np.ndarray:
        """The prognostic block (x, y, z, u, v, w, rho) of live particles (a view)."""
        return self.data[:N_PROGNOSTIC, : self.n]

    @property
    def positions(self) -> np.ndarray:
        return self.data[0:3, : self.n]

    @property
    def velocities(self) -> np.ndarray:
        return self.data[3:6, : self.n]

    @property
    def ids(self) -> np.ndarray:
        return self.gid[: self.n]

    @property
    def kinds(self) -> np.ndarray:
        return self.kind[: self.n]

    # -- mutation ----------------------------------------------------------------------
    def reserve(self, capacity: int) -> None:
        if capacity <= self.data.shape[1]:
            return
        cap = max(capacity, int(1.5 * self.data.shape[1]))
        data = np.zeros((self.data.shape[0], cap))
        data[:, : self.n] = self.data[:, : self.n]
        gid = np.zeros(cap, dtype=np.int64)
        gid[: self.n] = self.gid[: self.n]
        kind = np.zeros(cap, dtype=np.int8)
        kind[: self.n] = self.kind[: self.n]
        self.data, self.gid, self.kind = data, gid, kind

    def add(self, pos, vel, rho, mass, kind: int = FLUID, gid=None) -> np.ndarray:
        """Append particles; returns their global ids. ``pos``/``vel`` have shape (k, 3)."""
        pos = np.atleast_2d(np.asarray(pos, dtype=float))
        k = pos.shape[0]
        vel = np.broadcast_to(np.asarray(vel, dtype=float), (k, 3))
        self.reserve(self.n + k)
        s = slice(self.n, self.n + k)
        self.data[0:3, s] = pos.T
        self.data[3:6, s] = vel.T
        self.data[6, s] = np.broadcast_to(rho, (k,))
        self.data[7, s] = np.broadcast_to(mass, (k,))
        if gid is None:
            gid = np.arange(self.next_gid, self.next_gid + k, dtype=np.int64)
        gid = np.asarray(gid, dtype=np.int64)
        self.gid[s] = gid
        self.kind[s] = kind
        self.n += k
        if k:
            self.next_gid = max(self.next_gid, int(gid.max()) + 1)
        return gid

    def append_columns(self, data: np.ndarray, gid: np.ndarray, kind) -> None:
        """Append raw columns (all rows of ``data``), keeping their ids (migration, halos)."""
        k = gid.size
        self.reserve(self.n + k)
        s = slice(self.n, self.n + k)
        self.data[:, s] = data
        self.gid[s] = gid
        self.kind[s] = kind
        self.n += k

    def columns(self, idx: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(data, gid, kind) of the particles ``idx`` (copies), the unit of every message."""
        return self.data[:, : self.n][:, idx], self.gid[: self.n][idx], self.kind[: self.n][idx]

    def permute(self, perm: np.ndarray) -> None:
        """Reorder live particles: new i is old ``perm[i]``."""
        n = self.n
        self.data[:, :n] = self.data[:, :n][:, perm]
        self.gid[:n] = self.gid[:n][perm]
        self.kind[:n] = self.kind[:n][perm]

    def keep(self, mask: np.ndarray) -> None:
        """Drop particles where ``mask`` is False, preserving order."""
        idx = np.flatnonzero(mask)
        k = idx.size
        self.data[:, :k] = self.data[:, : self.n][:, idx]
        self.gid[:k] = self.gid[: self.n][idx]
        self.kind[:k] = self.kind[: self.n][idx]
        self.n = k

    def copy(self) -> "ParticleStore":
        other = ParticleStore(max(self.n, 1))
        other.data[:, : self.n] = self.live
        other.gid[: self.n] = self.ids
        other.kind[: self.n] = self.kinds
        other.n, other.next_gid = self.n, self.next_gid
        return other
