"""Where the towed hull's drag power goes: the dissipation of each numerical term from a checkpoint.

    python validation/power_budget.py RUN [--checkpoint INDEX]

In the tank's frame the hull does work D U on the water; a steady flow returns it as radiated wave
energy and as dissipation. From RUN's checkpoint this evaluates the rates three times - as run,
without the artificial viscosity, and the walls' impedance term alone (zero pressure, no gravity,
as validation/wall_impedance_force.py) - and prints, per term, sum_i m_i (u_i - u_wall).a_i
(negative: energy taken out of the flow), beside D U from the hull's Shepard pressure force and
from the walls' momentum exchange (the one the budget closes on), and the waves' share from the
run's cuts (post/summary.json: R_w = C_w rho U^2 S / 2). A diagnostic for issue 17's excess
pressure drag, not a test.
"""

from __future__ import annotations

import dataclasses
import json

import numpy as np

from checkpoints import impedance_grad_p, load, parser


def _rates(m):
    out = np.empty_like(m.state)
    m.rates(m.time, m.state, out)
    return out


def main(argv=None) -> int:
    args = parser(__doc__).parse_args(argv)
    sim, ck = load(args)
    m = sim.model
    ref = sim.reference
    U = float(ref["U"])
    forces = m.body_force_set()
    hull = len(forces["pressure"]) > 1  # an empty tank: the stream's own losses
    drag = float(forces["pressure"][1][0]) if hull else 0.0
    drag_exchange = float(forces["exchange"][1][0]) if hull else 0.0
    m.prepare()
    tg = m.targets
    d = m.store.data
    mass = d[7, tg]
    u = d[3:6, tg]
    full = _rates(m)
    scheme = m.scheme
    m.scheme = dataclasses.replace(scheme, alpha=0.0)
    inviscid = _rates(m)
    m.scheme = scheme
    a_av = full[3:6, tg] - inviscid[3:6, tg]
    e_av = mass * np.einsum("kn,kn->n", u, a_av)  # per particle, for the shells below
    p_av = float(e_av.sum())
    # the same power in the tank's frame, where the water far from the hull is at rest
    p_av_tank = p_av - U * float(np.sum(mass * a_av[0]))
    a_imp = -impedance_grad_p(m)[:, tg] / (m.gamma[tg] * d[6, tg])
    p_imp = float(np.sum(mass * np.einsum("kn,kn->n", u, a_imp)))  # the walls are at rest in this frame
    # where the viscosity dissipates: by distance to the hull (nearest hull element, in dx)
    shells = {}
    if m.walls.n_bodies > 1:
        hull = m.walls.pos[:, m.walls.body == 1]
        dist = np.full(tg.size, np.inf)
        box = np.all((d[0:3, tg] > hull.min(axis=1)[:, None] - 0.2) & (d[0:3, tg] < hull.max(axis=1)[:, None] + 0.2),
                     axis=0)
        idx = np.flatnonzero(box)
        for c in range(0, idx.size, 256):
            s = idx[c:c + 256]
            r2 = ((hull[:, None, :] - d[0:3, tg[s]][:, :, None]) ** 2).sum(axis=0)
            dist[s] = np.sqrt(r2.min(axis=1))
        dx = m.options.dx
        for lo, hi in ((0, 1), (1, 2), (2, 4), (4, 8), (8, np.inf)):
            sel = (dist >= lo * dx) & (dist < hi * dx)
            shells[f"{lo}-{hi} dx"] = {"particles": int(sel.sum()), "artificial_viscosity_W": float(e_av[sel].sum())}
    summary = args.run / "post" / "summary.json"
    waves = None
    if summary.exists() and "wetted_surface_half" in ref:
        res = json.loads(summary.read_text()).get("resistance", {})
        if res.get("c_w_cuts") is not None:  # R_w = C_w rho U^2 S / 2 on the simulated half
            waves = res["c_w_cuts"] * 0.5 * m.scheme.rho0 * U**2 * float(ref["wetted_surface_half"])
    out = {"run": str(args.run), "checkpoint": ck.name, "time": m.time, "U": U,
           "drag_pressure_N": drag, "drag_power_W": drag * U,
           "drag_exchange_N": drag_exchange, "drag_exchange_power_W": drag_exchange * U,
           "wave_power_from_cuts_W": None if waves is None else waves * U,
           "artificial_viscosity_W": p_av, "artificial_viscosity_tank_frame_W": p_av_tank,
           "wall_impedance_W": p_imp, "wall_impedance_force_x_N": float(np.sum(mass * a_imp[0])),
           "artificial_viscosity_by_distance_to_hull": shells}
    print(json.dumps(out, indent=1))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
