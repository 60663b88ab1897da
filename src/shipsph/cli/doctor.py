"""``shipsph doctor``: what is wrong with this set-up, before a long run finds out.

Each check prints one line, ``ok``, ``warning`` or ``error`` with what was found and what to
do; the exit status is 1 when any check failed. Checks: the threads numba will use against
the cores this process may run on, the numba cache folder (compiled kernels are loaded from
it: rule 6 of docs/design-notes.md, so it must be writable), the memory free, MPI (mpi4py
importable and two ranks that really exchange a message), and the disk space in the output
folder.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

from shipsph import memory

LOW_DISK = 1 << 30  # below 1 GiB free a 3D run's snapshots and checkpoints soon fill the disk
_MPI_PROGRAM = ("from mpi4py import MPI; c = MPI.COMM_WORLD; s = c.allreduce(c.rank + 1)\n"
                "if c.rank == 0: print(s, c.size)")


def _line(level: str, what: str, text: str) -> tuple[str, str]:
    return level, f"{level:7s} {what}: {text}"


def check_threads():
    from shipsph.backend import threading_info

    info = threading_info()
    try:
        cores = len(os.sched_getaffinity(0))
    except AttributeError:  # not on Linux
        cores = os.cpu_count() or 1
    threads = info["max_threads"]
    if threads > cores:
        return _line("warning", "threads", f"numba will start {threads} threads on {cores} usable cores; set "
                     f"NUMBA_NUM_THREADS={cores} or numerics.threads (oversubscribed threads slow every loop)")
    return _line("ok", "threads", f"{threads} numba threads on {cores} usable cores "
                 f"(numerics.threads picks fewer)")


def check_numba_cache():
    from shipsph.backend import cache_folder

    folder = Path(cache_folder() or Path(__file__).resolve().parents[1] / "physics" / "__pycache__")
    try:
        folder.mkdir(parents=True, exist_ok=True)
        with tempfile.NamedTemporaryFile(dir=folder, prefix=".shipsph-doctor-"):
            pass
    except OSError as exc:
        return _line("error", "numba cache", f"{folder} is not writable ({exc.strerror or exc}); every run would "
                     "compile its kernels in-process and lose bitwise reproducibility: set NUMBA_CACHE_DIR to a "
                     "writable folder")
    return _line("ok", "numba cache", f"{folder} is writable")


def check_memory():
    free = memory.available_bytes()
    particles = free // memory.BYTES_PER_PARTICLE
    return _line("ok", "memory", f"{free / 2**30:.1f} GiB free: room for about {particles:.2g} particles")


def check_mpi(timeout: float = 60.0):
    try:
        import mpi4py  # noqa: F401
    except ImportError:
        return _line("warning", "MPI", "mpi4py is not installed (pip install 'shipsph[mpi]'); runs use one process")
    launcher = shutil.which("mpiexec", path=os.pathsep.join([str(Path(sys.executable).parent), os.environ.get("PATH", "")]))
    if launcher is None:
        return _line("error", "MPI", "mpi4py is installed but no mpiexec was found next to Python or on PATH")
    try:
        res = subprocess.run([launcher, "-n", "2", sys.executable, "-c", _MPI_PROGRAM], capture_output=True,
                             text=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        return _line("error", "MPI", f"{launcher} -n 2 did not finish in {timeout:.0f} s (a hanging launcher or network)")
    except OSError as exc:
        return _line("error", "MPI", f"{launcher} could not start ({exc})")
    if res.returncode != 0 or res.stdout.split() != ["3", "2"]:
        tail = " | ".join((res.stderr or res.stdout).strip().splitlines()[-2:])
        return _line("error", "MPI", f"{launcher} -n 2 failed (exit {res.returncode}): {tail}")
    return _line("ok", "MPI", f"2 ranks exchanged a message through {launcher}")


def check_disk(out: Path):
    probe = out
    while not probe.exists() and probe != probe.parent:
        probe = probe.parent
    try:
        free = shutil.disk_usage(probe).free
    except OSError as exc:
        return _line("error", "disk", f"cannot inspect {probe} ({exc.strerror or exc})")
    if not os.access(probe, os.W_OK):
        return _line("error", "disk", f"{probe} is not writable: choose another --out")
    if free < LOW_DISK:
        return _line("warning", "disk", f"{free / 2**20:.0f} MiB free at {probe}: a run stops (exit 3) when the "
                     "disk fills; its last checkpoint survives")
    return _line("ok", "disk", f"{free / 2**30:.1f} GiB free at {probe}")


def doctor(out: Path) -> int:
    results = [check_threads(), check_numba_cache(), check_memory(), check_mpi(), check_disk(out)]
    for _, text in results:
        print(text)
    return 1 if any(level == "error" for level, _ in results) else 0
