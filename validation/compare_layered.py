"""A layered run against a uniform one (METHOD 6, the seed's Ship2/Ship3 check of Fig. 18).

    python validation/compare_layered.py UNIFORM_RUN LAYERED_RUN [--json OUT.json]

Both folders must have been through ``shipsph post`` (post/waves.npz: the time-mean eta on
the grid of the fine spacing). Reported: for each longitudinal cut of the case (towing: y/L =
0.12, 0.18, 0.24; the pressure patch: the track and two more) the RMS of the difference over
the RMS of the uniform run's cut; the transverse wavelength measured alike on both (zero
crossings along the track behind the body, METHOD 9.5); the cost of each run (wall and CPU
seconds from status.json; both runs must come from the same machine and window).
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

import numpy as np

from shipsph.diagnostics.waves import wave_cut, wavelength


def _load(run: Path):
    w = np.load(run / "post" / "waves.npz")
    ref = json.loads((run / "reference.json").read_text()) if (run / "reference.json").is_file() else {}
    status = json.loads((run / "status.json").read_text())
    return w["xs"], w["ys"], w["eta_mean"], ref, status


def _track_window(ref: dict, xs) -> tuple[float, float]:
    """Where the transverse waves are measured: behind the stern (towing) or the patch."""
    if "x_patch" in ref:
        lam = float(ref["wavelength"])
        return float(ref["x_patch"]) + 0.5 * lam, min(xs[-1] - 0.5 * lam, float(ref["x_patch"]) + 3.5 * lam)
    x_stern = float(ref["x_fp"]) + float(ref["length"])
    lam = float(ref["transverse_wavelength"])
    return x_stern, xs[-1] - 0.25 * lam


def compare(uniform: Path, layered: Path) -> dict:
    xu, yu, eu, ref, su = _load(uniform)
    xl, yl, el, _, sl = _load(layered)
    x0, x1 = max(xu[0], xl[0]), min(xu[-1], xl[-1])  # the common stretch (a layered box is whole periods)
    cu, cl = (xu >= x0 - 1e-9) & (xu <= x1 + 1e-9), (xl >= x0 - 1e-9) & (xl <= x1 + 1e-9)
    if cu.sum() != cl.sum() or not np.allclose(xu[cu], xl[cl]):
        raise SystemExit("the two runs do not share an x grid (different dx?)")
    cuts_y = ref.get("cuts_y") or sorted({float(yu[0]), float(yu[len(yu) // 4]), float(yu[len(yu) // 2])})
    out = {"uniform": str(uniform), "layered": str(layered), "cuts": []}
    for y in cuts_y:
        a = wave_cut(xu, yu, eu, y)[cu]
        b = wave_cut(xl, yl, el, y)[cl]
        ok = np.isfinite(a) & np.isfinite(b)
        rel = float(np.sqrt(np.mean((b[ok] - a[ok]) ** 2) / np.mean(a[ok] ** 2)))
        out["cuts"].append({"y": float(y), "rms_difference_over_rms": rel, "rms_uniform": float(np.sqrt(np.mean(a[ok] ** 2)))})
    w0, w1 = _track_window(ref, xu[cu])
    for name, xs, ys, eta, sel in (("uniform", xu, yu, eu, cu), ("layered", xl, yl, el, cl)):
        lam, waves = wavelength(xs[sel], wave_cut(xs, ys, eta, float(ys[0]))[sel], w0, w1)
        out[f"wavelength_{name}"], out[f"waves_{name}"] = lam, waves
    out["wavelength_window_x"] = [w0, w1]
    out["wavelength_difference"] = out["wavelength_layered"] / out["wavelength_uniform"] - 1.0
    for name, st in (("uniform", su), ("layered", sl)):
        out[f"{name}_particles"] = st["n_particles"]
        out[f"{name}_wall_s"] = st["wall_seconds"]
        out[f"{name}_steps"] = st["step"]
    out["cost_ratio_per_step"] = (su["wall_seconds"] / su["step"]) / (sl["wall_seconds"] / sl["step"])
    out["cost_ratio"] = su["wall_seconds"] / sl["wall_seconds"]
    return out


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("uniform", type=Path)
    ap.add_argument("layered", type=Path)
    ap.add_argument("--json", type=Path, default=None)
    args = ap.parse_args()
    res = compare(args.uniform, args.layered)
    text = json.dumps(res, indent=1, default=float)
    print(text)
    if args.json:
        args.json.write_text(text)
    worst = max(c["rms_difference_over_rms"] for c in res["cuts"])
    ok = worst <= 0.05 and abs(res["wavelength_difference"]) <= 0.01 and res["cost_ratio"] >= 2.5
    print(f"cuts within 5 % RMS: {worst <= 0.05} (worst {worst:.3f}); wavelength within 1 %: "
          f"{abs(res['wavelength_difference']) <= 0.01} ({res['wavelength_difference']:+.4f}); "
          f"cost ratio >= 2.5: {res['cost_ratio'] >= 2.5} ({res['cost_ratio']:.2f})", file=sys.stderr)
    sys.exit(0 if ok and math.isfinite(worst) else 1)


if __name__ == "__main__":
    main()
