"""Geometry in plain numpy: surface meshes, primitive tanks, particle lattices."""

from shipsph.geometry.lattice import lattice_box
from shipsph.geometry.mesh import SegmentMesh, TriangleMesh
from shipsph.geometry.primitives import box_tank, rectangle_tank

__all__ = ["TriangleMesh", "SegmentMesh", "box_tank", "rectangle_tank", "lattice_box"]
