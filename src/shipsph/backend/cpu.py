"""CPU backend: numba decorators, thread control and threading diagnostics.

Rules (ARCHITECTURE.md section 6): compiled code never raises, it reports through
flags; parameters travel as arguments; the same scalar source is used by every loop.

Fast-math: only the reassociation / contraction / reciprocal flags are enabled so that
LLVM may vectorise the pair reductions. ``nnan``/``ninf`` stay off, so NaN guards keep
working. Reassociation changes the summation grouping but not its dependence on the
data: the result is still a pure function of the (cell, id)-sorted neighbour order,
which is what makes runs reproducible across thread and rank counts.
"""

from __future__ import annotations

import os

import numba
from numba import njit, prange

FASTMATH = {"reassoc", "contract", "arcp", "nsz"}

__all__ = ["device", "serial", "parallel", "prange", "set_threads", "get_threads", "threading_info"]


def device(fn):
    """Compile a scalar helper called from other compiled functions (always inlined by LLVM)."""
    return njit(cache=True, fastmath=FASTMATH, inline="always")(fn)


def serial(fn):
    """Compile a serial loop."""
    return njit(cache=True, fastmath=FASTMATH)(fn)


def parallel(fn):
    """Compile a threaded gather loop (``prange`` over particles)."""
    return njit(cache=True, parallel=True, fastmath=FASTMATH)(fn)


def set_threads(n: int | None) -> int:
    """Set the number of threads used by ``parallel`` loops (None: all available)."""
    n_max = numba.config.NUMBA_NUM_THREADS
    n = n_max if n is None else max(1, min(int(n), n_max))
    numba.set_num_threads(n)
    return n


def get_threads() -> int:
    return numba.get_num_threads()


def threading_info() -> dict:
    """Threading layer, thread count and numba version (for ``shipsph info``)."""
    try:
        layer = numba.threading_layer()
    except ValueError:  # no parallel function has run yet
        layer = "not initialised"
    return {
        "numba": numba.__version__,
        "threading_layer": layer,
        "threads": numba.get_num_threads(),
        "max_threads": numba.config.NUMBA_NUM_THREADS,
        "NUMBA_NUM_THREADS_env": os.environ.get("NUMBA_NUM_THREADS"),
    }
