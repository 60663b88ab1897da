"""The communicator: ``MPIComm`` over mpi4py's COMM_WORLD, or ``SerialComm`` with the
same methods when mpi4py is missing or the run has one rank, so that one code path
serves a laptop and a cluster.

Messages are numpy arrays or small Python objects (pickled by mpi4py); the neighbour
exchange posts every receive before waiting, so it cannot deadlock however the ranks
are ordered.
"""

from __future__ import annotations

import os
import sys

import numpy as np


class SerialComm:
    rank = 0
    size = 1

    def allreduce(self, value, op: str = "sum"):
        return value

    def allgather(self, obj) -> list:
        return [obj]

    def gather(self, obj, root: int = 0):
        return [obj]

    def bcast(self, obj, root: int = 0):
        return obj

    def exchange(self, sends: dict) -> dict:
        """sends: {rank: payload}; returns {rank: payload received from it}."""
        return dict(sends) if 0 in sends else {}

    def exchange_arrays(self, sends: dict, recv_shapes: dict) -> dict:
        return {r: np.array(a) for r, a in sends.items()} if 0 in sends else {}

    def barrier(self) -> None:
        pass

    def abort(self, code: int = 1) -> None:
        sys.exit(code)

    def ranks_per_node(self) -> int:
        return 1


class MPIComm:
    def __init__(self, comm):
        from mpi4py import MPI

        self._MPI = MPI
        self.comm = comm
        self.rank = comm.Get_rank()
        self.size = comm.Get_size()
        self._ops = {"sum": MPI.SUM, "min": MPI.MIN, "max": MPI.MAX}

    def allreduce(self, value, op: str = "sum"):
        return self.comm.allreduce(value, op=self._ops[op])

    def allgather(self, obj) -> list:
        return self.comm.allgather(obj)

    def gather(self, obj, root: int = 0):
        return self.comm.gather(obj, root=root)

    def bcast(self, obj, root: int = 0):
        return self.comm.bcast(obj, root=root)

    def exchange(self, sends: dict, tag: int = 7) -> dict:
        """Send sends[r] to every rank r in ``sends`` and receive one message from each of
        them (the pattern is symmetric: a rank that sends to r also receives from r)."""
        reqs = [self.comm.isend(payload, dest=r, tag=tag) for r, payload in sends.items()]
        got = {r: self.comm.recv(source=r, tag=tag) for r in sends}
        for q in reqs:
            q.wait()
        return got

    def exchange_arrays(self, sends: dict, recv_shapes: dict, tag: int = 11) -> dict:
        """Like ``exchange`` for float64 arrays of known shapes, without pickling: the
        buffers go straight to MPI (the per-stage halo refresh)."""
        got = {r: np.empty(recv_shapes[r]) for r in recv_shapes}
        reqs = [self.comm.Irecv(got[r], source=r, tag=tag) for r in recv_shapes]
        bufs = {r: np.ascontiguousarray(a, dtype=np.float64) for r, a in sends.items()}
        reqs += [self.comm.Isend(b, dest=r, tag=tag) for r, b in bufs.items()]
        self._MPI.Request.Waitall(reqs)
        return got

    def barrier(self) -> None:
        self.comm.Barrier()

    def abort(self, code: int = 1) -> None:
        sys.stderr.flush()
        self.comm.Abort(code)

    def ranks_per_node(self) -> int:
        local = self.comm.Split_type(self._MPI.COMM_TYPE_SHARED)
        n = local.Get_size()
        local.Free()
        return n


_COMM = None


def get_comm():
    """The run's communicator: MPI when launched by mpiexec with more than one rank."""
    global _COMM
    if _COMM is not None:
        return _COMM
    launched = any(k in os.environ for k in ("PMI_RANK", "PMI_SIZE", "OMPI_COMM_WORLD_SIZE", "PMIX_RANK",
                                             "MPI_LOCALNRANKS", "HYDRA_CONTROL_FD"))
    if launched:
        try:
            from mpi4py import MPI
        except ImportError:
            _COMM = SerialComm()
            return _COMM
        comm = MPI.COMM_WORLD
        _COMM = MPIComm(comm) if comm.Get_size() > 1 else SerialComm()
    else:
        _COMM = SerialComm()
    return _COMM
