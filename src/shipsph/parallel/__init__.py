"""Distributed memory: a communicator (MPI through mpi4py, or a serial stand-in with the
same interface) and the slab decomposition along x (METHOD.md 8)."""

from shipsph.parallel.comm import SerialComm, get_comm
from shipsph.parallel.slabs import Slabs

__all__ = ["SerialComm", "get_comm", "Slabs"]
