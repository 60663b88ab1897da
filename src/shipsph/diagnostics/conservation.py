"""Global sums: mass, energies (METHOD.md 1.9), velocity and density ranges."""

from __future__ import annotations

import numpy as np


def summary(store, rho0: float, c0: float, gravity, select=None) -> dict:
    """mass [kg], e_kin, e_pot (= -sum m g.r), e_elastic (sum m c0^2 (ln(rho/rho0) + rho0/rho - 1)) [J],
    max_u [m/s], rho_min, rho_max [kg/m^3] over the particles ``select`` (a mask or indices;
    all by default). 2D quantities are per unit width."""
    sel = slice(None) if select is None else select
    m = store["m"][sel]
    rho = store["rho"][sel]
    u = store.velocities[:, sel]
    pos = store.positions[:, sel]
    u2 = np.einsum("kn,kn->n", u, u)
    g = np.asarray(gravity, dtype=float)
    if m.size == 0:
        return dict(mass=0.0, e_kin=0.0, e_pot=0.0, e_elastic=0.0, max_u=0.0, rho_min=np.nan, rho_max=np.nan)
    return dict(
        mass=float(m.sum()),
        e_kin=float(0.5 * np.dot(m, u2)),
        e_pot=float(-np.dot(m, g @ pos)),
        e_elastic=float(np.dot(m, c0 * c0 * (np.log(rho / rho0) + rho0 / rho - 1.0))),
        max_u=float(np.sqrt(u2.max())),
        rho_min=float(rho.min()),
        rho_max=float(rho.max()),
    )
