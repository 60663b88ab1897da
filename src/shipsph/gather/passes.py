"""The two gather passes of one RK stage (METHOD.md 1.3-1.5): which compiled loop runs for
which particles.

Pass 1 (``compute_gradients``): renormalisation matrix B_i, its guarded inverse L_i and
the renormalised density gradient <grad rho>^L_i = L_i sum_j (rho_j - rho_i) F_ij V_j r_ji.

Pass 2 (``compute_fluid_rates``): the particle-particle part of
    continuity   drho_i = -rho_i sum_j (u_j - u_i).r_ji F_ij V_j + delta h c0 D_i
                 D_i    = sum_j [2 (rho_j - rho_i) - (grad_i + grad_j).r_ji] F_ij V_j
    momentum     gradp_i = sum_j (p_j + p_i) F_ij V_j r_ji
    viscosity    visc_i = (alpha h c0 rho0 / rho_i) sum_j pi_ij F_ij V_j r_ji,
                 pi_ij = (u_j - u_i).r_ji / |r_ji|^2
Wall (boundary-integral) terms are added by ``shipsph.boundaries``; ``physics.finish_rates``
combines everything into d(x, u, rho)/dt.

The loops: ``gather.double`` (float64, with the centre-plane blocking variant) and
``gather.mixed`` (float32 pair geometry). Both call the same pair physics (``physics.pairs``)
and per-particle totals (``physics.totals``).
"""

from __future__ import annotations

import numpy as np

from shipsph.gather.blocking import split_by_profile
from shipsph.gather.double import FLUID_RATES, GRADIENTS
from shipsph.gather.mixed import compute_fluid_rates_mixed, compute_gradients_mixed
from shipsph.geometry.profile import CentrePlaneProfile
from shipsph.physics.params import R2

_NO_MATRIX = np.zeros((6, 0))
_NO_PROFILE = CentrePlaneProfile.none()


def _variants(data, cells, prm, frame, targets, profile):
    """(blocking, targets, profile) for each compiled variant to run: the plain loop for
    every target, or, with a profile, the plain loop for the targets with no pair through it
    and the blocking one for the others (``gather.blocking``)."""
    if profile is None or profile.empty:
        return [(False, targets, _NO_PROFILE)]
    plain, blocked = split_by_profile(data, cells, prm, frame, targets, profile)
    return [(False, plain, _NO_PROFILE), (True, blocked, profile)]


def scan_frame(cells, prm, moved: float | None = None) -> np.ndarray:
    """The pruning frame of the fluid passes: pairs within the kernel support R, with the
    particles ``moved`` at most this far since the cell list was built (None: the skin bound)."""
    return cells.grid.scan_frame(float(np.sqrt(prm[R2])), moved)


def target_indices(n: int, targets=None) -> np.ndarray:
    """The particles a pass computes: ``targets`` (int64 indices) or the first ``n``.
    Ghosts (mirror images, later MPI halos) sit among the sorted particles as neighbours
    only and are left out of ``targets``."""
    return np.arange(n, dtype=np.int64) if targets is None else targets


def compute_gradients(data, vol, cells, prm, grad, lmin, n=None, bmat=None, targets=None, profile=None,
                      moved=None, mixed=None) -> None:
    """Pass 1 for ``targets`` (default: the first ``n`` particles, all by default).

    data: (>=7, N) block (x, y, z, u, v, w, rho); vol: (N,) volumes m/rho [m^d];
    cells: CellList of the sorted particles; grad (3, N) and lmin (N,) are written, and
    the raw matrix B (6, N) into ``bmat`` when given. ``profile``: a CentrePlaneProfile
    whose crossing pairs are dropped (the blocking variant), None for the plain loop.
    ``moved``: the largest displacement of any particle since ``cells`` was built (the
    model measures it each stage; None assumes the skin bound, always safe).
    ``mixed``: the float32 block of ``gather.pack_mixed`` to run the plain loop in
    mixed precision (None: double); the blocking variant always runs in double.
    """
    n = data.shape[1] if n is None else n
    bmat = _NO_MATRIX if bmat is None else bmat
    frame = scan_frame(cells, prm, moved)
    for blocking, tg, pr in _variants(data, cells, prm, frame, target_indices(n, targets), profile):
        if mixed is not None and not blocking:
            compute_gradients_mixed(data, mixed, cells, prm, grad, lmin, tg, bmat=bmat, moved=moved)
            continue
        GRADIENTS[blocking](tg, data, vol, cells.cell, cells.start, cells.grid.shape_array, frame, prm, grad, lmin,
                            bmat, pr.weight, pr.frame)


def compute_fluid_rates(data, vol, p, grad, cells, prm, drho, gradp, visc, n=None, targets=None,
                        profile=None, moved=None, mixed=None) -> None:
    """Pass 2 (particle-particle terms) for ``targets`` (default: the first ``n``); ``profile``,
    ``moved`` and ``mixed`` as in ``compute_gradients`` (with ``mixed``, its gradient rows
    must hold ``grad``: ``gather.pack_gradient``)."""
    n = data.shape[1] if n is None else n
    frame = scan_frame(cells, prm, moved)
    for blocking, tg, pr in _variants(data, cells, prm, frame, target_indices(n, targets), profile):
        if mixed is not None and not blocking:
            compute_fluid_rates_mixed(data, mixed, cells, prm, drho, gradp, visc, tg, moved=moved)
            continue
        FLUID_RATES[blocking](tg, data, vol, p, grad, cells.cell, cells.start, cells.grid.shape_array, frame, prm,
                              drho, gradp, visc, pr.weight, pr.frame)


def renormalisation_matrix(data, vol, cells, prm, n=None) -> np.ndarray:
    """B_i = sum_j F_ij V_j r_ji (x) r_ji as (6, n) rows xx, xy, xz, yy, yz, zz (METHOD 1.3)."""
    n = data.shape[1] if n is None else n
    out = np.zeros((6, n))
    compute_gradients(data, vol, cells, prm, np.zeros((3, n)), np.zeros(n), n=n, bmat=out)
    return out
