"""Still-water force balance of the particles beside the walls of a 3D tank, at t = 0.

Prints, for the plain lattice and the packed one (startup.pack_iterations), the initial
acceleration of the particles by distance from the x = 0 wall (mid-depth, first and second
layer above the bottom, top layer) in units of g, with gravity removed from nothing: in
exact still water every entry is 0. Then the first-moment check beside the wall: the lattice
sum B_zz = sum_j F_ij V_j z_ji^2 against the quadrature gamma (equal in the continuum).
validation/README.md ("Near-wall circulation") quotes the output.

Usage: python validation/near_wall_balance.py [H_OVER_DX]      (default 12)
"""

import sys

import numpy as np

from shipsph.cases import build
from shipsph.gather import renormalisation_matrix
from shipsph.physics import pack_params


def main(h_over_dx: int = 12) -> None:
    for pack in (0, 60):
        sim = build("hydrostatic3d", [f"geometry.depth_over_dx={h_over_dx}", "run.progress=false",
                                      f"startup.pack_iterations={pack}"])
        m = sim.model
        m.prepare()
        n = m.store.n
        out = np.empty_like(m.state)
        m.rates(0.0, m.state, out)
        pos = m.store.data[0:3, :n] / m.options.dx
        ax, az = out[3, :n] / 9.81, out[5, :n] / 9.81
        band = (pos[1] > 0.4 * h_over_dx) & (pos[1] < 0.6 * h_over_dx)
        print(f"pack_iterations = {pack}: a_z / a_x [g] at 0.5, 1.5, ... 4.5 dx from the wall")
        for label, sel in (("mid-depth", (pos[2] > 0.3 * h_over_dx) & (pos[2] < 0.7 * h_over_dx)),
                           ("bottom layer", pos[2] < 1.0), ("second layer", (pos[2] >= 1.0) & (pos[2] < 2.0)),
                           ("top layer", pos[2] > h_over_dx - 1.0)):
            cells = []
            for k in range(5):
                s = band & sel & (pos[0] >= k) & (pos[0] < k + 1)
                cells.append(f"{az[s].mean():+.4f}/{ax[s].mean():+.4f}" if s.any() else "-")
            print(f"  {label:13s}", " ".join(cells))
        if pack == 0:
            st = m.store.data
            vol = st[7, :n] / st[6, :n]
            B = renormalisation_matrix(st, vol, m.cells, pack_params(m.scheme, gravity=m.gravity(0.0)), n=n)
            mid = band & (pos[2] > 0.3 * h_over_dx) & (pos[2] < 0.7 * h_over_dx)
            print("  lattice B_zz / gamma - 1 at 0.5 .. 4.5 dx:",
                  " ".join(f"{B[5, s].mean() / m.gamma[:n][s].mean() - 1:+.5f}"
                           for s in (mid & (np.abs(pos[0] - (k + 0.5)) < 0.01) for k in range(5))))
        m.drop_ghosts()


if __name__ == "__main__":
    main(*(int(a) for a in sys.argv[1:2]))
