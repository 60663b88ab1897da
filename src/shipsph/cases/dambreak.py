"""Dam breaks (METHOD.md 9.2).

2D: Martin & Moyce (1952), n^2 = 2: a column a wide and 2a high against the left wall of a
tank with a dry floor; the front position Z = x/a against T = t sqrt(2g/a).
3D: a column a x width x 2a in a box tank.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from shipsph.cases.common import G, Fluid, build_model
from shipsph.config import Config, ConfigError, NumericsConfig, RunConfig, spec
from shipsph.diagnostics import surge_front
from shipsph.geometry import box_tank_quads, lattice_box, rectangle_tank
from shipsph.simulation import Simulation

MARTIN_MOYCE_A = 0.05715  # 2.25 in [m]


@dataclass(frozen=True)
class DamBreakGeometry:
    a: float = spec(MARTIN_MOYCE_A, "column width a", "m", gt=0.0)
    column_height: float = spec(2.0, "column height (2: Martin & Moyce n^2 = 2; 0.5: Lobovsky 2014)", "a", gt=0.0)
    tank_length: float = spec(6.0, "tank length", "a", gt=1.0)
    tank_width: float = spec(1.0, "tank and column width (3D only)", "a", gt=0.0)
    wall_height: float = spec(3.0, "wall height", "a", gt=0.0)
    a_over_dx: int = spec(20, "resolution a/dx", ge=4)


def front_probe(radius: float):
    return lambda m: surge_front(m.store, m.grid, radius)


def _build(cfg: Config, dim: int) -> Simulation:
    g = cfg.geometry
    a = g.a
    dx = a / g.a_over_dx
    width = g.tank_width * a if dim == 3 else 0.0
    if dim == 3 and width < 2 * dx:
        raise ConfigError(f"geometry.tank_width = {g.tank_width} a is narrower than two particle spacings.")
    height = g.column_height * a
    if height > g.wall_height * a:
        raise ConfigError(f"geometry.column_height = {g.column_height} a exceeds geometry.wall_height = {g.wall_height} a.")
    pos = lattice_box([0, 0, 0], [a, width, height], dx, dim)
    L, Hw = g.tank_length * a, g.wall_height * a
    mesh = rectangle_tank(L, Hw) if dim == 2 else box_tank_quads(L, width, Hw, 0.5 * dx)
    model = build_model(cfg, dim=dim, dx=dx, fluid=Fluid(pos, height), tank_mesh=mesh,
                        domain_lo=[0, 0, 0], domain_hi=[L, width, Hw], u_ref=math.sqrt(G * a))
    return Simulation(model, cfg, {"front_x": front_probe(model.kernel.radius)})


def build_dambreak2d(cfg: Config) -> Simulation:
    return _build(cfg, 2)


def build_dambreak3d(cfg: Config) -> Simulation:
    return _build(cfg, 3)


def _defaults(name: str, a_over_dx: int) -> Config:
    t_unit = math.sqrt(MARTIN_MOYCE_A / (2 * G))  # T = t sqrt(2g/a)
    return Config(name, DamBreakGeometry(a_over_dx=a_over_dx), NumericsConfig(c0_factor=20.0),
                  run=RunConfig(t_end=3.5 * t_unit, output_interval=0.1 * t_unit, snapshot_every=5))


CASES = {
    "dambreak2d": (build_dambreak2d, lambda: _defaults("dambreak2d", 20),
                   "Martin & Moyce 2D dam break (n^2 = 2): surge front vs experiment"),
    "dambreak3d": (build_dambreak3d, lambda: _defaults("dambreak3d", 10),
                   "3D dam break: a column a x a x 2a collapsing in a box tank"),
}
