"""How a towed hull's drag measures converge with resolution, and the resolution they would need.

    python validation/drag_convergence.py RUN [RUN ...] [--set KEY=VALUE ...] [--json OUT.json]

Each RUN is one resolution of the same towing case (T/dx read from its case.toml). For each it
takes, at the newest checkpoint, the hull's surge force by the Shepard wall pressure and by the
walls' momentum exchange (``Model.body_force_set``), and from RUN/post/summary.json the waves'
C_w from the cuts, thin-ship theory's through the same cuts and the steady Shepard drag fitted
under the start-up transient. It fits the exchange drag, whose power closes the energy budget
(validation/power_budget.py), as C = C_inf + a (T/dx)^-p, and prints, from that fit, the T/dx at
which its part above the waves, a (T/dx)^-p, falls to 15 % of the theory's waves through the cuts:
issue 17's "C_w from the force and from the cuts within 15 %". Where no such curve passes through
the three coarsest runs (or with two runs) the finest pair gives p with C_inf = 0; beside it the
finest pair with C_inf set to the theory's waves through the cuts (a converged drag that is all
wave resistance). A diagnostic, not a test.
"""

from __future__ import annotations

import argparse
import json
import math
from pathlib import Path

import numpy as np

from shipsph.postprocess import load_checkpoint


def measures(run: Path, overrides=()) -> dict:
    sim, ck = load_checkpoint(run, -1, overrides)
    ref = sim.reference
    q = 0.5 * sim.model.scheme.rho0 * float(ref["U"]) ** 2 * float(ref["wetted_surface_half"])
    f = sim.model.body_force_set()
    summary = json.loads((run / "post" / "summary.json").read_text())
    res, steady = summary.get("resistance", {}), summary.get("steadiness", {})
    fit = steady.get("c_pressure_steady_fit") or {}
    return {"run": str(run), "checkpoint": ck.name, "time": sim.model.time,
            "draft_over_dx": float(sim.config.geometry.draft_over_dx),
            "c_pressure_now": float(f["pressure"][1][0]) / q, "c_exchange_now": float(f["exchange"][1][0]) / q,
            "c_pressure_steady_fit": fit.get("steady"), "c_w_cuts": res.get("c_w_cuts"),
            "c_w_cuts_theory": res.get("c_w_cuts_theory"), "c_w_michell": res.get("c_w_michell")}


def power_fit(n: np.ndarray, c: np.ndarray) -> dict:
    """C = C_inf + a n^-p through three points (or C = a n^-p through two)."""
    if n.size == 2:
        p = math.log(c[0] / c[1]) / math.log(n[1] / n[0])
        return {"order": p, "a": float(c[0] * n[0] ** p), "c_inf": 0.0}
    i, j, k = np.argsort(n)[:3]

    def gap(p):
        return (c[i] - c[j]) / (c[j] - c[k]) - (n[i] ** -p - n[j] ** -p) / (n[j] ** -p - n[k] ** -p)

    lo, hi = 0.05, 8.0  # the ratio of the differences grows with p: bisect for it
    if gap(lo) * gap(hi) > 0:  # no such curve through the three: the finest pair alone
        return {**power_fit(n[[j, k]], c[[j, k]]), "note": "no C_inf + a n^-p through all three; the finest pair"}
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if gap(lo) * gap(mid) > 0 else (lo, mid)
    p = 0.5 * (lo + hi)
    a = (c[j] - c[k]) / (n[j] ** -p - n[k] ** -p)
    return {"order": float(p), "a": float(a), "c_inf": float(c[k] - a * n[k] ** -p)}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("runs", type=Path, nargs="+")
    ap.add_argument("--json", type=Path, default=None)
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                    help="override a key of every run's case.toml (numerics.wall_impedance=element for towing "
                         "runs written before the key existed)")
    args = ap.parse_args(argv)
    rows = sorted((measures(r, args.set) for r in args.runs), key=lambda r: r["draft_over_dx"])
    print("| T/dx | C exchange | C Shepard (now; steady fit) | cuts' C_w | theory through the cuts |")
    print("|---|---|---|---|---|")
    for r in rows:
        fit = r["c_pressure_steady_fit"]
        print(f"| {r['draft_over_dx']:g} | {r['c_exchange_now']:.4g} | {r['c_pressure_now']:.4g}; "
              f"{'-' if fit is None else f'{fit:.4g}'} | {r['c_w_cuts']:.3g} | {r['c_w_cuts_theory']:.3g} |")
    out = {"runs": rows}
    if len(rows) >= 2:
        n = np.array([r["draft_over_dx"] for r in rows])
        c = np.array([r["c_exchange_now"] for r in rows])
        waves = float(np.mean([r["c_w_cuts_theory"] for r in rows]))
        fits = {"fitted": power_fit(n, c)}
        # the finest pair again, its limit taken as the theory's waves through the cuts (the drag
        # a converged run would have if it were all wave resistance)
        k = np.argsort(n)[-2:]
        if np.all(c[k] > waves):
            fits["limit_at_the_waves"] = {**power_fit(n[k], c[k] - waves), "c_inf": waves}
        for name, fit in fits.items():
            # the numerical part a n^-p down to 15 % of the theory's waves through the cuts
            needed = (fit["a"] / (0.15 * waves)) ** (1.0 / fit["order"]) if fit["a"] > 0 else None
            fit.update({"theory_waves_through_cuts": waves, "draft_over_dx_for_15_percent": needed})
            print(f"\nexchange drag ({name}{'; ' + fit['note'] if 'note' in fit else ''}): "
                  f"C = {fit['c_inf']:.3g} + {fit['a']:.3g} (T/dx)^-{fit['order']:.2f}; its numerical part "
                  f"falls to 15 % of the theory's waves through the cuts ({waves:.3g}) at "
                  f"T/dx = {'-' if needed is None else f'{needed:.0f}'}")
        out["exchange_fit"] = fits
    if args.json:
        args.json.write_text(json.dumps(out, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
