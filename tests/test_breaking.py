"""Overturning, plunging jet and closure (diagnostics.breaking) and the 2D+t cases (METHOD 7):
the detector on drawn shapes, the seed's flared channel overturning at a resolution that holds
its jet, and the hull's 2D+t bow wave."""

from __future__ import annotations

import json
import math
import subprocess
import sys

import numpy as np
import pytest

from shipsph.diagnostics.breaking import breaking_history, breaking_state

DX = 0.05


def _fill(mask_fn, lo=(0.0, 0.0), hi=(4.0, 2.0), dx=DX):
    x, z = np.meshgrid(np.arange(lo[0] + 0.5 * dx, hi[0], dx), np.arange(lo[1] + 0.5 * dx, hi[1], dx), indexing="ij")
    keep = mask_fn(x, z)
    return x[keep], z[keep]


def _state(mask_fn, **kw):
    x, z = _fill(mask_fn)
    return breaking_state(x, z, DX, lo=(0.0, 0.0), hi=(4.0, 2.0), **kw)


def test_a_flat_layer_and_a_droplet_above_it_are_not_overturned():
    s = _state(lambda x, z: (z < 1.0) | ((x - 2.0) ** 2 + (z - 1.5) ** 2 < 0.1**2))
    assert not s.overturned and s.columns == 0 and s.cavity_area == 0.0


def test_a_jet_over_air_attached_to_the_bulk_is_an_overturning_with_its_tip_and_gap():
    """A wave whose crest (z 1.0-1.6 over x 1.5-2.0) throws a 0.1-thick sheet out to x = 2.6
    at z = 1.4-1.5, with air below it down to the surface at z = 1."""
    crest = lambda x, z: (x > 1.5) & (x < 2.0) & (z < 1.6)  # noqa: E731
    sheet = lambda x, z: (x >= 2.0) & (x < 2.6) & (z > 1.4) & (z < 1.5)  # noqa: E731
    s = _state(lambda x, z: (z < 1.0) | crest(x, z) | sheet(x, z))
    assert s.overturned
    assert s.tip_x == pytest.approx(2.6, abs=DX)
    assert s.gap == pytest.approx(0.4, abs=1.5 * DX)  # air from z = 1.0 to 1.4
    assert s.tip_z == pytest.approx(1.4, abs=DX)
    assert s.jet_height == pytest.approx(0.2, abs=1.5 * DX)  # crest 1.6 down to the tip 1.4
    assert s.plunge_height == pytest.approx(0.6, abs=1.5 * DX)  # crest 1.6 over the water at 1.0
    assert s.cavity_area == 0.0  # the air under the sheet is open to the atmosphere


def test_an_enclosed_air_pocket_is_a_cavity_and_the_lattice_holes_are_not():
    pocket = lambda x, z: (x - 2.0) ** 2 + (z - 0.6) ** 2 < 0.15**2  # noqa: E731
    s = _state(lambda x, z: (z < 1.0) & ~pocket(x, z))
    assert s.cavity_area == pytest.approx(math.pi * 0.15**2, rel=0.5)
    rng = np.random.default_rng(3)
    x, z = _fill(lambda x, z: z < 1.0)
    keep = rng.uniform(size=x.size) > 0.05  # 5 % of the particles missing: holes of one spacing
    assert breaking_state(x[keep], z[keep], DX, lo=(0, 0), hi=(4, 2)).cavity_area == 0.0


def test_a_sheet_running_up_a_body_is_not_a_jet():
    """Water under an overhanging wall (x < 1 + z, z < 1.8) with a film along its underside."""
    body = lambda X, Z: X < 0.5 + 0.5 * Z  # noqa: E731
    film = lambda x, z: (x >= 0.5 + 0.5 * z) & (x < 0.5 + 0.5 * z + 2 * DX) & (z < 1.8)  # noqa: E731
    x, z = _fill(lambda x, z: ((z < 1.0) & ~body(x, z)) | film(x, z))
    assert not breaking_state(x, z, DX, lo=(0, 0), hi=(4, 2), solid=body).overturned


def test_the_history_measures_the_jet_before_closure():
    from shipsph.diagnostics.breaking import BreakingState

    nan = math.nan
    states = [BreakingState(False, nan, nan, nan, 0.0, 0), BreakingState(True, 2.0, 1.6, 0.3, 0.0, 3, 1.9),
              BreakingState(True, 2.4, 1.3, 0.05, 0.0, 6, 1.9), BreakingState(True, 2.5, 1.2, 0.02, 0.01, 2, 1.8)]
    h = breaking_history([0.0, 1.0, 2.0, 3.0], states)
    assert h.overturning and h.overturning_time == 1.0 and h.closure_time == 3.0
    assert h.plunging_jet_height == pytest.approx(0.65)  # the last snapshot before closure: 1.9 - (1.3 - 0.05)
    assert h.largest_gap == 0.3


def _run(out, *args):
    """``shipsph run``, which ends a breaking case with ``post`` and its report.md."""
    res = subprocess.run([sys.executable, "-m", "shipsph.cli.main", "run", *args, "--out", str(out)],
                         capture_output=True, text=True)
    assert res.returncode == 0, res.stderr[-3000:]
    assert "report:" in res.stderr and (out / "post" / "report.md").is_file()
    return json.loads((out / "post" / "summary.json").read_text())


def test_the_flared_channel_overturns_when_its_jet_is_resolved(tmp_path):
    """flare2dt at H/dx = 30 in a channel cut to 8 H: the bow wave's crest throws a jet out
    over the water from t = 4.2 sqrt(H/g) on (at H/dx = 20 it only steepens; validation/README.md)."""
    t_unit = math.sqrt(1.0 / 9.81)
    s = _run(tmp_path / "fl", "flare2dt", "--set", "geometry.depth_over_dx=30", "--set", "geometry.width=8",
             "--set", "geometry.sponge_length=0", "--set", f"run.t_end={4.8 * t_unit}", "--set", "run.progress=false")
    assert s["overturning"] is True
    assert 3.5 < s["overturning_time_sqrt_H_over_g"] < 4.8
    assert s["largest_gap_under_the_jet_over_H"] > 0.1  # three spacings of air under the jet
    assert 4.0 < s["jet_tip_where_measured_over_H"][0] < 7.0  # beyond the flare's foot, towards the open water
    assert (tmp_path / "fl" / "post" / "breaking.png").is_file() and (tmp_path / "fl" / "post" / "breaking.csv").is_file()
    report = (tmp_path / "fl" / "post" / "report.md").read_text()
    assert "overturns at t = " in report and "particles across the jet" in report and "`breaking.png`" in report


@pytest.mark.slow
def test_the_flared_channel_plunges_with_the_seed_jet_height(tmp_path):
    """flare2dt at the seed's H/dx = 40: a plunging jet of H_pj about 0.5 H (seed section 3; we
    take +-0.15 H), then closure on the water below it (measured 0.45 H, closure at 5.3 sqrt(H/g))."""
    t_unit = math.sqrt(1.0 / 9.81)
    s = _run(tmp_path / "fl", "flare2dt", "--set", f"run.t_end={6.5 * t_unit}", "--set", "run.progress=false")
    assert s["overturning"] is True and math.isfinite(s["closure_time_sqrt_H_over_g"])
    assert abs(s["plunging_jet_height_over_H"] - 0.5) < 0.15, s


def test_the_wigley_2dt_bow_wave_rises_on_the_hull_and_runs_away_from_it(tmp_path):
    """bow2dt (Wigley, Fr = 0.3, T/dx = 8) to station 0.3 L: the section grows, the water rises
    on it at the bow and the crest moves out."""
    s = _run(tmp_path / "bow", "bow2dt", "--set", "geometry.draft_over_dx=8", "--set", "geometry.station_end=0.3",
             "--set", "run.t_end=0.32", "--set", "run.progress=false")
    import csv

    rows = list(csv.DictReader((tmp_path / "bow" / "diagnostics.csv").open()))
    eta = np.array([float(r["hull_wave_g_over_U2"]) for r in rows])
    y = np.array([float(r["bow_wave_y_over_L"]) for r in rows])
    assert eta.max() > 0.05  # a bow wave of a few hundredths of U^2/g on the hull
    assert y[-1] > y[len(y) // 3] > 0.0  # the crest leaves the hull
    assert s["case"] == "bow2dt"


def _check(tmp_path, *args):
    import os

    env = dict(os.environ, XDG_CACHE_HOME=str(tmp_path / "cache"))
    return subprocess.run([sys.executable, "-m", "shipsph.cli.main", "check", *args], capture_output=True, text=True,
                          env=env)


def test_the_resolution_advisor_warns_when_dx_misses_the_jet_and_scales_the_run_that_would_not(tmp_path):
    """``shipsph check flare2dt --set geometry.depth_over_dx=20`` with the quick 2D+t cached
    (H_pj = 0.42 H, the value tests/test_breaking.py's quick run measures): 8.4 particles across
    the jet, dx must be <= H_pj/20 = 0.021 m, and the run at that dx is (0.05/0.021)^2 times the
    particles; without the cache, check says how to measure it and runs nothing."""
    from shipsph.cases.advisor import quick_case
    from shipsph.cases.registry import load_config

    res = _check(tmp_path, "flare2dt", "--set", "geometry.depth_over_dx=20")
    assert res.returncode == 0 and json.loads(res.stdout)["breaking"]["advice"].startswith("not measured yet")
    q = quick_case(load_config("flare2dt", ["geometry.depth_over_dx=20"]))
    cache = tmp_path / "cache" / "shipsph" / "advisor"
    cache.mkdir(parents=True)
    (cache / f"{q.digest()}.json").write_text(json.dumps(
        {"quick_case": "flare2dt", "quick_dx": 1 / 30, "quick_particles": 7200, "quick_seconds": 90.0,
         "overturning": True, "plunging_jet_height_m": 0.42, "closure_time_s": 1.75, "length_unit_m": 1.0}))
    res = _check(tmp_path, "flare2dt", "--set", "geometry.depth_over_dx=20")
    assert res.returncode == 0, res.stderr
    out = json.loads(res.stdout)
    b = out["breaking"]
    assert b["dx_needed_m"] == pytest.approx(0.021) and b["particles_across_the_jet"] == pytest.approx(8.4)
    assert b["particles_needed"] == pytest.approx(out["particles"] * (0.05 / 0.021) ** 2, rel=1e-3)
    assert "warning" in res.stderr and "H_pj/20" in res.stderr
    fine = _check(tmp_path, "flare2dt", "--set", "geometry.depth_over_dx=60")  # the same quick run: cached
    assert "breaking resolved" in json.loads(fine.stdout)["breaking"]["advice"] and "warning" not in fine.stderr
    assert _check(tmp_path, "dambreak2d").stdout.find("breaking") == -1  # no bow, no advice


def test_an_stl_hull_gives_its_2dt_sections(tmp_path):
    """bow2dt on the DTMB 5415 STL (scaled to 5.72 m, draft 0.248 m): the sections come from
    the mesh's offsets; the widest waterline half-breadth is half the waterline beam that
    ``geometry.particulars`` clips from the mesh, and at the stem it is zero."""
    from pathlib import Path

    from shipsph.cases.hulls import scaled_hull
    from shipsph.cases.registry import build, load_config
    from shipsph.geometry.hydrostatics import particulars

    stl = Path(__file__).resolve().parents[2] / "shared" / "validation-data" / "hulls" / "dtmb5415_fullscale_navaltoolbox.stl"
    if not stl.is_file():
        pytest.skip(f"{stl} not found")
    keys = [f"geometry.hull={stl}", "geometry.length=5.72", "geometry.draft=0.248", "geometry.froude=0.28",
            "geometry.draft_over_dx=4", "geometry.width=0.4", "geometry.sponge_length=0.05", "geometry.depth=0.1",
            "numerics.threads=1"]
    sim = build("bow2dt", keys)
    sec = sim.section
    L, U = sim.reference["length"], sim.reference["U"]
    mesh = scaled_hull(load_config("bow2dt", keys).geometry, 0.06).mesh
    bwl = particulars(mesh, 0.248, baseline=float(mesh.bounds[0][2])).bwl
    widest = max(sec.half_breadth(xi / U, 0.0) for xi in np.linspace(0.0, L, 201))
    assert widest == pytest.approx(0.5 * bwl, rel=0.02)
    assert sec.half_breadth(0.0, 0.0) < 0.01 * bwl
    for _ in range(5):
        sim.model.step()
    assert sim.model.inside_walls() == 0


@pytest.mark.parametrize("name", ["flare2dt_h60.toml", "wavemaker_h30.toml", "flare3d_reduced.toml"])
def test_the_example_presets_load_and_check(name, tmp_path):
    from pathlib import Path

    path = Path(__file__).resolve().parents[1] / "examples" / name
    res = _check(tmp_path, str(path))
    assert res.returncode == 0, res.stderr
    assert json.loads(res.stdout)["particles"] > 10_000
