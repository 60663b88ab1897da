"""Measure the per-particle costs of ``shipsph.simulation.cost`` on this machine (one thread).

    python benchmarks/calibrate_cost.py [--steps 3]

For each reference case it times real steps (``Model.timing``) and prints, per particle and
RK stage, the fluid passes per target, the wall terms per near-wall particle
(``cost.near_wall_count``) and the rest per particle, with the CPU's name; copy them into
``COSTS`` when the reference machine changes.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from bench_dambreak3d import cpu_name  # noqa: E402

from shipsph import cases  # noqa: E402
from shipsph.backend import set_threads  # noqa: E402
from shipsph.particles import FLUID  # noqa: E402
from shipsph.simulation.cost import near_wall_count, step_seconds  # noqa: E402

REFERENCES = {
    "dambreak3d": ["geometry.a_over_dx=30"],
    "towing": [],
    "dambreak2d": ["geometry.a_over_dx=80"],
}


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--steps", type=int, default=3)
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE")
    args = ap.parse_args()
    for name, sets in REFERENCES.items():
        m = cases.build(name, sets + args.set + ["run.progress=false"]).model
        set_threads(1)
        for _ in range(2):
            m.step()
        n, near = m.store.n, near_wall_count(m)
        targets = int((m.store.kinds == FLUID).sum())
        predicted = step_seconds(m, 1)
        m.timing.clear()
        for _ in range(args.steps):
            m.step()
        t = {k: v / args.steps / 4 for k, v in m.timing.items()}
        passes = t.get("pass1", 0.0) + t.get("pass2", 0.0)
        rest = t["step"] - passes - t.get("walls", 0.0)
        print(json.dumps({"cpu": cpu_name(), "case": name, "precision": m.options.precision, "particles": n,
                          "targets": targets, "near_wall": near, "fluid_per_target": passes / targets,
                          "wall_per_near": t.get("walls", 0.0) / max(near, 1), "rest_per_particle": rest / n,
                          "measured_step_s": 4 * t["step"], "predicted_step_s": predicted}), flush=True)


if __name__ == "__main__":
    main()
