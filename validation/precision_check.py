"""Mixed against double precision on the validated results (issue 15).

    python validation/precision_check.py [--threads 1] [--out /tmp/precision]

Runs, in both precisions (numerics.precision), the cases whose figures validation/README.md
quotes and the CI checks: the fixed Wigley's vertical force at T/dx = 4 over 5 sqrt(H/g)
(buoyancy) and the 2D pressure-patch wavelength (kelvin2d, lambda/32, `shipsph post`); the
hydrostatic tanks, dam-break front and standing-wave period come from
``run_validation.py NAME --set numerics.precision=...``. Prints one JSON line per run and a
table of the relative differences.
"""

from __future__ import annotations

import argparse
import json
import math
import time
from pathlib import Path

import numpy as np

from shipsph import cases
from shipsph.cli.main import main as cli


def hull_buoyancy(precision: str, threads: int, out: Path) -> dict:
    sim = cases.build("hullstatic", ["geometry.draft_over_dx=4", "run.progress=false",
                                     f"run.t_end={5 * math.sqrt(0.125 / 9.81)}",
                                     f"numerics.precision={precision}", f"numerics.threads={threads}"])
    t0 = time.perf_counter()
    res = sim.run(None)
    f = res.column("fz_over_buoyancy")
    return {"fz_over_buoyancy_max_dev": float(np.abs(f - 1).max()), "fz_over_buoyancy_end": float(f[-1]),
            "inside_hull_max": int(res.column("inside_hull").max()), "wall_s": time.perf_counter() - t0}


def kelvin2d(precision: str, threads: int, out: Path) -> dict:
    run_dir = out / f"kelvin2d-{precision}"
    sim = cases.build("kelvin2d", ["run.progress=false", f"numerics.precision={precision}",
                                   f"numerics.threads={threads}"])
    t0 = time.perf_counter()
    sim.run(run_dir)
    wall = time.perf_counter() - t0
    cli(["post", str(run_dir)])
    s = json.loads((run_dir / "post" / "summary.json").read_text())
    return {"wavelength_error": s["wavelength_error"], "wavelength": s["wavelength_measured"], "trough": s["trough"],
            "crest_behind": s["crest_behind"], "wall_s": wall}


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--out", default="/tmp/precision")
    ap.add_argument("--only", choices=("hull", "kelvin2d"))
    args = ap.parse_args()
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    results = {}
    for name, fn in (("hull", hull_buoyancy), ("kelvin2d", kelvin2d)):
        if args.only and name != args.only:
            continue
        for precision in ("double", "mixed"):
            results[name, precision] = r = fn(precision, args.threads, out)
            print(json.dumps({"run": name, "precision": precision, **r}), flush=True)
    for (name, precision), r in results.items():
        if precision != "mixed":
            continue
        d = results[name, "double"]
        rel = {k: (r[k] - d[k]) / abs(d[k]) for k in r if k != "wall_s" and isinstance(r[k], float) and d[k]}
        print(json.dumps({"run": name, "relative_difference_mixed_vs_double": rel}), flush=True)


if __name__ == "__main__":
    main()
