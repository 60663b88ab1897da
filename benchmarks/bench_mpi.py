"""Hybrid MPI x threads benchmark on the 3D dam break, and a communication-volume model.

Run under MPI, e.g.  mpiexec -n 2 python benchmarks/bench_mpi.py --threads 1 --a-over-dx 16
Each run appends one JSON line to --out: time per step and its breakdown (rates = the
interaction passes and walls, halo refresh, halo build, migration, balancing, the rest),
particles and halo particles per rank, and the bytes each rank sends per RK stage.

``python benchmarks/bench_mpi.py --model results.jsonl`` prints the model's predictions
for 16 nodes x 8 threads at 1M and 40M particles from the measured per-particle costs.
"""

from __future__ import annotations

import argparse
import json
import time

import numpy as np

STAGE_ROWS = 3 + 7  # per halo particle and stage: grad rho (3) then the rates (7), float64
BUILD_BYTES = 8 * 8 + 8 + 1  # per halo particle and step: data rows, global id, kind


def measure(args) -> None:
    from shipsph import cases
    from shipsph.parallel import get_comm

    comm = get_comm()
    sim = cases.build("dambreak3d", [f"geometry.a_over_dx={args.a_over_dx}", f"numerics.threads={args.threads}",
                                     "geometry.tank_length=4", "run.balance_every=10", "run.balance_by=time"])
    m = sim.model
    for _ in range(2):  # compile / warm caches
        m.step()
    m.timing.clear()
    halo_n, sent_bytes = [], []
    cpu0, t0 = time.process_time(), time.perf_counter()
    for _ in range(args.steps):
        m.step()
        if m.domain is not None:
            m.prepare()
            halo_n.append(int(sum(v.size for v in m.domain.recv_idx.values())))
            sent_bytes.append(int(sum(v.size for v in m.domain.send_idx.values())) * STAGE_ROWS * 8)
            m.drop_ghosts()
    wall = (time.perf_counter() - t0) / args.steps
    cpu = (time.process_time() - cpu0) / args.steps
    timing = {k: v / args.steps for k, v in m.timing.items()}
    mine = dict(n_own=int(m.store.n), halo=float(np.mean(halo_n)) if halo_n else 0.0,
                stage_bytes=float(np.mean(sent_bytes)) if sent_bytes else 0.0, timing=timing, cpu=cpu, wall=wall)
    everyone = comm.allgather(mine)
    if comm.rank == 0:
        step = max(e["timing"]["step"] for e in everyone)
        phases = ("halo_refresh", "halo_build", "migration", "balance")
        breakdown = {k: max(e["timing"].get(k, 0.0) for e in everyone) for k in phases}
        breakdown["passes_and_rest"] = step - sum(breakdown.values())
        total = sum(e["n_own"] for e in everyone)
        row = dict(ranks=comm.size, threads=args.threads, particles=total, steps=args.steps,
                   s_per_step=step, particle_steps_per_s=total / step, breakdown_s=breakdown,
                   share={k: v / step for k, v in breakdown.items()},
                   per_rank=[dict(n_own=e["n_own"], halo=e["halo"], stage_bytes=e["stage_bytes"],
                                  cpu_s_per_step=e["cpu"],
                                  compute_s_per_step=e["timing"].get("rates", 0.0) - e["timing"].get("halo_refresh", 0.0))
                             for e in everyone])
        print(json.dumps(row, indent=1))
        if args.out:
            with open(args.out, "a") as fh:
                fh.write(json.dumps(row) + "\n")


def predict(n_particles: float, nodes: int, threads: int, t_eval: float, t_prep: float,
            bandwidth: float = 10e9, latency: float = 2e-6, aspect=(8.0, 1.0, 1.0), halo_planes: float = 4.8):
    """Efficiency of one rank per node with ``threads`` threads on a uniform channel.

    t_eval: seconds per particle-evaluation per thread (both passes + walls of one stage);
    t_prep: seconds per particle per step for sort, cell list and halo/migration packing.
    A channel of N particles with edge ratios ``aspect`` has n_cs = (N ax ay az^-2 ...)
    particles per cross-section; each slab exchanges ``halo_planes`` (R (1 + skin) / dx)
    layers with each neighbour, twice per stage (10 float64 per particle) and once per step
    (the particles themselves, 73 B)."""
    ax, ay, az = aspect
    nx = (n_particles * ax * ax / (ay * az)) ** (1.0 / 3.0)
    n_cs = n_particles / nx
    own = n_particles / nodes
    halo = 2 * halo_planes * n_cs if nodes > 1 else 0.0
    compute = 4 * own * t_eval / threads + (own + halo) * t_prep / threads
    msgs = 2 * (4 * 2 + 2)  # neighbours x (4 stages x 2 refreshes + halo build + migration)
    comm = (0.0 if nodes == 1 else msgs * latency + (4 * 2 * halo / 2 * STAGE_ROWS * 8 / 2 + halo * BUILD_BYTES) / bandwidth)
    serial = 4 * n_particles * t_eval + n_particles * t_prep
    speedup = serial / (compute + comm)
    return dict(particles=n_particles, cores=nodes * threads, own=own, halo=halo, halo_over_own=halo / own,
                compute_s=compute, comm_s=comm, speedup=speedup, efficiency=speedup / (nodes * threads))


def model(path: str) -> None:
    rows = [json.loads(line) for line in open(path)]
    one = next(r for r in rows if r["ranks"] == 1 and r["threads"] == 1)
    step = one["s_per_step"]
    t_eval = step / (4 * one["particles"])  # everything per particle-evaluation, prep included
    t_prep = 0.05 * t_eval * 4  # sort + cell list measured at ~1 % of a step (benchmarks/README)
    for n in (1e6, 40e6):
        for nodes, threads in ((1, 8), (16, 8), (32, 8)):
            print(json.dumps({k: (round(v, 4) if isinstance(v, float) else v)
                              for k, v in predict(n, nodes, threads, t_eval, t_prep).items()}))


if __name__ == "__main__":
    ap = argparse.ArgumentParser()
    ap.add_argument("--a-over-dx", type=int, default=16)
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--steps", type=int, default=10)
    ap.add_argument("--out", default=None)
    ap.add_argument("--model", default=None, help="predict from a results file instead of measuring")
    a = ap.parse_args()
    if a.model:
        model(a.model)
    else:
        measure(a)
