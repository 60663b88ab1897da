"""A hull in steady forward motion: the fixed hull in a stream (seed sections 2.2, 4.1).

The towing tank in the ship's frame: a channel with forced inflow 0.25 L or more ahead of the
bow (``upstream``), level-controlled outflow behind the stern (``downstream``), the hull
(Wigley or any closed STL/OBJ) at its draft, the half domain with a symmetry plane. The stream
is ramped from rest over ``ramp_time`` (the ship accelerating). Probes: the hull force, its
resistance coefficient C_T = F_x / (1/2 rho U^2 S) on the wetted surface S at rest, the
sinkage force, and the channel's budget; ``shipsph post`` gives the wave pattern and the wave
cuts at y/L = 0.12, 0.18, 0.24 (the seed's DGA probes).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from shipsph.cases.channel import Channel, stream_model, stream_probes, whole
from shipsph.cases.common import G, RHO0
from shipsph.cases.hulls import hull_mesh
from shipsph.config import Config, ConfigError, NumericsConfig, RunConfig, StartupConfig, spec
from shipsph.geometry import (
    GeometryError,
    distance_to_mesh,
    particulars,
    place_hull,
    require_inside_tank,
    require_watertight,
    scale_to_length,
    winding_number,
)
from shipsph.simulation import Simulation


@dataclass(frozen=True)
class TowingGeometry:
    hull: str = spec("wigley", "'wigley' (generated) or the path of a closed STL/OBJ hull (x along the ship, bow at -x, z up)")
    length: float = spec(1.0, "hull length the mesh is scaled to along x", "m", gt=0.0)
    beam: float = spec(0.1, "Wigley beam B", "m", gt=0.0)
    draft: float = spec(0.0625, "draft T, from the lowest point of the hull", "m", gt=0.0)
    freeboard: float = spec(0.04, "Wigley freeboard above the waterline", "m", gt=0.0)
    froude: float = spec(0.3, "Froude number U / sqrt(g L)", gt=0.0)
    depth: float = spec(0.5, "water depth", "L", gt=0.0)
    upstream: float = spec(0.5, "inflow ahead of the bow", "L", ge=0.25)
    downstream: float = spec(1.0, "outflow behind the stern", "L", gt=0.0)
    half_width: float = spec(0.5, "tank half width (side wall at y = half_width, symmetry plane at y = 0)", "L", gt=0.0)
    ramp_time: float = spec(0.5, "stream ramped from rest over this time", "L/U", ge=0.0)
    draft_over_dx: int = spec(4, "resolution T/dx", ge=2)


def build_towing(cfg: Config) -> Simulation:
    g = cfg.geometry
    T = g.draft
    dx = T / g.draft_over_dx
    L = g.length
    U = g.froude * math.sqrt(G * L)
    H = whole(g.depth * L, dx)
    mesh, name = hull_mesh(g, dx)
    x_centre = whole(g.upstream * L, dx) + 0.5 * L
    length = whole((g.upstream + 1.0 + g.downstream) * L, dx)
    half = whole(g.half_width * L, dx)
    try:
        require_watertight(mesh, name)
        mesh = scale_to_length(mesh, L)
        hull = place_hull(mesh, T, waterline_z=H, x_centre=x_centre, name=name)
        require_inside_tank(hull, [0.0, -half, 0.0], [length, half, np.inf], name, clearance=dx)
    except GeometryError as exc:
        raise ConfigError(f"geometry.hull: {exc}") from None
    wall_height = max(float(hull.bounds[1][2]), H + 0.25 * L)
    ch = Channel(3, dx, H, length, 0.0, half, wall_height, True, U, g.ramp_time * L / U)
    model = stream_model(cfg, ch, body=hull)
    p = particulars(hull, T, baseline=H - T)
    wetted = 0.5 * p.wetted_surface  # the simulated half
    forces = {}

    def force(m, axis):
        if m.time not in forces:
            forces.clear()
            forces[m.time] = m.body_forces()[1]
        return float(forces[m.time][axis])

    def inside_hull(m):
        pts = m.store.positions.T
        near = np.isfinite(distance_to_mesh(pts, hull, m.kernel.radius))
        return int(np.sum(winding_number(pts[near], hull) > 0.5)) if near.any() else 0

    probes = stream_probes(ch, model, np.arange(0.5 * dx, length, dx))
    probes.update({
        "fx_hull": lambda m: force(m, 0),
        "fz_hull": lambda m: force(m, 2),
        "c_total": lambda m: force(m, 0) / (0.5 * RHO0 * U**2 * wetted),
        "fz_over_buoyancy": lambda m: force(m, 2) / (RHO0 * G * 0.5 * p.volume),
        "inside_hull": inside_hull,
    })
    x_fp = float(hull.bounds[0][0])
    reference = {"z_still": H, "U": U, "x_fp": x_fp, "length": L, "wetted_surface_half": wetted,
                 "displaced_volume_half": 0.5 * p.volume, "cuts_y": [0.12 * L, 0.18 * L, 0.24 * L],
                 "transverse_wavelength": 2 * math.pi * U**2 / G}
    sim = Simulation(model, cfg, probes, reference=reference)
    sim.hull = hull
    return sim


def _defaults() -> Config:
    L_over_U = 1.0 / (0.3 * math.sqrt(G))
    return Config("towing", TowingGeometry(), NumericsConfig(), StartupConfig(pack_iterations=30),
                  run=RunConfig(t_end=4 * L_over_U, output_interval=0.1 * L_over_U, snapshot_every=5))


CASES = {
    "towing": (build_towing, _defaults,
               "a Wigley (or STL) hull in steady forward motion: the fixed hull in a stream, half towing tank"),
}
