"""d(state)/dt from the pass totals and the wall terms (METHOD.md 1.4-1.5, 2.4 R1)."""

from __future__ import annotations

import numpy as np


def finish_rates(state, gradp, visc, drho, gamma, gravity, out) -> None:
    """d(x, y, z, u, v, w, rho)/dt into ``out`` (7, n):

        dr/dt = u,   du/dt = -gradp / (gamma rho) + g + visc,   drho/dt = drho
    gamma = 1 away from walls (METHOD.md 2.4 R1; all ones reproduces the seed literally).
    """
    rho = state[6]
    out[0:3] = state[3:6]
    inv = 1.0 / (gamma * rho)
    for a in range(3):
        np.multiply(gradp[a], -inv, out=out[3 + a])
        out[3 + a] += visc[a]
        out[3 + a] += gravity[a]
    out[6] = drho
