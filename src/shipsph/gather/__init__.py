"""The loops that walk neighbours on the CPU: the fluid passes over the pruned cell strips,
in double (``gather.double``) and mixed precision (``gather.mixed``), dispatched per particle
set by ``gather.passes`` (``gather.blocking`` finds the particles with a pair through a half
hull's centre-plane profile, which take the blocking variant).

The physics they evaluate is written once in ``shipsph.physics`` (``physics.pairs`` for a
pair, ``physics.totals`` for a particle's totals); ``physics`` itself holds no loop (the
architecture test checks it), so another driver - a pair list, a GPU kernel - reuses the same
bodies with a loop of its own.
"""

from shipsph.gather.mixed import N_ROWS, pack_gradient, pack_mixed
from shipsph.gather.passes import compute_fluid_rates, compute_gradients, renormalisation_matrix, scan_frame

__all__ = ["N_ROWS", "pack_gradient", "pack_mixed", "compute_fluid_rates", "compute_gradients",
           "renormalisation_matrix", "scan_frame"]
