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

from shipsph.cases.channel import Channel, relaxation_length, stream_model, stream_probes
from shipsph.cases.common import G, RHO0, case_layers, lattice_unit, whole
from shipsph.cases.hulls import HullShape, hull_probes, placed_hull, scaled_hull
from shipsph.config import Config, NumericsConfig, RunConfig, StartupConfig, spec
from shipsph.diagnostics.startup_transient import critical_wave, ramp_excitation
from shipsph.geometry import particulars
from shipsph.simulation import Simulation


@dataclass(frozen=True)
class TowingGeometry(HullShape):
    froude: float = spec(0.3, "Froude number U / sqrt(g L)", gt=0.0)
    depth: float = spec(0.5, "water depth", "L", gt=0.0)
    upstream: float = spec(0.5, "inflow ahead of the bow", "L", ge=0.25)
    downstream: float = spec(1.0, "outflow behind the stern", "L", gt=0.0)
    half_width: float = spec(0.5, "tank half width (side wall at y = half_width, symmetry plane at y = 0)", "L", gt=0.0)
    ramp_time: float = spec(0.5, "stream ramped from rest over this time; the drag's start-up oscillation (the critical wave that travels with the hull, period ~3 L/U at Fr 0.3 in a 0.3 L deep tank) keeps 0.92 of an impulsive start's amplitude after 0.5 L/U, 0.47 after 2, 0.20 after 4.5 (the report quotes it; diagnostics.startup_transient)", "L/U", ge=0.0)
    draft_over_dx: int = spec(4, "resolution T/dx", ge=2)
    inflow_relaxation: float = spec(0.2, "length of the inflow relaxation zone (vertical velocity damped, numerics.inflow_relaxation_rate; 0: none); at most the region upstream of the bow", "L", ge=0.0)
    layered: bool = spec(False, "multi-resolution at constant h (METHOD 6, seed Ship3): particles 1.5x coarser below geometry.interface_depth; the tank's lengths are rounded to whole 3 dx")
    interface_depth: float = spec(0.25, "depth of the fine/coarse interface below the still level, the seed's 0.25 T (lowered to a multiple of 3 dx above the bottom)", "T", gt=0.0)


def build_towing(cfg: Config) -> Simulation:
    g = cfg.geometry
    T = g.draft
    dx = T / g.draft_over_dx
    scaled = scaled_hull(g, dx)
    L = scaled.length
    U = g.froude * math.sqrt(G * L)
    H = whole(g.depth * L, dx)
    x_centre = whole(g.upstream * L, dx) + 0.5 * L
    layers = case_layers(cfg, dx, H, 0.0, T, "T")
    length = whole((g.upstream + 1.0 + g.downstream) * L, lattice_unit(dx, layers))
    half = whole(g.half_width * L, lattice_unit(dx, layers))
    hull = placed_hull(scaled, T, H, x_centre, [0.0, -half, 0.0], [length, half, np.inf], dx)
    wall_height = max(float(hull.bounds[1][2]), H + 0.25 * L)
    ramp_time = g.ramp_time * L / U
    ch = Channel(3, dx, H, length, 0.0, half, wall_height, True, U, ramp_time,
                 relaxation=relaxation_length(g.inflow_relaxation, g.upstream, L, "L", "bow"), layers=layers)
    model = stream_model(cfg, ch, body=hull)
    p = particulars(hull, T, baseline=H - T)
    wetted = 0.5 * p.wetted_surface  # the simulated half
    probes = stream_probes(ch, model)
    hull_cols, force = hull_probes(hull, RHO0 * G * 0.5 * p.volume)
    probes.update(hull_cols)
    probes["c_total"] = lambda m: force(m, 0) / (0.5 * RHO0 * U**2 * wetted)
    probes["c_exchange"] = lambda m: force(m, 0, "exchange") / (0.5 * RHO0 * U**2 * wetted)
    x_fp = float(hull.bounds[0][0])
    reference = {"z_still": H, "U": U, "x_fp": x_fp, "length": L, "wetted_surface_half": wetted,
                 "displaced_volume_half": 0.5 * p.volume, "cuts_y": [0.12 * L, 0.18 * L, 0.24 * L],
                 "transverse_wavelength": 2 * math.pi * U**2 / G, "froude": g.froude, "hull_notes": list(scaled.notes),
                 "startup_transient": transient_reference(U, H, ramp_time)}
    sim = Simulation(model, cfg, probes, reference=reference)
    sim.hull, sim.hull_notes = hull, scaled.notes
    return sim


def transient_reference(speed: float, depth: float, ramp_time: float) -> dict | None:
    """The start-up transient this tank and ramp leave in the drag (None above sqrt(g d))."""
    wave = critical_wave(speed, depth, G)
    if wave is None:
        return None
    return {"period": wave.period, "wavenumber": wave.wavenumber, "ramp_time": ramp_time,
            "excitation": ramp_excitation(wave, ramp_time)}


def _defaults() -> Config:
    L_over_U = 1.0 / (0.3 * math.sqrt(G))
    # the walls' impedance along their strong normal directions only: on the curved hull the seed's
    # per-element form is a friction of first order in dx that makes the water feel 4x the reported
    # drag; at T/dx 4 the filtered form gives 1.5x the waves through the cuts, the ITTC bow crest
    # and no clamp event (validation/README.md, issue 17, sessions 22-23)
    return Config("towing", TowingGeometry(), NumericsConfig(wall_impedance="filtered"), StartupConfig(pack_iterations=30),
                  run=RunConfig(t_end=4 * L_over_U, output_interval=0.1 * L_over_U, snapshot_every=5))


CASES = {
    "towing": (build_towing, _defaults,
               "a Wigley (or STL) hull in steady forward motion: the fixed hull in a stream, half towing tank"),
}
