"""Cell-linked lists on a grid aligned to a global origin."""

from shipsph.neighbours.cells import CellGrid, CellList, brute_force_pairs, build_cell_list
from shipsph.neighbours.count import count_neighbours
from shipsph.neighbours.verlet import NeighbourList, build_neighbour_list

__all__ = ["CellGrid", "CellList", "build_cell_list", "brute_force_pairs", "count_neighbours", "NeighbourList", "build_neighbour_list"]
