"""What one output of a run costs beside a step: the global view, a diagnostics row, a snapshot.

    python benchmarks/bench_outputs.py [--a-over-dx 44] [--repeats 3]

Builds ``dambreak3d`` at the given resolution, takes 2 steps, then times each part of an output
``--repeats`` times and one more step, and prints them with the share of the run they take at
the case's default schedule (an output every ``run.output_interval``, a snapshot every
``run.snapshot_every`` outputs), as JSON with the CPU's name.
"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from bench_dambreak3d import cpu_name  # noqa: E402

from shipsph import cases  # noqa: E402
from shipsph.simulation import writers  # noqa: E402


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--a-over-dx", type=int, default=44)
    ap.add_argument("--repeats", type=int, default=3)
    args = ap.parse_args()
    sim = cases.build("dambreak3d", [f"geometry.a_over_dx={args.a_over_dx}", "run.progress=false"])
    m = sim.model
    for _ in range(2):
        m.step()
    parts = {"view": [], "row": [], "snapshot": []}
    with tempfile.TemporaryDirectory() as tmp:
        for _ in range(args.repeats):
            t0 = time.perf_counter()
            v = sim.view()
            t1 = time.perf_counter()
            writers.diagnostics_row(v, sim.probes)
            t2 = time.perf_counter()
            writers.write_snapshot(v, Path(tmp) / "snapshot.vtkhdf")
            t3 = time.perf_counter()
            for k, dt in zip(parts, (t1 - t0, t2 - t1, t3 - t2)):
                parts[k].append(dt)
    t0 = time.perf_counter()
    m.step()
    step = time.perf_counter() - t0
    rc = sim.config.run
    mean = {k: sum(v) / len(v) for k, v in parts.items()}
    steps_per_output = rc.output_interval / m.last_dt
    per_output = mean["view"] + mean["row"] + (mean["snapshot"] / rc.snapshot_every if rc.snapshot_every else 0.0)
    print(json.dumps({"cpu": cpu_name(), "particles": m.store.n, "step_s": step, "output_parts_s": mean,
                      "steps_per_output": steps_per_output, "snapshot_every": rc.snapshot_every,
                      "output_share": per_output / (steps_per_output * step)}, indent=1))


if __name__ == "__main__":
    main()
