"""Where a still-water tank's pressure error sits: mean error per depth band, and the particles'
first moment tr(B_i)/3 (1 for a consistent gradient), from a hydrostatic run's last snapshot.

    python validation/pressure_bands.py RUN [--bands 5]
    python validation/pressure_bands.py --lattice 0.887 1.0 1.33     # the same moment on a cubic lattice

RUN is the output folder of a `hydrostatic3d` run (case.toml and particles/*.vtkhdf). Each band
of depth H / bands reports the mean of (p - rho0 g (H - z)) / (rho0 g H) over all its particles
and over the inner columns (x and y at least R from the side walls), and the mean tr(B_i)/3 of
both, B_i = sum_j F_ij V_j r_ji (x) r_ji over the fluid (no wall terms, so it is below 1 within R
of a wall or the surface). Used by validation/README.md, "Multi-resolution" (session 18).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

from shipsph.cases.registry import load_config
from shipsph.io.vtkhdf import read_vtkhdf
from shipsph.kernels import make_kernel

G = 9.81
RHO0 = 1000.0


def first_moments(pos: np.ndarray, vol: np.ndarray, h: float, chunk: int = 256) -> np.ndarray:
    """tr(B_i)/3 for every particle (brute force in chunks: tanks of a few thousand particles)."""
    kernel = make_kernel("gaussian", h, 3)
    c, r2max = kernel.c, kernel.radius**2
    out = np.empty(len(pos))
    for s in range(0, len(pos), chunk):
        d = pos[None, :, :] - pos[s:s + chunk, None, :]
        r2 = np.einsum("ijk,ijk->ij", d, d)
        f = np.where((r2 <= r2max) & (r2 > 0.0), 2.0 * c * np.exp(-r2 / h**2) / h**2, 0.0)
        out[s:s + chunk] = (f * r2) @ vol / 3.0
    return out


def lattice_moment(h_over_dx: float) -> float:
    """tr(B)/3 of a particle in a simple cubic lattice of unit spacing, unbounded (continuum: 1)."""
    n = int(3.0 * h_over_dx) + 1
    g = np.arange(-n, n + 1, dtype=float)
    pos = np.stack(np.meshgrid(g, g, g, indexing="ij"), axis=-1).reshape(-1, 3)
    kernel = make_kernel("gaussian", h_over_dx, 3)
    r2 = np.einsum("ij,ij->i", pos, pos)
    f = np.where((r2 <= kernel.radius**2) & (r2 > 0.0), 2.0 * kernel.c * np.exp(-r2 / h_over_dx**2) / h_over_dx**2, 0.0)
    return float(f @ r2 / 3.0)


def bands(run: Path, n_bands: int = 5) -> list[dict]:
    cfg = load_config(str(run / "case.toml"))
    g, nc = cfg.geometry, cfg.numerics
    if nc.kernel != "gaussian":
        raise SystemExit(f"{run}: pressure_bands.py knows the Gaussian kernel only, not {nc.kernel!r}")
    H = g.depth
    h = nc.h_over_dx * H / g.depth_over_dx
    snap = sorted((run / "particles").glob("*.vtkhdf"))
    if not snap:
        raise SystemExit(f"{run}: no particles/*.vtkhdf snapshot")
    pos, data, _ = read_vtkhdf(snap[-1])
    err = (data["pressure"] - RHO0 * G * (H - pos[:, 2])) / (RHO0 * G * H)
    moment = first_moments(pos, data["mass"] / data["density"], h)
    lo, hi, R = pos.min(0), pos.max(0), 3.0 * h
    inner = np.all((pos[:, :2] > lo[:2] + R) & (pos[:, :2] < hi[:2] - R), axis=1)
    rows = []
    for b in range(n_bands):
        z0, z1 = b * H / n_bands, (b + 1) * H / n_bands
        s = (pos[:, 2] >= z0) & (pos[:, 2] < z1)
        si = s & inner
        rows.append({"z0_over_H": z0 / H, "z1_over_H": z1 / H, "particles": int(s.sum()),
                     "p_err_mean": float(err[s].mean()), "p_err_mean_inner": float(err[si].mean()) if si.any() else None,
                     "moment": float(moment[s].mean()), "moment_inner": float(moment[si].mean()) if si.any() else None})
    return rows


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("run", type=Path, nargs="?")
    ap.add_argument("--bands", type=int, default=5)
    ap.add_argument("--lattice", type=float, nargs="+", metavar="H_OVER_DX")
    a = ap.parse_args()
    if a.lattice:
        for q in a.lattice:
            print(f"h/dx = {q:g}: cubic lattice tr(B)/3 = {lattice_moment(q):.5f}")
        return
    if a.run is None:
        ap.error("give a RUN folder or --lattice")
    print(f"{'z/H':>9} {'n':>5} {'p err':>8} {'inner':>8} {'trB/3':>7} {'inner':>7}")
    for r in bands(a.run, a.bands):
        fmt = lambda v, spec: "-" if v is None else format(v, spec)  # noqa: E731
        print(f"{r['z0_over_H']:.2f}-{r['z1_over_H']:.2f} {r['particles']:5d} {100 * r['p_err_mean']:+7.2f}% "
              f"{fmt(r['p_err_mean_inner'] and 100 * r['p_err_mean_inner'], '+7.2f')}% {r['moment']:7.4f} "
              f"{fmt(r['moment_inner'], '7.4f')}")


if __name__ == "__main__":
    sys.exit(main())
