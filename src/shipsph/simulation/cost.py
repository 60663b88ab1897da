"""What a run will cost, from the model's counts and per-particle costs measured on a
reference machine (``benchmarks/calibrate_cost.py`` re-measures them).

One RK stage costs, per thread,

    t_stage = (N_fine + k_coarse N_coarse) c_fluid + N_near c_wall + N c_rest

with N_near the particles in cells within the scan reach of a cell holding wall elements
(the wall terms' work sits there), c_fluid the two fluid passes per particle, c_wall the wall
terms per near-wall particle and c_rest everything else a step does (RK4 block operations,
EOS, the cell list, the clamp), per particle. A step is four stages; threads divide it with
the measured parallel efficiency. On a layered lattice (METHOD 6) a coarse target has 1.5^d
fewer candidates in its scan window and costs k_coarse of a fine one (measured).
"""

from __future__ import annotations

import numpy as np

from shipsph.geometry.lattice import is_coarse
from shipsph.particles import FLUID

#: seconds per particle and RK stage on one thread, by (dimension, precision): measured on the
#: 2-core AMD EPYC (Zen 2, AVX2), idle, in session 11 by benchmarks/calibrate_cost.py --steps 20
#: (3D: the dam break at a/dx = 30 and the towing case, fluid 4.86 / 4.91e-6, wall 4.04 / 3.72e-6,
#: rest 0.42 / 0.47e-6; 2D: the dam break at a/dx = 80); double: the fluid passes 1.42x slower
#: (benchmarks/README.md). Session 8's figures, from the same CPU on a shared host, were 20-45 %
#: higher and overestimated a measured 100-step towing run by 52 %.
COSTS = {
    (3, "mixed"): {"fluid": 4.9e-6, "wall": 3.9e-6, "rest": 0.45e-6},
    (3, "double"): {"fluid": 7.0e-6, "wall": 3.9e-6, "rest": 0.45e-6},
    (2, "mixed"): {"fluid": 1.04e-6, "wall": 1.03e-6, "rest": 0.12e-6},
    (2, "double"): {"fluid": 1.48e-6, "wall": 1.03e-6, "rest": 0.12e-6},
}
#: the fluid passes of a coarse target over a fine one's (a 3:2 layered lattice), by dimension:
#: measured 0.58 by benchmarks/calibrate_cost.py on the Wigley towing case at its default T/dx = 4
#: (session 11, same CPU; 0.70 at T/dx = 3 in session 9), far from the 0.30 that 3.4x fewer
#: candidates would give: a target's fixed costs (its 25 cell strips per pass, their float32
#: partial sums) do not shrink with the candidates; 2D assumed alike (not measured)
COARSE_FLUID = {3: 0.58, 2: 0.58}
#: speed-up per added thread: the towing case ran 1.82x faster on 2 threads than on one on the idle
#: EPYC (session 11, 100 steps against 20); a shared host gave 1.41-1.52x (session 6)
PARALLEL_EFFICIENCY = 0.8


def near_wall_count(model) -> int:
    """Particles in cells within the grid's reach of a cell that holds wall elements."""
    return int(np.count_nonzero(near_wall_mask(model)))


def near_wall_mask(model) -> np.ndarray:
    """Which particles lie in cells within the grid's reach of a cell that holds wall elements."""
    g, w = model.grid, model.walls
    if w.n == 0 or model.store.n == 0:
        return np.zeros(model.store.n, dtype=bool)
    nx, ny, nz = g.shape
    mark = np.zeros((nz, ny, nx), dtype=bool)
    ijk = g.cell_coords(w.pos)
    mark[ijk[2], ijk[1], ijk[0]] = True
    r = g.reach
    for axis in range(3):  # dilate by the reach along each axis: the scan window is a box
        if mark.shape[axis] == 1:
            continue
        grown = mark.copy()
        for s in range(1, r + 1):
            src = [slice(None)] * 3
            dst = [slice(None)] * 3
            src[axis], dst[axis] = slice(0, -s), slice(s, None)
            grown[tuple(dst)] |= mark[tuple(src)]
            grown[tuple(src)] |= mark[tuple(dst)]
        mark = grown
    p = g.cell_coords(model.store.positions)
    return mark[p[2], p[1], p[0]]


def coarse_particles(model) -> np.ndarray:
    """Particles of a coarse layer (``geometry.lattice.is_coarse``; none on a uniform lattice)."""
    return is_coarse(model.store["m"] / model.scheme.rho0, model.options.dx, model.scheme.dim)


def step_seconds(model, threads: int) -> float:
    """Estimated wall seconds per time step of ``model`` on ``threads`` threads."""
    fluid = model.store.kinds == FLUID
    coarse = int(np.count_nonzero(fluid & coarse_particles(model)))
    return step_seconds_of(model.scheme.dim, model.options.precision, int(np.count_nonzero(fluid)) - coarse, coarse,
                           near_wall_count(model), model.store.n, threads)


def step_seconds_of(dim: int, precision: str, fine: float, coarse: float, near_wall: float, particles: float,
                    threads: int) -> float:
    """The same from the counts: fine and coarse fluid targets, near-wall and all particles."""
    c = COSTS[dim, precision]
    stage = (fine + COARSE_FLUID[dim] * coarse) * c["fluid"] + near_wall * c["wall"] + particles * c["rest"]
    speedup = 1.0 + (max(threads, 1) - 1) * PARALLEL_EFFICIENCY
    return 4.0 * stage / speedup
