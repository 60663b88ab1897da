"""The cost estimate of `shipsph check` (simulation/cost.py)."""

from __future__ import annotations

import json

import numpy as np
import pytest

from shipsph import cases
from shipsph.cli.main import main
from shipsph.simulation.cost import COSTS, near_wall_count, step_seconds


def _near_by_brute_force(m) -> int:
    """Particles whose cell lies within the reach (per axis) of a cell holding an element."""
    g = m.grid
    wall = g.cell_coords(m.walls.pos)
    part = g.cell_coords(m.store.positions)
    wall_cells = np.unique(wall.T, axis=0)
    near = 0
    for c in part.T:
        near += bool(np.any(np.all(np.abs(wall_cells - c) <= g.reach, axis=1)))
    return near


def test_near_wall_count_matches_the_scan_windows():
    m = cases.build("hydrostatic3d", ["geometry.depth_over_dx=8", "geometry.length=4", "geometry.width=3",
                                      "startup.pack_iterations=0", "run.progress=false"]).model
    n = near_wall_count(m)
    assert n == _near_by_brute_force(m)
    assert 0 < n < m.store.n  # the tank is wide enough for particles beyond every wall's reach


def test_step_estimate_adds_the_parts_and_divides_by_the_threads():
    m = cases.build("dambreak2d", ["geometry.a_over_dx=10", "run.progress=false"]).model
    c = COSTS[2, "mixed"]
    one = step_seconds(m, 1)
    assert one == pytest.approx(4 * (m.store.n * (c["fluid"] + c["rest"]) + near_wall_count(m) * c["wall"]), rel=1e-12)
    assert step_seconds(m, 2) < one < 2 * step_seconds(m, 2)


def test_check_reports_the_step_cost_and_the_run_time(capsys):
    assert main(["check", "dambreak2d", "--set", "geometry.a_over_dx=10"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["step_s"] > 0
    assert out["estimated_run_time_s"] == pytest.approx(out["steps"] * out["step_s"], rel=1e-3, abs=0.1)
