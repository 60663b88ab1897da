"""Shared assembly of a Model from a configuration (kernel, c0, grid, walls, particles)."""

from __future__ import annotations

import math
import os
from dataclasses import dataclass

import numpy as np

from shipsph.backend import set_threads
from shipsph.boundaries import IMPEDANCE_FILTER, WallOptions, walls_from_mesh
from shipsph.boundaries.packing import pack_particles
from shipsph.config import Config, ConfigError
from shipsph.geometry.lattice import Layers
from shipsph.geometry.profile import CentrePlaneProfile
from shipsph.kernels import make_kernel
from shipsph.model import Model, ModelOptions
from shipsph.neighbours import CellGrid
from shipsph.parallel import get_comm
from shipsph.particles import ParticleStore
from shipsph.physics import SchemeParams, hydrostatic_density

G = 9.81
RHO0 = 1000.0


@dataclass(frozen=True)
class Fluid:
    """Initial fluid: positions (n, 3), velocities (n, 3) or None, still level z_fs [m];
    movable: the particles start-up packing may move (None: all); spacing: each particle's
    lattice spacing [m] on a layered lattice (None: the case's dx), which sets its mass."""

    positions: np.ndarray
    z_fs: float
    velocities: np.ndarray | None = None
    movable: np.ndarray | None = None
    spacing: np.ndarray | None = None
    layers: Layers | None = None  # the layered lattice of ``spacing`` (None: uniform)


@dataclass
class ModelParts:
    """Everything a Model is made of, before it is made: a case adds what it needs (a channel
    its buffer particles) and then builds the model complete with ``model(...)``."""

    store: ParticleStore
    scheme: SchemeParams
    walls: object
    wall_options: WallOptions
    grid: CellGrid
    options: ModelOptions
    profile: object = None
    layers: Layers | None = None

    def model(self, openings=None, forcing=(), motions=()) -> Model:
        return Model(self.store, self.scheme, self.walls, self.wall_options, self.grid, self.options,
                     openings=openings, forcing=forcing, profile=self.profile, layers=self.layers,
                     motions=motions)


def build_model(cfg: Config, **parts) -> Model:
    """The model of ``model_parts(cfg, **parts)``, with neither openings nor forcing."""
    return model_parts(cfg, **parts).model()


def model_parts(cfg: Config, *, dim: int, dx: float, fluid: Fluid, tank_mesh, domain_lo, domain_hi,
                u_ref: float, walls=None, symmetry_plane: bool = False, hull=None) -> ModelParts:
    """Assemble the model's parts. u_ref [m/s]: reference velocity, c0 = numerics.c0_factor * u_ref;
    ``walls`` (WallElements) replaces the elements made from ``tank_mesh``; ``hull``: a closed
    mesh crossing the symmetry plane, whose centre-plane profile blocks the pairs through it
    (METHOD 2.4 R3): the clamp always ignores the elements behind it, the sums with
    numerics.centre_plane_blocking."""
    nc = cfg.numerics
    comm = get_comm()
    # threads per rank: the node's cores shared by its ranks (numerics.threads overrides)
    set_threads(nc.threads or max(1, (os.cpu_count() or 1) // comm.ranks_per_node()))
    kernel = make_kernel(nc.kernel, nc.h_over_dx * dx, dim)
    c0 = nc.c0_factor * u_ref
    scheme = SchemeParams(kernel, RHO0, c0, delta=nc.delta, alpha=nc.alpha, gravity=(0.0, 0.0, -G))
    pos = fluid.positions
    if len(pos) == 0:
        raise ConfigError(f"case {cfg.case}: the fluid region holds no particles at dx = {dx:g} m; it is thinner "
                          "than half a particle spacing. Enlarge the water (geometry) or refine the resolution.")
    if walls is None and tank_mesh is not None:
        walls = walls_from_mesh(tank_mesh, 0.5 * dx, fluid_inside=True)
    grid = CellGrid.covering(domain_lo, domain_hi, kernel.radius * (1.0 + nc.skin), dim, reach=2)
    vis = nc.visibility * dx if nc.visibility > 0 else None
    profile = None
    if hull is not None and symmetry_plane:
        profile = CentrePlaneProfile.of_hull(hull, 0.25 * dx, grid.search_radius, ramp=0.5 * dx)
    spacing = dx if fluid.spacing is None else fluid.spacing
    if cfg.startup.pack_iterations and walls is not None:
        walls.sort_into(grid)
        pos, _ = pack_particles(pos, spacing, scheme, walls, grid, fluid.z_fs, symmetry=symmetry_plane,
                                iterations=cfg.startup.pack_iterations, visibility=vis, movable=fluid.movable,
                                profile=profile, block_pairs=nc.centre_plane_blocking,
                                jitter=cfg.startup.pack_jitter)
    rho = hydrostatic_density(pos[:, 2], fluid.z_fs, G, c0, RHO0)
    store = ParticleStore(len(pos))
    vel = 0.0 if fluid.velocities is None else fluid.velocities
    store.add(pos, vel, rho, rho * spacing**dim)
    su = cfg.startup
    options = ModelOptions(dx=dx, cfl=nc.cfl, skin=nc.skin, clamp=nc.clamp, clamp_distance=nc.clamp_distance,
                           ramp_time=su.ramp_time, damping_time=su.damping_time, damping_rate=su.damping_rate,
                           symmetry_plane=symmetry_plane, block_pairs=nc.centre_plane_blocking,
                           precision=nc.precision)
    return ModelParts(store, scheme, walls,
                      WallOptions(gamma=nc.gamma, visibility=vis,
                                  mirror_y0=0.0 if symmetry_plane and nc.far_side_pressure == "image" else -math.inf,
                                  impedance_filter=IMPEDANCE_FILTER if nc.wall_impedance == "filtered" else (0.0, 0.0)),
                      grid, options, profile, fluid.layers)


def support_radius(nc, dx: float, dim: int) -> float:
    """The kernel support radius R [m] the [numerics] section gives at spacing dx."""
    return make_kernel(nc.kernel, nc.h_over_dx * dx, dim).radius


def hydrostatic_error(model, z_fs: float, depth: float) -> tuple[float, float]:
    """RMS and max of (p - rho0 g (z_fs - z)) / (rho0 g depth) over the fluid."""
    sp = model.scheme
    st = model.store
    p = sp.c0**2 * (st["rho"] - sp.rho0)
    err = (p - sp.rho0 * G * (z_fs - st["z"])) / (sp.rho0 * G * depth)
    return float(np.sqrt(np.mean(err**2))), float(np.abs(err).max())


def time_unit(length: float) -> float:
    return math.sqrt(length / G)


def whole(length: float, dx: float) -> float:
    """A length rounded to whole particle spacings dx (the lattice runs on through the buffers;
    a layered lattice passes its period, which holds the fine and the coarse lattice alike)."""
    return dx * max(1, round(length / dx))


def lattice_unit(dx: float, layers: Layers | None) -> float:
    """The length every dimension of the fluid box must be a multiple of."""
    return dx if layers is None else layers.period


def case_layers(cfg: Config, dx: float, z_surface: float, z_bottom: float, unit: float, unit_name: str) -> Layers | None:
    """The layered lattice ``geometry.layered`` asks for (None: uniform): the interface
    ``geometry.interface_depth`` [unit] below the still level, lowered onto the period grid,
    the spacings in ``numerics.layer_ratio``."""
    g = cfg.geometry
    if not g.layered:
        return None
    try:
        return Layers.below_surface(dx, z_surface, z_bottom, g.interface_depth * unit, cfg.numerics.layer_ratio)
    except ValueError as exc:
        raise ConfigError(f"geometry.interface_depth = {g.interface_depth:g} {unit_name}: {exc}; "
                          "choose a shallower interface or a finer resolution.") from None
