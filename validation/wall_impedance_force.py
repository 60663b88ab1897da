"""The walls' impedance term (rho c0 (u_i - u_k).n_k of seed eq. 10) as a force on the walls.

    python validation/wall_impedance_force.py RUN [--checkpoint INDEX]

From RUN's newest checkpoint: the wall terms of grad p with zero pressure and no gravity leave only
the impedance part; F = sum_i V_i grad p_i is the force the water exerts on the walls through it
(x: the drag it feels), with its x-distribution along the hull (0.1 L bins from 0.05 L ahead of
the bow), beside the hull's Shepard pressure force. validation/experiments/wall_impedance_mean_normal.patch
adds the mean-normal form this was compared with (validation/README.md, session 21).
"""

from __future__ import annotations

import numpy as np

from checkpoints import impedance_grad_p, load, parser


def main(argv=None) -> int:
    ap = parser(__doc__)
    ap.add_argument("--filter", type=float, nargs=2, metavar=("R0", "R1"),
                    help="the impedance through the walls' spectral filter (WallOptions.impedance_filter)")
    args = ap.parse_args(argv)
    sim, ck = load(args)
    m = sim.model
    pressure = m.body_forces("pressure")[1]
    m.prepare()
    m.rates(m.time, m.state, np.empty_like(m.state))
    n, tg, W = m.store.n, m.targets, m.walls
    x = m.store.data[0, tg]
    hx = W.pos[0, W.body == 1]
    edges = np.linspace(hx.min() - 0.05, hx.max() + 0.05, 12)
    print(f"{args.run.name} at t = {m.time:.4g} s; hull pressure force {np.round(pressure, 4)} N")
    f = m.vol[:n][tg] * impedance_grad_p(m, args.filter)[:, tg]
    bins = " ".join(f"{f[0, (x >= a) & (x < b)].sum():.3f}" for a, b in zip(edges[:-1], edges[1:]))
    print(f"impedance force on the walls {np.round(f.sum(axis=1), 4)} N; x by 0.1 L from the bow: {bins}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
