"""The towing tank: a Wigley hull fixed in a ramped stream (smoke test at a coarse resolution),
and its wave pattern by `shipsph post`."""

from __future__ import annotations

import numpy as np
import pytest

from shipsph.cases import build

COARSE = ["geometry.draft_over_dx=2", "run.progress=false", "geometry.depth=0.25", "geometry.half_width=0.3",
          "geometry.downstream=0.5", "run.t_end=0.25", "run.output_interval=0.05"]


def test_towed_wigley_starts_smoothly_without_leaks(tmp_path):
    """`shipsph run towing` (the CLI, as a user runs it), which ends with the wave report."""
    from shipsph.cli.main import main
    from shipsph.postprocess import read_table

    sim = build("towing", COARSE)
    m = sim.model
    assert m.walls.n_bodies == 2 and m.openings is not None
    assert m.wall_options.mirror_y0 == 0.0  # the far face of the thin bow reads the images' velocity
    args = ["run", "towing", "--out", str(tmp_path / "tow")]
    for item in COARSE:
        args += ["--set", item]
    assert main(args) == 0
    res = read_table(tmp_path / "tow" / "diagnostics.csv")
    n = res["n_particles"]
    assert np.all(n == n[0])  # during the ramp nothing reaches the outflow yet: no particle lost or made
    vol = res["fluid_volume"]
    assert np.max(np.abs(vol / vol[0] - 1.0)) < 0.005
    assert np.all(res["inside_hull"] == 0)
    u = res["mean_u"]
    assert np.all(np.diff(u) > 0)  # the stream accelerates as imposed
    stream = sim.model.openings.stream
    assert abs(u[-1] / stream.velocity(res["time"][-1]) - 1.0) < 0.05
    fx = res["fx_hull"]
    assert np.all(fx[1:] > 0) and fx[-1] > fx[1]  # the water pushes the hull downstream, more as it speeds up
    # so does the walls' momentum exchange, the force the dynamics applies to the water
    fxe = res["fx_hull_exchange"]
    assert np.all(fxe[1:] > 0) and fxe[-1] > fxe[1]
    assert res["max_u"].max() < 1.5 * stream.velocity(res["time"][-1])

    # the wave pattern from the saved output, with the columns through the hull masked
    from shipsph.geometry import winding_number

    waves = np.load(tmp_path / "tow" / "post" / "waves.npz")
    X, Y = np.meshgrid(waves["xs"], waves["ys"], indexing="ij")
    pts = np.stack([X.ravel(), Y.ravel(), np.full(X.size, 0.25)], axis=1)
    inside = (winding_number(pts, sim.hull) > 0.5).reshape(X.shape)
    assert inside.sum() > 10 and np.all(np.isnan(waves["eta_mean"][inside]))
    assert np.all(np.isfinite(waves["eta_mean"][~inside]))
    # the hull's pressure drag over the window beside Michell's C_w at the tank's depth and Fr
    import json
    import math

    from shipsph.diagnostics.thin_ship import michell
    from shipsph.geometry import wigley_wetted_surface
    from shipsph.geometry.offsets import wigley_offsets

    summary = json.loads((tmp_path / "tow" / "post" / "summary.json").read_text())
    g = sim.config.geometry
    theory = michell(wigley_offsets(g.length, g.beam, g.draft), [0.3], g.length,
                     wigley_wetted_surface(g.length, g.beam, g.draft), depth=0.25 * g.length,
                     wigley=(g.length, g.beam, g.draft))[0].c_w
    # (the case divides by the wetted surface of its panelled hull: 5e-5 from the formula's)
    assert summary["resistance"]["c_w_michell"] == pytest.approx(theory, rel=1e-3)
    assert summary["resistance"]["froude"] == 0.3
    assert math.isfinite(summary["resistance"]["c_pressure_mean"])
    assert math.isfinite(summary["resistance"]["c_exchange_mean"])
    # and the wave resistance of the mean cuts (a 0.25 s start-up: only that it is measured)
    assert summary["resistance"]["c_w_cuts"] >= 0.0 and len(summary["resistance"]["c_w_cuts_per_cut"]) == 3
    # beside it thin-ship theory's waves through the same cuts, the same analysis: a part of Michell's
    # C_w, as the cuts are finite (0.33 of it in this short tank, 0.80 in the validation tank)
    alike = summary["resistance"]["c_w_cuts_theory"]
    assert 0.2 * theory < alike < 1.2 * theory and len(summary["resistance"]["c_w_cuts_theory_per_cut"]) == 3
    # and its far-field waves by thin-ship theory, on the same grid (a map beside the run's)
    lin = summary["thin_ship_theory"]
    assert lin["eta_rms_theory"] > 0 and math.isfinite(lin["rms_difference_over_rms"])
    assert (tmp_path / "tow" / "post" / "elevation_linear_theory.png").is_file()
    # the report's files: the cuts and the hull profile as numbers, report.md naming them
    post = tmp_path / "tow" / "post"
    cuts = np.genfromtxt(post / "wave_cuts.csv", delimiter=",", names=True)
    assert len(cuts.dtype.names) == 7 and np.all(np.isfinite(cuts["x"]))  # x, then run and theory per cut
    prof = np.genfromtxt(post / "hull_profile.csv", delimiter=",", names=True)
    assert prof.dtype.names == ("x_over_L", "eta_g_over_U2")
    assert prof["x_over_L"].min() >= -0.05 and prof["x_over_L"].max() <= 1.05 and prof.size > 10
    report = (post / "report.md").read_text()
    assert "Wigley (formula) at Fr = 0.3" in report and "T/dx = 2" in report
    assert f"{summary['resistance']['c_w_michell']:.3g}" in report and "`hull_profile.csv`" in report
    assert f"momentum exchange with the water, F_x / (rho U^2 S / 2) | {summary['resistance']['c_exchange_mean']:.3g}" in report
    # the start-up transient the case's ramp leaves (too short a run for its period's mean)
    ref = json.loads((tmp_path / "tow" / "reference.json").read_text())
    transient = ref["startup_transient"]
    assert transient["ramp_time"] == pytest.approx(g.ramp_time * g.length / stream.speed)
    assert 0.0 < transient["excitation"] < 1.0 and transient["period"] > 0.0
    assert f"period {transient['period'] * stream.speed / g.length:.3g} L/U" in report
    # `shipsph post` over another window rewrites the report with it, and the run's cost context
    status = json.loads((tmp_path / "tow" / "status.json").read_text())
    assert status["threads"] >= 1 and status["ranks"] == 1
    assert main(["post", str(tmp_path / "tow"), "--window", "0"]) == 0  # every snapshot
    window = json.loads((post / "summary.json").read_text())["window"]
    assert window[0] < summary["window"][0]
    again = (post / "report.md").read_text()
    assert f"time mean over t = {window[0]:.3g}-{window[1]:.3g} s" in again
    assert f"on {status['threads']} thread(s)" in again


def test_an_stl_hull_runs_end_to_end_with_its_report(tmp_path):
    """DTMB 5415 (the shared closed STL, scaled to the 5.72 m model, T = 6.15 m / 24.824 above the
    file's baseline z = 0, not the sonar dome's tip) at Fr = 0.28, a few steps at T/dx = 2: `shipsph run` writes the whole report, with the hull named, its offsets sampled from
    the mesh for thin-ship theory, and every number finite."""
    import json
    import math
    from pathlib import Path

    from shipsph.cli.main import main

    stl = Path(__file__).resolve().parents[2] / "shared" / "validation-data" / "hulls" / "dtmb5415_fullscale_navaltoolbox.stl"
    if not stl.is_file():
        pytest.skip(f"{stl} not found")
    args = ["run", "towing", "--out", str(tmp_path / "dtmb")]
    for item in [f"geometry.hull={stl}", "geometry.length=5.72", "geometry.draft=0.2477", "geometry.baseline=origin",
                 "geometry.froude=0.28",
                 "geometry.draft_over_dx=2", "geometry.depth=0.25", "geometry.half_width=0.3", "geometry.downstream=0.5",
                 "run.t_end=0.05", "run.output_interval=0.025", "run.progress=false", "startup.pack_iterations=0"]:
        args += ["--set", item]
    assert main(args) == 0
    post = tmp_path / "dtmb" / "post"
    for name in ("report.md", "summary.json", "elevation.png", "elevation_linear_theory.png", "wave_cuts.png",
                 "wave_cuts.csv", "hull_profile.png", "hull_profile.csv", "time_series.png", "transverse_cut.png"):
        assert (post / name).is_file(), name
    summary = json.loads((post / "summary.json").read_text())
    res = summary["resistance"]
    # Michell for the 5415 at Fr = 0.28 at the depth 0.25 L: 2.71e-3 (deep water 2.69e-3; `shipsph theory
    # michell --baseline origin`); 1.29e-3 before its draft was measured from the baseline, not the dome
    assert 2.4e-3 < res["c_w_michell"] < 3.0e-3
    assert math.isfinite(res["c_pressure_mean"]) and res["c_w_cuts"] >= 0.0
    assert summary["hull_profile"]["points"] > 20
    report = (post / "report.md").read_text()
    assert "dtmb5415_fullscale_navaltoolbox.stl at Fr = 0.28" in report
    # the file's bow is at +x (x from the aft perpendicular): found and turned to face the stream
    assert "bow at +x" in report and "turned 180 degrees about z" in report and "above the origin" in report


def test_steadiness_reads_the_drag_halves_and_the_water_against_the_particle_count():
    """The ship report's steadiness (issue 17: C_T within 5 % over the last L/U, the volume within
    0.5 %): the drag's two half-window means, and each volume's largest deviation from its
    window mean; rows outside the window do not count."""
    from shipsph.postprocess import steadiness

    t = np.linspace(0.0, 2.0, 21)
    table = {"time": t, "c_total": np.where(t < 1.5, 0.004, 0.003),
             "water_volume": np.full(t.size, 1.0), "fluid_volume": 1.0 + 0.008 * (np.arange(t.size) % 2)}
    table["water_volume"][:5] = 0.9  # the start, outside the window
    sel = t >= 1.0 - 1e-12
    s = steadiness(table, sel)
    assert s["c_pressure_halves"] == pytest.approx([(5 * 0.004 + 0.003) / 6, 0.003])  # rows 1.0-1.5 s, 1.6-2.0 s
    assert s["c_pressure_halves_differ"] == pytest.approx(abs(s["c_pressure_halves"][0] - s["c_pressure_halves"][1])
                                                          / np.mean(table["c_total"][sel]))
    assert s["water_volume_swing"] == 0.0
    assert s["fluid_volume_swing"] == pytest.approx(0.008 * 6 / 11 / (1 + 0.008 * 5 / 11))
    assert s["c_pressure_range"] == pytest.approx(0.001 / np.mean(table["c_total"][sel]))


def test_steadiness_averages_out_the_start_up_transient():
    """With the towing case's start-up transient (period, ramp): the drag's mean over the last
    whole period, and the steady value fitted under the decaying oscillation from 1 L/U after
    the ramp on, both near the steady drag where the window's plain mean is not."""
    from shipsph.postprocess import steadiness

    period, ramp, l_over_u = 3.17, 0.53, 1.064
    t = np.linspace(0.0, 5.32, 51)
    c = np.where(t > ramp, 0.005 + 0.004 / np.sqrt(np.maximum(t, 1e-3)) * np.cos(2 * np.pi * t / period), 0.0)
    table = {"time": t, "c_total": c}
    sel = t >= 5.32 - l_over_u - 1e-12
    s = steadiness(table, sel, {"period": period, "ramp_time": ramp}, l_over_u)
    assert s["last_period_window"] == pytest.approx([t[t >= 5.32 - period - 1e-12][0], 5.32])
    assert s["c_pressure_last_period"] == pytest.approx(0.005, rel=0.05)
    fit = s["c_pressure_steady_fit"]
    assert fit["window"][0] == pytest.approx(t[t >= ramp + l_over_u][0])
    assert fit["steady"] == pytest.approx(0.005, rel=1e-6)
    assert abs(np.mean(c[sel]) - 0.005) > 0.1 * 0.005  # what the last L/U alone reads
    assert "c_pressure_steady_fit" not in steadiness(table, sel, {"period": period, "ramp_time": 3.0}, l_over_u)
    short = t <= 3.2 + 1e-12  # 3 L/U: its last period would start at 0.03 s, in the start-up
    s = steadiness({"time": t[short], "c_total": c[short]}, sel[short], {"period": period, "ramp_time": ramp}, l_over_u)
    assert "c_pressure_last_period" not in s and "c_pressure_steady_fit" not in s
