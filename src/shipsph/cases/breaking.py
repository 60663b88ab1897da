"""2D+t bow waves (METHOD.md 7 and 9.7, seed section 3): the seed's flared channel and any slender hull.

A slender body moving at U through an earth-fixed transverse plane is, in that plane, a wall
that deforms with time: the section at xi = U t behind the bow. For the seed's ruled flare
wall (seed eq. 11) between x = 5H and 25H the section at station s = U t / (20 H) is the line

    y_w(z; s) = 5 H s + z s (sqrt(2)/2) / (1 - s (1 - sqrt(2)/2)),   0 <= z <= 5 H (1 - s (1 - sqrt(2)/2)),

vertical at s = 0 and flared 45 degrees over the water at s = 1; the water is on y > y_w.
At fixed z the wall moves along y at dy_w/dt = (U / 20H) [5H + z (sqrt(2)/2) / (1 - s (1 - sqrt(2)/2))^2].
After s = 1 the section no longer changes (the wall is at rest).

The 2D solver's x axis is the transverse y of the 3D problem. The whole boundary (flare wall,
bottom from its foot on, far wall) is one contour made for every RK stage, so no bottom
element lies inside the body. A sponge before the far wall absorbs what the body radiates.
Results at time t belong to the 3D station x = 5H + U t (``station_over_H`` in the outputs).

``bow2dt`` does the same for a hull (the Wigley generator or an STL/OBJ mesh): the section at
xi = U t behind the stem is the half-breadth b(xi, z) sampled from its offsets (continued
vertically above the waterline), moving at U db/dxi; a free-slip wall below the keel is the
plane of symmetry.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from shipsph.boundaries import DeformingContour, WallElements
from shipsph.cases.common import G, Fluid, model_parts, time_unit
from shipsph.cases.hulls import HullShape, placed_hull, scaled_hull
from shipsph.config import Config, ConfigError, RunConfig, spec
from shipsph.diagnostics.breaking import breaking_state
from shipsph.geometry import flare_y, lattice_box
from shipsph.geometry.flare import R2
from shipsph.geometry.offsets import Offsets, hull_offsets, wigley_offsets
from shipsph.physics import DampingZone
from shipsph.simulation import Simulation


@dataclass(frozen=True)
class Flare2dtGeometry:
    depth: float = spec(1.0, "channel depth H", "m", gt=0.0)
    froude_h: float = spec(2.0, "Fr_H = U / sqrt(g H) (the seed: 2)", gt=0.0)
    width: float = spec(20.0, "distance from the body's plane of symmetry to the far wall", "H", ge=8.0)
    sponge_length: float = spec(4.0, "absorbing zone before the far wall (0: none)", "H", ge=0.0)
    sponge_rate: float = spec(2.0, "the sponge's damping rate at the far wall", "sqrt(g/H)", ge=0.0)
    depth_over_dx: int = spec(40, "resolution H/dx (the seed: 40-60; breaking needs dx < H_pj/20)", ge=8)
    tracker_layers: int = spec(2, "the top particle layers at t = 0 marked as Lagrangian trackers (seed Fig. 6)", ge=0)


class FlareSection:
    """The seed's flare wall in the transverse plane at time t (METHOD 7)."""

    def __init__(self, H: float, U: float):
        self.H, self.U = H, U
        self.s_rate = U / (20.0 * H)  # ds/dt

    def station(self, t: float) -> float:
        return min(max(self.s_rate * t, 0.0), 1.0)

    def moving(self, t: float) -> bool:
        return 0.0 <= self.s_rate * t < 1.0

    def _q(self, s: float) -> float:
        return 1.0 - s * (1.0 - R2)

    def top(self, t: float) -> float:
        """z of the wall's upper edge at t [m]."""
        return 5.0 * self.H * self._q(self.station(t))

    def y_wall(self, t: float, z):
        return flare_y(self.station(t), z, self.H)  # the 3D wall's section (geometry.flare)

    def y_rate(self, t: float, z):
        """dy_w/dt at fixed z [m/s] (0 once the section stops changing)."""
        if not self.moving(t):
            return np.zeros_like(np.asarray(z, dtype=float))
        s = self.station(t)
        return self.s_rate * (5.0 * self.H + np.asarray(z) * R2 / self._q(s) ** 2)

    def y_accel(self, t: float, z):
        if not self.moving(t):
            return np.zeros_like(np.asarray(z, dtype=float))
        s = self.station(t)
        return self.s_rate**2 * np.asarray(z) * R2 * 2.0 * (1.0 - R2) / self._q(s) ** 3

    def inside(self, t: float, y, z):
        """True in the body (y < y_w, below its top edge)."""
        z = np.asarray(z)
        return (np.asarray(y) < self.y_wall(t, z)) & (z <= self.top(t))

    def outline(self, t: float):
        """(y, z) [m] of the wall in the plane, for figures."""
        z = np.linspace(0.0, self.top(t), 20)
        return self.y_wall(t, z), z

    def station_label(self, t: float) -> str:
        return f"station x = {5.0 + self.U * t / self.H:.1f} H"


def flare_contour(section: FlareSection, width: float, wall_top: float, dx: float) -> DeformingContour:
    """Flare wall (segment 0, walked down to its foot), bottom, far wall: normals out of the water."""

    def contour(t):
        zt = section.top(t)
        return np.array([[float(section.y_wall(t, zt)), 0.0, zt], [float(section.y_wall(t, 0.0)), 0.0, 0.0],
                         [width, 0.0, 0.0], [width, 0.0, wall_top]])

    def field(rate):
        def f(t, pts, segment):
            out = np.zeros_like(pts)
            on = segment == 0
            out[0, on] = rate(t, pts[2, on])
            return out
        return f

    return DeformingContour(contour, field(section.y_rate), field(section.y_accel), 0.5 * dx, body=1)


def build_flare2dt(cfg: Config) -> Simulation:
    g = cfg.geometry
    H = g.depth
    dx = H / g.depth_over_dx
    U = g.froude_h * math.sqrt(G * H)
    width = g.width * H
    if g.width - g.sponge_length < 8.0:
        raise ConfigError(f"geometry.sponge_length = {g.sponge_length} H: leaves less than 8 H of undamped water "
                          f"beside the body (geometry.width = {g.width} H); the flare's foot moves out to 5 H and "
                          "at Fr_H = 2 its jet plunges 4-7 H from the plane of symmetry.")
    section = FlareSection(H, U)
    wall_top = 5.0 * H
    contour = flare_contour(section, width, wall_top, dx)
    pos = lattice_box([0, 0, 0], [width, 0.0, H], dx, 2)
    parts = model_parts(cfg, dim=2, dx=dx, fluid=Fluid(pos, H), tank_mesh=None, walls=contour.at(0.0),
                        domain_lo=[0, 0, 0], domain_hi=[width, 0, wall_top], u_ref=U)
    parts.walls = WallElements.empty(2)  # every wall is the contour's, made for each time
    forcing = []
    if g.sponge_length > 0:
        forcing.append(DampingZone(width - g.sponge_length * H, g.sponge_length * H, g.sponge_rate * math.sqrt(G / H)))
    model = parts.model(forcing=forcing, motions=[contour])
    st = model.store
    depth_below = (H - st["z"]) / dx  # the top layer lies half a spacing below the still level
    trackers = [np.sort(st.ids[(depth_below > k) & (depth_below < k + 1)]).tolist() for k in range(g.tracker_layers)]
    t_unit = time_unit(H)

    def measure(t, x, z):
        """The breaking state of particles at (x, z) at time t (``diagnostics.breaking``)."""
        return breaking_state(x, z, dx, lo=(0.0, 0.0), hi=(width, wall_top),
                              solid=lambda X, Z: section.inside(t, X, Z))

    state_cache = {}

    def state(m):
        key = (m.time, m.step_count)
        if state_cache.get("key") != key:
            state_cache["key"] = key
            state_cache["value"] = measure(m.time, m.store["x"], m.store["z"])
        return state_cache["value"]

    probes = {
        "station_over_H": lambda m: 5.0 + U * m.time / H,
        "wall_foot_over_H": lambda m: float(section.y_wall(m.time, 0.0)) / H,
        "overturned": lambda m: float(state(m).overturned),
        "jet_tip_y_over_H": lambda m: state(m).tip_x / H,
        "jet_tip_z_over_H": lambda m: state(m).tip_z / H,
        "jet_gap_over_H": lambda m: state(m).gap / H,
        "jet_height_over_H": lambda m: state(m).jet_height / H,
        "cavity_area_over_H2": lambda m: state(m).cavity_area / H**2,
        "surface_max_z_over_H": lambda m: float(m.store["z"].max()) / H,
    }
    reference = {"z_still": H, "U": U, "H": H, "dx": dx, "time_unit": t_unit, "froude_h": g.froude_h,
                 "t_flare_end": 20.0 * H / U, "trackers": trackers, "seed_plunging_jet_height_over_H": 0.5}
    sim = Simulation(model, cfg, probes, reference=reference)
    sim.breaking = measure  # what ``post`` measures every snapshot with
    sim.section = section
    return sim


def _defaults() -> Config:
    t = time_unit(1.0)
    return Config("flare2dt", Flare2dtGeometry(), run=RunConfig(t_end=12.0 * t, output_interval=0.1 * t))


@dataclass(frozen=True)
class Bow2dtGeometry(HullShape):
    froude: float = spec(0.3, "Froude number U / sqrt(g L)", gt=0.0)
    station_end: float = spec(0.5, "the last station xi/L behind the stem (the run ends there)", gt=0.0, le=1.0)
    depth: float = spec(0.25, "water depth", "L", gt=0.0)
    width: float = spec(0.5, "distance from the plane of symmetry to the far wall", "L", gt=0.0)
    sponge_length: float = spec(0.15, "absorbing zone before the far wall (0: none)", "L", ge=0.0)
    draft_over_dx: int = spec(16, "resolution T/dx", ge=3)


class HullSection:
    """The hull's half-breadth b(xi, z) in a transverse plane, from its offsets: xi from the
    stem, z from the still level (the keel at z = -T), continued vertically above the waterline
    up to the freeboard; db/dxi and d2b/dxi2 by central differences on the offsets' stations."""

    def __init__(self, offsets: Offsets, speed: float, freeboard: float, plane_depth: float, length: float):
        self.xi = offsets.x - offsets.x[0]
        self.z = offsets.z
        self.f = offsets.f
        self.df = np.gradient(offsets.f, self.xi, axis=0)
        self.ddf = np.gradient(self.df, self.xi, axis=0)
        self.U = speed
        self.freeboard = freeboard
        self.draft = float(-offsets.z[0])
        self.D = plane_depth  # the still level's height above the plane's bottom
        self.L = length

    def _at(self, table, xi: float, z):
        """Bilinear interpolation of ``table`` at station xi and heights z (clamped to the grid)."""
        z = np.clip(np.asarray(z, dtype=float), self.z[0], self.z[-1])
        i = int(np.clip(np.searchsorted(self.xi, xi) - 1, 0, self.xi.size - 2))
        w = float(np.clip((xi - self.xi[i]) / (self.xi[i + 1] - self.xi[i]), 0.0, 1.0))
        row = (1.0 - w) * table[i] + w * table[i + 1]
        return np.interp(z, self.z, row)

    def half_breadth(self, t: float, z):
        return self._at(self.f, self.U * t, z)

    def y_rate(self, t: float, z):
        return self.U * self._at(self.df, self.U * t, z)

    def y_accel(self, t: float, z):
        return self.U**2 * self._at(self.ddf, self.U * t, z)

    def inside(self, t: float, y, zp):
        """True in the hull at plane heights zp (the bottom at 0)."""
        z = np.asarray(zp) - self.D
        return (np.asarray(y) < self.half_breadth(t, z)) & (z >= -self.draft) & (z <= self.freeboard)

    def outline(self, t: float):
        yz = self.profile(t, self.draft / 20)
        return yz[:, 0], yz[:, 1] + self.D

    def station_label(self, t: float) -> str:
        return f"station xi = {self.U * t / self.L:.2f} L"

    def profile(self, t: float, dz: float) -> np.ndarray:
        """(y, z) vertices of the section from the top of the freeboard down to the keel."""
        n = max(2, int(math.ceil((self.freeboard + self.draft) / dz)) + 1)
        z = np.linspace(self.freeboard, -self.draft, n)
        return np.stack([self.half_breadth(t, z), z], axis=1)


def bow_contour(section: HullSection, depth: float, width: float, wall_top: float, dx: float) -> DeformingContour:
    """Hull section (segment 0 onwards, walked from the freeboard down to the keel), the plane of
    symmetry below the keel, bottom, far wall; z = 0 of the plane is the bottom."""
    n_hull = section.profile(0.0, 0.5 * dx).shape[0] - 1

    def contour(t):
        yz = section.profile(t, 0.5 * dx)
        hull = np.stack([yz[:, 0], np.zeros(len(yz)), yz[:, 1] + depth], axis=1)
        rest = np.array([[0.0, 0.0, 0.0], [width, 0.0, 0.0], [width, 0.0, wall_top]])
        return np.concatenate([hull, rest])

    def field(rate):
        def f(t, pts, segment):
            out = np.zeros_like(pts)
            on = segment < n_hull
            out[0, on] = rate(t, pts[2, on] - depth)
            return out
        return f

    return DeformingContour(contour, field(section.y_rate), field(section.y_accel), 0.5 * dx, body=1)


def build_bow2dt(cfg: Config) -> Simulation:
    g = cfg.geometry
    dx = g.draft / g.draft_over_dx
    scaled = scaled_hull(g, dx)
    L, name = scaled.length, scaled.name
    U = g.froude * math.sqrt(G * L)
    if g.hull == "wigley":
        offsets = wigley_offsets(L, g.beam, g.draft, nx=401, nz=81)
        freeboard = g.freeboard
    else:
        hull = placed_hull(scaled, g.draft, 0.0, 0.0, [-L, -L, -2 * g.draft], [L, L, 2 * g.draft], dx)
        offsets = hull_offsets(hull, nx=401, nz=81)
        freeboard = float(hull.bounds[1][2])
    D, width = g.depth * L, g.width * L
    section = HullSection(offsets, U, freeboard, D, L)
    if D <= g.draft + 2 * dx:
        raise ConfigError(f"geometry.depth = {g.depth} L: the keel must clear the bottom (draft {g.draft} m).")
    beam_max = float(offsets.f.max())
    if width - g.sponge_length * L < beam_max + 0.25 * L:
        raise ConfigError(f"geometry.width = {g.width} L, sponge_length = {g.sponge_length} L: leaves less than "
                          f"0.25 L of undamped water beside the hull's half beam ({beam_max:g} m).")
    wall_top = D + max(freeboard, 0.5 * g.draft) + 4 * dx
    contour = bow_contour(section, D, width, wall_top, dx)
    pos = lattice_box([0, 0, 0], [width, 0.0, D], dx, 2)
    pos = pos[~((pos[:, 0] < section.half_breadth(0.0, pos[:, 2] - D) + 0.5 * dx) & (pos[:, 2] > D - g.draft))]
    parts = model_parts(cfg, dim=2, dx=dx, fluid=Fluid(pos, D), tank_mesh=None, walls=contour.at(0.0),
                        domain_lo=[0, 0, 0], domain_hi=[width, 0, wall_top], u_ref=U)
    parts.walls = WallElements.empty(2)
    forcing = []
    if g.sponge_length > 0:
        forcing.append(DampingZone(width - g.sponge_length * L, g.sponge_length * L, 2.0 * math.sqrt(G / g.draft)))
    model = parts.model(forcing=forcing, motions=[contour])

    def bow_wave(m):
        """(height above the still level [m], y [m]) of the highest fluid in the plane."""
        x, z = m.store["x"], m.store["z"]
        i = int(np.argmax(z))
        return float(z[i] - D), float(x[i])

    def on_hull(m):
        """The wave height on the hull [m]: the top of the fluid within 2 dx of the section
        (the 3D hull profile's eta at station xi = U t), + dx/2 like ``column_top``."""
        x, z = m.store["x"], m.store["z"]
        near = x < section.half_breadth(m.time, z - D) + 2.0 * dx
        return float(z[near].max() + 0.5 * dx - D) if near.any() else math.nan

    probes = {
        "station_over_L": lambda m: U * m.time / L,
        "half_breadth_waterline_over_L": lambda m: float(section.half_breadth(m.time, 0.0)) / L,
        "bow_wave_height_over_L": lambda m: bow_wave(m)[0] / L,
        "bow_wave_y_over_L": lambda m: bow_wave(m)[1] / L,
        "bow_wave_height_g_over_U2": lambda m: bow_wave(m)[0] * G / U**2,
        "hull_wave_g_over_U2": lambda m: on_hull(m) * G / U**2,
    }
    reference = {"z_still": D, "U": U, "length": L, "froude": g.froude, "draft": g.draft, "hull": name, "dx": dx,
                 "H": g.draft, "time_unit": time_unit(g.draft)}  # breaking measures over the draft
    sim = Simulation(model, cfg, probes, reference=reference)
    sim.section = section
    sim.breaking = lambda t, x, z: breaking_state(x, z, dx, lo=(0.0, 0.0), hi=(width, wall_top),
                                                  solid=lambda X, Z: section.inside(t, X, Z))
    return sim


def _bow_defaults() -> Config:
    g = Bow2dtGeometry()
    U = g.froude * math.sqrt(G * g.length)
    return Config("bow2dt", g, run=RunConfig(t_end=g.station_end * g.length / U, output_interval=0.01 * g.length / U))


CASES = {
    "flare2dt": (build_flare2dt, _defaults,
                 "the seed's flared channel in 2D+t (Fr_H = 2): a deforming wall whose bow wave overturns into a plunging jet"),
    "bow2dt": (build_bow2dt, _bow_defaults,
               "2D+t bow wave of a hull (Wigley or STL/OBJ) at a Froude number: the section at xi = U t in a transverse plane"),
}
