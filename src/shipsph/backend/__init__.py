"""Compute backend: the only package that imports numba.

Physics, kernels and neighbour search are written as plain Python functions and
compiled through the decorators re-exported here, so that a second backend (CUDA)
is one new module rather than a second copy of the physics (ARCHITECTURE.md section 3).
"""

from shipsph.backend.cpu import (
    cache_folder,
    device,
    parallel,
    prange,
    serial,
    set_threads,
    threading_info,
    get_threads,
)

__all__ = [
    "cache_folder",
    "device",
    "parallel",
    "prange",
    "serial",
    "set_threads",
    "get_threads",
    "threading_info",
]
