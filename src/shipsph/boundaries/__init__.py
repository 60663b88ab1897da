"""Solid walls by the normal-flux boundary integral (seed eqs. 4-10; METHOD.md section 2)."""

from shipsph.boundaries.clamp import clamp_to_walls, count_inside_walls
from shipsph.boundaries.forces import body_forces, wall_pressure, wall_pressure_forces, wall_wetness
from shipsph.boundaries.normal_flux import IMPEDANCE_FILTER, WallOptions, add_wall_terms, flat_wall_gamma, gamma_at, gamma_near
from shipsph.boundaries.motion import DeformingContour, MovingWalls, RampPath, RigidMotion, SinePath
from shipsph.boundaries.openings import OpenBoundaries, Stream, buffer_length, fluid_volume, water_volume
from shipsph.boundaries.symmetry import MirrorPlane
from shipsph.boundaries.walls import WallElements, walls_from_mesh

__all__ = [
    "WallElements",
    "walls_from_mesh",
    "WallOptions",
    "IMPEDANCE_FILTER",
    "add_wall_terms",
    "gamma_at",
    "gamma_near",
    "flat_wall_gamma",
    "clamp_to_walls",
    "count_inside_walls",
    "MirrorPlane",
    "MovingWalls",
    "RigidMotion",
    "DeformingContour",
    "SinePath",
    "RampPath",
    "OpenBoundaries",
    "Stream",
    "buffer_length",
    "fluid_volume",
    "water_volume",
    "body_forces",
    "wall_pressure",
    "wall_pressure_forces",
    "wall_wetness",
]
