"""The 3D flared channel against its 2D+t model, station by station (seed Fig. 8).

    python validation/compare_flare.py RUN_3D RUN_2DT [--json OUT.json] [--figure OUT.png] [--stations 10 14 18]

RUN_3D is a `flare3d` run folder, RUN_2DT a `flare2dt` run of the same H and Fr_H, both after
`shipsph post`. The steady 3D flow's transverse cut at x (RUN_3D/post/flare_cuts.csv, the
snapshot at geometry.cut_time) is what the 2D+t plane shows at t = (x - 5H)/U
(RUN_2DT/post/breaking.csv, the nearest output): the script prints, per station, both runs'
overturning and wave peak (the highest bulk-water surface away from the wall: its y and z over
H) and their differences, and draws the two cuts' particles over each other at the chosen
stations.
"""

from __future__ import annotations

import argparse
import csv
import json
import sys
from pathlib import Path

import numpy as np


def _table(path: Path) -> dict[str, np.ndarray]:
    with path.open() as fh:
        rows = list(csv.DictReader(fh))
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}


def _nearest(files, t):
    return min(files, key=lambda f: abs(f[1] - t))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run_3d")
    ap.add_argument("run_2dt")
    ap.add_argument("--json", default=None)
    ap.add_argument("--figure", default=None)
    ap.add_argument("--stations", type=float, nargs="*", default=None, help="x/H of the cuts drawn")
    args = ap.parse_args()
    r3, r2 = Path(args.run_3d), Path(args.run_2dt)
    cuts = _table(r3 / "post" / "flare_cuts.csv")
    plane = _table(r2 / "post" / "breaking.csv")
    ref3 = json.loads((r3 / "reference.json").read_text())
    ref2 = json.loads((r2 / "reference.json").read_text())
    if abs(ref3["H"] - ref2["H"]) > 1e-12 or abs(ref3["froude_h"] - ref2["froude_h"]) > 1e-12:
        sys.exit(f"compare_flare: the runs differ in H or Fr_H ({ref3['H']}, {ref3['froude_h']} against "
                 f"{ref2['H']}, {ref2['froude_h']})")
    rows = []
    for i, x in enumerate(cuts["x_over_H"]):
        t = cuts["t_2dt_sqrt_g_over_H"][i]
        j = int(np.argmin(np.abs(plane["t_sqrt_g_over_H"] - t)))
        rows.append({"x_over_H": float(x), "t_2dt_sqrt_g_over_H": float(t),
                     "t_2dt_output": float(plane["t_sqrt_g_over_H"][j]),
                     "overturned_3d": bool(cuts["overturned"][i]), "overturned_2dt": bool(plane["overturned"][j]),
                     "peak_y_3d": float(cuts["peak_y_over_H"][i]), "peak_y_2dt": float(plane["peak_y_over_H"][j]),
                     "peak_z_3d": float(cuts["peak_z_over_H"][i]), "peak_z_2dt": float(plane["peak_z_over_H"][j])})
    dy = np.array([r["peak_y_3d"] - r["peak_y_2dt"] for r in rows])
    dz = np.array([r["peak_z_3d"] - r["peak_z_2dt"] for r in rows])
    result = {"run_3d": str(r3), "run_2dt": str(r2), "H_over_dx_3d": ref3["H"] / ref3["dx"],
              "H_over_dx_2dt": ref2["H"] / ref2["dx"], "stations": rows,
              "peak_y_difference_mean_over_H": float(np.mean(dy)), "peak_y_difference_rms_over_H": float(np.sqrt(np.mean(dy**2))),
              "peak_z_difference_mean_over_H": float(np.mean(dz)), "peak_z_difference_rms_over_H": float(np.sqrt(np.mean(dz**2))),
              "peak_z_3d_over_2dt_mean": float(np.mean([(r["peak_z_3d"] - 1.0) / (r["peak_z_2dt"] - 1.0) for r in rows
                                                        if r["peak_z_2dt"] > 1.05]))}
    print(f"{'x/H':>5} {'t 2D+t':>7} | {'peak y/H 3D':>11} {'2D+t':>6} | {'peak z/H 3D':>11} {'2D+t':>6} | overturned 3D, 2D+t")
    for r in rows:
        print(f"{r['x_over_H']:5.1f} {r['t_2dt_sqrt_g_over_H']:7.2f} | {r['peak_y_3d']:11.2f} {r['peak_y_2dt']:6.2f} | "
              f"{r['peak_z_3d']:11.2f} {r['peak_z_2dt']:6.2f} | {r['overturned_3d']}, {r['overturned_2dt']}")
    print(json.dumps({k: v for k, v in result.items() if k != "stations"}, indent=1))
    if args.json:
        Path(args.json).write_text(json.dumps(result, indent=1) + "\n")
    if args.figure:
        _figure(r3, r2, ref3, rows, args.stations, Path(args.figure))


def _figure(r3: Path, r2: Path, ref: dict, rows, stations, path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from shipsph.geometry import FlareChannel
    from shipsph.postprocess import read_snapshot, snapshots

    H, dx, tu, U = ref["H"], ref["dx"], ref["time_unit"], ref["U"]
    cfg3 = json.loads((r3 / "post" / "summary.json").read_text())
    snap3 = _nearest(snapshots(r3), cfg3["cut_time_sqrt_H_over_g"] * tu)
    pts3, data3 = read_snapshot(snap3[0])
    fluid3 = data3["kind"] == 0
    files2 = snapshots(r2)
    stations = stations or [rows[len(rows) // 4]["x_over_H"], rows[len(rows) // 2]["x_over_H"],
                            rows[(3 * len(rows)) // 4]["x_over_H"]]
    wall = FlareChannel(H, 1.0, 1.0)
    fig, axes = plt.subplots(len(stations), 1, figsize=(10, 2.6 * len(stations)), squeeze=False)
    for ax, xs in zip(axes[:, 0], stations):
        x = xs * H
        sel = fluid3 & (np.abs(pts3[:, 0] - x) < 0.5 * dx)
        t = (x - 5.0 * H) / U
        p2, _ = read_snapshot(_nearest(files2, t)[0])
        ax.scatter(p2[:, 0] / H, p2[:, 2] / H, s=1.0, c="tab:orange", linewidths=0, label="2D+t")
        ax.scatter(pts3[sel, 1] / H, pts3[sel, 2] / H, s=3.0, c="tab:blue", linewidths=0, label="3D cut")
        z = np.linspace(0.0, 3.0 * H, 20)
        ax.plot(wall.wall_y(np.full(z.size, x), z) / H, z / H, "k-", lw=1.5)
        ax.set_aspect("equal")
        ax.set_xlim(0.0, 10.0)
        ax.set_ylim(0.0, 2.5)
        ax.set_ylabel("z / H")
        ax.set_title(f"x = {xs:.1f} H (3D at t = {snap3[1] / tu:.1f} sqrt(H/g)); 2D+t at t = {t / tu:.2f} sqrt(H/g)",
                     fontsize=9)
        ax.legend(loc="upper right", fontsize=8, markerscale=6)
    axes[-1, 0].set_xlabel("y / H")
    fig.suptitle(f"flared channel: 3D (H/dx = {H / dx:.0f}) against 2D+t")
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=130)


if __name__ == "__main__":
    main()
