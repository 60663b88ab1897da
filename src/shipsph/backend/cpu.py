"""CPU backend: numba decorators, thread control and threading diagnostics.

Rules (ARCHITECTURE.md section 6): compiled code never raises, it reports through
flags; parameters travel as arguments; the same scalar source is used by every loop.

Fast-math: only the reassociation / contraction / reciprocal flags are enabled so that
LLVM may vectorise the pair reductions. ``nnan``/``ninf`` stay off, so NaN guards keep
working. Reassociation changes the summation grouping but not its dependence on the
data: the result is still a pure function of the (cell, id)-sorted neighbour order,
which is what makes runs reproducible across thread and rank counts.

Cached code only: with ``reassoc`` a ``parallel=True`` kernel that a process compiles itself
and the same kernel loaded from numba's on-disk cache round differently (1e-13 after two
steps; the loaded gufunc is re-linked and re-optimised, numba issues #8085 and #10617), so a
restart after a cold first run, or MPI ranks of which one compiled, would not be bitwise
equal. Dropping ``reassoc`` removes the difference but halves the throughput (measured), so
instead every parallel kernel runs code loaded from the cache: a signature missing from the
cache is compiled by a child process, under a file lock, and then loaded (``CachedKernel``).
"""

from __future__ import annotations

import functools
import hashlib
import importlib
import os
import pickle
import subprocess
import sys
import warnings
from contextlib import contextmanager

import numba
from numba import njit, prange
from numba._dispatcher import compute_fingerprint
from numba.core.caching import FunctionCache

FASTMATH = {"reassoc", "contract", "arcp", "nsz"}

__all__ = ["device", "serial", "parallel", "prange", "set_threads", "get_threads", "threading_info", "cache_folder",
           "CachedKernel"]

#: every parallel kernel by a key its module recreates on import (the child finds it there)
_REGISTRY: dict[str, "CachedKernel"] = {}


@functools.lru_cache(maxsize=1)
def source_hash() -> str:
    """SHA-256 of every Python source file of the package (path and contents)."""
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    h = hashlib.sha256()
    for top, dirs, files in os.walk(root):
        dirs[:] = sorted(d for d in dirs if d != "__pycache__")
        for name in sorted(f for f in files if f.endswith(".py")):
            path = os.path.join(top, name)
            h.update(os.path.relpath(path, root).encode())
            with open(path, "rb") as fh:
                h.update(fh.read())
    return h.hexdigest()


class SourceAwareCache(FunctionCache):
    """numba's on-disk cache, keyed also by the package's source (``source_hash``).

    numba keys a cached function by its own bytecode and its file's time stamp only, so a
    kernel whose inlined helper lives in another module (the kernels, the scan window,
    ``physics.params`` constants) would load stale machine code after that module changed.
    With the package hash in the key every kernel is recompiled after any source change:
    slower after an edit, never wrong."""

    def _index_key(self, sig, codegen):
        key = super()._index_key(sig, codegen)
        return key[:2] + (tuple(key[2]) + (source_hash(),),)


def _source_aware(dispatcher):
    if hasattr(dispatcher, "_cache"):  # not under NUMBA_DISABLE_JIT
        dispatcher._cache = SourceAwareCache(dispatcher.py_func)
    return dispatcher


def device(fn):
    """Compile a scalar helper called from other compiled functions (always inlined by LLVM)."""
    return _source_aware(njit(cache=True, fastmath=FASTMATH, inline="always")(fn))


def serial(fn):
    """Compile a serial loop."""
    return _source_aware(njit(cache=True, fastmath=FASTMATH)(fn))


def parallel(fn):
    """Compile a threaded gather loop (``prange`` over particles); it runs cached code only."""
    dispatcher = _source_aware(njit(cache=True, parallel=True, fastmath=FASTMATH)(fn))
    if not hasattr(dispatcher, "overloads"):  # NUMBA_DISABLE_JIT: plain Python
        return dispatcher
    name = f"{fn.__module__}.{fn.__qualname__}"
    key = f"{name}#{sum(k.startswith(name + '#') for k in _REGISTRY)}"  # closures: creation order
    kernel = CachedKernel(dispatcher, key)
    _REGISTRY[key] = kernel
    return kernel


class CachedKernel:
    """A ``parallel=True`` dispatcher that executes only code loaded from numba's cache.

    The first call with new argument types makes sure the signature is in the on-disk cache
    (compiling it in a child process if not) and loads it from there; later calls cost one
    C-level fingerprint per argument (about 0.1 us) on top of numba's own dispatch.
    """

    def __init__(self, dispatcher, key: str):
        self.dispatcher = dispatcher
        self.key = key
        self._seen: set = set()
        self.__wrapped__ = dispatcher.py_func
        self.__name__ = dispatcher.py_func.__name__
        self.__doc__ = dispatcher.py_func.__doc__

    def __call__(self, *args):
        try:
            fingerprint = tuple(map(compute_fingerprint, args))
        except (TypeError, ValueError, NotImplementedError):  # a type without a fast fingerprint
            fingerprint = tuple(self.dispatcher.typeof_pyval(a) for a in args)
        if fingerprint not in self._seen:
            self.load(tuple(self.dispatcher.typeof_pyval(a) for a in args))
            self._seen.add(fingerprint)
        return self.dispatcher(*args)

    def load(self, sig: tuple) -> None:
        """Load the compiled code for argument types ``sig``, compiling it in a child if needed."""
        d = self.dispatcher
        if sig in d.overloads:
            return
        cache = d._cache
        if getattr(cache, "_enabled", False) and hasattr(cache, "_cache_file"):
            with _compile_lock(cache._cache_file._index_path):
                detail = ""
                for _ in range(2):  # a second try if another process rewrote the index meanwhile
                    if _in_cache(d, sig):
                        break
                    detail = _compile_in_child(self, sig)
                else:
                    if not _in_cache(d, sig):
                        warnings.warn(
                            f"shipsph: could not compile {self.key} into numba's cache in a child "
                            "process; compiling it here, so this run may differ at round-off "
                            f"from runs that load it from the cache. {detail}", RuntimeWarning, stacklevel=3)
        d.compile(sig)


def _in_cache(dispatcher, sig: tuple) -> bool:
    cache = dispatcher._cache
    key = cache._index_key(sig, dispatcher.targetctx.codegen())
    return key in cache._cache_file._load_index()


@contextmanager
def _compile_lock(index_path: str):
    """Serialise the compilation of one kernel across processes (MPI ranks, test workers).

    One lock per kernel (beside its cache index), not per folder: processes that need different
    kernels compile them at the same time, and one that needs a kernel being compiled waits and
    then loads it instead of compiling it again.
    """
    try:
        import fcntl
        os.makedirs(os.path.dirname(index_path), exist_ok=True)
        fh = open(index_path + ".lock", "a")
    except (ImportError, OSError):
        yield
        return
    with fh:
        fcntl.flock(fh, fcntl.LOCK_EX)
        try:
            yield
        finally:
            fcntl.flock(fh, fcntl.LOCK_UN)


def _compile_in_child(kernel: CachedKernel, sig: tuple) -> str:
    """Run the compiling child; returns the end of its error output ('' on success)."""
    payload = pickle.dumps({"path": list(sys.path), "module": kernel.__wrapped__.__module__,
                            "key": kernel.key, "sig": sig})
    code = "from shipsph.backend.cpu import _child_compile; _child_compile()"
    try:
        res = subprocess.run([sys.executable, "-c", code], input=payload, capture_output=True, check=False)
    except OSError as exc:  # no interpreter to start (embedded Python)
        return f"The child could not start: {exc}"
    tail = res.stderr.decode(errors="replace").strip().splitlines()[-3:]
    return "" if res.returncode == 0 else "The child said: " + " | ".join(tail)


def _child_compile() -> None:
    """Entry point of the compiling child: compile one kernel signature into the cache."""
    job = pickle.loads(sys.stdin.buffer.read())
    sys.path[:] = job["path"]
    importlib.import_module(job["module"])
    _REGISTRY[job["key"]].dispatcher.compile(job["sig"])


def set_threads(n: int | None) -> int:
    """Set the number of threads used by ``parallel`` loops (None: all available)."""
    n_max = numba.config.NUMBA_NUM_THREADS
    n = n_max if n is None else max(1, min(int(n), n_max))
    numba.set_num_threads(n)
    return n


def get_threads() -> int:
    return numba.get_num_threads()


def cache_folder() -> str | None:
    """numba's cache folder when NUMBA_CACHE_DIR sets one, else None (beside the sources)."""
    return numba.config.CACHE_DIR or None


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
