"""The speed of a uniform stream by depth band: does a layered lattice carry the stream as a
uniform one does (METHOD 9.8, 6)?

    python validation/stream_profile.py [--set KEY=VALUE ...] [--bands 6]

Runs `channel3d` 2 H long at H/dx = 12 for ten flow-through times (the layered-stream test's
set-up, tests/test_channel.py), then prints the mean u / U - 1 per band of H / bands over the
middle of the channel (0.4-0.8 of its length) at the end, and each band's share of coarse
particles. Used by validation/README.md, "Multi-resolution" (session 18).
"""

from __future__ import annotations

import argparse
import math

import numpy as np

from shipsph.cases import build
from shipsph.geometry.lattice import is_coarse

G = 9.81


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE")
    ap.add_argument("--bands", type=int, default=6)
    a = ap.parse_args()
    t_end = 10 * 2.0 / 0.5 * math.sqrt(1.0 / G)
    sim = build("channel3d", ["run.progress=false", "geometry.length=2.0", "geometry.depth_over_dx=12",
                              f"run.t_end={t_end}", f"run.output_interval={t_end / 20}"] + a.overrides)
    sim.run()
    g = sim.config.geometry
    U = g.froude * math.sqrt(G * g.depth)
    st = sim.model.store
    x, z, u, mass = st["x"], st["z"], st["u"], st["m"]
    middle = (x > 0.4 * g.length) & (x < 0.8 * g.length)
    coarse = is_coarse(mass / sim.model.scheme.rho0, sim.model.options.dx, 3)
    width = g.depth / a.bands
    print(f"channel3d {' '.join(a.overrides)}: U = {U:.4f} m/s")
    for b in range(a.bands):
        s = middle & (z >= b * width) & (z < (b + 1) * width)
        print(f"z/H {b / a.bands:.2f}-{(b + 1) / a.bands:.2f}: {s.sum():4d} particles, mean u/U - 1 = "
              f"{100 * (u[s].mean() / U - 1):+.2f} %, coarse {np.mean(coarse[s]):.2f}")


if __name__ == "__main__":
    main()
