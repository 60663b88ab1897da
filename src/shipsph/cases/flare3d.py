"""The seed's flared channel in 3D (seed section 3, Table 1, eq. 11; METHOD 9.7 and 10).

A stream of depth H at U = Fr_H sqrt(g H) (the seed: Fr_H = 2) enters a channel whose right
wall (y = 0 upstream of 5H) is the ruled surface of seed eq. 11 between x = 5H and 25H: it
closes in on the stream and flares 45 degrees over it, and the stream's bow wave along it
overturns into a plunging jet at fine enough resolution. Inflow at x = 0 (the top inflow
layers are the Lagrangian trackers of seed Fig. 10), a free outflow at the end of the fluid
region (velocity and density frozen: the stream is supercritical), a flat bottom and a
vertical far wall at y = width. The stream is ramped from rest, so the run starts from
still water.

The flow is steady in the channel's frame, and a transverse cut at x is what the 2D+t plane
shows at t = (x - 5H)/U (METHOD 7): ``post`` measures the breaking (``diagnostics.breaking``)
in cuts every H/2 along the flare of the snapshot nearest ``geometry.cut_time`` (the seed's
14 sqrt(H/g)), with the history taken along x as the 2D+t takes it along t.

Presets: R1-R4 of seed Table 1 are ``geometry.depth_over_dx`` = 25, 30, 50, 60 at the default
30 H x 10 H channel (4-50 M particles: a cluster); ``examples/flare3d_reduced.toml`` runs on two
cores in about two hours.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from shipsph.cases.channel import Channel, stream_model, stream_probes
from shipsph.cases.common import G, case_layers, lattice_unit, time_unit, whole
from shipsph.config import Config, ConfigError, NumericsConfig, RunConfig, StartupConfig, spec
from shipsph.diagnostics.breaking import breaking_state
from shipsph.geometry import FlareChannel
from shipsph.geometry.flare import FLARE_END, FLARE_START
from shipsph.particles import FLUID
from shipsph.simulation import Simulation


AIR_ABOVE = 2.0  # [H]


@dataclass(frozen=True)
class Flare3dGeometry:
    depth: float = spec(1.0, "inflow depth H", "m", gt=0.0)
    froude_h: float = spec(2.0, "Fr_H = U / sqrt(g H) (the seed: 2)", gt=0.0)
    length: float = spec(30.0, "fluid region from the inflow to the free outflow (the flare spans 5-25 H; a shorter channel cuts it)", "H", gt=FLARE_START + 2.0)
    width: float = spec(10.0, "distance of the far wall from the channel's straight upstream wall", "H", gt=6.0)
    wall_height: float = spec(5.0, "height of the flare and the far wall (the seed's ruled wall: 5 H at x = 5 H); the domain reaches 2 H above it", "H", gt=1.5)
    depth_over_dx: int = spec(25, "resolution H/dx (seed Table 1: R1-R4 = 25, 30, 50, 60; breaking needs dx < H_pj/20)", ge=4)
    ramp_time: float = spec(2.0, "the stream ramped from rest over this time", "sqrt(H/g)", ge=0.0)
    cut_time: float = spec(14.0, "the time of the transverse cuts post measures (the seed: 14, the start-up over)", "sqrt(H/g)", gt=0.0)
    tracker_layers: int = spec(2, "the top inflow layers whose particles are Lagrangian trackers (seed Fig. 10)", ge=0)
    layered: bool = spec(False, "multi-resolution at constant h (METHOD 6): particles 1.5x coarser below geometry.interface_depth; the lengths are rounded to whole 3 dx")
    interface_depth: float = spec(0.5, "depth of the fine/coarse interface below the inflow level (lowered to a multiple of 3 dx above the bottom; the jet and its splash-up stay above it)", "H", gt=0.0)


@dataclass(frozen=True)
class FlareCuts:
    """Transverse cuts of a flare3d run: stations x [m] every H/2 along the flare's wetted
    part, and the breaking state of the fluid in the slab |x - station| < dx/2."""

    channel: FlareChannel
    stations: np.ndarray
    dx: float
    speed: float

    def slab(self, store, x: float) -> np.ndarray:
        return np.flatnonzero((store.kinds == FLUID) & (np.abs(store["x"] - x) < 0.5 * self.dx))

    def measure(self, store, x: float):
        idx = self.slab(store, x)
        fc = self.channel
        return breaking_state(store["y"][idx], store["z"][idx], self.dx, lo=(0.0, 0.0), hi=(fc.width, fc.wall_height),
                              solid=lambda Y, Z: fc.inside(x, Y, Z))

    def time_2dt(self, x) -> np.ndarray:
        """The 2D+t time [s] of station x: the plane the flare's section at x has reached."""
        return (np.asarray(x) - FLARE_START * self.channel.depth) / self.speed

    def outline(self, x: float):
        z = np.linspace(0.0, self.channel.wall_height, 20)
        return self.channel.wall_y(x, z), z


def build_flare3d(cfg: Config) -> Simulation:
    g = cfg.geometry
    H = g.depth
    dx = H / g.depth_over_dx
    U = g.froude_h * math.sqrt(G * H)
    if g.ramp_time >= g.cut_time:
        raise ConfigError(f"geometry.cut_time = {g.cut_time} sqrt(H/g) must come after the ramp "
                          f"(geometry.ramp_time = {g.ramp_time}).")
    layers = case_layers(cfg, dx, H, 0.0, H, "H")
    unit = lattice_unit(dx, layers)
    fc = FlareChannel(H, whole(g.width * H, unit), g.wall_height * H)
    # the domain reaches AIR_ABOVE over the walls: a sheet thrown off the flare's top edge, or
    # a splash the free outflow carries on at its frozen velocity, stays in it (the reduced run
    # with walls of 3 H lost a buffer particle through the top at t = 12.7 sqrt(H/g))
    ch = Channel(3, dx, H, whole(g.length * H, unit), 0.0, fc.width, fc.wall_height + AIR_ABOVE * H, False, U,
                 g.ramp_time * time_unit(H), outflow="free", layers=layers)
    model = stream_model(cfg, ch, side=fc)
    x_end = min(ch.length, FLARE_END * H + 2.0 * H)
    cuts = FlareCuts(fc, np.arange(FLARE_START * H + H, x_end - H + 1e-9 * H, 0.5 * H), dx, U)
    probes = stream_probes(ch, model, y_line=fc.width - H)  # the elevation along the far wall, clear of the flare
    cache = {}

    def states(m):
        key = (m.time, m.step_count)
        if cache.get("key") != key:
            cache["key"], cache["states"] = key, [cuts.measure(m.store, x) for x in cuts.stations]
        return cache["states"]

    probes["stations_overturned"] = lambda m: float(sum(s.overturned for s in states(m)))
    probes["peak_z_max_over_H"] = lambda m: float(np.nanmax([s.peak_z for s in states(m)] + [0.0])) / H
    probes["surface_max_z_over_H"] = lambda m: float(m.store["z"][m.store.kinds == FLUID].max()) / H
    reference = {"z_still": H, "U": U, "H": H, "dx": dx, "time_unit": time_unit(H), "froude_h": g.froude_h,
                 "cut_time": g.cut_time * time_unit(H), "tracker_layers": g.tracker_layers,
                 "stations_over_H": (cuts.stations / H).tolist(), "seed_plunging_jet_height_over_H": 0.5}
    sim = Simulation(model, cfg, probes, reference=reference)
    sim.cuts = cuts
    return sim


def _defaults() -> Config:
    t = time_unit(1.0)
    # packing relaxes the lattice the slanted wall cuts (every point outside it, some very close)
    return Config("flare3d", Flare3dGeometry(), NumericsConfig(), StartupConfig(pack_iterations=30),
                  run=RunConfig(t_end=16.0 * t, output_interval=0.5 * t, snapshot_every=2))


CASES = {
    "flare3d": (build_flare3d, _defaults,
                "the seed's 3D flared channel (Table 1, eq. 11): inflow, free outflow, a stream at Fr_H = 2 breaking along a ruled wall"),
}
