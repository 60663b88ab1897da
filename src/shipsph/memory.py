"""The memory budget: a case is refused before it allocates more than the machine has.

Every generator whose output grows with the resolution (particle lattices, wall-element
grids, the Wigley panels) calls ``require`` with its count *before* it allocates, so a
resolution far beyond the machine ends in a message in milliseconds instead of the kernel's
out-of-memory killer minutes later. The bytes per item are the planning figures of a 3D run
(benchmarks/README.md: 838 B per particle at the peak of a step, 170 B per wall element);
what is available is the memory the system reports free, shared by the MPI ranks of this
node (each rank builds the whole case before the slabs are cut).
"""

from __future__ import annotations

import contextlib
import os

BYTES_PER_PARTICLE = 1024
BYTES_PER_WALL_ELEMENT = 200
BYTES_PER_PANEL = 200

def planned_bytes(particles: int, wall_elements: int) -> int:
    """The memory a run of this size plans for at the peak of a step (what ``run`` checks)."""
    return particles * BYTES_PER_PARTICLE + wall_elements * BYTES_PER_WALL_ELEMENT


#: allocations below this are never checked (the check reads /proc/meminfo)
SMALL = 64 << 20

_state = {"unlimited": False, "sharing": 1}


class TooLarge(ValueError):
    """A generator would allocate more than the machine has; the case turns it into a
    ConfigError naming its resolution key."""

    def __init__(self, what: str, count: int, nbytes: int, available: int, sharing: int):
        self.what, self.count, self.nbytes, self.available, self.sharing = what, count, nbytes, available, sharing
        per = f" per rank ({sharing} ranks on this node)" if sharing > 1 else ""
        super().__init__(f"{count:.3g} {what} need about {_size(nbytes)}, more than the {_size(available)} "
                         f"this machine has free{per}")


def _size(n: float) -> str:
    units = ("B", "KiB", "MiB", "GiB", "TiB", "PiB")
    k = 0
    while n >= 1024 and k < len(units) - 1:
        n, k = n / 1024, k + 1
    return f"{n:.3g} {units[k]}"


def available_bytes() -> int:
    """Memory the system can give this process without swapping (MemAvailable), shared
    equally by the ranks of this node."""
    total = None
    with contextlib.suppress(OSError, ValueError):
        with open("/proc/meminfo") as fh:
            for line in fh:
                if line.startswith("MemAvailable:"):
                    total = int(line.split()[1]) * 1024
                    break
    if total is None:
        try:
            total = os.sysconf("SC_AVPHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")
        except (ValueError, OSError, AttributeError):
            return 1 << 62  # unknown: do not refuse
    return total // max(1, _state["sharing"])


def require(count: int, bytes_each: int, what: str) -> None:
    """Raise TooLarge if ``count`` items of ``bytes_each`` would not fit (unless ``unlimited``)."""
    nbytes = int(count) * int(bytes_each)
    if _state["unlimited"] or nbytes < SMALL:
        return
    available = available_bytes()
    if nbytes > available:
        raise TooLarge(what, int(count), nbytes, available, _state["sharing"])


def sharing() -> int:
    """The number of processes of this run on this node (``share_among``)."""
    return _state["sharing"]


def share_among(ranks_on_node: int) -> None:
    """The number of processes of this run that share this node's memory."""
    _state["sharing"] = max(1, int(ranks_on_node))


@contextlib.contextmanager
def unlimited():
    """No refusal inside the block (``shipsph run --force``)."""
    saved = _state["unlimited"]
    _state["unlimited"] = True
    try:
        yield
    finally:
        _state["unlimited"] = saved
