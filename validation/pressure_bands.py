"""Where a still-water tank's pressure error sits: mean error per depth band, and the particles'
first moment tr(B_i)/3 (1 for a consistent gradient), from a hydrostatic run's last snapshot.

    python validation/pressure_bands.py RUN [--bands 5]
    python validation/pressure_bands.py --lattice 0.887 1.0 1.33     # the same moment on a cubic lattice

RUN is the output folder of a `hydrostatic3d` run (case.toml and particles/*.vtkhdf). Each band
of depth H / bands reports the mean of (p - rho0 g (H - z)) / (rho0 g H) over all its particles
and over the inner columns (x and y at least R from the side walls), and the mean tr(B_i)/3 of
both (the case's kernel), B_i = sum_j F_ij V_j r_ji (x) r_ji over the fluid (no wall terms, so it
is below 1 within R of a wall or the surface). Used by validation/README.md, "Multi-resolution"
(session 18).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

from shipsph.cases.registry import load_config
from shipsph.io.vtkhdf import read_vtkhdf
from shipsph.kernels import kernel_f, make_kernel

G = 9.81
RHO0 = 1000.0


def _moment_terms(kernel, d2: np.ndarray) -> np.ndarray:
    """F(r) r^2 of each pair at squared distance d2: zero for the particle itself and beyond R."""
    return np.where(d2 > 0.0, kernel_f(kernel, np.sqrt(d2)) * d2, 0.0)


def first_moments(pos: np.ndarray, vol: np.ndarray, kernel, chunk: int = 256) -> np.ndarray:
    """tr(B_i)/3 for every particle (brute force in chunks: tanks of a few thousand particles)."""
    out = np.empty(len(pos))
    for s in range(0, len(pos), chunk):
        d = pos[None, :, :] - pos[s:s + chunk, None, :]
        out[s:s + chunk] = _moment_terms(kernel, np.einsum("ijk,ijk->ij", d, d)) @ vol / 3.0
    return out


def lattice_moment(h_over_dx: float, kernel_name: str = "gaussian") -> float:
    """tr(B)/3 of a particle in an unbounded simple cubic lattice of unit spacing (continuum: 1)."""
    kernel = make_kernel(kernel_name, h_over_dx, 3)
    n = int(kernel.radius) + 1
    g = np.arange(-n, n + 1, dtype=float)
    pos = np.stack(np.meshgrid(g, g, g, indexing="ij"), axis=-1).reshape(-1, 3)
    return float(_moment_terms(kernel, np.einsum("ij,ij->i", pos, pos)).sum() / 3.0)


def bands(run: Path, n_bands: int = 5) -> list[dict]:
    if not (run / "case.toml").is_file():
        raise SystemExit(f"{run}: no case.toml; expected the output folder of a hydrostatic3d run")
    cfg = load_config(str(run / "case.toml"))
    g, nc = cfg.geometry, cfg.numerics
    H = g.depth
    kernel = make_kernel(nc.kernel, nc.h_over_dx * H / g.depth_over_dx, 3)
    snap = sorted((run / "particles").glob("*.vtkhdf"))
    if not snap:
        raise SystemExit(f"{run}: no particles/*.vtkhdf snapshot")
    pos, data, _ = read_vtkhdf(snap[-1])
    err = (data["pressure"] - RHO0 * G * (H - pos[:, 2])) / (RHO0 * G * H)
    moment = first_moments(pos, data["mass"] / data["density"], kernel)
    lo, hi = pos.min(0), pos.max(0)
    inner = np.all((pos[:, :2] > lo[:2] + kernel.radius) & (pos[:, :2] < hi[:2] - kernel.radius), axis=1)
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
    rows = bands(a.run, a.bands)
    print(f"{'z/H':>9} {'n':>5} {'p err':>8} {'inner':>8} {'trB/3':>7} {'inner':>7}")
    for r in rows:
        p_in, m_in = r["p_err_mean_inner"], r["moment_inner"]
        p_inner = "-" if p_in is None else f"{100 * p_in:+7.2f}%"
        m_inner = "-" if m_in is None else f"{m_in:7.4f}"
        print(f"{r['z0_over_H']:.2f}-{r['z1_over_H']:.2f} {r['particles']:5d} {100 * r['p_err_mean']:+7.2f}% "
              f"{p_inner:>8} {r['moment']:7.4f} {m_inner:>7}")


if __name__ == "__main__":
    sys.exit(main())
