"""Still water in tanks and the standing wave (METHOD.md 9.1, 9.3)."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from shipsph.cases.common import G, Fluid, build_model, case_layers, hydrostatic_error, time_unit, whole
from shipsph.config import Config, ConfigError, NumericsConfig, RunConfig, StartupConfig, spec
from shipsph.diagnostics import centre_of_mass, column_top
from shipsph.diagnostics.layers import mixing_probes
from shipsph.geometry import box_tank_quads, lattice_box, layered_lattice_box, rectangle_tank
from shipsph.simulation import Simulation


@dataclass(frozen=True)
class TankGeometry:
    depth: float = spec(1.0, "still-water depth H", "m", gt=0.0)
    length: float = spec(2.0, "tank length (x)", "m", gt=0.0)
    width: float = spec(1.0, "tank width (y, 3D only)", "m", gt=0.0)
    wall_height: float = spec(1.5, "wall height", "m", gt=0.0)
    depth_over_dx: int = spec(20, "resolution H/dx", ge=4)
    layered: bool = spec(False, "multi-resolution at constant h (METHOD 6): particles 1.5x coarser below geometry.interface_depth; the tank's length and width are rounded to whole 3 dx")
    interface_depth: float = spec(0.25, "depth of the fine/coarse interface below the still level (lowered to a multiple of 3 dx above the bottom)", "H", gt=0.0)


def _tank(cfg: Config, dim: int) -> Simulation:
    g = cfg.geometry
    dx = g.depth / g.depth_over_dx
    if g.wall_height < g.depth:
        raise ConfigError(f"geometry.wall_height = {g.wall_height}: must be >= geometry.depth = {g.depth} m.")
    layers = case_layers(cfg, dx, g.depth, 0.0, g.depth, "H")
    # a layered tank holds both lattices exactly: its length and width in whole periods
    L, W = (g.length, g.width) if layers is None else (whole(g.length, layers.period), whole(g.width, layers.period))
    for name in ("length", "width") if dim == 3 else ("length",):
        if getattr(g, name) < 2 * dx:
            raise ConfigError(f"geometry.{name} = {getattr(g, name)} m is smaller than two particle spacings ({2*dx:g} m).")
    hi = [L, W if dim == 3 else 0.0, g.depth]
    pos, spacing = layered_lattice_box([0, 0, 0], hi, layers, dx, dim)
    mesh = rectangle_tank(L, g.wall_height) if dim == 2 else box_tank_quads(L, W, g.wall_height, 0.5 * dx)
    top = [L, W if dim == 3 else 0.0, g.wall_height]
    model = build_model(cfg, dim=dim, dx=dx, fluid=Fluid(pos, g.depth, spacing=spacing, layers=layers), tank_mesh=mesh,
                        domain_lo=[0, 0, 0], domain_hi=top, u_ref=math.sqrt(G * g.depth))
    probes = {
        "p_err_rms": lambda m: hydrostatic_error(m, g.depth, g.depth)[0],
        "p_err_max": lambda m: hydrostatic_error(m, g.depth, g.depth)[1],
        "surface_z": lambda m: column_top(m.store, 0.25 * L, 0.75 * L, dx),
    }
    if layers is not None:
        probes.update(mixing_probes(layers, dim, model.scheme.rho0, model.kernel.radius))
    return Simulation(model, cfg, probes)


def _tank_defaults(name: str, dim: int, depth_over_dx: int) -> Config:
    t = time_unit(1.0)
    geom = TankGeometry(length=2.0 if dim == 2 else 1.0, depth_over_dx=depth_over_dx)
    # still water starts from a packed lattice: the plain lattice leaves the first layers beside
    # the walls with a zeroth-order error E_i that 2 p_i E_i turns into a force growing with depth,
    # which no pressure field balances (validation/README.md, near-wall circulation); the lattice
    # is jittered first, as the packing leaves a cubic lattice wherever E_i = 0 already and in still
    # water that lattice shears slowly, layer against layer, into a cell (3D: 0.0116 -> 0.008-0.0096 sqrt(gH))
    return Config(name, geom, NumericsConfig(), StartupConfig(pack_iterations=60, pack_jitter=0.1),
                  run=RunConfig(t_end=15 * t, output_interval=0.25 * t))


def build_hydrostatic2d(cfg: Config) -> Simulation:
    return _tank(cfg, 2)


def build_hydrostatic3d(cfg: Config) -> Simulation:
    return _tank(cfg, 3)


@dataclass(frozen=True)
class StandingWaveGeometry:
    length: float = spec(1.0, "tank length L (the first mode has k = pi/L)", "m", gt=0.0)
    depth: float = spec(0.5, "still-water depth H", "m", gt=0.0)
    amplitude: float = spec(0.01, "wave amplitude A", "m", gt=0.0)
    length_over_dx: int = spec(40, "resolution L/dx", ge=8)


def standing_wave_theory(L: float, H: float):
    """(omega [1/s], period [s]) of the first sloshing mode, omega^2 = g k tanh(k H)."""
    k = math.pi / L
    omega = math.sqrt(G * k * math.tanh(k * H))
    return omega, 2 * math.pi / omega


def build_standingwave2d(cfg: Config) -> Simulation:
    g = cfg.geometry
    if g.amplitude >= 0.5 * g.depth:
        raise ConfigError(f"geometry.amplitude = {g.amplitude} m: expected well below the depth ({g.depth} m).")
    dx = g.length / g.length_over_dx
    pos = lattice_box([0, 0, 0], [g.length, 0.0, g.depth], dx, 2)
    k = math.pi / g.length
    omega, _ = standing_wave_theory(g.length, g.depth)
    zz = pos[:, 2] - g.depth  # z = 0 at the still level
    amp = g.amplitude * omega / math.sinh(k * g.depth)
    vel = np.zeros_like(pos)
    vel[:, 0] = -amp * np.cosh(k * (zz + g.depth)) * np.sin(k * pos[:, 0])
    vel[:, 2] = amp * np.sinh(k * (zz + g.depth)) * np.cos(k * pos[:, 0])
    mesh = rectangle_tank(g.length, 2.0 * g.depth)
    model = build_model(cfg, dim=2, dx=dx, fluid=Fluid(pos, g.depth, vel), tank_mesh=mesh,
                        domain_lo=[0, 0, 0], domain_hi=[g.length, 0, 2.0 * g.depth], u_ref=math.sqrt(G * g.depth))
    probes = {
        "eta_left": lambda m: column_top(m.store, 0.0, dx, dx) - g.depth,
        "x_cm": lambda m: float(centre_of_mass(m.store)[0]),  # oscillates with the mode's period
    }
    return Simulation(model, cfg, probes)


def _standing_defaults() -> Config:
    _, period = standing_wave_theory(1.0, 0.5)
    return Config("standingwave2d", StandingWaveGeometry(),
                  run=RunConfig(t_end=4 * period, output_interval=period / 40))


CASES = {
    "hydrostatic2d": (build_hydrostatic2d, lambda: _tank_defaults("hydrostatic2d", 2, 20),
                      "still water in a 2D tank (H x 2H), hydrostatic equilibrium with BI walls"),
    "hydrostatic3d": (build_hydrostatic3d, lambda: _tank_defaults("hydrostatic3d", 3, 15),
                      "still water in a 3D cube tank, hydrostatic equilibrium with BI walls"),
    "standingwave2d": (build_standingwave2d, _standing_defaults,
                       "first sloshing mode in a 2D tank: period and viscous decay vs linear theory"),
}
