"""Measure the per-particle costs of ``shipsph.simulation.cost`` on this machine (one thread).

    python benchmarks/calibrate_cost.py [--steps 3]

For each reference case it times real steps (``Model.timing``) and prints, per particle and
RK stage, the fluid passes per target, the wall terms per near-wall particle
(``cost.near_wall_count``) and the rest per particle, with the CPU's name; copy them into
``COSTS`` when the reference machine changes. A layered reference (``towing-layered``, METHOD 6)
prints ``coarse_fluid``: a coarse target's share of the passes over a fine one's, from the
fine cost per target of the uniform reference before it (``COARSE_FLUID``).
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
from shipsph.simulation.cost import coarse_particles, near_wall_count, step_seconds  # noqa: E402

#: label -> (case, overrides); a layered reference follows the uniform one it is measured against
REFERENCES = {
    "dambreak3d": ("dambreak3d", ["geometry.a_over_dx=30"]),
    "towing": ("towing", []),
    "towing-layered": ("towing", ["geometry.layered=true"]),
    "dambreak2d": ("dambreak2d", ["geometry.a_over_dx=80"]),
}


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--steps", type=int, default=3)
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE")
    ap.add_argument("--only", action="append", default=[], help="a label of REFERENCES (repeatable)")
    args = ap.parse_args()
    fine_cost = None
    for label, (name, sets) in REFERENCES.items():
        if args.only and label not in args.only:
            continue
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
        coarse = int((coarse_particles(m) & (m.store.kinds == FLUID)).sum())
        extra = {}
        if coarse and fine_cost:  # passes = (targets - coarse + k coarse) fine_cost
            extra["coarse_fluid"] = (passes / fine_cost - (targets - coarse)) / coarse
        elif not coarse:
            fine_cost = passes / targets
        print(json.dumps({"cpu": cpu_name(), "case": label, "precision": m.options.precision, "particles": n,
                          "targets": targets, "coarse_targets": coarse, **extra,
                          "near_wall": near, "fluid_per_target": passes / targets,
                          "wall_per_near": t.get("walls", 0.0) / max(near, 1), "rest_per_particle": rest / n,
                          "measured_step_s": 4 * t["step"], "predicted_step_s": predicted}), flush=True)


if __name__ == "__main__":
    main()
