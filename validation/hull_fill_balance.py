"""Does the fill put the right amount of water beside a hull? Wigley case, at t = 0 (packed).

For the particles within 4 dx of the hull (layers 3-6 below the surface) and far from it,
prints the fluid Shepard sum sum_j W_ij V_j (ghosts included) against the geometric gamma
(equal when the water is all there) and the mean vertical acceleration in g (0 in exact still
water. Pass a fill clearance (in dx) to compare (the lattice hole itself is checked in
tests/test_geometry.py); validation/README.md ("Fixed Wigley hull", item 7) quotes it.

Usage: python validation/hull_fill_balance.py [CLEARANCE] [DRAFT_OVER_DX]   (default 0 4)
"""

import sys

import numpy as np

import shipsph.cases.hulls as hull_case
from shipsph.cases import build
from shipsph.geometry import fill_box_around


def main(clearance: float = 0.0, t_over_dx: int = 4) -> None:
    hull_case.fill_box_around = lambda *a, **kw: fill_box_around(*a, clearance=clearance, **kw)
    sim = build("hullstatic", [f"geometry.draft_over_dx={t_over_dx}", "run.progress=false"])
    m, g = sim.model, sim.config.geometry
    dx, depth = g.draft / t_over_dx, g.depth * g.draft
    m.prepare()
    rates = np.empty_like(m.state)
    m.rates(m.time, m.state, rates)
    n = m.store.n
    everyone = m.store.data[0:3, :n].copy()
    vol = m.store.data[7, :n] / m.store.data[6, :n]
    fluid = np.flatnonzero(m.store.kinds == 0)
    pos, az, gamma = everyone[:, fluid], rates[5, fluid] / 9.81, m.gamma[fluid]
    m.drop_ghosts(derived=True)
    lo, hi = sim.hull.bounds
    x_mid, half_length = 0.5 * (lo[0] + hi[0]), 0.5 * (hi[0] - lo[0])
    x, y, z = pos
    zz = np.minimum(z - depth, 0.0) / g.draft
    surface_y = 0.5 * g.beam * np.clip(1 - ((x - x_mid) / half_length) ** 2, 0, None) * np.clip(1 - zz**2, 0, None)
    gap = (y - surface_y) / dx
    layer = np.round((depth - z) / dx - 0.5)
    mid = (layer >= 2) & (layer <= 5)
    along = np.abs(x - x_mid) < 0.9 * half_length
    far = (np.abs(x - x_mid) > 1.2 * half_length) & (x > 4 * dx) & (x < x.max() - 4 * dx) & (y < y.max() - 4 * dx)
    k = m.kernel
    for name, sel in (("< 1 dx from the hull", along & (gap < 1)), ("1-2 dx", along & (gap >= 1) & (gap < 2)),
                      ("2-4 dx", along & (gap >= 2) & (gap < 4)), ("far from it", far)):
        idx = np.flatnonzero(sel & mid)
        shepard = np.empty(idx.size)
        for c in range(0, idx.size, 256):
            d = everyone[:, None, :] - pos[:, idx[c:c + 256], None]
            r = np.sqrt(np.einsum("kij,kij->ij", d, d))
            shepard[c:c + 256] = (np.where(r < k.radius, k.w(np.minimum(r, k.radius)), 0.0) * vol).sum(axis=1)
        print(f"{name:22s} Shepard {shepard.mean():.4f}  gamma {gamma[idx].mean():.4f}  ratio "
              f"{(shepard / gamma[idx]).mean():.4f}  a_z {az[idx].mean():+.4f} g  ({idx.size} particles)")
    print(f"fluid particles {fluid.size} (clearance {clearance} dx, T/dx = {t_over_dx})")


if __name__ == "__main__":
    main(*(float(a) if i == 0 else int(a) for i, a in enumerate(sys.argv[1:])))
