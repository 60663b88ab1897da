"""A fixed hull piercing still water in a towing tank (issue: geometry; METHOD.md 2.5-2.7).

The hull is the Wigley generator or any closed STL/OBJ surface, scaled to ``length`` and
floated at ``draft``; the tank is a box around it; with ``symmetry`` (the default for
symmetric hulls) only y >= 0 is simulated, with mirror ghosts on the centre plane. The
vertical force on the hull must equal rho g times the displaced volume.
"""

from __future__ import annotations

import math
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import NamedTuple

import numpy as np

from shipsph import memory
from shipsph.boundaries import MirrorPlane, WallElements, walls_from_mesh
from shipsph.cases.common import G, RHO0, Fluid, build_model, hydrostatic_error, support_radius, time_unit
from shipsph.config import Config, ConfigError, NumericsConfig, RunConfig, StartupConfig, spec
from shipsph.diagnostics import column_top
from shipsph.geometry import (
    GeometryError,
    bow_direction,
    box_tank_quads,
    check_units,
    distance_to_mesh,
    fill_box_around,
    particulars,
    place_hull,
    read_mesh,
    require_hull,
    require_inside_tank,
    scale_to_length,
    wigley_hull,
    winding_number,
)
from shipsph.geometry.mesh import TriangleMesh
from shipsph.parallel import get_comm
from shipsph.simulation import Simulation


@dataclass(frozen=True)
class HullShape:
    """The hull keys every hull case shares."""

    hull: str = spec("wigley", "'wigley' (generated) or the path of an STL/OBJ hull, closed or with the small seams of a CAD triangulation (x along the ship, z up)")
    length: float = spec(1.0, "hull length the mesh is scaled to along x (0: keep the file's size, in metres)", "m", ge=0.0)
    beam: float = spec(0.1, "Wigley beam B", "m", gt=0.0)
    draft: float = spec(0.0625, "draft T above the baseline (geometry.baseline)", "m", gt=0.0)
    freeboard: float = spec(0.04, "Wigley freeboard above the waterline", "m", gt=0.0)
    bow: str = spec("auto", "the end of the mesh that is the bow (it is turned to face the stream at -x): 'auto' (the finer end: a stern ends in a full section, a transom, a bow tapers to its stem; a fore-aft symmetric hull keeps -x), '-x' or '+x' (most CAD frames, x from the aft perpendicular)", choices=("auto", "-x", "+x"))
    baseline: str = spec("keel", "the draft's datum: 'keel' (the lowest point of the hull) or 'origin' (z = 0 of the file, the usual CAD baseline: DTMB 5415's sonar dome hangs 3 m below it)", choices=("keel", "origin"))


@dataclass(frozen=True)
class HullGeometry(HullShape):
    depth: float = spec(2.0, "water depth", "T", gt=1.0)
    tank_length: float = spec(1.6, "tank length (the hull in the middle)", "L", gt=1.0)
    tank_half_width: float = spec(0.2, "tank half width", "L", gt=0.0)
    draft_over_dx: int = spec(6, "resolution T/dx", ge=3)
    symmetry: bool = spec(True, "simulate y >= 0 with a symmetry plane (mirror ghosts) at y = 0")
    submerged: bool = spec(False, "allow a fully submerged body (a draft beyond its height)")


def hull_mesh(g: HullShape, dx: float):
    """(mesh, name) of the hull keys: the Wigley generator or the file."""
    if g.hull == "wigley":
        # panels of wall-element size (edges <= dx/2 with the diagonal): no refinement needed,
        # 16 elements per dx^2 like the tank walls; the volume is within 0.1 % of (4/9) L B T
        L = g.length if g.length > 0 else 1.0
        nx = max(80, int(math.ceil(L / (0.35 * dx))))
        nz = max(24, int(math.ceil(g.draft * math.hypot(1.0, g.beam / g.draft) / (0.35 * dx))))  # edges along the flare
        nyd = max(1, int(math.ceil(g.beam / (0.35 * dx))))
        memory.require(2 * (nx * nz + nx * nyd), memory.BYTES_PER_PANEL, "hull panels")
        return wigley_hull(L, g.beam, g.draft, g.freeboard, nx=nx, nz=nz, clustered=False, ny_deck=nyd), "wigley"
    path = Path(g.hull)
    try:
        mesh = read_mesh(path)
    except GeometryError as exc:
        raise ConfigError(f"geometry.hull = {g.hull!r}: {exc}") from None
    return mesh, str(path)


_SAID: set[str] = set()  # the hull notes printed by this process


class ScaledHull(NamedTuple):
    """A hull mesh ready to place: scaled, its bow at -x; ``baseline``: the z of the draft's
    datum in its frame; ``notes``: what was found and done to the file (for the log and the
    report)."""

    mesh: TriangleMesh
    name: str
    length: float
    baseline: float
    notes: tuple[str, ...] = ()


def scaled_hull(g: HullShape, dx: float) -> ScaledHull:
    """The hull checked (closed, or open with gaps the winding number tolerates: a warning),
    scaled to ``g.length`` (or, with length 0, kept in the file's units after a units check
    against the draft) and turned so that its bow is at -x."""
    mesh, name = hull_mesh(g, dx)
    notes = []
    try:
        _, gaps = require_hull(mesh, name)
        if gaps is not None:
            notes.append(gaps.note(name))
        if g.length > 0:
            mesh = scale_to_length(mesh, g.length)
        else:  # the file's own units: its height must fit the draft given in metres
            check_units(float(np.ptp(mesh.vertices[:, 2])), 2.0 * g.draft, name)
        baseline = float(mesh.bounds[0][2]) if g.baseline == "keel" else 0.0
        if g.hull != "wigley":
            if g.bow == "auto":
                sign, why = bow_direction(mesh, name)
                notes.append(f"{name}: {why} (geometry.bow = 'auto')")
            else:
                sign = 1 if g.bow == "+x" else -1
            if sign > 0:  # half a turn about z keeps the mesh's orientation and its centre plane
                mesh = mesh.rotated("z", 180.0)
                notes.append(f"{name}: turned 180 degrees about z, the bow to -x (the stream comes from -x)")
    except GeometryError as exc:
        raise ConfigError(f"geometry.hull: {exc}") from None
    for note in notes:
        if get_comm().rank == 0 and note not in _SAID:  # once per process: check and post build a case often
            _SAID.add(note)
            print(f"shipsph: {'warning: ' if 'open edge' in note else ''}{note}", file=sys.stderr)
    return ScaledHull(mesh, name, float(np.ptp(mesh.vertices[:, 0])), baseline, tuple(notes))


def placed_hull(hull: ScaledHull, draft: float, waterline_z: float, x_centre: float, tank_lo, tank_hi, dx: float,
                submerged: bool = False):
    """The hull at its draft above its baseline, centred on x_centre, checked to lie in the tank with dx to spare."""
    try:
        placed = place_hull(hull.mesh, draft, waterline_z=waterline_z, x_centre=x_centre, baseline=hull.baseline,
                            name=hull.name, submerged=submerged)
        require_inside_tank(placed, tank_lo, tank_hi, hull.name, clearance=dx)
    except GeometryError as exc:
        raise ConfigError(f"geometry.hull: {exc}") from None
    return placed


def hull_probes(hull, buoyancy: float) -> tuple[dict, object]:
    """The hull's probes (force components on body 1 from the Shepard wall pressure, the
    surge force of the walls' momentum exchange beside them, F_z over the buoyancy, the particles
    inside the hull by the exact winding number, the largest speed near the hull) and the force
    function they share, ``force(m, axis, method="pressure")``, which evaluates both forces once
    per output time."""
    forces = {}

    def force(m, axis, method="pressure"):
        if m.time not in forces:
            forces.clear()
            forces[m.time] = {k: f[1] for k, f in m.body_force_set().items()}
        return float(forces[m.time][method][axis])

    def inside_hull(m):
        pts = m.store.positions.T
        near = np.isfinite(distance_to_mesh(pts, hull, m.kernel.radius))
        return int(np.sum(winding_number(pts[near], hull) > 0.5)) if near.any() else 0

    def max_u_near_hull(m):
        """The largest speed within two support radii of the hull: the hull's own share of
        max_u, apart from the tank's walls."""
        near = np.isfinite(distance_to_mesh(m.store.positions.T, hull, 2.0 * m.kernel.radius))
        return float(np.linalg.norm(m.store.velocities[:, near], axis=0).max()) if near.any() else 0.0

    return {
        "max_u_near_hull": max_u_near_hull,
        "fx_hull": lambda m: force(m, 0),
        "fx_hull_exchange": lambda m: force(m, 0, "exchange"),
        "fz_hull": lambda m: force(m, 2),
        "fz_over_buoyancy": lambda m: force(m, 2) / buoyancy,
        "inside_hull": inside_hull,
    }, force


def build_hullstatic(cfg: Config) -> Simulation:
    g = cfg.geometry
    T = g.draft
    dx = T / g.draft_over_dx
    H = g.depth * T
    scaled = scaled_hull(g, dx)
    L = scaled.length
    # whole numbers of particle spacings, so that the lattice meets every tank wall at dx/2
    Lt = dx * round(g.tank_length * L / dx)
    hw = dx * round(g.tank_half_width * L / dx)
    hull = placed_hull(scaled, T, H, 0.5 * Lt, [0.0, -hw, 0.0], [Lt, hw, np.inf], dx, submerged=g.submerged)
    wall_h = max(float(hull.bounds[1][2]), H + 4 * dx)  # the tank walls rise above the water
    lo_y = 0.0 if g.symmetry else -hw
    pos = fill_box_around([0.0, lo_y, 0.0], [Lt, hw, wall_h], dx, H, (hull,))
    tank = box_tank_quads(Lt, 2 * hw, wall_h, 0.5 * dx).translated([0.0, -hw, 0.0])
    walls = WallElements.concatenate([walls_from_mesh(tank, 0.5 * dx, fluid_inside=True, body=0),
                                      walls_from_mesh(hull, 0.5 * dx, fluid_inside=False, body=1)])
    radius = support_radius(cfg.numerics, dx, 3)
    if g.symmetry:
        walls = MirrorPlane(0.0).half_walls(walls, radius * (1.0 + cfg.numerics.skin), scale=L)
    model = build_model(cfg, dim=3, dx=dx, fluid=Fluid(pos, H), tank_mesh=None, domain_lo=[0.0, lo_y, 0.0],
                        domain_hi=[Lt, hw, wall_h], u_ref=math.sqrt(G * H), walls=walls,
                        symmetry_plane=g.symmetry, hull=hull)
    volume = particulars(hull, T, baseline=H - T).volume
    share = 0.5 if g.symmetry else 1.0
    buoyancy = RHO0 * G * volume * share
    probes, _ = hull_probes(hull, buoyancy)
    probes.update({
        "p_err_rms": lambda m: hydrostatic_error(m, H, H)[0],
        "p_err_max": lambda m: hydrostatic_error(m, H, H)[1],
        "surface_z": lambda m: column_top(m.store, 0.02 * Lt, 0.1 * Lt, dx),
    })
    sim = Simulation(model, cfg, probes)
    sim.hull, sim.buoyancy, sim.displaced_volume, sim.hull_notes = hull, buoyancy, volume * share, scaled.notes
    return sim


def _defaults() -> Config:
    t = time_unit(2.0 * 0.0625)
    # jittered before packing like the tanks, harder and packed longer (validation/README.md, Wigley item 8):
    # T/dx = 6 max|u| 0.0136 (packed lattice) -> 0.0103 (+-0.1 dx, 60 sweeps) -> 0.0087 sqrt(gH) (these)
    return Config("hullstatic", HullGeometry(), NumericsConfig(), StartupConfig(pack_iterations=100, pack_jitter=0.15),
                  run=RunConfig(t_end=15 * t, output_interval=0.5 * t, snapshot_every=10))


CASES = {
    "hullstatic": (build_hullstatic, _defaults,
                   "a fixed Wigley (or STL) hull in still water, half tank with a symmetry plane: buoyancy"),
}
