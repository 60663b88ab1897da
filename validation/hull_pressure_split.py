"""Where a towing run's pressure drag comes from: the Shepard wall pressure on the hull, split.

    python validation/hull_pressure_split.py RUN [--checkpoint INDEX]

From RUN's newest checkpoint (or --checkpoint, an index into the sorted list): the hull's pressure
force fore and aft of midship, the hydrostatic part rho0 g (H - z) (which cancels fore and aft on a
fore-aft symmetric hull), and per 0.05 L bin the mean Cp = (p - rho0 g (H - z)) / (rho U^2 / 2) at
mid-draft (0.2-0.8 T below the still level) and the bin's C_T share, whole and without the
hydrostatic part. C_T here is on the wetted elements' area (elements with water in reach), not the
report's wetted surface at rest.
"""

from __future__ import annotations

import json

import numpy as np

from checkpoints import load, parser
from shipsph.boundaries import wall_pressure
from shipsph.physics.params import pack_params

G, RHO0 = 9.81, 1000.0


def main(argv=None) -> int:
    args = parser(__doc__).parse_args(argv)
    sim, ck = load(args)
    m = sim.model
    ref = json.loads((args.run / "reference.json").read_text())
    H, U, T = float(ref["z_still"]), float(ref["U"]), sim.config.geometry.draft
    m.prepare()
    m.rates(m.time, m.state, np.empty_like(m.state))
    n = m.store.n
    prm = pack_params(m.scheme, gravity=m.body_acceleration(m.time))
    pbar = wall_pressure(m.store.data, m.p[:n], m.vol[:n], m.cells, prm, m.walls, m.shepard_visibility)
    m.drop_ghosts(derived=True)
    W = m.walls
    hull = W.body == 1
    x, y, z = W.pos
    weight = (y > 0.0) + 0.5 * (y == 0.0)  # the simulated half
    wet = hull & (pbar != 0.0)
    q = 0.5 * RHO0 * U**2
    S = float((W.area * weight)[wet].sum())
    hyd = RHO0 * G * np.clip(H - z, 0.0, None)
    fx = W.normal[0] * pbar * W.area * weight
    fx_dyn = W.normal[0] * (pbar - hyd) * W.area * weight
    xb, xs = x[hull].min(), x[hull].max()
    mid = 0.5 * (xb + xs)
    print(f"{args.run.name} at t = {m.time:.4g} s ({ck.name}); wetted elements' area {S:.4g} m^2")
    print(f"C_T {fx[hull].sum() / (q * S):+.5f}: fore {fx[hull & (x < mid)].sum() / (q * S):+.5f}, "
          f"aft {fx[hull & (x >= mid)].sum() / (q * S):+.5f}; hydrostatic part alone "
          f"{(W.normal[0] * hyd * W.area * weight)[hull].sum():+.3g} N")
    print(f"without the hydrostatic part: fore {fx_dyn[hull & (x < mid)].sum() / (q * S):+.5f}, "
          f"aft {fx_dyn[hull & (x >= mid)].sum() / (q * S):+.5f}")
    print("x/L from the bow | Cp at mid-draft | C_T share | C_T share without hydrostatics")
    cp = (pbar - hyd) / q
    edges = np.linspace(xb, xs, 21)
    for a, b in zip(edges[:-1], edges[1:]):
        s = wet & (x >= a) & (x < b)
        band = s & (z > H - 0.8 * T) & (z < H - 0.2 * T)
        c = np.average(cp[band], weights=W.area[band]) if band.any() else np.nan
        print(f"{(0.5 * (a + b) - xb) / (xs - xb):.3f} {c:+.4f} {fx[s].sum() / (q * S):+.5f} {fx_dyn[s].sum() / (q * S):+.5f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
