"""Physical validation of the core solver at CI size (METHOD.md 9.1-9.3).

Each test runs a built-in case and evaluates it with the functions of
validation/metrics.py, which also produce the long-run reports in validation/README.md.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import pytest

from shipsph import cases

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "validation"))
from metrics import dam_break_front_errors, hydrostatic_metrics, standing_wave_metrics  # noqa: E402


def run_case(name, overrides):
    sim = cases.build(name, list(overrides) + ["run.progress=false"])
    return sim, sim.run()


@pytest.fixture(scope="module")
def hydrostatic20():
    sim, res = run_case("hydrostatic2d", ["geometry.depth_over_dx=20"])
    return hydrostatic_metrics(res.rows, depth=1.0, dx=1.0 / 20)


def test_hydrostatic_tank_2d_pressure_surface_and_walls(hydrostatic20):
    m = hydrostatic20
    assert m["p_err_rms_end"] < 0.01
    assert m["p_err_max_end"] < 0.05
    assert m["penetrations_max"] == 0
    assert m["surface_offset_over_dx_max"] < 0.25


def test_hydrostatic_tank_2d_settles_below_one_percent_of_sqrt_gh(hydrostatic20):
    assert hydrostatic20["max_u_after_3T"] < 0.01


def test_hydrostatic_tank_2d_at_h_over_dx_40():
    """The same criteria at twice the resolution (the case default packs the lattice first)."""
    _, res = run_case("hydrostatic2d", ["geometry.depth_over_dx=40"])
    m = hydrostatic_metrics(res.rows, depth=1.0, dx=1.0 / 40)
    assert m["max_u_after_3T"] < 0.01
    assert m["p_err_rms_end"] < 0.01 and m["p_err_max_end"] < 0.05
    assert m["penetrations_max"] == 0 and m["surface_offset_over_dx_max"] < 0.25


def test_hydrostatic_tank_2d_seed_walls_drift(hydrostatic20):
    """The seed's walls as written (no gamma) never settle (METHOD.md 2.3): at least 5x the
    residual velocity of the gamma-renormalised walls."""
    _, res = run_case("hydrostatic2d", ["geometry.depth_over_dx=20", "numerics.gamma=false"])
    seed = hydrostatic_metrics(res.rows, depth=1.0, dx=1.0 / 20)
    assert seed["max_u_after_3T"] > 5 * hydrostatic20["max_u_after_3T"]
    assert seed["p_err_max_end"] > 0.05


@pytest.fixture(scope="module")
def front_errors(validation_data):
    out = {}
    for res_ in (10, 20, 40):
        sim, res = run_case("dambreak2d", [f"geometry.a_over_dx={res_}"])
        out[res_] = dam_break_front_errors(res.rows, sim.config.geometry.a, validation_data)
    return out


def test_dam_break_2d_front_against_martin_moyce(front_errors):
    """Front within 10 % of Martin & Moyce (a = 2.25 in) for 1 <= T <= 3 at a/dx = 20."""
    assert front_errors[20]["max_abs_rel_error"] < 0.10


def test_dam_break_2d_front_converges_when_refined(front_errors):
    """The front position at the experiment's times converges as dx halves: the change from
    a/dx = 20 to 40 is less than 0.75 of the change from 10 to 20 (measured 0.58; 0.55 from 20 to
    40 to 80, validation/README.md). It converges to a front ahead of the experiment: the
    free-slip inviscid model has no floor friction, so "closer to the experiment when refined"
    (the earlier, withdrawn criterion) is out of its reach."""
    z = {r: np.array(e["Z_sph"]) for r, e in front_errors.items()}
    coarse, fine = np.abs(z[20] - z[10]).max(), np.abs(z[40] - z[20]).max()
    assert coarse > 0.05  # the runs differ: the test compares real increments
    assert fine < 0.75 * coarse, (coarse, fine)


def test_dam_break_2d_no_wall_penetration(front_errors):
    assert front_errors[20]["penetrations_max"] == 0
    assert front_errors[40]["penetrations_max"] == 0


def test_standing_wave_period_within_two_percent_of_linear_theory():
    sim, res = run_case("standingwave2d", ["geometry.length_over_dx=40"])
    g = sim.config.geometry
    nu = sim.config.numerics.alpha * sim.model.kernel.h_ref * sim.model.scheme.c0 / 8
    m = standing_wave_metrics(res.rows, g.length, g.depth, nu)
    assert m["n_periods"] >= 3
    assert abs(m["period_rel_error"]) < 0.02
    # the decay is reported (validation/README.md); it must at least be a decay
    assert m["energy_decay_rate_sph"] > 0


def test_dam_break_3d_smoke():
    sim, res = run_case("dambreak3d", ["geometry.a_over_dx=6", "run.max_steps=40"])
    rows = res.rows
    assert rows[-1]["n_particles"] == rows[0]["n_particles"]
    assert rows[-1]["mass"] == pytest.approx(rows[0]["mass"], rel=1e-14)
    assert rows[-1]["inside_walls"] == 0
    assert rows[-1]["front_x"] > rows[0]["front_x"]
    assert np.all(np.isfinite(sim.model.store.state))


@pytest.mark.slow
def test_hydrostatic_tank_3d():
    """METHOD 9.1 in 3D at H/dx = 15, the case defaults (packed after a 0.1 dx jitter of the lattice):
    measured max|u| 0.0096 sqrt(gH) after 3 sqrt(H/g) (0.0080-0.0082 with other jitter seeds; the
    packed lattice without the jitter: 0.0116), pressure RMS 0.53 %, max 2.2 %, 0 clamp events."""
    _, res = run_case("hydrostatic3d", ["geometry.depth_over_dx=15"])
    m = hydrostatic_metrics(res.rows, depth=1.0, dx=1.0 / 15)
    assert m["penetrations_max"] == 0
    assert m["surface_offset_over_dx_max"] < 0.25
    assert m["p_err_max_end"] < 0.05
    assert m["p_err_rms_end"] < 0.01
    assert m["max_u_after_3T"] < 0.01
