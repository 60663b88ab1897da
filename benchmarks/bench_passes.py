"""The two fluid passes in isolation, and the pair-list drivers measured against them on this CPU.

    python benchmarks/bench_passes.py [--a-over-dx 30] [--threads 1 2] [--lists 1.0 1.05 1.1] [--out FILE.json]

The 3D dam break after two steps; pass 1, pass 2 (mixed precision, the solver's strips over the
pruned cell window) and the wall terms, each the best of ``--repeat`` calls on the same state.
With ``--lists``, per list radius (in R): the neighbour list's build (``neighbours.verlet``) and
two list drivers of both passes, built here from the solver's own pair bodies (``physics.pairs``,
``physics.totals``; the same float32 block):

  list        a loop over the list, reading the neighbours' rows (one 64-byte row per particle)
              by index: LLVM vectorises it only where gathers are cheap in its cost model
              (it did not for haswell, znver3, znver4 in session 16; skylake-avx512 did)
  list-copy   the neighbours' rows copied into a small per-thread scratch first (scalar), then
              the pair sums over it vectorised like the strips

Each driver's totals are checked against the strips' (relative 1e-5). The verdict on a CPU is
the ratio, at 2 threads, of eight list passes plus one build (a list per step) to eight strip
passes (docs/design-notes.md, "Mixed precision, and the pair lists that did not pay").
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np
from numba import njit, prange

sys.path.insert(0, str(Path(__file__).resolve().parent))
from bench_dambreak3d import cpu_name  # noqa: E402

from shipsph import cases  # noqa: E402
from shipsph.backend import set_threads  # noqa: E402
from shipsph.backend.cpu import FASTMATH  # noqa: E402
from shipsph.boundaries.normal_flux import add_wall_terms  # noqa: E402
from shipsph.gather.mixed import (  # noqa: E402
    DRHO0, GRX, GRY, GRZ, IX, IY, IZ, OX, OY, OZ, P, U, V, VOL, W, compute_fluid_rates_mixed, compute_gradients_mixed)
from shipsph.kernels import gaussian  # noqa: E402
from shipsph.neighbours.verlet import build_neighbour_list  # noqa: E402
from shipsph.physics.pairs import gradient_terms, rate_terms  # noqa: E402
from shipsph.physics.params import ALPHA_HC0_RHO0, DELTA_HC0, F_SCALE, INV_H2, R2, pack_params  # noqa: E402
from shipsph.physics.totals import store_fluid_rates, store_gradient  # noqa: E402

_F32 = gaussian.f32
_ZERO, _ONE = np.float32(0.0), np.float32(1.0)
BLOCK = 128  # targets per scratch allocation of the copy driver


@njit(parallel=True, fastmath=FASTMATH)
def _grad_list(targets, aos, lstart, lend, lidx, size, prm, grad, lmin, bmat):
    inv_h2, cf, r2max = np.float32(prm[INV_H2]), np.float32(prm[F_SCALE]), np.float32(prm[R2])
    for t in prange(targets.size):
        i = targets[t]
        oxi, oyi, ozi, ixi, iyi, izi, rhoi = aos[i, OX], aos[i, OY], aos[i, OZ], aos[i, IX], aos[i, IY], aos[i, IZ], aos[i, DRHO0]
        bxx = bxy = bxz = byy = byz = bzz = gx = gy = gz = _ZERO
        for k in range(np.uint64(lstart[i]), np.uint64(lend[i])):
            j = np.uint64(lidx[k])
            dx = (aos[j, IX] - ixi) * size + (aos[j, OX] - oxi)
            dy = (aos[j, IY] - iyi) * size + (aos[j, OY] - oyi)
            dz = (aos[j, IZ] - izi) * size + (aos[j, OZ] - ozi)
            r2 = dx * dx + dy * dy + dz * dz
            fv = _F32(r2, inv_h2, cf) * aos[j, VOL] if r2 < r2max else _ZERO
            a, b, c, d, e, f, g, h, q = gradient_terms(fv, dx, dy, dz, aos[j, DRHO0] - rhoi)
            bxx += a; bxy += b; bxz += c; byy += d; byz += e; bzz += f; gx += g; gy += h; gz += q  # noqa: E702
        store_gradient(i, prm, float(bxx), float(bxy), float(bxz), float(byy), float(byz), float(bzz),
                       float(gx), float(gy), float(gz), grad, lmin, bmat)


@njit(parallel=True, fastmath=FASTMATH)
def _grad_copy(targets, aos, lstart, lend, lidx, size, prm, maxlen, grad, lmin, bmat):
    inv_h2, cf, r2max = np.float32(prm[INV_H2]), np.float32(prm[F_SCALE]), np.float32(prm[R2])
    for blk in prange((targets.size + BLOCK - 1) // BLOCK):
        buf = np.empty((8, maxlen), np.float32)
        for t in range(blk * BLOCK, min((blk + 1) * BLOCK, targets.size)):
            i = targets[t]
            oxi, oyi, ozi, ixi, iyi, izi, rhoi = aos[i, OX], aos[i, OY], aos[i, OZ], aos[i, IX], aos[i, IY], aos[i, IZ], aos[i, DRHO0]
            a0, m = lstart[i], lend[i] - lstart[i]
            for q in range(m):
                j = lidx[a0 + q]
                for c in range(8):  # OX..VOL
                    buf[c, q] = aos[j, c]
            bxx = bxy = bxz = byy = byz = bzz = gx = gy = gz = _ZERO
            for q in range(np.uint64(0), np.uint64(m)):
                dx = (buf[IX, q] - ixi) * size + (buf[OX, q] - oxi)
                dy = (buf[IY, q] - iyi) * size + (buf[OY, q] - oyi)
                dz = (buf[IZ, q] - izi) * size + (buf[OZ, q] - ozi)
                r2 = dx * dx + dy * dy + dz * dz
                fv = _F32(r2, inv_h2, cf) * buf[VOL, q] if r2 < r2max else _ZERO
                a, b, c, d, e, f, g, h, s = gradient_terms(fv, dx, dy, dz, buf[DRHO0, q] - rhoi)
                bxx += a; bxy += b; bxz += c; byy += d; byz += e; bzz += f; gx += g; gy += h; gz += s  # noqa: E702
            store_gradient(i, prm, float(bxx), float(bxy), float(bxz), float(byy), float(byz), float(bzz),
                           float(gx), float(gy), float(gz), grad, lmin, bmat)


@njit(fastmath=FASTMATH, inline="always")
def _rates_pair(row, j, oxi, oyi, ozi, ixi, iyi, izi, rhoi, ui, vi, wi, pi_, gix, giy, giz, size, inv_h2, cf, r2max):
    dx = (row[IX, j] - ixi) * size + (row[OX, j] - oxi)
    dy = (row[IY, j] - iyi) * size + (row[OY, j] - oyi)
    dz = (row[IZ, j] - izi) * size + (row[OZ, j] - ozi)
    r2 = dx * dx + dy * dy + dz * dz
    inside = r2 < r2max and r2 > _ZERO
    fv = _F32(r2, inv_h2, cf) * row[VOL, j] if inside else _ZERO
    inv_r2 = _ONE / r2 if inside else _ZERO
    return rate_terms(fv, inv_r2, dx, dy, dz, row[U, j] - ui, row[V, j] - vi, row[W, j] - wi, row[DRHO0, j] - rhoi,
                      gix + row[GRX, j], giy + row[GRY, j], giz + row[GRZ, j], row[P, j] + pi_)


@njit(parallel=True, fastmath=FASTMATH)
def _rates_copy(targets, aos, lstart, lend, lidx, size, prm, maxlen, rhos, drho, gradp, visc):
    inv_h2, cf, r2max = np.float32(prm[INV_H2]), np.float32(prm[F_SCALE]), np.float32(prm[R2])
    dhc0, ahc0r0 = prm[DELTA_HC0], prm[ALPHA_HC0_RHO0]
    for blk in prange((targets.size + BLOCK - 1) // BLOCK):
        buf = np.empty((15, maxlen), np.float32)
        for t in range(blk * BLOCK, min((blk + 1) * BLOCK, targets.size)):
            i = targets[t]
            a0, m = lstart[i], lend[i] - lstart[i]
            for q in range(m):
                j = lidx[a0 + q]
                for c in range(15):
                    buf[c, q] = aos[j, c]
            s0 = s1 = s2 = s3 = s4 = s5 = s6 = s7 = _ZERO
            for q in range(np.uint64(0), np.uint64(m)):
                a, b, c, d, e, f, g, h = _rates_pair(
                    buf, q, aos[i, OX], aos[i, OY], aos[i, OZ], aos[i, IX], aos[i, IY], aos[i, IZ], aos[i, DRHO0],
                    aos[i, U], aos[i, V], aos[i, W], aos[i, P], aos[i, GRX], aos[i, GRY], aos[i, GRZ], size, inv_h2, cf, r2max)
                s0 += a; s1 += b; s2 += c; s3 += d; s4 += e; s5 += f; s6 += g; s7 += h  # noqa: E702
            store_fluid_rates(i, rhos[i], float(s0), float(s1), float(s2), float(s3), float(s4), float(s5), float(s6),
                              float(s7), dhc0, ahc0r0, drho, gradp, visc)


@njit(parallel=True, fastmath=FASTMATH)
def _rates_list(targets, aos, lstart, lend, lidx, size, prm, rhos, drho, gradp, visc):
    inv_h2, cf, r2max = np.float32(prm[INV_H2]), np.float32(prm[F_SCALE]), np.float32(prm[R2])
    dhc0, ahc0r0 = prm[DELTA_HC0], prm[ALPHA_HC0_RHO0]
    rows = aos.T  # (16, n) view: row[c, j] reads aos[j, c]
    for t in prange(targets.size):
        i = targets[t]
        s0 = s1 = s2 = s3 = s4 = s5 = s6 = s7 = _ZERO
        for k in range(np.uint64(lstart[i]), np.uint64(lend[i])):
            a, b, c, d, e, f, g, h = _rates_pair(
                rows, np.uint64(lidx[k]), aos[i, OX], aos[i, OY], aos[i, OZ], aos[i, IX], aos[i, IY], aos[i, IZ],
                aos[i, DRHO0], aos[i, U], aos[i, V], aos[i, W], aos[i, P], aos[i, GRX], aos[i, GRY], aos[i, GRZ], size,
                inv_h2, cf, r2max)
            s0 += a; s1 += b; s2 += c; s3 += d; s4 += e; s5 += f; s6 += g; s7 += h  # noqa: E702
        store_fluid_rates(i, rhos[i], float(s0), float(s1), float(s2), float(s3), float(s4), float(s5), float(s6),
                          float(s7), dhc0, ahc0r0, drho, gradp, visc)


def best(fn, repeat: int) -> float:
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times)


def close(a, b) -> float:
    """Largest difference relative to the largest value."""
    return float(np.max(np.abs(a - b)) / max(np.max(np.abs(b)), 1e-300))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--a-over-dx", type=int, default=30)
    ap.add_argument("--threads", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--lists", type=float, nargs="*", default=[], metavar="R_FACTOR")
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--out", default=None)
    args = ap.parse_args()
    m = cases.build("dambreak3d", [f"geometry.a_over_dx={args.a_over_dx}", "run.progress=false"]).model
    for _ in range(2):
        m.step()
    m.prepare()
    m.rates(m.time, m.state, np.empty_like(m.state))  # the float32 block and the gradients of this state
    n, d, tg, cells = m.store.n, m.store.data, m.targets, m.cells
    prm = pack_params(m.scheme, gravity=m.body_acceleration(m.time))
    size = np.float32(cells.grid.cell)
    radius = float(np.sqrt(prm[R2]))
    aos = np.zeros((m.d32.shape[1], 16), np.float32)
    aos[:, :15] = m.d32.T
    no_b = np.zeros((6, 0))
    result = {"cpu": cpu_name(), "particles": n, "a_over_dx": args.a_over_dx, "threads": {}}
    for th in args.threads:
        set_threads(th)
        grad, lmin = m.grad.copy(), m.lmin.copy()
        drho, gradp, visc = m.drho.copy(), m.gradp.copy(), m.visc.copy()
        gamma = m.gamma.copy()
        row = {
            "pass1_s": best(lambda: compute_gradients_mixed(d, m.d32, cells, prm, grad, lmin[:n], tg, moved=0.0), args.repeat),
            "pass2_s": best(lambda: compute_fluid_rates_mixed(d, m.d32, cells, prm, drho[:n], gradp, visc, tg, moved=0.0),
                            args.repeat),
        }

        def walls():
            drho[:n] = 0.0
            add_wall_terms(d, m.p[:n], cells, prm, m.walls, m.gamma_table, m.wall_options, drho[:n], gradp, gamma[:n], targets=tg)

        row["walls_s"] = best(walls, args.repeat)
        compute_fluid_rates_mixed(d, m.d32, cells, prm, drho[:n], gradp, visc, tg, moved=0.0)
        ref1, ref2 = grad[:, tg].copy(), np.vstack([drho[tg], gradp[:, tg], visc[:, tg]])
        lists = []
        for factor in args.lists:
            nl = build_neighbour_list(d[:3], cells, radius * factor)
            maxlen = int((nl.end - nl.start).max())
            entry = {"radius_over_R": factor, "pairs_per_particle": nl.pairs / n, "list_bytes_per_particle": nl.nbytes / n,
                     "build_s": best(lambda: build_neighbour_list(d[:3], cells, radius * factor), 3)}
            g2, l2 = np.zeros_like(grad), np.zeros_like(lmin)
            r2_, p2, v2 = np.zeros_like(drho), np.zeros_like(gradp), np.zeros_like(visc)
            rhos = d[6]
            for name, p1, p2call in (
                ("list", lambda: _grad_list(tg, aos, nl.start, nl.end, nl.index, size, prm, g2, l2, no_b),
                 lambda: _rates_list(tg, aos, nl.start, nl.end, nl.index, size, prm, rhos, r2_, p2, v2)),
                ("list-copy", lambda: _grad_copy(tg, aos, nl.start, nl.end, nl.index, size, prm, maxlen, g2, l2, no_b),
                 lambda: _rates_copy(tg, aos, nl.start, nl.end, nl.index, size, prm, maxlen, rhos, r2_, p2, v2)),
            ):
                t1, t2 = best(p1, args.repeat), best(p2call, args.repeat)
                err1 = close(g2[:, tg], ref1)
                err2 = close(np.vstack([r2_[tg], p2[:, tg], v2[:, tg]]), ref2)
                if max(err1, err2) > 1e-5:
                    raise SystemExit(f"{name} at {factor} R differs from the strips: {err1:.2e}, {err2:.2e}")
                per_step = entry["build_s"] + 4 * (t1 + t2)
                entry[name] = {"pass1_s": t1, "pass2_s": t2, "pass1_speedup": row["pass1_s"] / t1,
                               "pass2_speedup": row["pass2_s"] / t2,
                               "step_passes_speedup": 4 * (row["pass1_s"] + row["pass2_s"]) / per_step,
                               "max_rel_difference": max(err1, err2)}
            lists.append(entry)
        row["lists"] = lists
        result["threads"][str(th)] = row
        print(json.dumps({"threads": th, **row}), flush=True)
    if args.out:
        Path(args.out).write_text(json.dumps(result, indent=1) + "\n")


if __name__ == "__main__":
    main()
