"""Geometry in plain numpy (+ numba for the point queries): surface meshes, STL files,
mesh checks, hull particulars, generators, placement, particle lattices and filling."""

from shipsph.geometry.checks import GapReport, MeshReport, check_units, inspect_mesh, require_hull, require_watertight
from shipsph.geometry.errors import GeometryError
from shipsph.geometry.fill import fill_box_around, fill_layered_around, lattice_rows
from shipsph.geometry.flare import FlareChannel, flare_station, flare_y
from shipsph.geometry.hulls import flare_wall, wigley_hull, wigley_volume, wigley_wetted_surface
from shipsph.geometry.hydrostatics import Particulars, clip_below, particulars
from shipsph.geometry.inside import distance_to_mesh, inside_by_rays, winding_number
from shipsph.geometry.lattice import Layers, lattice_box, layered_lattice_box
from shipsph.geometry.mesh import QuadMesh, SegmentMesh, TriangleMesh
from shipsph.geometry.placement import bow_direction, place_hull, require_inside_tank, scale_to_length
from shipsph.geometry.primitives import box_mesh, box_tank, box_tank_quads, channel_mesh, rectangle_tank
from shipsph.geometry.stl import read_mesh, read_stl, weld, write_stl

__all__ = [
    "TriangleMesh", "QuadMesh", "box_mesh", "SegmentMesh", "box_tank_quads", "GeometryError", "box_tank", "rectangle_tank", "lattice_box", "Layers", "layered_lattice_box",
    "read_stl", "read_mesh", "write_stl", "weld", "inspect_mesh", "require_watertight", "MeshReport",
    "check_units", "particulars", "Particulars", "clip_below", "wigley_hull", "wigley_volume",
    "wigley_wetted_surface", "flare_wall", "channel_mesh", "inside_by_rays", "winding_number",
    "distance_to_mesh", "fill_box_around", "fill_layered_around", "lattice_rows", "scale_to_length", "place_hull",
    "require_inside_tank", "FlareChannel", "flare_station", "flare_y", "GapReport", "require_hull", "bow_direction",
]
