"""The transverse wavelength along a towing run's track against thin-ship theory, measured alike.

    python validation/ship_wavelength.py RUN_DIR [--y 0.0 0.05] [--json OUT.json]

Reads RUN_DIR/post/waves.npz (the mean elevation of `shipsph post`), computes thin-ship theory's
far-field waves on the same grid (``thin_ship.wave_elevation``, what `post` draws beside the run)
and measures both with the same function (``waves.wavelength``: the mean spacing of the zero
crossings) along cuts at y = const (in L; default the centre plane and 0.05 L), from half a
transverse wavelength behind the stern (``--after-stern``) to the last grid column with water
(the outflow buffer excluded). The zero-crossing measure needs two crossings of each sign: about
two wavelengths of cut. Issue 17's criterion: within 3 % of the theory's measured value.
Prints JSON: per cut, the run's and the theory's wavelength, the waves counted, the ratio.
"""

from __future__ import annotations

import argparse
import json
import math
from pathlib import Path

import numpy as np

from shipsph.cases import load_config
from shipsph.diagnostics.thin_ship import wave_elevation
from shipsph.diagnostics.waves import wave_cut, wavelength
from shipsph.geometry.offsets import wigley_offsets


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run_dir")
    ap.add_argument("--y", type=float, nargs="+", default=[0.0, 0.05], help="cuts at y/L")
    ap.add_argument("--after-stern", type=float, default=0.5,
                    help="the window starts this many transverse wavelengths behind the stern")
    ap.add_argument("--json", default=None)
    args = ap.parse_args()
    run = Path(args.run_dir)
    cfg = load_config(str(run / "case.toml"))
    ref = json.loads((run / "reference.json").read_text())
    g = cfg.geometry
    if g.hull != "wigley":
        raise SystemExit("ship_wavelength: the Wigley only (its offsets by formula)")
    w = np.load(run / "post" / "waves.npz")
    xs, ys, mean = w["xs"], w["ys"], w["eta_mean"]
    length, speed, lam = float(ref["length"]), float(ref["U"]), float(ref["transverse_wavelength"])
    x_fp = float(ref["x_fp"])
    x_c = x_fp + 0.5 * length
    offsets = wigley_offsets(length, g.beam, g.draft).shifted(x_c)
    theory = wave_elevation(offsets, xs, ys, speed=speed, x_centre=x_c, depth=float(ref["z_still"]))
    x_min = x_fp + length + args.after_stern * lam
    out = {"run": str(run), "froude": g.froude, "draft_over_dx": g.draft_over_dx, "lambda_0": lam,
           "x_window": None, "cuts": []}
    for y_over_l in args.y:
        y = y_over_l * length
        run_cut, th_cut = wave_cut(xs, ys, mean, y), wave_cut(xs, ys, theory, y)
        wet = np.isfinite(run_cut) & (xs >= x_min)
        x_max = float(xs[wet][-1]) if wet.any() else math.nan
        # the last column with water, contiguous from x_min (the outflow's columns are dry or NaN)
        lam_run, n_run = wavelength(xs, run_cut, x_min, x_max)
        lam_th, n_th = wavelength(xs, th_cut, x_min, x_max)
        out["x_window"] = [x_min, x_max]
        out["cuts"].append({"y_over_L": y_over_l, "wavelength_run": lam_run, "waves_run": n_run,
                            "wavelength_theory": lam_th, "waves_theory": n_th,
                            "ratio": lam_run / lam_th if n_run and n_th else math.nan})
    text = json.dumps(out, indent=1)
    print(text)
    if args.json:
        Path(args.json).write_text(text + "\n")


if __name__ == "__main__":
    main()
