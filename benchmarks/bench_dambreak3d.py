"""Throughput of the delta-SPH core on the 3D dam break (issue: core solver benchmark).

Reports, for 1 and 2 threads:
  particle-evaluations per second  (one evaluation = both passes + wall terms of one RK stage
                                    for one particle; a step is 4 evaluations per particle),
                                    from whole steps; and the issue's own measure, both fluid
                                    passes only (``..._both_passes``), from the components
  time per component               (timed as the model runs its first RK stage: the cell list
                                    just built, strips pruned at R)
  pairs per second                 (fluid pairs within R visited by the two passes)
  time shares                      (neighbour search / pass 1 / pass 2 / walls / rest)
  CPU-time speed-up 1 -> 2 threads (process CPU seconds per step; wall time is noisy on shared machines)
  memory per particle              (particle store + work arrays + cell list, bytes)

Compilation (warm-up) is timed separately. Run:  python benchmarks/bench_dambreak3d.py [--a-over-dx 50] [--steps 5]
"""

from __future__ import annotations

import argparse
import json
import time

import numpy as np

from shipsph import cases
from shipsph.backend import set_threads
from shipsph.boundaries import add_wall_terms
from shipsph.neighbours import count_neighbours
from shipsph.physics import compute_fluid_rates, compute_gradients, pack_params


def timed(fn, repeat: int):
    w, c = time.perf_counter(), time.process_time()
    for _ in range(repeat):
        fn()
    return (time.perf_counter() - w) / repeat, (time.process_time() - c) / repeat


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--a-over-dx", type=int, default=50)
    ap.add_argument("--steps", type=int, default=4)
    ap.add_argument("--out", default=None, help="write the results as JSON here")
    args = ap.parse_args()

    t0 = time.perf_counter()
    sim = cases.build("dambreak3d", [f"geometry.a_over_dx={args.a_over_dx}", "run.progress=false"])
    m = sim.model
    t_build = time.perf_counter() - t0
    t0 = time.perf_counter()
    m.step()  # compiles everything (or loads the cache)
    t_warm = time.perf_counter() - t0
    for _ in range(3):  # move away from the lattice start, so the state is representative
        m.step()
    n = m.store.n
    st = m.state
    prm = pack_params(m.scheme, gravity=m.gravity(m.time))
    m.prepare()
    vol, p = m.vol[:n], m.p[:n]
    np.divide(m.store["m"], st[6], out=vol)
    p[:] = m.scheme.c0**2 * (st[6] - m.scheme.rho0)
    neigh = count_neighbours(m.store.positions, m.cells, m.kernel.radius)
    pairs_per_eval = float(neigh.sum()) * 2  # both passes visit every pair
    mem = (m.store.data.nbytes + m.store.gid.nbytes + m.store.kind.nbytes
           + sum(a.nbytes for a in (m.vol, m.p, m.grad, m.lmin, m.drho, m.gradp, m.visc, m.gamma))
           + m.cells.cell.nbytes + m.cells.start.nbytes + 7 * 8 * 4 * m.store.data.shape[1])  # RK4 buffers
    results = {"particles": n, "wall_elements": m.walls.n, "mean_neighbours": float(neigh.mean()),
               "build_s": t_build, "warmup_s": t_warm, "memory_bytes_per_particle": mem / n, "threads": {}}
    for threads in (1, 2):
        set_threads(threads)
        parts = {
            "neighbour_search": lambda: m.prepare(),
            "pass1_gradients": lambda: compute_gradients(st, vol, m.cells, prm, m.grad[:, :n], m.lmin[:n],
                                                         moved=0.0),
            "pass2_fluid": lambda: compute_fluid_rates(st, vol, p, m.grad[:, :n], m.cells, prm, m.drho[:n],
                                                       m.gradp[:, :n], m.visc[:, :n], moved=0.0),
            "walls": lambda: add_wall_terms(st, p, m.cells, prm, m.walls, m.gamma_table, m.wall_options,
                                            m.drho[:n], m.gradp[:, :n], m.gamma[:n]),
        }
        timing = {k: timed(f, 2) for k, f in parts.items()}
        step_wall, step_cpu = timed(lambda: m.step(), args.steps)
        both = timing["pass1_gradients"][0] + timing["pass2_fluid"][0]
        per_stage = both + timing["walls"][0]
        results["threads"][threads] = {
            "step_wall_s": step_wall,
            "step_cpu_s": step_cpu,
            "particle_evaluations_per_s": 4 * n / step_wall,
            "particle_evaluations_per_s_passes_and_walls": n / per_stage,
            "particle_evaluations_per_s_both_passes": n / both,
            "pairs_per_s": pairs_per_eval / both,
            "share_of_step": {k: (v[0] * (1 if k == "neighbour_search" else 4)) / step_wall for k, v in timing.items()},
            "component_wall_s": {k: v[0] for k, v in timing.items()},
        }
    r1, r2 = results["threads"][1], results["threads"][2]
    # CPU-time speed-up: CPU seconds per step on 1 thread over CPU seconds per thread on 2
    results["cpu_time_speedup_1_to_2"] = r1["step_cpu_s"] / (r2["step_cpu_s"] / 2)
    results["wall_speedup_1_to_2"] = r1["step_wall_s"] / r2["step_wall_s"]
    print(json.dumps(results, indent=1))
    if args.out:
        with open(args.out, "w") as fh:
            json.dump(results, fh, indent=1)


if __name__ == "__main__":
    main()
