"""Throughput of a channel with inflow/outflow buffers (case channel3d) and the cost of the buffers.

    python benchmarks/bench_channel.py --depth-over-dx 16 --steps 20 --threads 2

Reports particle-steps per second (fluid particles, and all owned particles with the buffers),
the share of a step spent in the buffer exchange (conversion, capture, deletion) and in the
rates, and the buffers' share of the particles; one JSON line appended to --out.
"""

from __future__ import annotations

import argparse
import json
import time

import numpy as np


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--depth-over-dx", type=int, default=16)
    ap.add_argument("--steps", type=int, default=20)
    ap.add_argument("--threads", type=int, default=0)
    ap.add_argument("--out", default="benchmarks/results_channel.jsonl")
    args = ap.parse_args()
    from shipsph import cases
    from shipsph.backend import get_threads
    from shipsph.particles import FLUID

    sim = cases.build("channel3d", [f"geometry.depth_over_dx={args.depth_over_dx}", "geometry.ramp_time=0",
                                    f"numerics.threads={args.threads}", "run.progress=false"])
    m = sim.model
    for _ in range(3):  # compile, warm caches, let the buffers start converting
        m.step()
    m.timing.clear()
    n_fluid = int(np.sum(m.store.kinds == FLUID))
    n_owned = m.store.n
    cpu0, t0 = time.process_time(), time.perf_counter()
    for _ in range(args.steps):
        m.step()
    wall, cpu = time.perf_counter() - t0, time.process_time() - cpu0
    step = m.timing["step"] / args.steps
    res = {
        "case": "channel3d", "depth_over_dx": args.depth_over_dx, "threads": int(get_threads()),
        "fluid_particles": n_fluid, "owned_particles": n_owned, "buffer_share": 1.0 - n_fluid / n_owned,
        "seconds_per_step": wall / args.steps, "cpu_seconds_per_step": cpu / args.steps,
        "fluid_particle_steps_per_s": n_fluid * args.steps / wall,
        "owned_particle_steps_per_s": n_owned * args.steps / wall,
        "share_rates": m.timing["rates"] / args.steps / step,
        "share_openings": m.timing["openings"] / args.steps / step,
    }
    print(json.dumps(res, indent=1))
    with open(args.out, "a") as fh:
        fh.write(json.dumps(res) + "\n")


if __name__ == "__main__":
    main()
