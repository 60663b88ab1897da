"""Lattice second moment B_zz against the geometric gamma beside a vertical tank wall.

The vertical pressure force on a still-water particle is g B_zz / gamma (B_zz = sum_j F_ij V_j
z_ji^2 over the fluid, gamma the R1 kernel mass from the wall quadrature). Beside a vertical
wall the continuum gives B_zz = gamma; the difference on the lattice is the near-wall force
that drives the circulation in 3D still water (validation/README.md, "Near-wall circulation").

Usage: python validation/near_wall_moments.py [DIM] [H_OVER_DX]      (default 3 12)
"""

import sys

import numpy as np

from shipsph.cases import build
from shipsph.physics import pack_params, renormalisation_matrix

ZZ = 5  # rows of B: xx, xy, xz, yy, yz, zz


def main(dim: int = 3, h_over_dx: int = 12) -> None:
    sim = build(f"hydrostatic{dim}d", [f"geometry.depth_over_dx={h_over_dx}", "run.progress=false"])
    m = sim.model
    m.prepare()
    n = m.store.n
    st = m.store.data
    vol = st[7, :n] / st[6, :n]
    B = renormalisation_matrix(st, vol, m.cells, pack_params(m.scheme, gravity=m.gravity(0.0)), n=n)
    m.rates(0.0, m.state, np.empty_like(m.state))  # gamma of every particle
    gamma = m.gamma[:n]
    pos = st[0:3, :n] / m.options.dx
    mid = (pos[2] > 0.3 * h_over_dx) & (pos[2] < 0.7 * h_over_dx)
    if dim == 3:
        mid &= (pos[1] > 5) & (pos[1] < h_over_dx - 5)
    print("distance from the x = 0 wall | gamma | B_zz | B_zz/gamma - 1")
    for k in range(6):
        s = mid & (np.abs(pos[0] - (k + 0.5)) < 0.01)
        g, b = gamma[s].mean(), B[ZZ, s].mean()
        print(f"{k + 0.5} dx | {g:.5f} | {b:.5f} | {b / g - 1:+.5f}")
    m.drop_ghosts()


if __name__ == "__main__":
    main(*(int(a) for a in sys.argv[1:3]))
