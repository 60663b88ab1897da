"""``report.md``: a ship run's wave report in one page, written by ``shipsph run`` after ``post``.

What a naval architect reads first: the hull, the speed and the resolution, what the run cost,
the resistance three ways (the hull's pressure drag, C_w from the wave cuts, Michell's C_w),
the waves against thin-ship theory, the run's own checks (water inside the hull, the fluid
volume), and which file holds what. Every number comes from the run folder: ``case.toml``,
``status.json``, ``diagnostics.csv`` and ``post/summary.json``.
"""

from __future__ import annotations

import json
import platform
from pathlib import Path

import numpy as np

from shipsph.cases import load_config
from shipsph.files import write_text_atomic
from shipsph.postprocess import read_table

FILES = (
    ("elevation.png", "top view of the mean wave elevation over the window"),
    ("elevation_linear_theory.png", "thin-ship theory's far-field waves on the same grid"),
    ("wave_cuts.png", "longitudinal cuts, the run's mean with its RMS band and the theory's"),
    ("wave_cuts.csv", "the cuts as numbers (x [m], eta [m] per cut, run and theory)"),
    ("hull_profile.png", "the wave profile along the hull's outer side"),
    ("hull_profile.csv", "the same, x / L from the bow and eta g / U^2"),
    ("time_series.png", "the diagnostics against time: hull forces, C_T, volume, max|u|"),
    ("transverse_cut.png", "a slab of particles at x = const coloured by |vorticity|"),
    ("waves.npz", "the eta grid, its time mean and RMS (numpy)"),
    ("summary.json", "every number of this report"),
)


def cpu_name() -> str:
    """The CPU's model name (/proc/cpuinfo on Linux), else what platform knows."""
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown CPU"


def _cost(status: dict, threads: int | None, ranks: int) -> str:
    """The run's wall time and what it ran on (threads None: a run from before status.json
    recorded them); a resumed run's clock starts at its resume."""
    on = f"{threads} thread(s)" if threads else "threads not recorded"
    first = int(status.get("first_step") or 0)
    part = f" for steps {first}-{status['step']} (resumed: the earlier steps' time is not counted)" if first else ""
    return f"{float(status['wall_seconds']):.0f} s wall{part} on {on}{f' x {ranks} ranks' if ranks > 1 else ''}"


def _transient_lines(transient: dict | None, steady: dict, l_over_u: float) -> list[str]:
    """The start-up transient the ramp left (diagnostics.startup_transient) and the drag's mean
    over its last whole period."""
    if not transient:
        return []
    text = (f"Start-up transient: the wave that travels with the hull (group velocity U) makes the drag "
            f"oscillate with period {transient['period'] / l_over_u:.3g} L/U; the ramp over "
            f"{transient['ramp_time'] / l_over_u:.3g} L/U leaves {transient['excitation']:.2f} of an impulsive "
            "start's amplitude")
    if "c_pressure_last_period" in steady:
        t0, t1 = steady["last_period_window"]
        text += f". Over the last whole period (t = {t0:.3g}-{t1:.3g} s) C_T = {steady['c_pressure_last_period']:.3g}"
    fit = steady.get("c_pressure_steady_fit")
    if fit:
        text += (f"; fitted under the decaying oscillation (t = {fit['window'][0]:.3g}-{fit['window'][1]:.3g} s), "
                 f"the steady C_T is {fit['steady']:.3g}, the oscillation +-{fit['amplitude_end']:.2g} at the end")
    fit = steady.get("c_exchange_steady_fit")
    if fit:
        text += (f". The momentum exchange's drag over the last period is {steady['c_exchange_last_period']:.3g}, "
                 f"fitted steady {fit['steady']:.3g}")
    return [text + ".", ""]


def _fmt(v, digits: int = 3) -> str:
    return "-" if v is None else f"{v:.{digits}g}"


def write_report(run_dir, summary: dict, threads: int | None, ranks: int = 1) -> Path:
    """Write RUN_DIR/post/report.md from the run folder and ``post``'s ``summary``; returns its path."""
    run_dir = Path(run_dir)
    cfg = load_config(str(run_dir / "case.toml"))
    g = cfg.geometry
    status = json.loads((run_dir / "status.json").read_text())
    ref = json.loads((run_dir / "reference.json").read_text())
    table = read_table(run_dir / "diagnostics.csv")
    res = summary.get("resistance", {})
    lin = summary.get("thin_ship_theory", {})
    length, speed = float(ref["length"]), float(ref["U"])
    dx = float(summary["dx"])
    hull = "Wigley (formula)" if g.hull == "wigley" else Path(g.hull).name
    volume_key = "water_volume" if "water_volume" in table else "fluid_volume"  # runs before water_volume
    volume_label = "Water volume between the open ends" if volume_key == "water_volume" else "Fluid particles' volume"
    vol = table.get(volume_key)
    volume = f"{100 * (vol[-1] / vol[0] - 1):+.2f} % over the run" if vol is not None and vol.size else "-"
    steady = summary.get("steadiness", {})
    if "water_volume_swing" in steady:
        volume += f", within {100 * steady['water_volume_swing']:.2f} % of its mean over the averaging window"
    halves = steady.get("c_pressure_halves")
    inside = int(np.max(table["inside_hull"])) if "inside_hull" in table else None
    cuts = res.get("c_w_cuts_per_cut") or []
    cut_text = ", ".join(f"{c:.3g}" for c in cuts)
    ys = ", ".join(f"{y / length:.2g}" for y in res.get("cuts_y", []))
    lines = [
        f"# {cfg.case}: {hull} at Fr = {g.froude}",
        "",
        "| | |",
        "|---|---|",
        f"| hull | {hull}, L = {length:.4g} m, draft T = {g.draft:.4g} m above the {g.baseline} |",
        *(f"| hull mesh | {note} |" for note in ref.get("hull_notes", [])),
        f"| speed | Fr = {g.froude}, U = {speed:.4g} m/s; tank depth {float(ref['z_still']):.4g} m |",
        f"| resolution | T/dx = {g.draft_over_dx}, dx = {dx:.4g} m (L/dx = {length / dx:.0f})"
        f"{', layered (geometry.layered)' if g.layered else ''} |",
        f"| particles | {int(table['n_particles'][0]) if 'n_particles' in table else '-'} at the start, "
        f"{status.get('n_particles', '-')} at the end |",
        f"| simulated | {float(status['time']):.4g} s = {float(status['time']) * speed / length:.3g} L/U, "
        f"{status['step']} steps |",
        f"| cost | {_cost(status, threads, ranks)}, "
        f"{cpu_name()} |",
        "",
        f"## Resistance, time mean over t = {summary['window'][0]:.3g}-{summary['window'][1]:.3g} s",
        "",
        "| measure | C |",
        "|---|---|",
        f"| hull pressure drag C_T = F_x / (rho U^2 S / 2) | {_fmt(res.get('c_pressure_mean'))} |",
        *([f"| the walls' momentum exchange with the water, F_x / (rho U^2 S / 2) | {_fmt(res['c_exchange_mean'])} |"]
          if res.get("c_exchange_mean") is not None else []),
        f"| wave resistance C_w from the cuts (y/L = {ys}) | {_fmt(res.get('c_w_cuts'))} (per cut {cut_text or '-'}) |",
        f"| Michell's C_w (thin-ship theory, the tank's depth) | {_fmt(res.get('c_w_michell'))} |",
        f"| thin-ship theory's waves through the same cuts (the cuts' reference) | {_fmt(res.get('c_w_cuts_theory'))} |",
        "",
        *([f"Steadiness: the pressure drag over the window's two halves is {halves[0]:.3g} and {halves[1]:.3g} "
           f"({100 * steady['c_pressure_halves_differ']:.0f} % apart), its range over the window "
           f"{100 * steady['c_pressure_range']:.0f} % of the mean.", ""] if halves else []),
        *_transient_lines(summary.get("startup_transient"), steady, length / speed),
        "The SPH walls are free-slip: the pressure drag is wave resistance plus the wake's pressure",
        "drag, no friction. The cuts measure the energy the waves carry away (Eggers/Sharma);",
        "directions up to the grid's resolution are counted. The pressure drag integrates the",
        "particles' Shepard pressure over the hull; the momentum exchange is the force the walls'",
        "terms apply to the water, whose power balances the waves' and the scheme's dissipation",
        "(validation/power_budget.py); it holds the walls' impedance, a numerical drag the Shepard",
        "pressure does not see.",
        "",
        "## Waves",
        "",
        f"- Wave RMS behind the stern ({lin.get('region', '-')}): {_fmt(lin.get('eta_rms_run'))} m in the run, "
        f"{_fmt(lin.get('eta_rms_theory'))} m by thin-ship theory; RMS difference {_fmt(lin.get('rms_difference_over_rms'))}"
        " of the theory's.",
        f"- Largest eta g / U^2 on the hull's side: {_fmt(summary.get('hull_profile', {}).get('max_eta_g_over_U2'))}.",
        "",
        "## Checks",
        "",
        f"- Particles inside the hull, most at any output: {inside if inside is not None else '-'}.",
        f"- {volume_label}: {volume}.",
        f"- Clamp events (particles put back out of a wall): {status.get('last_row', {}).get('clamp_events', '-')}.",
        "",
        "## Files in this folder",
        "",
    ]
    post_dir = run_dir / "post"
    lines += [f"- `{name}`: {what}" for name, what in FILES if (post_dir / name).is_file()]
    path = post_dir / "report.md"
    write_text_atomic(path, "\n".join(lines) + "\n")
    return path


BREAKING_FILES = (
    ("breaking.png", "2D+t snapshots (seed Fig. 6): free surface blue, the top layers' trackers red and orange"),
    ("breaking.csv", "the breaking state at every snapshot: overturned, jet tip, gap, jet height, cavity, wave peak"),
    ("flare_cuts.png", "transverse cuts along the flare (seed Figs. 7, 10): free surface, the top inflow layers' trackers"),
    ("flare_cuts.csv", "the breaking state of every cut, with the 2D+t time (x - 5H)/U of its station"),
    ("hull_profile.csv", "2D+t: the wave on the hull at each station"),
    ("elevation.png", "top view of the mean elevation (3D; seed Fig. 9)"),
    ("transverse_cut.png", "a slab of particles at x = const coloured by |vorticity| (3D)"),
    ("time_series.png", "the diagnostics against time"),
    ("summary.json", "every number of this report"),
)


def write_breaking_report(run_dir, summary: dict, threads: int | None, ranks: int = 1) -> Path:
    """RUN_DIR/post/report.md of a breaking case (flare2dt, bow2dt, flare3d): the case, its
    resolution and cost, whether and where the bow wave overturned, the plunging jet against the
    seed's 0.5 H and against the resolution rule dx < H_pj/20 (seed eq. 12), the checks."""
    run_dir = Path(run_dir)
    cfg = load_config(str(run_dir / "case.toml"))
    status = json.loads((run_dir / "status.json").read_text())
    ref = json.loads((run_dir / "reference.json").read_text())
    table = read_table(run_dir / "diagnostics.csv")
    H, dx, tu = float(ref["H"]), float(ref["dx"]), float(ref["time_unit"])
    t = float(status["time"])
    three_d = "cut_time_sqrt_H_over_g" in summary
    hpj = summary.get("plunging_jet_height_m")
    hpj = None if hpj is None or not np.isfinite(hpj) else float(hpj)
    closure = summary.get("closure_time_sqrt_H_over_g")
    over = bool(summary.get("overturning"))
    if not over:
        verdict = ("does not overturn: it steepens and runs up the body without a plunging jet"
                   + (f" in any cut along the flare at t = {summary['cut_time_sqrt_H_over_g']:.1f} sqrt(H/g)" if three_d
                      else ""))
    elif three_d:
        verdict = (f"overturns from x = {summary['overturning_station_over_H']:.1f} H on "
                   f"({summary['stations_overturned']} cuts overturned)")
    else:
        verdict = f"overturns at t = {summary['overturning_time_sqrt_H_over_g']:.2f} sqrt(H/g)"
    vol = table.get("fluid_volume")
    lines = [
        f"# {cfg.case}: breaking report",
        "",
        "| | |",
        "|---|---|",
        f"| case | {cfg.case}, H = {H:.4g} m (the reference length), Fr_H = {ref.get('froude_h', '-')} |",
        f"| resolution | H/dx = {H / dx:.0f}, dx = {dx:.4g} m |",
        f"| particles | {int(table['n_particles'][0]) if 'n_particles' in table else '-'} at the start, "
        f"{status.get('n_particles', '-')} at the end |",
        f"| simulated | {t:.4g} s = {t / tu:.3g} sqrt(H/g), {status['step']} steps |",
        f"| cost | {_cost(status, threads, ranks)}, "
        f"{cpu_name()} |",
        "",
        "## Breaking",
        "",
        f"- The bow wave {verdict}.",
        f"- Plunging-jet height H_pj: {_fmt(hpj / H if hpj else None)} H (the seed: about "
        f"{summary.get('seed_plunging_jet_height_over_H') or 0.5} H).",
        f"- Closure (the jet meets the water below it) at t = {_fmt(closure if closure is not None and np.isfinite(closure) else None)} "
        "sqrt(H/g)" + (" as the 2D+t counts it, (x - 5H)/U" if three_d else "") + ".",
        f"- The wave's highest crest: {_fmt(summary.get('peak_z_max_over_H'))} H." if three_d else
        "- Snapshots: `breaking.png` at the start, " + ("the first overturning, the measured jet, closure and "
                                                        if over else "") + "the end.",
        (f"- Resolution rule (seed eq. 12, dx < H_pj/20): {hpj / dx:.1f} particles across the jet"
         f"{'' if hpj / dx >= 20 else ' (too few: the jet is under-resolved)'}." if hpj else
         "- Resolution rule (seed eq. 12): no jet to count particles across; `shipsph check CASE --breaking` "
         "estimates the dx a breaking run needs."),
        "",
        "## Checks",
        "",
        f"- Particles inside walls at the end: {status.get('last_row', {}).get('inside_walls', '-')}; clamp events "
        f"(particles put back out of a wall) {status.get('last_row', {}).get('clamp_events', '-')}.",
    ]
    if vol is not None and vol.size and "volume_in" in table:
        budget = vol[0] + table["volume_in"][-1] - table["volume_out"][-1]
        lines.append(f"- Fluid volume {vol[-1]:.4g} m^3 against {budget:.4g} m^3 from the start and the buffers' "
                     f"fluxes ({100 * (vol[-1] / budget - 1):+.2f} %).")
    lines += ["", "## Files in this folder", ""]
    post_dir = run_dir / "post"
    lines += [f"- `{name}`: {what}" for name, what in BREAKING_FILES if (post_dir / name).is_file()]
    path = post_dir / "report.md"
    write_text_atomic(path, "\n".join(lines) + "\n")
    return path
