"""``shipsph post RUN_DIR``: diagnostics and figures recomputed from a run's saved output.

The run folder holds everything needed: ``case.toml`` rebuilds the case (walls, buffers,
grid), each snapshot refills its particles, ``diagnostics.csv`` gives the time series and
``reference.json`` the case's theoretical values. Written to RUN_DIR/post/:

    waves.npz             the eta grid (xs, ys), its time mean and RMS over the window
    elevation.png         top view of the mean eta (3D) or the mean profile eta(x) (2D)
    wave_cuts.png, .csv   longitudinal cuts at the requested y (3D) with their RMS band (and
                          the linear theory's cuts where there is one)
    hull_profile.png, .csv  (ships) the mean wave profile along the hull's outer side,
                          eta g / U^2 against x / L from the bow
    time_series.png       the diagnostics columns against time
    transverse_cut.png    (3D) the particles of a slab x = const coloured by |vorticity|
    summary.json          the window, and the measured wavelength / Kelvin angle against
                          theory where the case has a reference; for ships the resistance:
                          pressure drag, C_w from the cuts, Michell's C_w
    report.md             (ships, written by ``shipsph run``) ``shipsph.report``
"""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path

import numpy as np

from shipsph.cases import build, load_config
from shipsph.config import ConfigError, apply_overrides
from shipsph.diagnostics import elevation, free_surface, vorticity
from shipsph.diagnostics.linear_waves import patch_elevation
from shipsph.diagnostics.breaking import breaking_history
from shipsph.diagnostics.startup_transient import steady_fit
from shipsph.diagnostics.surface import free_surface_mesh
from shipsph.diagnostics.cut_resistance import cut_resistance
from shipsph.diagnostics.thin_ship import G, RHO, michell, wave_elevation
from shipsph.diagnostics.wavemaker import height_at_source, wave_height
from shipsph.diagnostics.waves import WaveField, cusp_angle, wave_cut, wavelength
from shipsph.files import write_text_atomic
from shipsph.geometry import winding_number
from shipsph.geometry.offsets import hull_offsets, wigley_offsets
from shipsph.io import SeriesIndex, atomic_path, read_vtkhdf, read_vtu, write_vtkhdf_polydata
from shipsph.io.figures import (plot_breaking_snapshots, plot_elevation_map, plot_time_series, plot_transverse_cut,
                                plot_wave_cuts)
from shipsph.particles import FLUID, owned


def snapshots(run_dir: Path) -> list[tuple[Path, float]]:
    """(file, time) of the run's particle snapshots, in time order."""
    for index in ("particles.vtkhdf.series", "particles.pvd"):
        path = run_dir / index
        if path.is_file():
            break
    else:
        raise ConfigError(f"{run_dir}: no particle snapshots (particles.vtkhdf.series or particles.pvd).")
    if path.suffix == ".series":
        files = [(run_dir / f["name"], float(f["time"])) for f in json.loads(path.read_text())["files"]]
    else:
        import xml.etree.ElementTree as ET

        files = [(run_dir / d.get("file"), float(d.get("timestep"))) for d in ET.parse(path).iter("DataSet")]
    return sorted(files, key=lambda f: f[1])


def read_snapshot(path: Path) -> tuple[np.ndarray, dict]:
    """(points (n, 3), point data) of a snapshot file (VTKHDF or VTU)."""
    if path.suffix == ".vtu":
        points, data, _, _ = read_vtu(path)
    else:
        points, data, _ = read_vtkhdf(path)
    return points, data


def load_snapshot(model, path: Path, time: float) -> tuple[dict, np.ndarray]:
    """Replace the model's particles with those of a snapshot file; returns its point data and
    the row of the file each particle of the store came from (for fields the model does not hold)."""
    points, data = read_snapshot(path)
    st = model.store
    st.n = 0
    vel = data["velocity"]
    rows = []
    for kind in np.unique(data["kind"]):
        sel = np.flatnonzero(data["kind"] == kind)
        st.add(points[sel], vel[sel], data["density"][sel], data["mass"][sel], kind=int(kind),
               gid=data["global_id"][sel])
        rows.append(sel)
    model.time = time
    model.drop_ghosts()
    return data, np.concatenate(rows) if rows else np.zeros(0, dtype=np.int64)


def load_checkpoint(run_dir, index: int = -1, overrides=()):
    """The run's case rebuilt from its case.toml (and ``overrides``, KEY=VALUE) with the state of
    one of its checkpoints (``index`` into them, oldest first; -1: the newest): (Simulation,
    checkpoint path), for measures the snapshots do not hold (wall pressures, the wall terms).
    A run written before a key existed takes its case's default today: pass the old behaviour
    as an override (numerics.wall_impedance=element for towing runs before session 23)."""
    from shipsph.io.checkpoint import read_checkpoint
    from shipsph.simulation.restart import restore_model

    run_dir = Path(run_dir)
    found = sorted((run_dir / "checkpoints").glob("checkpoint_*.h5"))
    if not found:
        raise ConfigError(f"{run_dir}: no checkpoints/checkpoint_*.h5 to load.")
    path = found[index]
    sim = build(str(run_dir / "case.toml"), list(overrides))
    arrays, attrs = read_checkpoint(path)
    restore_model(sim.model, arrays, attrs, str(path))
    return sim, path


def read_table(path: Path) -> dict[str, np.ndarray]:
    with path.open() as fh:
        rows = list(csv.DictReader(fh))
    return {k: np.array([float(r[k]) if r[k] not in ("", "nan") else math.nan for r in rows]) for k in rows[0]} if rows else {}


def _grid(model, dx: float):
    """Columns (xs, ys) over the fluid region at spacing dx (2D: ys = [0])."""
    ob = model.openings
    own = owned(model.store.kinds)
    x = model.store["x"][own]
    x0, x1 = (ob.x_in, ob.x_out) if ob is not None else (x.min() - 0.5 * dx, x.max() + 0.5 * dx)
    xs = np.arange(x0 + 0.5 * dx, x1, dx)
    if model.scheme.dim == 2:
        return xs, np.zeros(1)
    y = model.store["y"][own]
    return xs, np.arange(y.min(), y.max() + 0.25 * dx, dx)


def _patch_measures(xs, ys, mean, ref: dict, window: tuple[float, float], dim: int) -> tuple[dict, tuple]:
    """The Kelvin-case measures of a mean elevation field: the wavelength along the track in
    ``window`` and, in 3D, the cusp-line half-angle (METHOD 9.5); with the fitted cusp line's
    points (x, y) for the map (empty in 2D)."""
    lam, xp = float(ref["wavelength"]), float(ref["x_patch"])
    measured, waves = wavelength(xs, wave_cut(xs, ys, mean, float(ys[0])), *window)
    out = {"wavelength_theory": lam, "wavelength_measured": measured, "waves_measured": waves,
           "wavelength_error": measured / lam - 1.0 if waves else math.nan, "wavelength_window_x": list(window),
           "trough": float(np.nanmin(mean)), "crest_behind": float(np.nanmax(mean[xs > xp]))}
    line = ()
    if dim == 3 and "kelvin_half_angle_deg" in ref:
        angle, xa, ya = cusp_angle(xs, ys, mean, xp, 0.0, xp + 1.0 * lam, window[1], y_min=0.25 * lam,
                                   envelope=0.5 * lam)
        out.update(cusp_angle_deg=angle, cusp_angle_theory_deg=float(ref["kelvin_half_angle_deg"]))
        line = (xa, ya)
    return out, line


def is_ship(sim) -> bool:
    """A 3D case with a hull and a Froude number: post adds thin-ship theory, the cuts' C_w and the
    hull profile, and ``shipsph run`` ends with the report."""
    return getattr(sim, "hull", None) is not None and "froude" in sim.reference and sim.model.scheme.dim == 3


def is_breaking(sim) -> bool:
    """A breaking case: a 2D+t plane (``sim.breaking``) or the 3D flare's cuts (``sim.cuts``)."""
    return getattr(sim, "breaking", None) is not None or getattr(sim, "cuts", None) is not None


def _ship_offsets(cfg, hull, ref: dict, z_still: float):
    """The hull's offsets in the run's frame (waterline at z = 0) and, for the Wigley, (L, B, T)
    for thin-ship theory's closed form (None for a mesh, whose offsets are sampled)."""
    lo, hi = hull.bounds
    g = cfg.geometry
    exact = (float(ref["length"]), g.beam, g.draft) if g.hull == "wigley" else None
    if exact:
        return wigley_offsets(*exact).shifted(0.5 * (float(lo[0]) + float(hi[0]))), exact
    return hull_offsets(hull.translated([0.0, 0.0, -z_still])), None


def _thin_ship_theory(offsets, exact, hull, xs, ys, mean, inside, ref: dict, z_still: float):
    """Thin-ship theory for a ship run: its far-field waves on the run's grid (``thin_ship.
    wave_elevation``, the waves the grid can hold), how far the run's mean field is from them
    behind the stern (half a transverse wavelength on), where that form is exact, and Michell's
    C_w at the run's Froude number and the tank's depth. The Wigley by its formula, any other
    hull by its offsets."""
    lo, hi = hull.bounds
    x_c = 0.5 * (float(lo[0]) + float(hi[0]))
    length = float(ref["length"])
    theory = wave_elevation(offsets, xs, ys, speed=float(ref["U"]), x_centre=x_c, depth=z_still)
    theory[inside] = np.nan
    behind = xs > float(hi[0]) + 0.5 * float(ref["transverse_wavelength"])
    diff = (mean - theory)[behind]
    lin = {"region": "x > stern + lambda/2", "eta_rms_run": float(np.sqrt(np.nanmean(mean[behind] ** 2))),
           "eta_rms_theory": float(np.sqrt(np.nanmean(theory[behind] ** 2))),
           "rms_difference_over_rms": float(np.sqrt(np.nanmean(diff**2) / np.nanmean(theory[behind] ** 2)))}
    c_w = michell(offsets, [float(ref["froude"])], length, 2.0 * float(ref["wetted_surface_half"]), depth=z_still,
                  wigley=exact)[0].c_w
    return theory, lin, c_w


def _cuts_resistance(xs, cuts_y, cuts, ref: dict, hull) -> dict:
    """C_w from the run's mean longitudinal cuts (``cut_resistance``, Sharma's tail correction
    on), the full hull's, on the wetted surface at rest; the cuts taken over the x range where
    every one of them has water."""
    etas = np.array([eta for _, _, eta, _ in cuts])
    ok = np.all(np.isfinite(etas), axis=0)
    first, last = int(np.argmax(ok)), len(ok) - int(np.argmax(ok[::-1]))
    if not ok[first:last].all() or last - first < 8:
        return {"c_w_cuts": None, "c_w_cuts_note": "a cut has no water over part of its length"}
    lo, hi = hull.bounds
    speed, surface = float(ref["U"]), 2.0 * float(ref["wetted_surface_half"])
    res = cut_resistance(xs[first:last], cuts_y, etas[:, first:last], speed=speed, x_centre=0.5 * (float(lo[0]) + float(hi[0])),
                         depth=float(ref.get("z_still", math.inf)))
    scale = 0.5 * RHO * speed**2 * surface  # C_w does not depend on rho: R_w is computed with RHO too
    return {"c_w_cuts": res.r_w / scale, "c_w_cuts_per_cut": [r / scale for r in res.per_cut],
            "cuts_y": [float(y) for y in cuts_y], "cuts_theta_max_deg": res.theta_max_deg}


def hull_profile(xs, ys, mean, offsets, x_bow: float, length: float, speed: float, distance: float,
                 g: float = G):
    """The wave profile along the hull's outer side: the mean elevation at ``distance`` (one
    particle spacing) outside the waterline y = f(x, 0) of the hull's ``offsets`` (linear in y
    between the grid rows), at every grid column along the hull, as (x - x_bow) / L and
    eta g / U^2. A fixed distance keeps the samples off the wall's own kernel layer and the
    profile free of the steps that the nearest grid point would give."""
    ys = np.asarray(ys, dtype=float)
    along = (xs > offsets.x[0]) & (xs < offsets.x[-1])
    y = np.interp(xs[along], offsets.x, offsets.f[:, -1]) + distance
    j = np.clip(np.searchsorted(ys, y) - 1, 0, ys.size - 2)
    w = (y - ys[j]) / (ys[j + 1] - ys[j])
    rows = np.flatnonzero(along)
    eta = (1.0 - w) * mean[rows, j] + w * mean[rows, j + 1]
    ok = np.isfinite(eta) & (y <= ys[-1])
    return np.column_stack([(xs[rows][ok] - x_bow) / length, eta[ok] * g / speed**2])


def _breaking_measures(sim, files, ref: dict, out: Path) -> dict:
    """A 2D+t run's breaking (``diagnostics.breaking``) from every snapshot: the history, its
    measures over the case's H (flare2dt: the depth; bow2dt: the draft) and sqrt(H/g),
    ``breaking.csv`` and ``breaking.png`` (seed Fig. 6: free
    surface in blue, the top layers' trackers in red and orange, at the first overturning, the
    largest jet, closure and the end)."""
    H, tu = float(ref["H"]), float(ref["time_unit"])
    trackers = [np.asarray(ids, dtype=np.int64) for ids in ref.get("trackers", [])]  # per layer, the top first
    times, states = [], []
    for path, t in files:
        points, _ = read_snapshot(path)
        states.append(sim.breaking(t, points[:, 0], points[:, 2]))
        times.append(t)
    hist = breaking_history(times, states)
    rows = [[t / tu, float(s.overturned), s.tip_x / H, s.tip_z / H, s.gap / H, s.jet_height / H,
             s.cavity_area / H**2, s.peak_x / H, s.peak_z / H] for t, s in zip(times, states)]
    _write_csv(out / "breaking.csv", ["t_sqrt_g_over_H", "overturned", "tip_y_over_H", "tip_z_over_H", "gap_over_H",
                                      "jet_height_over_H", "cavity_area_over_H2", "peak_y_over_H", "peak_z_over_H"],
               np.array(rows).T)
    picks = {0: "start"}
    if hist.overturning:
        picks[times.index(hist.overturning_time)] = "first overturning"
        at = next(i for i, s in enumerate(states) if s.overturned and s.tip_x == hist.tip_x and s.tip_z == hist.tip_z)
        picks[at] = f"H_pj = {hist.plunging_jet_height / H:.2f} H measured"
        if math.isfinite(hist.closure_time):
            picks[times.index(hist.closure_time)] = "closure"
    picks.setdefault(len(files) - 1, "end")
    panels = []
    for i in sorted(picks):
        path, t = files[i]
        load_snapshot(sim.model, path, t)
        surface, _, _ = free_surface(sim.model)  # reorders the store: read it after
        st = sim.model.store
        gid = st.ids
        mark = np.zeros(gid.size, dtype=np.int8)
        for layer, ids in enumerate(trackers, start=1):
            mark[np.isin(gid, ids)] = layer
        ys, zs = sim.section.outline(t)
        panels.append({"x": st["x"] / H, "z": st["z"] / H, "surface": surface, "trackers": mark,
                       "wall": (ys / H, zs / H),
                       "label": f"{picks[i]}: t = {t / tu:.2f} sqrt(H/g), {sim.section.station_label(t)}"})
    top = max(float(np.max(p["z"])) for p in panels)
    x_hi = hist.tip_x / H + 4.0 if hist.overturning else None  # the jet and a few H beyond it
    plot_breaking_snapshots(panels, out / "breaking.png", f"{ref.get('case', '2D+t')}: 2D+t snapshots (H = {H:g} m)",
                            xlim=(0.0, x_hi), ylim=(0.0, 1.1 * top))
    return {"overturning": hist.overturning, "H_m": H,
            "plunging_jet_height_m": hist.plunging_jet_height,
            "overturning_time_sqrt_H_over_g": hist.overturning_time / tu,
            "plunging_jet_height_over_H": hist.plunging_jet_height / H,
            "closure_time_sqrt_H_over_g": hist.closure_time / tu,
            "jet_tip_where_measured_over_H": [hist.tip_x / H, hist.tip_z / H],
            "largest_gap_under_the_jet_over_H": hist.largest_gap / H,
            "seed_plunging_jet_height_over_H": ref.get("seed_plunging_jet_height_over_H")}


def _cut_measures(sim, files, ref: dict, out: Path) -> dict:
    """A flare3d run's breaking in transverse cuts (``FlareCuts``) of the snapshot nearest
    ``cut_time``: each station's state, the history along x (the steady flow's cut at x is the
    2D+t plane at t = (x - 5H)/U), ``flare_cuts.csv`` with that 2D+t time beside each station,
    and ``flare_cuts.png`` (seed Figs. 7 and 10: free surface in blue, the top inflow layers'
    trackers in red and orange)."""
    cuts, model = sim.cuts, sim.model
    H, tu, U = float(ref["H"]), float(ref["time_unit"]), float(ref["U"])
    path, t = min(files, key=lambda f: abs(f[1] - float(ref["cut_time"])))
    load_snapshot(model, path, t)
    surface, _, _ = free_surface(model)  # reorders the store: read it after
    st = model.store
    states = [cuts.measure(st, x) for x in cuts.stations]
    hist = breaking_history(cuts.stations, states)
    t2dt = cuts.time_2dt(cuts.stations) / tu
    _write_csv(out / "flare_cuts.csv", ["x_over_H", "t_2dt_sqrt_g_over_H", "overturned", "tip_y_over_H", "tip_z_over_H",
                                        "gap_over_H", "jet_height_over_H", "cavity_area_over_H2", "peak_y_over_H",
                                        "peak_z_over_H"],
               [cuts.stations / H, t2dt, [float(s.overturned) for s in states], *(
                   [getattr(s, k) / H for s in states] for k in ("tip_x", "tip_z", "gap", "jet_height")),
                [s.cavity_area / H**2 for s in states], [s.peak_x / H for s in states], [s.peak_z / H for s in states]])
    n = len(cuts.stations)
    picks = {i: "" for i in sorted({0, n // 3, (2 * n) // 3, n - 1})}
    if hist.overturning:
        picks[int(np.flatnonzero(cuts.stations == hist.overturning_time)[0])] = "first overturning"
        if math.isfinite(hist.closure_time):
            picks[int(np.flatnonzero(cuts.stations == hist.closure_time)[0])] = "closure"
    layer = model.openings.inflow_layer(st.ids)
    mark = np.where((layer >= 0) & (layer < int(ref.get("tracker_layers", 2))), layer + 1, 0).astype(np.int8)
    panels = []
    for i in sorted(picks):
        x = float(cuts.stations[i])
        idx = cuts.slab(st, x)
        panels.append({"x": st["y"][idx] / H, "z": st["z"][idx] / H, "surface": surface[idx], "trackers": mark[idx],
                       "wall": tuple(v / H for v in cuts.outline(x)),
                       "label": f"{picks[i] + ': ' if picks[i] else ''}x = {x / H:.1f} H (2D+t t = {t2dt[i]:.2f} "
                                f"sqrt(H/g)), t = {t / tu:.1f} sqrt(H/g)"})
    top = min(cuts.channel.wall_height / H, 1.15 * max(float(p["z"].max(initial=0.0)) for p in panels) + 0.3)
    plot_breaking_snapshots(panels, out / "flare_cuts.png", f"{ref.get('case', 'flare3d')}: transverse cuts "
                            f"(H = {H:g} m, H/dx = {H / model.options.dx:.0f})", xlim=(0.0, cuts.channel.width / H),
                            ylim=(0.0, top), spacing=model.options.dx / H)
    return {"overturning": hist.overturning, "H_m": H, "cut_time_sqrt_H_over_g": t / tu,
            "plunging_jet_height_m": hist.plunging_jet_height,
            "plunging_jet_height_over_H": hist.plunging_jet_height / H,
            "overturning_station_over_H": hist.overturning_time / H,
            "closure_station_over_H": hist.closure_time / H,
            "closure_time_sqrt_H_over_g": float(cuts.time_2dt(hist.closure_time)) / tu,  # as 2D+t would count it
            "stations_overturned": int(sum(s.overturned for s in states)),
            "peak_z_max_over_H": float(np.nanmax([s.peak_z for s in states])) / H,
            "seed_plunging_jet_height_over_H": ref.get("seed_plunging_jet_height_over_H")}


def surfaces(sim, files, z_still: float, folder: Path) -> dict:
    """Every snapshot's free surface (``diagnostics.surface``) as VTKHDF PolyData in ``folder``
    with a ``.series`` index beside the particles' (ParaView opens both as time series)."""
    if sim.model.scheme.dim != 3:
        raise ConfigError("post --surface: the free-surface mesh is for 3D runs (a 2D run's profile is elevation.png).")
    try:
        import vtk  # noqa: F401 (an optional dependency: refuse before any work, not after)
    except ImportError:
        raise ConfigError("post --surface needs VTK's marching cubes: pip install 'shipsph[surface]' "
                          "(or pip install vtk)") from None
    folder.mkdir(parents=True, exist_ok=True)
    index = SeriesIndex(folder.parent / "surface.vtkhdf.series")
    hull = getattr(sim, "hull", None)
    bodies = () if hull is None else (hull,)
    area = []
    for k, (path, t) in enumerate(files):
        data, rows = load_snapshot(sim.model, path, t)
        mesh = free_surface_mesh(sim.model, z_still, vorticity=data["vorticity"][rows].T, bodies=bodies)
        name = f"surface_{k:05d}.vtkhdf"
        write_vtkhdf_polydata(folder / name, mesh.points, mesh.triangles,
                              {"elevation": mesh.elevation, "vorticity_magnitude": mesh.vorticity}, time=t)
        index.add(f"{folder.name}/{name}", t)
        area.append(mesh.area)
    return {"snapshots": len(files), "index": str(index.path), "area_last_m2": area[-1] if area else None}


def _wavemaker_measures(table: dict, ref: dict) -> dict:
    """The wave height at every gauge over the steady window (the ramp over, the wave front
    past the last gauge, one period of margin), the height extrapolated to the piston along
    the gauges and both against linear wavemaker theory."""
    omega, cg = float(ref["omega"]), float(ref["group_velocity"])
    gauges = [float(x) for x in ref["gauges"]]
    period = 2 * math.pi / omega
    t0 = float(ref["ramp_time"]) + gauges[-1] / cg + period
    t1 = float(table["time"][-1])
    if t1 - t0 < 2 * period:
        return {"wavemaker": f"the run ends at {t1:.3g} s: the steady window from {t0:.3g} s needs two periods more"}
    heights = [wave_height(table["time"], table[f"eta_gauge{i + 1}"], omega, t0, t1)[0] for i in range(len(gauges))]
    h0, beta = height_at_source(gauges, heights)
    theory = float(ref["wave_height"])
    return {"window": [t0, t1], "kh": float(ref["kh"]), "wave_height_theory": theory, "gauges": gauges,
            "wave_height": heights, "wave_height_over_theory": [h / theory for h in heights],
            "wave_height_at_piston": h0, "wave_height_at_piston_over_theory": h0 / theory,
            "decay_rate_per_m": beta}


def steadiness(table: dict, sel: np.ndarray, transient: dict | None = None, l_over_u: float | None = None) -> dict:
    """How steady a ship run is over the rows ``sel`` of its diagnostics (the averaging window):
    the pressure drag's means over the window's two halves and their difference over the whole
    mean, its range (max - min) over the mean, and the largest deviation of the water volume
    from its window mean (``water_volume``, counted continuously; ``fluid_volume``, the
    particles' count, beside it). With the start-up transient (the towing case's reference:
    its ``period`` [s] and ``ramp_time`` [s]) and L/U [s]: the drag's mean over the run's last
    whole period, which the oscillation averages out of (when that period starts after the ramp
    and after 1.5 L/U), and its steady value fitted under the decaying oscillation from 1 L/U
    after the ramp on (``startup_transient.steady_fit``): ``c_pressure_*`` for the Shepard
    pressure's drag (``c_total``), ``c_exchange_*`` for the walls' momentum exchange where the
    table has it."""
    out = {}
    c = table["c_total"][sel]
    if c.size >= 2:
        first, second = np.array_split(c, 2)
        out["c_pressure_halves"] = [float(first.mean()), float(second.mean())]
        out["c_pressure_halves_differ"] = float(abs(first.mean() - second.mean()) / abs(c.mean()))
        out["c_pressure_range"] = float((c.max() - c.min()) / abs(c.mean()))
    t = table["time"]
    period = transient["period"] if transient else None
    # the last period must lie after the ramp and the first peak of the drag (about 1 L/U after an
    # impulsive start): a short run's last period would average the start-up in
    if period and t.size and t[-1] - period >= max(transient["ramp_time"], 1.5 * (l_over_u or 0.0)):
        last = t >= t[-1] - period - 1e-12
        after = t >= transient["ramp_time"] + (l_over_u or 0.0) - 1e-12
        out["last_period_window"] = [float(t[last][0]), float(t[last][-1])]
        # the Shepard pressure's drag, and the walls' momentum exchange where the run has it
        for column, name in (("c_total", "c_pressure"), ("c_exchange", "c_exchange")):
            if column not in table or not np.all(np.isfinite(table[column][after | last])):
                continue  # (a run resumed by a version that records it has nan before)
            tl, cl = t[last], table[column][last]  # the trapezoidal mean: outputs need not be even
            out[f"{name}_last_period"] = float(np.sum(0.5 * (cl[1:] + cl[:-1]) * np.diff(tl)) / (tl[-1] - tl[0]))
            fit = steady_fit(t[after], table[column][after], period)
            if fit is not None:
                out[f"{name}_steady_fit"] = fit
    for key in ("water_volume", "fluid_volume"):
        if key in table and sel.any():
            v = table[key][sel]
            out[f"{key}_swing"] = float(np.max(np.abs(v / v.mean() - 1.0)))
    return out


def _window_mean(table: dict, column: str, sel: np.ndarray) -> float | None:
    """The column's mean over the rows ``sel``; None where the run lacks it there (a run made,
    or resumed from rows made, before the version that records it)."""
    if column not in table or not np.all(np.isfinite(table[column][sel])):
        return None
    return float(np.mean(table[column][sel]))


def _write_csv(path: Path, header: list[str], columns) -> None:
    data = np.column_stack([np.asarray(c, dtype=float) for c in columns])
    lines = [",".join(header)] + [",".join(f"{v:.8g}" for v in row) for row in data]
    write_text_atomic(path, "\n".join(lines) + "\n")


def post(run_dir, window_start: float | None = None, cuts_y=(), slab_x: float | None = None,
         window_end: float | None = None, surface: bool = False) -> dict:
    """Recompute the wave field and figures of a finished (or running) run.

    window_start: average eta over the snapshots with t >= this [s] (default: the last 40 %
    of the run); window_end: and t <= this (default: the last snapshot; two runs compared over
    the same window); cuts_y: y [m] of the longitudinal cuts (default: the track and two more);
    slab_x: x [m] of the transverse cut (default: the middle of the fluid region); surface: 3D,
    write every snapshot's triangulated free surface (``surfaces``)."""
    run_dir = Path(run_dir)
    if not (run_dir / "case.toml").is_file():
        raise ConfigError(f"{run_dir}: not a run folder (no case.toml).")
    cfg = load_config(str(run_dir / "case.toml"))
    # the snapshots replace the particles, so the case is built without packing its lattice
    sim = build(apply_overrides(cfg, ["startup.pack_iterations=0"]))
    model = sim.model
    ref_path = run_dir / "reference.json"
    ref = dict(sim.reference)  # the rebuilt case's, completed by what the run wrote
    ref.update(json.loads(ref_path.read_text()) if ref_path.is_file() else {})
    files = snapshots(run_dir)
    if window_end is not None:
        files = [(p, t) for p, t in files if t <= float(window_end) + 1e-12] or files[:1]
    t_last = files[-1][1]
    t0 = 0.6 * t_last if window_start is None else float(window_start)
    chosen = [(p, t) for p, t in files if t >= t0 - 1e-12] or files[-1:]
    dx = model.options.dx
    xs, ys = _grid(model, dx)
    field = WaveField(xs, ys)
    z_still = float(ref.get("z_still", 0.0))
    hull = getattr(sim, "hull", None)
    inside = np.zeros((xs.size, ys.size), dtype=bool)
    if hull is not None and model.scheme.dim == 3:  # columns through the hull's waterplane are masked
        X, Y = np.meshgrid(xs, ys, indexing="ij")
        pts = np.stack([X.ravel(), Y.ravel(), np.full(X.size, z_still)], axis=1)
        inside = (winding_number(pts, hull) > 0.5).reshape(X.shape)
    elif getattr(sim, "cuts", None) is not None:  # the flare's solid under the still level
        X, Y = np.meshgrid(xs, ys, indexing="ij")
        inside = sim.cuts.channel.inside(X, Y, np.full(X.shape, z_still))
    for path, t in chosen:
        load_snapshot(model, path, t)
        eta = np.asarray(elevation(model, xs, ys, z_still), dtype=float).reshape(inside.shape)
        eta[inside] = np.nan
        field.add(eta, t)
    out = run_dir / "post"
    out.mkdir(exist_ok=True)
    mean, rms = field.mean, field.rms
    with atomic_path(out / "waves.npz") as tmp:
        with open(tmp, "wb") as fh:
            np.savez(fh, xs=xs, ys=ys, eta_mean=mean, eta_rms=rms, times=np.array(field.times))
    summary = {"run": str(run_dir), "case": cfg.case, "window": [chosen[0][1], chosen[-1][1]],
               "snapshots_averaged": len(chosen), "dx": dx, "eta_max_abs": float(np.nanmax(np.abs(mean)))}
    dim = model.scheme.dim
    title = f"{cfg.case}: mean wave elevation, t = {chosen[0][1]:.3g}-{chosen[-1][1]:.3g} s"
    if dim == 3:
        cuts_y = list(cuts_y) or list(ref.get("cuts_y", ())) or [float(ys[0]), float(ys[len(ys) // 4]),
                                                                   float(ys[len(ys) // 2])]
    else:
        cuts_y = [0.0]
    cuts = [(f"y = {y:.3g} m", xs, wave_cut(xs, ys, mean, y), wave_cut(xs, ys, rms, y)) for y in cuts_y]
    lines = []
    theory = None
    if "wavelength" in ref and "x_patch" in ref:  # a point source: the track behind it is open water
        lam, xp = float(ref["wavelength"]), float(ref["x_patch"])
        x_end = min(xs[-1] - 0.5 * lam, xp + 3.5 * lam)
        window = (xp + 0.5 * lam, x_end)
        measures, cusp_line = _patch_measures(xs, ys, mean, ref, window, dim)
        summary.update(measures)
        if "patch" in ref:  # linear theory on the same grid, measured the same way
            pt = ref["patch"]
            theory = patch_elevation(xs, ys, speed=float(ref["U"]), radius=pt["b"], p0=pt["p0"], x0=pt["x0"],
                                     y0=pt["y0"], depth=pt["depth"], rho=pt["rho0"], g=pt["g"], dim=dim)
            theory = theory if dim == 3 else theory[:, None]
            lin, _ = _patch_measures(xs, ys, theory, ref, window, dim)
            wake = (xs >= xp - 0.5 * lam) & (xs <= x_end)
            diff = (mean - theory)[wake]
            lin["rms_difference_over_rms"] = float(np.sqrt(np.nanmean(diff**2) / np.mean(theory[wake] ** 2)))
            summary["linear_theory"] = lin
        if cusp_line:
            wedge = math.tan(math.radians(float(ref["kelvin_half_angle_deg"])))
            xl = np.array([xp, xs[-1]])
            lines = [("Kelvin wedge 19.47 deg", xl, (xl - xp) * wedge), ("fitted cusp line", *cusp_line)]
    c_w = None
    ship = theory is None and is_ship(sim)
    if ship:  # thin-ship theory from the hull's offsets, the same ones the hull profile follows
        offsets, exact = _ship_offsets(cfg, hull, ref, z_still)
        theory, summary["thin_ship_theory"], c_w = _thin_ship_theory(offsets, exact, hull, xs, ys, mean, inside, ref,
                                                                     z_still)
    reference_cuts = None
    if theory is not None:
        # sampled as the run's cuts are (linear between grid rows), for the figures, the CSV and C_w
        reference_cuts = {label: (x, wave_cut(xs, ys, theory, y)) for (label, x, _, _), y in zip(cuts, cuts_y)}
    if dim == 3:
        plot_elevation_map(xs, ys, mean, out / "elevation.png", title, lines=lines)
        if theory is not None:
            plot_elevation_map(xs, ys, theory, out / "elevation_linear_theory.png",
                               f"{cfg.case}: linear theory (same grid and measures)", lines=lines[:1])
    else:
        plot_wave_cuts(cuts, out / "elevation.png", title, reference=reference_cuts, reference_label="linear theory")
    plot_wave_cuts(cuts, out / "wave_cuts.png", f"{cfg.case}: longitudinal wave cuts", reference=reference_cuts,
                   reference_label="linear theory")
    header, columns = ["x"], [xs]
    for (label, _, eta, _), y in zip(cuts, cuts_y):
        header.append(f"eta_y{y:.4g}")
        columns.append(eta)
        if reference_cuts is not None:
            header.append(f"eta_theory_y{y:.4g}")
            columns.append(reference_cuts[label][1])
    _write_csv(out / "wave_cuts.csv", header, columns)
    if ship:
        prof = hull_profile(xs, ys, mean, offsets, float(ref["x_fp"]),
                            float(ref["length"]), float(ref["U"]), distance=dx)
        _write_csv(out / "hull_profile.csv", ["x_over_L", "eta_g_over_U2"], prof.T)
        plot_wave_cuts([(f"one spacing ({dx:.3g} m) outside the waterline", prof[:, 0], prof[:, 1], None)],
                       out / "hull_profile.png", f"{cfg.case}: wave profile on the hull, Fr = {ref['froude']}",
                       xlabel="x / L from the bow", ylabel="eta g / U^2")
        summary["hull_profile"] = {"points": int(prof.shape[0]),
                                   "max_eta_g_over_U2": float(prof[:, 1].max()) if prof.size else None}
    table = read_table(run_dir / "diagnostics.csv") if (run_dir / "diagnostics.csv").is_file() else {}
    if table:
        cols = [c for c in table if c not in ("time", "dt")]
        plot_time_series(table, cols, out / "time_series.png", f"{cfg.case}: diagnostics",
                         units={"mass": "kg", "e_kin": "J", "e_pot": "J", "e_elastic": "J", "max_u": "m/s",
                                "mean_u": "m/s", "rho_min": "kg/m^3", "rho_max": "kg/m^3", "fluid_volume": "m^3",
                                "water_volume": "m^3", "volume_in": "m^3", "volume_out": "m^3", "eta_max": "m", "eta_mean": "m",
                                "eta_inflow": "m", "eta_patch": "m", "front_x": "m"})
    if "c_total" in table and c_w is not None:  # a ship: its pressure drag against Michell
        sel = (table["time"] >= chosen[0][1] - 1e-12) & (table["time"] <= chosen[-1][1] + 1e-12)
        summary["resistance"] = {"froude": ref.get("froude"), "window": summary["window"],
                                 "c_pressure_mean": float(np.mean(table["c_total"][sel])),
                                 "c_exchange_mean": _window_mean(table, "c_exchange", sel),
                                 "c_w_michell": c_w, **_cuts_resistance(xs, cuts_y, cuts, ref, hull)}
        # thin-ship theory's far field cut alike: the same cuts, grid and x range, the same analysis
        # (the finite cuts see part of the theory's C_w: 80 % of Michell's on the Wigley at Fr 0.3)
        alike = [(label, x, np.where(np.isfinite(eta), reference_cuts[label][1], np.nan), None)
                 for label, x, eta, _ in cuts]
        alike = _cuts_resistance(xs, cuts_y, alike, ref, hull)
        summary["resistance"]["c_w_cuts_theory"] = alike.get("c_w_cuts")
        summary["resistance"]["c_w_cuts_theory_per_cut"] = alike.get("c_w_cuts_per_cut")
        summary["startup_transient"] = ref.get("startup_transient")  # the rebuilt case's, for runs made before it
        summary["steadiness"] = steadiness(table, sel, summary["startup_transient"],
                                           float(ref["length"]) / float(ref["U"]))
    if dim == 3:
        path, t = files[-1]
        load_snapshot(model, path, t)
        x_cut = 0.5 * (xs[0] + xs[-1]) if slab_x is None else float(slab_x)
        omega = vorticity(model)
        st = model.store
        sel = (np.abs(st["x"] - x_cut) < 0.5 * dx) & (st.kinds == FLUID)
        plot_transverse_cut(st["y"][sel], st["z"][sel], np.linalg.norm(omega[:, sel], axis=0),
                            out / "transverse_cut.png", "|vorticity| [1/s]",
                            f"{cfg.case}: particles at x = {x_cut:.3g} m, t = {t:.3g} s")
        summary["transverse_cut_x"] = x_cut
    if surface:
        summary["surface"] = surfaces(sim, files, z_still, out / "surface")
    if getattr(sim, "breaking", None) is not None:
        summary.update(_breaking_measures(sim, files, {**ref, "case": cfg.case}, out))
    if getattr(sim, "cuts", None) is not None:
        summary.update(_cut_measures(sim, files, {**ref, "case": cfg.case}, out))
    if "hull_wave_g_over_U2" in table:  # 2D+t: the wave on the hull at each station, as a ship's hull profile
        _write_csv(out / "hull_profile.csv", ["x_over_L", "eta_g_over_U2"],
                   [table["station_over_L"], table["hull_wave_g_over_U2"]])
        plot_wave_cuts([("2D+t, the top of the water within 2 dx of the section", table["station_over_L"],
                         table["hull_wave_g_over_U2"], None)], out / "hull_profile.png",
                       f"{cfg.case}: wave profile on the hull, Fr = {ref.get('froude')}", xlabel="x / L from the bow",
                       ylabel="eta g / U^2")
    if "wave_height" in ref and table:
        summary["wavemaker"] = _wavemaker_measures(table, ref)
    write_text_atomic(out / "summary.json", json.dumps(summary, indent=1, default=float))
    return summary
