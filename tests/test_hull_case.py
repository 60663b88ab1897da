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
    half = cases.build("hullstatic", FAST)
    full = cases.build("hullstatic", FAST + ["geometry.symmetry=false"])
    fh, ff = half.model.body_forces()[1], full.model.body_forces()[1]
    assert 2 * fh[2] == pytest.approx(ff[2], rel=0.01)
    assert abs(ff[1]) < 1e-3 * ff[2]  # port and starboard balance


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


@pytest.mark.slow
@pytest.mark.xfail(strict=True, reason="measured (validation/README.md, T/dx = 6): max|u| 0.2-0.4 sqrt(gH), "
                   "p error max 50-70 % near the hull: lattice inconsistency at the curved hull and fluid pairs "
                   "across its thin keel and ends (METHOD 2.4 R3 fluid part not implemented)")
def test_wigley_in_still_water_stays_at_rest():
    import math

    sim = cases.build("hullstatic", FAST)
    t_unit = math.sqrt(0.125 / 9.81)
    sim.config = sim.config  # the case defaults: t_end 15 sqrt(H/g)
    res = sim.run(None)
    t = res.column("time")
    late = t >= 3 * t_unit
    assert res.column("max_u")[late].max() < 0.01 * math.sqrt(9.81 * 0.125)
    assert np.all(res.column("inside_hull") == 0)
    assert np.abs(res.column("fz_over_buoyancy") - 1).max() < 0.02
    assert res.column("p_err_rms")[late].max() < 0.01 and res.column("p_err_max")[late].max() < 0.05
