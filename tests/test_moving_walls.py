"""Moving and deforming walls (METHOD.md 2.1, 7): kinematics, the wall pressure's acceleration
term, free slip along a sliding wall, no particle through a wall that advances into the water,
and restart safety (the walls follow from the time alone)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from shipsph.boundaries import RampPath, RigidMotion, SinePath, WallElements, add_wall_terms, walls_from_mesh
from shipsph.boundaries.normal_flux import GammaTable, WallOptions
from shipsph.cases.breaking import FlareSection, flare_contour
from shipsph.cases.common import G, Fluid, model_parts
from shipsph.cases.registry import load_config
from shipsph.cases.wavemaker import piston_kinematics, tank_contour
from shipsph.geometry import lattice_box, rectangle_tank
from shipsph.physics import pack_params

from helpers import lattice_setup


@pytest.mark.parametrize("path", [SinePath((0.3, 0.0, -0.1), 2.0, ramp_time=1.5), RampPath((0.5, 0.0, 0.2), 0.8)])
def test_path_velocity_and_acceleration_are_the_derivatives_of_the_displacement(path):
    eps = 1e-5
    for t in (0.0, 0.3, 0.79, 1.2, 1.6, 3.0):
        d, v, a = path.kinematics(t)
        dp, vp, _ = path.kinematics(t + eps)
        dm, vm, _ = path.kinematics(max(t - eps, 0.0))
        h = t + eps - max(t - eps, 0.0)
        assert np.allclose((dp - dm) / h, v, atol=1e-8), t
        assert np.allclose((vp - vm) / h, a, atol=1e-4), t
    d0, v0, _ = path.kinematics(0.0)
    assert np.all(d0 == 0.0) and np.all(v0 == 0.0)  # started from rest


def test_rigid_motion_translates_the_elements_and_gives_them_the_path_velocity():
    base = walls_from_mesh(rectangle_tank(1.0, 1.0), 0.05)
    motion = RigidMotion(base, RampPath((0.2, 0.0, 0.0), 0.0), body=2)
    e = motion.at(0.5)
    assert np.allclose(e.pos[0], base.pos[0] + 0.1) and np.allclose(e.pos[2], base.pos[2])
    assert np.allclose(e.corners[[0, 3, 6]], base.corners[[0, 3, 6]] + 0.1)
    assert np.allclose(e.vel[0], 0.2) and np.all(e.acc == 0.0) and np.all(e.body == 2)
    assert np.array_equal(e.normal, base.normal) and np.array_equal(e.area, base.area)


def test_a_deforming_contour_is_redistributed_into_short_elements_with_outward_normals():
    section = FlareSection(1.0, 2.0 * math.sqrt(G))
    dx = 0.05
    contour = flare_contour(section, 12.0, 5.0, dx)
    for t in (0.0, 1.0, 3.19):
        e = contour.at(t)
        v = contour.contour(t)
        assert e.size.max() <= 0.5 * dx + 1e-12
        assert math.isclose(e.area.sum(), np.linalg.norm(np.diff(v, axis=0), axis=1).sum(), rel_tol=1e-12)
        assert np.allclose(np.linalg.norm(e.normal, axis=0), 1.0)
        # a point one element inside the water, against each normal, is outside the body
        probe = e.pos - 0.01 * e.normal
        assert not section.inside(t, probe[0], probe[2]).any()
        assert np.all(e.vel[:, e.pos[2] < 0.0] == 0.0)
    # the flare is vertical at s = 0, 45 degrees at s = 1, where it stops
    assert math.isclose(section.y_wall(0.0, 0.7), 0.0) and math.isclose(section.top(0.0), 5.0)
    t1 = 20.0 / section.U
    assert math.isclose(section.y_wall(t1, 1.0) - section.y_wall(t1, 0.0), 1.0, rel_tol=1e-12)
    assert section.y_rate(t1 + 0.1, 1.0) == 0.0


def test_flare_wall_velocity_and_acceleration_are_the_time_derivatives_of_its_section():
    section = FlareSection(1.0, 2.0 * math.sqrt(G))
    eps = 1e-6
    for t in (0.1, 1.0, 2.5):
        for z in (0.0, 0.5, 1.2):
            fd = (section.y_wall(t + eps, z) - section.y_wall(t - eps, z)) / (2 * eps)
            assert math.isclose(section.y_rate(t, z), fd, rel_tol=1e-7)
            fd2 = (section.y_rate(t + eps, z) - section.y_rate(t - eps, z)) / (2 * eps)
            assert math.isclose(section.y_accel(t, z), fd2, rel_tol=1e-5, abs_tol=1e-9)


def test_the_wall_acceleration_enters_the_wall_pressure_as_minus_the_gravity():
    """p_k = p_i + rho c0 (u_i - u_k).n + rho (g - a_k).(r_k - r_i): a wall accelerating at g
    gives the wall terms of no gravity, to round-off."""
    st, cells, k, sp, _ = lattice_setup(8, 2, dx=0.1)
    walls = walls_from_mesh(rectangle_tank(0.8, 1.0), 0.05)
    walls.sort_into(cells.grid)
    p = np.linspace(0.0, 5e3, st.n)

    def terms(gravity, wall_acc):
        walls.acc = np.repeat(np.asarray(wall_acc, dtype=float)[:, None], walls.n, axis=1)
        drho, gradp, gamma = np.zeros(st.n), np.zeros((3, st.n)), np.ones(st.n)
        add_wall_terms(st.data, p, cells, pack_params(sp, gravity=gravity), walls, GammaTable(k), WallOptions(),
                       drho, gradp, gamma, n=st.n)
        return gradp

    still = terms((0, 0, 0), (0, 0, 0))
    falling = terms((0, 0, -G), (0, 0, -G))
    resting = terms((0, 0, -G), (0, 0, 0))
    assert np.allclose(falling, still, rtol=0, atol=1e-9 * np.abs(still).max())
    assert not np.allclose(resting, still, rtol=0, atol=1e-3 * np.abs(still).max())


def _tank_model(path, *, length=1.0, depth=0.4, dx=0.04, top=2.0, bottom_speed=0.0):
    """A 2D tank whose left wall follows ``path`` and whose bottom slides at ``bottom_speed``."""
    cfg = load_config("wavemaker2d", ["numerics.threads=1"])
    wall = tank_contour(path, length, top * depth, dx, bottom_speed)
    pos = lattice_box([0, 0, 0], [length, 0.0, depth], dx, 2)
    parts = model_parts(cfg, dim=2, dx=dx, fluid=Fluid(pos, depth), tank_mesh=None, walls=wall.at(0.0),
                        domain_lo=[-0.5 * length, 0, 0], domain_hi=[length, 0, top * depth], u_ref=math.sqrt(G * depth))
    parts.walls = WallElements.empty(2)
    return parts.model(motions=[wall])


def test_a_wall_sliding_along_itself_exerts_no_force_on_the_water():
    """Free slip: only (u_i - u_k).n_k enters, so a bottom sliding at 0.5 sqrt(gH) leaves the
    water exactly as a still bottom does."""
    still = _tank_model(RampPath((0.0, 0.0, 0.0)))
    sliding = _tank_model(RampPath((0.0, 0.0, 0.0)), bottom_speed=0.5 * math.sqrt(G * 0.4))
    for _ in range(40):
        dt = still.step()
        assert sliding.step() == dt
    assert np.array_equal(still.store.live, sliding.store.live)
    assert np.abs(sliding.store.velocities).max() > 0  # the tank is not frozen: it settles


def test_a_wall_advancing_into_the_water_lets_no_particle_through():
    """The left wall pushed in at 0.3 sqrt(gH) over 0.3 H: every step, no particle behind it."""
    depth = 0.4
    path = RampPath((0.3 * math.sqrt(G * depth), 0.0, 0.0), 0.1)
    m = _tank_model(path, depth=depth)
    worst = math.inf
    while m.time < 0.3 * depth / (0.3 * math.sqrt(G * depth)) + 0.05:
        m.step()
        xp = path.kinematics(m.time)[0][0]
        worst = min(worst, float((m.store["x"] - xp).min()))
        assert m.inside_walls() == 0
    assert xp > 0.25 * depth
    assert worst > 0.2 * m.options.dx  # the clamp keeps d_min = 0.25 dx from the advancing wall


def test_the_piston_contour_has_no_bottom_behind_the_piston():
    cfg = load_config("wavemaker2d")
    g = cfg.geometry
    contour = tank_contour(piston_kinematics(g), g.length, g.wall_height * g.depth, 0.025)
    for t in (0.0, 3.3, 3.55):
        e = contour.at(t)
        xp = contour.contour(t)[0, 0]
        assert e.pos[0].min() >= xp - 1e-12
        on = np.isclose(e.pos[0], xp) & (e.pos[2] > 0)
        assert np.allclose(e.normal[:, on], [[-1], [0], [0]])


FLARE = ["flare2dt", "--set", "geometry.depth_over_dx=10", "--set", "geometry.width=12", "--set", "geometry.sponge_length=1",
         "--set", "run.t_end=0.4", "--set", "run.output_interval=0.05", "--set", "run.progress=false",
         "--set", "numerics.threads=1", "--no-report"]


def _run_cli(*args):
    import subprocess
    import sys

    res = subprocess.run([sys.executable, "-m", "shipsph.cli.main", "run", *args], capture_output=True, text=True)
    assert res.returncode == 0, res.stderr[-3000:]
    return res


def test_a_deforming_wall_run_resumes_bit_for_bit(tmp_path):
    """The walls follow from the time: a run stopped part way and resumed is the straight run,
    and the checkpoint holds only the fixed walls."""
    from helpers import same_outputs
    from shipsph.io import list_checkpoints, read_checkpoint

    straight, resumed = tmp_path / "straight", tmp_path / "resumed"
    _run_cli(*FLARE, "--out", str(straight))
    _run_cli(*FLARE, "--out", str(resumed), "--set", "run.max_steps=90")
    res = _run_cli(*FLARE, "--out", str(resumed), "--resume", "auto")
    assert "resumed from" in res.stderr
    same_outputs(straight, resumed)
    arrays, _ = read_checkpoint(list_checkpoints(straight / "checkpoints")[-1])
    assert arrays["wall_area"].size == 0  # every wall of flare2dt is the deforming contour's


@pytest.mark.slow
def test_piston_wavemaker_makes_the_wave_height_of_linear_theory(tmp_path):
    """METHOD 2.1 with a moving wall: the default wavemaker2d (h/dx = 20, kh = 2.08, H/S = 1.71).
    The wave decays as it runs (the artificial viscosity, beta = 2 nu k^2 / c_g; measured 0.084/m
    against 0.074/m), so the height is extrapolated back to the piston along the four gauges:
    within 5 % of linear wavemaker theory (measured -4.8 %; -3.0 % at h/dx = 30,
    validation/README.md)."""
    import subprocess
    import sys

    out = tmp_path / "wm"
    _run_cli("wavemaker2d", "--out", str(out), "--set", "run.progress=false")
    res = subprocess.run([sys.executable, "-m", "shipsph.cli.main", "post", str(out)], capture_output=True, text=True)
    assert res.returncode == 0, res.stderr[-3000:]
    import json

    w = json.loads((out / "post" / "summary.json").read_text())["wavemaker"]
    assert abs(w["wave_height_at_piston_over_theory"] - 1.0) < 0.05, w
    assert all(a > b for a, b in zip(w["wave_height"], w["wave_height"][1:]))  # decays monotonically along the tank
    from shipsph.cases.registry import build

    sim = build("wavemaker2d")
    sp, ref = sim.model.scheme, sim.reference
    nu = sp.alpha * sim.model.kernel.h_ref * sp.c0 / (2 * (sp.dim + 2))  # the artificial viscosity's (METHOD 1.5)
    assert 0.7 < w["decay_rate_per_m"] / (2 * nu * ref["k"] ** 2 / ref["group_velocity"]) < 1.5, w
