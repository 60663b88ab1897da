"""Multi-resolution with constant h (METHOD 6): layered lattices, their masses, the buffers
of a layered channel, the mixing diagnostic, and short layered runs."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from shipsph.cases import build
from shipsph.cases.channel import inflow_layers
from shipsph.cli.main import main
from shipsph.config import ConfigError
from shipsph.diagnostics.layers import layer_mixing, mixing_probes
from shipsph.geometry import Layers, layered_lattice_box
from shipsph.geometry.lattice import is_coarse
from shipsph.particles import FLUID, INFLOW, ParticleStore
from shipsph.simulation.cost import COARSE_FLUID, COSTS, coarse_particles, near_wall_count, step_seconds

QUICK = ["run.progress=false", "startup.pack_iterations=0"]


@pytest.mark.parametrize("ratio,p,q", [("3:2", 3, 2), ("4:3", 4, 3)])
def test_interface_sits_on_the_period_grid_at_least_as_deep_as_asked(ratio, p, q):
    dx = 0.1
    lay = Layers.below_surface(dx, z_surface=2.0, z_bottom=0.2, depth=0.55, ratio=ratio)
    assert lay.dx_coarse == pytest.approx(p * dx / q) and lay.period == pytest.approx(p * dx)
    levels = (lay.z_interface - 0.2) / lay.period
    assert levels == pytest.approx(round(levels)) and round(levels) >= 1
    assert 2.0 - lay.z_interface >= 0.55 - 1e-12  # the fine layer at least as thick as asked
    assert 2.0 - lay.z_interface < 0.55 + lay.period
    with pytest.raises(ValueError, match="coarse period"):
        Layers.below_surface(dx, 2.0, 0.2, 1.7, ratio)


@pytest.mark.parametrize("ratio", ["3:2", "4:3"])
def test_layered_lattice_tiles_the_box_with_the_volumes_of_its_layers(ratio):
    lay = Layers(0.1, 1.2, ratio)
    L = 2 * lay.period * 4
    pts, spacing = layered_lattice_box([0, 0, 0], [L, L / 2, 2.1], lay, 0.1, 3)
    fine = spacing == lay.dx
    assert np.all(pts[fine, 2] > lay.z_interface) and np.all(pts[~fine, 2] < lay.z_interface)
    # the particles' volumes dx_i^3 add up to the box exactly: no gap, no overlap at the interface
    assert np.sum(spacing**3) == pytest.approx(L * L / 2 * 2.1, rel=1e-12)
    # the first layers on each side stand half their own spacing off the interface
    assert pts[fine, 2].min() == pytest.approx(lay.z_interface + 0.5 * lay.dx)
    assert pts[~fine, 2].max() == pytest.approx(lay.z_interface - 0.5 * lay.dx_coarse)
    # both lattices meet the side walls at half their spacing
    for s in (lay.dx, lay.dx_coarse):
        sel = spacing == s
        assert pts[sel, 0].min() == pytest.approx(0.5 * s) and pts[sel, 0].max() == pytest.approx(L - 0.5 * s)
    assert is_coarse(spacing**3, lay.dx, 3).tolist() == (~fine).tolist()


def test_layered_tank_masses_volume_and_counts():
    uni = build("hydrostatic3d", QUICK + ["geometry.depth_over_dx=12"]).model
    sim = build("hydrostatic3d", QUICK + ["geometry.depth_over_dx=12", "geometry.layered=true"])
    m = sim.model
    st = m.store
    vol = st["m"] / st["rho"]
    assert vol.sum() == pytest.approx(1.0, rel=1e-12)  # the 1 m^3 of water, on either lattice
    # the hydrostatic density is linear in z and each particle samples it at its cell's centre,
    # so the two lattices hold the same mass to round-off
    assert st["m"].sum() == pytest.approx(uni.store["m"].sum(), rel=1e-12)
    coarse = coarse_particles(m)
    dx = 1.0 / 12
    # interface 0.25 H below the surface: z = 9 dx, three fine layers above it
    assert coarse.sum() == 8 * 8 * 6 and (~coarse).sum() == 12 * 12 * 3
    assert np.allclose(vol[coarse], (1.5 * dx) ** 3, rtol=0.02) and np.allclose(vol[~coarse], dx**3, rtol=0.02)
    assert sim.row()["coarse_above"] == 0 and sim.row()["fine_below"] == 0


def test_layered_tank_is_rounded_to_whole_periods_and_mistakes_name_the_key():
    m = build("hydrostatic3d", QUICK + ["geometry.depth_over_dx=10", "geometry.layered=true"]).model
    x = m.store["x"]  # 1 m is 3.33 periods of 0.3 m: the tank is 0.9 m long, both lattices fit
    assert x.max() + x.min() == pytest.approx(0.9)
    assert np.sum(m.store["m"] / m.store["rho"]) == pytest.approx(0.9 * 0.9 * 1.0, rel=1e-12)
    with pytest.raises(ConfigError, match="geometry.interface_depth"):
        build("hydrostatic3d", QUICK + ["geometry.depth_over_dx=12", "geometry.layered=true",
                                        "geometry.interface_depth=0.9"])


def test_layered_channel_buffers_are_periodic_under_the_recycling_shift():
    sim = build("channel3d", QUICK + ["geometry.depth_over_dx=12", "geometry.layered=true", "geometry.length=2.0"])
    m = sim.model
    ob, st = m.openings, m.store
    lay = Layers.below_surface(1.0 / 12, 1.0, 0.0, 0.25)
    assert ob.length / lay.period == pytest.approx(round(ob.length / lay.period))
    assert ob.length >= m.kernel.radius + lay.dx_coarse
    inflow = st.kinds == INFLOW
    pos = st.positions[:, inflow]
    shifted = pos.copy()
    shifted[0] += ob.length  # where a converted particle's replacement comes from, seen from the fluid side
    fluid = st.positions[:, st.kinds == FLUID]
    first = fluid[:, fluid[0] < ob.length]
    key = lambda a: set(map(tuple, np.round(a.T / 1e-9).astype(np.int64)))  # noqa: E731
    assert key(shifted) == key(first)  # the buffer continues the fluid's two lattices exactly
    # the trackers number the inflow layers from the top, fine and coarse alike
    layer = inflow_layers(pos[2])
    assert layer[np.argmax(pos[2])] == 0 and layer.max() == len(np.unique(np.round(pos[2], 9))) - 1


def test_mixing_counts_coarse_above_and_fine_far_below(capsys):
    lay = Layers(0.1, 1.0)
    st = ParticleStore(8)
    rho0 = 1000.0
    z = np.array([0.4, 0.95, 1.05, 0.5, 1.3, 0.95])  # coarse, coarse, coarse(up), fine(deep), fine, fine
    spacing = np.array([0.15, 0.15, 0.15, 0.1, 0.1, 0.1])
    pos = np.stack([np.zeros(6), np.zeros(6), z], axis=1)
    st.add(pos, 0.0, rho0, rho0 * spacing**3)
    assert layer_mixing(st, lay, 3, rho0, radius=0.4) == (1, 1)

    class M:
        step_count, time, store = 1, 0.5, st

    probes = mixing_probes(lay, 3, rho0, 0.4, warn_at=1)
    assert probes["coarse_above"](M) == 1 and probes["fine_below"](M) == 1
    assert "the layers mix" in capsys.readouterr().err


def test_short_layered_runs_stay_layered_and_finite():
    sim = build("hydrostatic3d", ["run.progress=false", "geometry.depth_over_dx=12", "geometry.layered=true",
                                  "run.t_end=0.3", "run.output_interval=0.1"])
    res = sim.run()
    assert np.all(np.isfinite(sim.model.store.state))
    assert res.column("inside_walls").max() == 0
    assert res.column("coarse_above").max() <= 2 and res.column("fine_below").max() == 0


def test_layered_kelvin_and_towing_build_with_fewer_particles():
    for case, sets in (("kelvin3d", ["geometry.lambda_over_dx=12", "geometry.downstream=1.0", "geometry.upstream=1.0", "geometry.inflow_relaxation=0.5",
                                     "geometry.half_width=1.0"]),
                       # lengths that are whole periods (3 dx = 0.09375 L) on both lattices
                       ("towing", ["geometry.draft_over_dx=2", "geometry.downstream=0.1875", "geometry.half_width=0.28125"])):
        uni = build(case, QUICK + sets).model
        lay = build(case, QUICK + sets + ["geometry.layered=true"]).model
        assert coarse_particles(lay).sum() > 0 and coarse_particles(uni).sum() == 0
        assert lay.store.n < 0.8 * uni.store.n, case
        # the same water on both lattices (the hull's fill differs by what each lattice resolves)
        v_uni = np.sum(uni.store["m"][uni.store.kinds == FLUID] / uni.store["rho"][uni.store.kinds == FLUID])
        v_lay = np.sum(lay.store["m"][lay.store.kinds == FLUID] / lay.store["rho"][lay.store.kinds == FLUID])
        assert v_lay == pytest.approx(v_uni, rel=0.005 if case == "towing" else 1e-12), case


def test_cost_weighs_coarse_targets_and_check_reports_both_lattices(capsys):
    m = build("hydrostatic3d", QUICK + ["geometry.depth_over_dx=12", "geometry.layered=true"]).model
    c = COSTS[3, "mixed"]
    coarse = int(coarse_particles(m).sum())
    fine = m.store.n - coarse
    assert step_seconds(m, 1) == pytest.approx(
        4 * ((fine + COARSE_FLUID[3] * coarse) * c["fluid"] + near_wall_count(m) * c["wall"] + m.store.n * c["rest"]))
    assert main(["check", "hydrostatic3d", "--set", "geometry.depth_over_dx=12", "--set", "geometry.layered=true"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["particles"] == m.store.n and out["coarse_particles"] == coarse
    assert out["uniform"]["particles"] == 12**3
    assert out["estimated_run_time_s"] < out["uniform"]["estimated_run_time_s"]
    assert main(["check", "hydrostatic3d", "--set", "geometry.depth_over_dx=12"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["particles"] == 12**3 and out["layered"]["particles"] == m.store.n
    assert math.isfinite(out["layered"]["estimated_run_time_s"])


def test_operators_see_no_interface_in_a_layered_tank():
    """Every operator weighs neighbours by V_j (METHOD 6): on a layered tank at rest the
    free-surface detection, the colour function and eta, and the renormalised curl give
    what they give on the uniform lattice."""
    from shipsph.diagnostics import colour, elevation, free_surface, vorticity

    zz = np.linspace(0.1, 0.9, 33)
    probe = np.stack([np.full_like(zz, 0.5), np.full_like(zz, 0.5), zz])
    colours = {}
    for layered in (False, True):
        m = build("hydrostatic3d", QUICK + ["geometry.depth_over_dx=12", f"geometry.layered={str(layered).lower()}"]).model
        st, dx = m.store, m.options.dx
        flag, lam, _ = free_surface(m)
        top = st["z"] > 1.0 - dx
        assert np.array_equal(flag, top), layered  # the top layer, and nothing at the interface
        interface = np.abs(st["z"] - 0.75) < 1.5 * dx
        assert lam[interface].min() > 0.9
        eta = elevation(m, np.linspace(0.1, 0.9, 5), np.linspace(0.1, 0.9, 5), 1.0)
        assert np.nanmax(np.abs(eta)) < 0.05 * dx
        colours[layered] = colour(m, probe)
        omega = 0.3  # rigid rotation about the vertical: the renormalised curl is exact for it
        st.data[3, :st.n] = -omega * (st["y"] - 0.5)
        st.data[4, :st.n] = omega * (st["x"] - 0.5)
        w = vorticity(m)
        assert np.abs(w[2] - 2 * omega).max() < 1e-12 and np.abs(w[:2]).max() < 1e-12
    assert np.abs(colours[True] - colours[False]).max() < 0.03  # measured 0.015


def test_hull_force_at_rest_is_the_same_on_a_layered_lattice():
    """The wall pressure (a V_j-weighted interpolation) and the hull force: a Wigley piercing
    the interface (T/dx = 2, interface 0.25 T below the still level, lowered to 1.5 T)."""
    sets = QUICK[:1] + ["geometry.draft_over_dx=2", "geometry.downstream=0.1875", "geometry.half_width=0.28125"]
    rows = [build("towing", sets + [f"geometry.layered={v}"]).row() for v in ("false", "true")]
    assert rows[0]["fz_over_buoyancy"] == pytest.approx(1.0, abs=2e-3)
    assert rows[1]["fz_over_buoyancy"] == pytest.approx(rows[0]["fz_over_buoyancy"], abs=1e-3)  # measured 2e-5
    assert rows[1]["inside_hull"] == 0
