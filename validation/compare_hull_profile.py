"""A towing run's wave profile on the hull against the digitised experiment (ITTC Wigley, Fr = 0.313).

    python validation/compare_hull_profile.py RUN_DIR [--out validation/results/wigley_fr0.30_hull_profile.csv]
        [--figure validation/figures/NAME.png]

Reads RUN_DIR/post/hull_profile.csv (written by `shipsph post` or at the end of `shipsph run`),
interpolates it at the measured stations (validation/data/wigley_fr0.313_hull_profile_digitised.csv,
see validation/digitise_wigley_profile.py) and prints, as JSON, the RMS difference and the bow crest
and first trough of both. The run's profile is copied to --out (columns x_over_L,eta_g_over_U2,
x/L from the bow, the hull's outer side). The run need not be at exactly Fr = 0.313: the profile
scales as g/U^2, and the crest positions move with Fr^2 (a 0.3 run's transverse wave is 8 % shorter).
"""

from __future__ import annotations

import argparse
import json
import shutil
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
DATA = HERE / "data" / "wigley_fr0.313_hull_profile_digitised.csv"


def _extrema(x, y):
    """The bow crest (the largest value in the first 0.2 L) and the first trough after it."""
    bow = x <= 0.2
    i = int(np.argmax(np.where(bow, y, -np.inf)))
    after = (x > x[i]) & (x <= 0.6)
    j = int(np.argmin(np.where(after, y, np.inf)))
    return {"crest_x_over_L": float(x[i]), "crest": float(y[i]), "trough_x_over_L": float(x[j]), "trough": float(y[j])}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run_dir")
    ap.add_argument("--out", default=None)
    ap.add_argument("--figure", default=None)
    args = ap.parse_args()
    run = np.genfromtxt(Path(args.run_dir) / "post" / "hull_profile.csv", delimiter=",", names=True)
    exp = np.genfromtxt(DATA, delimiter=",", names=True, skip_header=2)
    xr, yr = run["x_over_L"], run["eta_g_over_U2"]
    xe, ye = exp["x_over_L"], exp["eta_g_over_U2"]
    inside = (xe >= xr.min()) & (xe <= xr.max())
    diff = np.interp(xe[inside], xr, yr) - ye[inside]
    out = {"run": args.run_dir, "stations_compared": int(inside.sum()),
           "rms_difference": float(np.sqrt(np.mean(diff**2))), "rms_experiment": float(np.sqrt(np.mean(ye**2))),
           "run_extrema": _extrema(xr, yr), "experiment_extrema": _extrema(xe, ye)}
    print(json.dumps(out, indent=1))
    if args.out:
        shutil.copyfile(Path(args.run_dir) / "post" / "hull_profile.csv", args.out)
    if args.figure:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig, ax = plt.subplots(figsize=(8, 3.2))
        ax.plot(xr, yr, "C0-", label=f"shipsph ({args.run_dir})")
        ax.plot(xe, ye, "ko", ms=4, label="experiment, Fr = 0.313 (digitised)")
        ax.axhline(0.0, color="0.6", lw=0.6)
        ax.set_xlabel("x / L from the bow")
        ax.set_ylabel("eta g / U^2")
        ax.legend(fontsize=8)
        fig.tight_layout()
        fig.savefig(args.figure, dpi=120)


if __name__ == "__main__":
    main()
