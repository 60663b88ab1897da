"""The start-up transient in towing runs' pressure drag: theory's period beside the drag's own.

    python validation/startup_transient.py RUN [RUN ...] [--label L ...] [--out PNG] [--json]

For each RUN (a `towing` run folder): the critical wave of its tank and speed
(diagnostics.startup_transient: c_g = U), the excitation its ramp leaves, and two fits of the
drag C_T(t) from 1 L/U after the ramp on: (a) the period left free, c = C + t^-1/2 (a cos wt +
b sin wt) with w scanned (does the drag oscillate at the theory's period?), and (b) the period
fixed to the theory's (what `shipsph post` reports as the steady C_T). --out draws C_T(t) with
fit (b); --json prints the numbers.
"""

from __future__ import annotations

import argparse
import json
import math
from pathlib import Path

import numpy as np

from shipsph.cases.registry import load_config
from shipsph.cases.towing import transient_reference
from shipsph.diagnostics.startup_transient import steady_fit
from shipsph.postprocess import read_table

G = 9.81


def _free_period_fit(t, c, period):
    """The period [s] that fits c(t) best, scanned over 0.5-2x the theory's."""
    best = None
    for p in np.linspace(0.5 * period, 2.0 * period, 1501):
        fit = steady_fit(t, c, p)
        if fit is not None and (best is None or fit["rms_residual"] < best[1]["rms_residual"]):
            best = (p, fit)
    return best


def measure(run: Path) -> dict:
    cfg = load_config(str(run / "case.toml"))
    g = cfg.geometry
    ref = json.loads((run / "reference.json").read_text())  # the tank as built: its depth in whole dx
    length, speed, depth = float(ref["length"]), float(ref["U"]), float(ref["z_still"])
    l_over_u = length / speed
    transient = transient_reference(speed, depth, g.ramp_time * l_over_u)
    table = read_table(run / "diagnostics.csv")
    t, c = table["time"], table["c_total"]
    after = t >= transient["ramp_time"] + l_over_u - 1e-12
    fixed = steady_fit(t[after], c[after], transient["period"])
    free = _free_period_fit(t[after], c[after], transient["period"])
    return {"run": str(run), "froude": g.froude, "draft_over_dx": g.draft_over_dx, "alpha": cfg.numerics.alpha,
            "t_end_over_L_U": float(t[-1] / l_over_u), "period_theory_s": transient["period"],
            "period_theory_L_U": transient["period"] / l_over_u, "ramp_L_U": g.ramp_time,
            "excitation": transient["excitation"],
            "period_fitted_s": free[0] if free else None, "steady_free_period": free[1]["steady"] if free else None,
            "fit": fixed}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("runs", nargs="+", type=Path)
    ap.add_argument("--label", action="append", default=None)
    ap.add_argument("--out", type=Path, default=None)
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args(argv)
    results = [measure(run) for run in args.runs]
    if args.json:
        print(json.dumps(results, indent=1))
    else:
        for r in results:
            fit = r["fit"] or {}
            print(f"{r['run']}: period theory {r['period_theory_s']:.3f} s, fitted "
                  f"{r['period_fitted_s'] if r['period_fitted_s'] is None else round(r['period_fitted_s'], 3)} s; "
                  f"ramp {r['ramp_L_U']:.3g} L/U leaves {r['excitation']:.3f}; steady C_T {fit.get('steady')}, "
                  f"oscillation at the end {fit.get('amplitude_end')}")
    if args.out:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        labels = args.label or [run.name for run in args.runs]
        fig, ax = plt.subplots(figsize=(8, 3.6))
        for run, label, r in zip(args.runs, labels, results):
            table = read_table(run / "diagnostics.csv")
            line, = ax.plot(table["time"], table["c_total"], label=label)
            fit = r["fit"]
            if fit:
                ts = np.linspace(fit["window"][0], fit["window"][1], 400)
                ax.axhline(fit["steady"], color=line.get_color(), lw=0.8, ls=":")
                w = 2 * math.pi / r["period_theory_s"]
                a, b = fit["cos_sin"]
                model = fit["steady"] + (a * np.cos(w * ts) + b * np.sin(w * ts)) / np.sqrt(ts)
                ax.plot(ts, model, color=line.get_color(), lw=0.8, ls="--")
        ax.set_xlabel("t [s]")
        ax.set_ylabel("C_T (pressure)")
        ax.set_title("pressure drag; dashed: C + t^-1/2 oscillation at the theory's period; dotted: C", fontsize=9)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
        fig.tight_layout()
        args.out.parent.mkdir(parents=True, exist_ok=True)
        fig.savefig(args.out, dpi=120)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
