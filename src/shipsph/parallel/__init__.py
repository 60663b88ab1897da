"""Distributed memory: a communicator (MPI through mpi4py, or a serial stand-in with the
same interface) and the slab decomposition along x and its load balancer (METHOD.md 8)."""

from shipsph.parallel.balance import LoadBalancer, initial_slabs
from shipsph.parallel.comm import SerialComm, get_comm
from shipsph.parallel.slabs import Slabs

__all__ = ["LoadBalancer", "SerialComm", "get_comm", "Slabs", "initial_slabs"]
