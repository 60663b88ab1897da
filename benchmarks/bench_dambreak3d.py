"""Throughput of the delta-SPH core on the 3D dam break.

    python benchmarks/bench_dambreak3d.py [--a-over-dx 50] [--steps 3] [--out FILE.json]
    python benchmarks/bench_dambreak3d.py --ab COMMIT [--rounds 2] [--threads 2] [--case towing] ...

Reports, from real time steps (``Model.step``, timed per phase by ``Model.timing``):

  particle-evaluations per second  one evaluation = both fluid passes + the wall terms of one
                                   RK stage for one particle (a step is 4 per particle); for
                                   whole steps, and for the two fluid passes alone
  pairs per second                 fluid pairs within R visited by the two passes
  time shares                      cell list / pass 1 / pass 2 / walls / the rest of the step
  skin retries per step            steps redone with dt/2 because a particle outran the skin
  scaling 1 -> 2 threads           wall time and process CPU seconds per step
  bytes per particle               from two sizes: (memory(N2) - memory(N1)) / (N2 - N1), the
                                   memory held by the model after a step and the peak during one
                                   (numpy allocations, traced by tracemalloc)

``--ab COMMIT`` times whole steps of an older commit (checked out into a git worktree) and of
the working tree alternately, ``--rounds`` times each, in child processes with their own numba
caches, and prints the ratio: the A/B measure the machine's noise does not spoil.
Compilation (warm-up) is timed separately; the CPU is named in the output (lscpu).
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import subprocess
import sys
import time
import tracemalloc
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent


def cpu_name() -> str:
    try:
        out = subprocess.run(["lscpu"], capture_output=True, text=True, check=False).stdout
        for line in out.splitlines():
            if line.startswith("Model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def build(a_over_dx: int, extra=(), case: str = "dambreak3d"):
    from shipsph import cases

    size = [f"geometry.a_over_dx={a_over_dx}"] if case == "dambreak3d" else []
    return cases.build(case, [*size, "run.progress=false", *extra]).model


def time_steps(m, steps: int) -> tuple[float, float]:
    """(wall, CPU) seconds per step over ``steps`` steps."""
    w, c = time.perf_counter(), time.process_time()
    for _ in range(steps):
        m.step()
    return (time.perf_counter() - w) / steps, (time.process_time() - c) / steps


def child(args) -> None:
    """Whole steps only, through the API every commit has (the A/B child)."""
    from shipsph.backend import set_threads

    m = build(args.a_over_dx, args.set, args.case)
    set_threads(args.threads)
    for _ in range(args.warm_steps):
        m.step()
    wall, cpu = time_steps(m, args.steps)
    print(json.dumps({"particles": m.store.n, "step_wall_s": wall, "step_cpu_s": cpu,
                      "particle_evaluations_per_s": 4 * m.store.n / wall}))


def memory_per_particle(a_small: int, a_large: int, extra=()) -> dict:
    """Bytes per particle from the difference of two sizes (held after a step, peak during one)."""
    held, peak, count = [], [], []
    for a in (a_small, a_large):
        tracemalloc.start()
        m = build(a, extra)
        m.step()
        base = tracemalloc.get_traced_memory()[0]
        tracemalloc.reset_peak()
        m.step()
        cur, top = tracemalloc.get_traced_memory()
        tracemalloc.stop()
        held.append(cur)
        peak.append(max(top, base))
        count.append(m.store.n)
        del m
    dn = count[1] - count[0]
    return {"sizes": count, "bytes_per_particle_held": (held[1] - held[0]) / dn,
            "bytes_per_particle_peak": (peak[1] - peak[0]) / dn}


def measure(args) -> dict:
    from shipsph.backend import set_threads
    from shipsph.neighbours import count_neighbours

    t0 = time.perf_counter()
    m = build(args.a_over_dx, args.set)
    t_build = time.perf_counter() - t0
    t0 = time.perf_counter()
    m.step()  # compiles everything (or loads the cache)
    t_warm = time.perf_counter() - t0
    for _ in range(args.warm_steps - 1):  # move away from the lattice start: a representative state
        m.step()
    n = m.store.n
    m.prepare()
    neigh = count_neighbours(m.store.positions, m.cells, m.kernel.radius)
    m.drop_ghosts()
    results = {"cpu": cpu_name(), "particles": n, "wall_elements": m.walls.n, "precision": m.options.precision,
               "mean_neighbours": float(neigh.mean()), "build_s": t_build, "warmup_s": t_warm, "threads": {}}
    pairs_per_stage = 2.0 * float(neigh.sum())  # both passes visit every pair
    for threads in (1, 2):
        set_threads(threads)
        m.timing.clear()
        retries0 = m.stats.skin_retries
        wall, cpu = time_steps(m, args.steps)
        per = {k: v / args.steps for k, v in m.timing.items()}
        passes = per.get("pass1", 0.0) + per.get("pass2", 0.0)
        results["threads"][threads] = {
            "step_wall_s": wall,
            "step_cpu_s": cpu,
            "particle_evaluations_per_s": 4 * n / wall,
            "particle_evaluations_per_s_both_passes": 4 * n / passes,
            "pairs_per_s": 4 * pairs_per_stage / passes,
            "skin_retries_per_step": (m.stats.skin_retries - retries0) / args.steps,
            "share_of_step": {k: per.get(k, 0.0) / wall for k in ("cell_list", "pass1", "pass2", "walls")},
            "phase_s_per_step": per,
        }
        share = results["threads"][threads]["share_of_step"]
        share["rest"] = 1.0 - sum(share.values())
    r1, r2 = results["threads"][1], results["threads"][2]
    results["cpu_time_speedup_1_to_2"] = r1["step_cpu_s"] / (r2["step_cpu_s"] / 2)
    results["wall_speedup_1_to_2"] = r1["step_wall_s"] / r2["step_wall_s"]
    del m
    results["memory"] = memory_per_particle(max(8, args.a_over_dx // 2), args.a_over_dx, args.set)
    return results


def ab(args) -> dict:
    """Alternate child runs of an older commit and of the working tree."""
    old = Path(f"/tmp/shipsph-ab-{args.ab}")
    if not old.exists():
        subprocess.run(["git", "-C", str(ROOT), "worktree", "add", "--detach", str(old), args.ab], check=True,
                       capture_output=True)
    trees = {"old": old / "src", "new": ROOT / "src"}
    runs: dict[str, list] = {k: [] for k in trees}
    cmd = [sys.executable, __file__, "--child", "--case", args.case, "--a-over-dx", str(args.a_over_dx),
           "--steps", str(args.steps),
           "--threads", str(args.threads), "--warm-steps", str(args.warm_steps)]
    for s in args.set:
        cmd += ["--set", s]
    for _ in range(args.rounds):
        for name, src in trees.items():
            env = dict(os.environ, PYTHONPATH=str(src), NUMBA_CACHE_DIR=f"/tmp/shipsph-ab-cache-{name}")
            out = subprocess.run(cmd, env=env, capture_output=True, text=True, check=True).stdout
            runs[name].append(json.loads(out.strip().splitlines()[-1]))
    mean = {k: float(np.mean([r["step_wall_s"] for r in v])) for k, v in runs.items()}
    cpu = {k: float(np.mean([r["step_cpu_s"] for r in v])) for k, v in runs.items()}
    return {"cpu": cpu_name(), "case": args.case, "old_commit": args.ab, "threads": args.threads,
            "a_over_dx": args.a_over_dx, "steps": args.steps,
            "particles": runs["new"][0]["particles"], "runs": runs, "mean_step_wall_s": mean,
            "mean_step_cpu_s": cpu, "speedup_wall": mean["old"] / mean["new"], "speedup_cpu": cpu["old"] / cpu["new"]}


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--a-over-dx", type=int, default=50)
    ap.add_argument("--steps", type=int, default=3)
    ap.add_argument("--warm-steps", type=int, default=4)
    ap.add_argument("--threads", type=int, default=2, help="A/B and child runs")
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                    help="a case override (with --ab: for both trees, so only keys the older commit knows)")
    ap.add_argument("--case", default="dambreak3d", help="A/B only: the case to time (its defaults but a/dx)")
    ap.add_argument("--ab", metavar="COMMIT", help="time this older commit against the working tree")
    ap.add_argument("--rounds", type=int, default=2)
    ap.add_argument("--child", action="store_true", help=argparse.SUPPRESS)
    ap.add_argument("--out", default=None, help="write the results as JSON here")
    args = ap.parse_args()
    if args.child:
        child(args)
        return
    results = ab(args) if args.ab else measure(args)
    print(json.dumps(results, indent=1))
    if args.out:
        Path(args.out).write_text(json.dumps(results, indent=1))


if __name__ == "__main__":
    main()
