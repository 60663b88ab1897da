"""A fixed Wigley hull in still water (half tank, symmetry plane): set-up, buoyancy, no leaks."""

from __future__ import annotations

import numpy as np
import pytest

from shipsph import cases
from shipsph.geometry import winding_number

FAST = ["geometry.draft_over_dx=4", "run.progress=false"]


@pytest.fixture(scope="module")
def hull_case():
    return cases.build("hullstatic", FAST)


def test_hull_case_set_up(hull_case):
    sim = hull_case
    m = sim.model
    pos = m.store.positions.T
    assert pos[:, 1].min() > 0  # the half domain
    assert not np.any(winding_number(pos, sim.hull) > 0.5)  # no water inside the hull
    assert m.walls.n_bodies == 2 and np.all(m.walls.pos[1] > -1.5 * m.kernel.radius)
    # displaced volume of the half hull at its draft: (4/9) L B T / 2
    assert sim.displaced_volume == pytest.approx(4 / 9 * 1.0 * 0.1 * 0.0625 / 2, rel=0.005)


def test_vertical_force_on_the_hull_at_rest_is_its_buoyancy(hull_case):
    sim = hull_case
    f = sim.model.body_forces("pressure")[1]
    assert f[2] == pytest.approx(sim.buoyancy, rel=0.02)  # measured 0.9990
    assert abs(f[0]) < 1e-3 * sim.buoyancy  # fore-aft symmetric hull: no surge force


def test_symmetric_and_full_domain_forces_agree():
    """The half hull with its mirror images feels half the full hull's force. On the lattice as
    built (unpacked: packing the full domain is not exactly symmetric, which allowed only 1 %)
    the two particle sets are mirror images, so the forces agree to round-off (measured 6e-16)."""
    unpacked = FAST + ["startup.pack_iterations=0"]
    half = cases.build("hullstatic", unpacked)
    full = cases.build("hullstatic", unpacked + ["geometry.symmetry=false"])
    fh, ff = half.model.body_forces()[1], full.model.body_forces()[1]
    assert 2 * fh[2] == pytest.approx(ff[2], rel=1e-9)
    assert abs(ff[1]) < 1e-12 * ff[2]  # port and starboard balance


def test_bad_hull_inputs_are_refused(tmp_path):
    from shipsph.config import ConfigError
    from shipsph.geometry import TriangleMesh, wigley_hull, write_stl

    with pytest.raises(ConfigError, match="mesh file not found"):
        cases.build("hullstatic", FAST + [f"geometry.hull={tmp_path / 'none.stl'}"])
    m = wigley_hull(nx=12, nz=4)
    write_stl(tmp_path / "open.stl", TriangleMesh(m.vertices, m.faces[3:]))
    with pytest.raises(ConfigError, match="open edge"):
        cases.build("hullstatic", FAST + [f"geometry.hull={tmp_path / 'open.stl'}"])
    write_stl(tmp_path / "mm.stl", m.scaled(1000.0))
    with pytest.raises(ConfigError, match="looks like it is in mm"):
        cases.build("hullstatic", FAST + [f"geometry.hull={tmp_path / 'mm.stl'}", "geometry.length=0"])
    with pytest.raises(ConfigError, match="does not fit in the tank"):
        cases.build("hullstatic", FAST + ["geometry.beam=0.5"])


@pytest.mark.parametrize("units", [3, pytest.param(5, marks=pytest.mark.slow)])
def test_wigley_vertical_force_stays_its_buoyancy_while_the_water_settles(units):
    """The issue's 2 % on F_z, over 3 (slow: 5) sqrt(H/g) of the run at T/dx = 4 (measured
    0.999-1.016 over 5, levelling off at 1.016 by 15 sqrt(H/g)).
    With the lattice hole dx/2 wider than the hull (the fill's former clearance) F_z rose to
    1.054 by t = 0.34 s, 3 sqrt(H/g): the water next to the hull sank and its pressure rose."""
    import math

    sim = cases.build("hullstatic", FAST + [f"run.t_end={units * math.sqrt(0.125 / 9.81)}"])
    res = sim.run(None)
    assert np.abs(res.column("fz_over_buoyancy") - 1).max() < 0.02
    assert np.all(res.column("inside_hull") == 0)


@pytest.mark.slow
def test_wigley_in_still_water_stays_at_rest():
    """The issue's still-water criteria at the case defaults (T/dx = 6, 15 sqrt(H/g), ~12 min on
    2 threads). Measured (validation/README.md, Wigley item 8): max|u| 0.0056-0.0087 sqrt(gH) after
    3 sqrt(H/g), Fz 0.9994-1.0074 rho g V, p error RMS 0.73 %, max 2.8 %, no particle in the hull.
    At T/dx = 4 max|u| is 0.0123-0.0164 (a floor-edge row of the tank sliding), not tested."""
    import math

    sim = cases.build("hullstatic", ["run.progress=false"])
    t_unit = math.sqrt(0.125 / 9.81)
    res = sim.run(None)
    t = res.column("time")
    late = t >= 3 * t_unit
    assert res.column("max_u")[late].max() < 0.01 * math.sqrt(9.81 * 0.125)
    assert np.all(res.column("inside_hull") == 0)
    assert np.abs(res.column("fz_over_buoyancy") - 1).max() < 0.02
    assert res.column("p_err_rms")[late].max() < 0.01 and res.column("p_err_max")[late].max() < 0.05


@pytest.mark.parametrize("t_end", [0.1, pytest.param(0.3, marks=pytest.mark.slow)])
def test_submerged_box_at_rest_feels_its_buoyancy(tmp_path, t_end):
    """Issue 6: the force on a submerged box at rest is its buoyancy within 2 % (and stays so
    while the water settles: 0.1 s, 0.75 sqrt(H/g), in the quick suite, 0.3 s in the slow one;
    the walls are two thirds of a step here). Box 0.2 x 0.1 x 0.05 m, its top 0.04 m under the
    surface, dx = 1 cm (the box 5 dx high), half tank with the symmetry plane, the case's 60 packing
    sweeps (without them the lattice's truncated supports at the box's edges give 0.87-1.20 rho g V
    while it settles)."""
    import math

    from shipsph.geometry import box_mesh, write_stl

    write_stl(tmp_path / "box.stl", box_mesh([0.0, -0.05, 0.0], [0.2, 0.05, 0.05]))
    sim = cases.build("hullstatic", [f"geometry.hull={tmp_path / 'box.stl'}", "geometry.length=0.2",
                                     "geometry.draft=0.09", "geometry.submerged=true", "geometry.depth=2.0",
                                     "geometry.tank_length=2.5", "geometry.tank_half_width=0.5",
                                     "geometry.draft_over_dx=9", f"run.t_end={t_end}",
                                     f"run.output_interval={t_end / 6}", "run.progress=false"])
    assert sim.displaced_volume == pytest.approx(0.2 * 0.05 * 0.05, rel=1e-9)  # the half box, all of it
    res = sim.run(None)
    f = res.column("fz_over_buoyancy")
    assert np.abs(f - 1.0).max() < 0.02, f  # measured 0.998-1.003
    assert np.all(res.column("inside_hull") == 0)
    assert res.column("max_u").max() < 0.01 * math.sqrt(9.81 * 0.18)  # measured 0.007 sqrt(gH)
