"""Validation runs of the delta-SPH core against analytic solutions and experiments.

    python validation/run_validation.py NAME [--out validation/results] [--set KEY=VALUE ...]

NAME: hydrostatic2d-20, hydrostatic2d-40, hydrostatic2d-20-seed (gamma off), hydrostatic3d-15,
hydrostatic3d-15-seed, hydrostatic{2d-20,2d-40,3d-15,3d-20}-{packed,jittered}, hydrostatic3d-{12,15,24}-layered[-43],
hydrostatic3d-10-h0.89, hydrostatic3d-12-h1.0, dambreak2d-20, dambreak2d-40, standingwave2d-40, standingwave2d-80,
lobovsky2d-40, dambreak3d-20. Each writes NAME.json (metrics, cost) and figures;
validation/README.md quotes them. The same evaluation functions are used by the tests.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

from metrics import (  # noqa: E402
    dam_break_front_errors,
    hydrostatic_metrics,
    standing_wave_metrics,
)

from shipsph import cases  # noqa: E402
from shipsph.diagnostics import pressure_at  # noqa: E402

G = 9.81
DATA = HERE.parent.parent / "shared" / "validation-data"

RUNS = {
    "hydrostatic2d-20": ("hydrostatic2d", ["geometry.depth_over_dx=20", "startup.pack_iterations=0"]),
    "hydrostatic2d-40": ("hydrostatic2d", ["geometry.depth_over_dx=40", "startup.pack_iterations=0"]),
    "hydrostatic2d-20-seed": ("hydrostatic2d", ["geometry.depth_over_dx=20", "numerics.gamma=false",
                                                "startup.pack_iterations=0"]),
    "hydrostatic2d-40-seed": ("hydrostatic2d", ["geometry.depth_over_dx=40", "numerics.gamma=false",
                                                "startup.pack_iterations=0"]),
    "hydrostatic3d-15": ("hydrostatic3d", ["geometry.depth_over_dx=15", "startup.pack_iterations=0"]),
    "hydrostatic3d-15-seed": ("hydrostatic3d", ["geometry.depth_over_dx=15", "numerics.gamma=false",
                                                "startup.pack_iterations=0"]),
    # the same tanks started from a packed lattice (startup.pack_iterations, Colagrossi et al. 2012)
    "hydrostatic2d-20-packed": ("hydrostatic2d", ["geometry.depth_over_dx=20", "startup.pack_jitter=0"]),
    "hydrostatic2d-40-packed": ("hydrostatic2d", ["geometry.depth_over_dx=40", "startup.pack_jitter=0"]),
    "hydrostatic3d-15-packed": ("hydrostatic3d", ["geometry.depth_over_dx=15", "startup.pack_jitter=0"]),
    "hydrostatic3d-20-packed": ("hydrostatic3d", ["geometry.depth_over_dx=20", "startup.pack_jitter=0"]),
    # the defaults since session 7: the lattice jittered by +-0.1 dx, then packed
    "hydrostatic2d-20-jittered": ("hydrostatic2d", ["geometry.depth_over_dx=20"]),
    "hydrostatic2d-40-jittered": ("hydrostatic2d", ["geometry.depth_over_dx=40"]),
    "hydrostatic3d-15-jittered": ("hydrostatic3d", ["geometry.depth_over_dx=15"]),
    "hydrostatic3d-20-jittered": ("hydrostatic3d", ["geometry.depth_over_dx=20"]),
    # multi-resolution (METHOD 6): the water below 0.5 H on a coarser lattice (3:2, the seed's, or 4:3)
    "hydrostatic3d-24-layered": ("hydrostatic3d", ["geometry.depth_over_dx=24", "geometry.layered=true",
                                                   "geometry.interface_depth=0.5"]),
    "hydrostatic3d-24-layered-43": ("hydrostatic3d", ["geometry.depth_over_dx=24", "geometry.layered=true",
                                                      "geometry.interface_depth=0.5", "numerics.layer_ratio=4:3"]),
    "hydrostatic3d-12-layered": ("hydrostatic3d", ["geometry.depth_over_dx=12", "geometry.layered=true"]),
    "hydrostatic3d-12-layered-43": ("hydrostatic3d", ["geometry.depth_over_dx=12", "geometry.layered=true",
                                                      "numerics.layer_ratio=4:3"]),
    # the coarse layers alone: uniform lattices at the coarse layers' h/dx (0.89, 1.0), the same h
    "hydrostatic3d-10-h0.89": ("hydrostatic3d", ["geometry.depth_over_dx=10", "numerics.h_over_dx=0.88667"]),
    "hydrostatic3d-12-h1.0": ("hydrostatic3d", ["geometry.depth_over_dx=12", "numerics.h_over_dx=1.0"]),
    "dambreak2d-20": ("dambreak2d", ["geometry.a_over_dx=20"]),
    "dambreak2d-40": ("dambreak2d", ["geometry.a_over_dx=40"]),
    "dambreak2d-80": ("dambreak2d", ["geometry.a_over_dx=80"]),
    "dambreak2d-40-seed": ("dambreak2d", ["geometry.a_over_dx=40", "numerics.gamma=false", "numerics.clamp=false"]),
    "standingwave2d-40": ("standingwave2d", ["geometry.length_over_dx=40"]),
    "standingwave2d-80": ("standingwave2d", ["geometry.length_over_dx=80"]),
    "dambreak3d-20": ("dambreak3d", ["geometry.a_over_dx=20", "run.snapshot_every=10"]),
    # Lobovsky et al. 2014: H = 0.3 m, column 0.6 m long, tank 1.61 m; sensors on the downstream wall
    "lobovsky2d-40": ("dambreak2d", ["geometry.a=0.6", "geometry.column_height=0.5", "geometry.tank_length=2.6833333",
                                      "geometry.wall_height=1.5", "geometry.a_over_dx=40",
                                      "run.t_end=1.4", "run.output_interval=0.005", "run.snapshot_every=20"]),
}
LOBOVSKY_SENSORS = {"p_z3mm": 0.003, "p_z30mm": 0.030, "p_z80mm": 0.080}


def run(name: str, out: Path, extra: list[str] | None = None) -> dict:
    case, overrides = RUNS[name]
    overrides = overrides + list(extra or [])
    sim = cases.build(case, overrides + ["run.progress=false"])
    m = sim.model
    if name.startswith("lobovsky"):
        x_wall = sim.config.geometry.tank_length * sim.config.geometry.a
        for col, z in LOBOVSKY_SENSORS.items():
            sim.probes[col] = (lambda zz: lambda mm: pressure_at(mm.store, mm.kernel, mm.scheme.c0, mm.scheme.rho0,
                                                                 [x_wall, 0.0, zz]))(z)
    t0 = time.perf_counter()
    c0 = time.process_time()
    res = sim.run(out / name)
    cost = {"wall_s": time.perf_counter() - t0, "cpu_s": time.process_time() - c0, "steps": res.steps,
            "particles": m.store.n, "wall_elements": m.walls.n}
    rows = res.rows
    metrics: dict = {}
    if case.startswith("hydrostatic"):
        g = sim.config.geometry
        metrics = hydrostatic_metrics(rows, depth=g.depth, dx=g.depth / g.depth_over_dx)
    elif case == "dambreak2d" and not name.startswith("lobovsky"):
        metrics = dam_break_front_errors(rows, sim.config.geometry.a, DATA)
    elif case == "standingwave2d":
        g = sim.config.geometry
        nu = sim.config.numerics.alpha * m.kernel.h_ref * m.scheme.c0 / 8.0
        metrics = standing_wave_metrics(rows, g.length, g.depth, nu)
    elif case == "dambreak3d":
        a = sim.config.geometry.a
        T = np.array([r["time"] for r in rows]) * math.sqrt(2 * G / a)
        Z = np.array([r["front_x"] for r in rows]) / a
        metrics = {"T": T.tolist(), "Z": Z.tolist(), "penetrations_max": int(max(r["inside_walls"] for r in rows)),
                   "clamp_events": int(rows[-1]["clamp_events"])}
        from shipsph.io.figures import plot_particles

        plot_particles(m, out / name / "final_state.png", title=f"3D dam break, a/dx = 20, T = {T[-1]:.2f}")
    elif name.startswith("lobovsky"):
        H = 0.3
        metrics = {"t_sqrt_g_over_H": [r["time"] * math.sqrt(G / H) for r in rows]}
        for col in LOBOVSKY_SENSORS:
            metrics[col + "_over_rho_g_H"] = [r[col] / (1000.0 * G * H) for r in rows]
    result = {"name": name, "case": case, "overrides": overrides, "cost": cost, "metrics": metrics,
              "config_sha256": sim.config.digest()}
    (out / f"{name}.json").write_text(json.dumps(result, indent=1))
    return result


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("names", nargs="+", choices=sorted(RUNS))
    ap.add_argument("--out", default=str(HERE / "results"))
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                    help="override a case key for every run (e.g. numerics.precision=double)")
    args = ap.parse_args()
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    for name in args.names:
        r = run(name, out, args.set)
        summary = {k: v for k, v in r["metrics"].items() if not isinstance(v, list)}
        print(json.dumps({"name": name, "cost": r["cost"], "metrics": summary}, indent=1), flush=True)


if __name__ == "__main__":
    main()
