"""Wall pressure of the 2D Lobovsky et al. (2014) dam break against the experiment.

    python validation/plot_lobovsky.py   (after run_validation.py lobovsky2d-40)

Writes figures/lobovsky2d-40_pressure.png and prints, per sensor, the impact time (first
p > 0.2 rho g H), the peak and the mean pressure over 3 <= t sqrt(g/H) <= 6, SPH vs experiment.
"""

from __future__ import annotations

import json
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

HERE = Path(__file__).resolve().parent
DATA = HERE.parent.parent / "shared" / "validation-data" / "dam-break"
FILES = {"p_z3mm": "lobovsky_2014_H300_sensor1_z3mm.csv", "p_z30mm": "lobovsky_2014_H300_sensor3_z30mm.csv",
         "p_z80mm": "lobovsky_2014_H300_sensor4_z80mm.csv"}


def read(path):
    lines = [ln for ln in path.read_text().splitlines() if ln.strip() and not ln.startswith("#")][1:]
    a = np.array([[float(v) for v in ln.split(",")] for ln in lines])
    return a[np.argsort(a[:, 0])]


def stats(t, p):
    hit = np.flatnonzero(p > 0.2)
    window = (t >= 3) & (t <= 6)
    return {"impact_t": float(t[hit[0]]) if hit.size else float("nan"), "peak": float(np.nanmax(p)),
            "mean_3_6": float(np.nanmean(p[window])) if window.any() else float("nan")}


def main():
    res = json.loads((HERE / "results" / "lobovsky2d-40.json").read_text())["metrics"]
    t = np.array(res["t_sqrt_g_over_H"])
    fig, axes = plt.subplots(3, 1, figsize=(7, 8), sharex=True)
    report = {}
    for ax, (col, fname) in zip(axes, FILES.items()):
        exp = read(DATA / fname)
        p = np.array(res[col + "_over_rho_g_H"])
        ax.plot(exp[:, 0], exp[:, 1], "k.", ms=3, label="Lobovsky et al. 2014 (H = 300 mm)")
        ax.plot(t, p, "C0-", lw=1, label="shipsph 2D, H/dx = 20")
        ax.set_ylabel("p / (rho g H)")
        ax.set_title(col.replace("p_z", "sensor z = ").replace("mm", " mm"))
        report[col] = {"sph": stats(t, p), "experiment": stats(exp[:, 0], exp[:, 1])}
    axes[0].legend(fontsize=8)
    axes[-1].set_xlabel("t sqrt(g/H)")
    axes[-1].set_xlim(0, 8)
    fig.tight_layout()
    fig.savefig(HERE / "figures" / "lobovsky2d-40_pressure.png", dpi=110)
    print(json.dumps(report, indent=1))


if __name__ == "__main__":
    main()
