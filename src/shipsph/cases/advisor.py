"""The breaking resolution advisor (seed sections 3 and 4.3; METHOD 7 and 9.7).

The seed learns from a 2D+t run of the bow how large its plunging jet is (H_pj) and that a 3D
run captures the breaking only with at least 20 particles across the jet, dx < H_pj / 20
(seed eq. 12). ``breaking_advice`` does the same for a case: a quick 2D+t of its bow
(``flare2dt`` for the flared channel, 2D+t or 3D, at H/dx = 30, where its jet is first resolved;
``bow2dt`` for a hull at T/dx = 12 to station 0.5 L), the jet height from
``diagnostics.breaking``, and the case's dx against H_pj / 20, with the particle count and the
cost a run at that dx would take (``cases.size``: counts and step time scale as (dx/dx')^d and
the steps as dx/dx'). The quick run's result is cached by its configuration's digest, so a
second ``check`` costs nothing.
"""

from __future__ import annotations

import json
import math
import os
import time
from pathlib import Path

from shipsph.cases.common import G, time_unit
from shipsph.cases.registry import build, load_config
from shipsph.config import Config
from shipsph.diagnostics.breaking import breaking_history
from shipsph.files import write_text_atomic

PARTICLES_ACROSS_THE_JET = 20  # seed eq. 12
SHIP_CASES = ("towing", "hullstatic")
FLARE_CASES = ("flare2dt", "flare3d")


def cache_dir() -> Path:
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "shipsph" / "advisor"


def quick_case(cfg: Config) -> Config | None:
    """The quick 2D+t of the case's bow (None for a case without a bow)."""
    g = cfg.geometry
    if cfg.case in FLARE_CASES:  # the 3D channel's bow is the 2D+t flare at its depth and speed
        t = time_unit(g.depth)
        return load_config("flare2dt", [f"geometry.depth={g.depth!r}", f"geometry.froude_h={g.froude_h!r}",
                                        "geometry.depth_over_dx=30", "geometry.width=8", "geometry.sponge_length=0",
                                        f"run.t_end={6.0 * t!r}", f"run.output_interval={0.1 * t!r}"])
    if cfg.case in SHIP_CASES and hasattr(g, "froude"):
        keys = [f"geometry.{k}={getattr(g, k)!r}" for k in ("length", "beam", "draft", "freeboard", "froude")]
        hull = f"geometry.hull={json.dumps(g.hull)}"  # a TOML string
        L = g.length if g.length > 0 else 1.0
        U = g.froude * math.sqrt(G * L)
        return load_config("bow2dt", [hull, *keys, "geometry.draft_over_dx=12", "geometry.station_end=0.5",
                                      f"run.t_end={0.5 * L / U!r}", f"run.output_interval={0.01 * L / U!r}"])
    return None


def case_dx(cfg: Config) -> float:
    g = cfg.geometry
    return g.depth / g.depth_over_dx if cfg.case in FLARE_CASES else g.draft / g.draft_over_dx


def quick_run(q: Config) -> dict:
    """Run the quick 2D+t (no files written) and measure its breaking at every output time."""
    sim = build(q)
    m = sim.model
    t0 = time.perf_counter()
    times, states = [], []
    k = 0
    while True:
        t_out = min(k * q.run.output_interval, q.run.t_end)
        while m.time < t_out * (1.0 - 1e-12):
            m.step(dt_max=t_out - m.time)
        m.drop_ghosts()
        times.append(m.time)
        states.append(sim.breaking(m.time, m.store["x"], m.store["z"]))
        if t_out >= q.run.t_end:
            break
        k += 1
    h = breaking_history(times, states)
    finite = lambda v: float(v) if math.isfinite(v) else None  # noqa: E731 (strict JSON: no NaN)
    return {"quick_case": q.case, "quick_dx": m.options.dx, "quick_particles": m.store.n,
            "quick_seconds": round(time.perf_counter() - t0, 1), "overturning": h.overturning,
            "plunging_jet_height_m": finite(h.plunging_jet_height), "closure_time_s": finite(h.closure_time),
            "length_unit_m": sim.reference["H"]}


def breaking_advice(cfg: Config, size_of, run: bool) -> dict | None:
    """The advice for ``cfg`` (None: the case has no bow). ``size_of(cfg) -> (particles,
    run seconds)`` of a configuration; run: make the quick 2D+t if it is not cached."""
    q = quick_case(cfg)
    if q is None:
        return None
    path = cache_dir() / f"{q.digest()}.json"
    if path.is_file():
        result = json.loads(path.read_text())
    elif not run:
        return {"advice": f"not measured yet: `shipsph check {cfg.case} --breaking` runs a quick 2D+t of the bow "
                          f"({q.case}) and caches its plunging-jet height"}
    else:
        result = quick_run(q)
        path.parent.mkdir(parents=True, exist_ok=True)
        write_text_atomic(path, json.dumps(result, indent=1))
    dx = case_dx(cfg)
    out = {"quick_2dt": result, "dx_m": dx}
    if not result["overturning"]:
        out["advice"] = (f"the quick 2D+t ({result['quick_case']}, dx = {result['quick_dx']:.3g} m) does not overturn: "
                         "no plunging jet to resolve at this speed (a spilling bow wave at most)")
        return out
    hpj = result["plunging_jet_height_m"]
    need = hpj / PARTICLES_ACROSS_THE_JET
    out.update(plunging_jet_height_m=hpj, dx_needed_m=need, particles_across_the_jet=hpj / dx)
    if dx <= need:
        out["advice"] = f"dx = {dx:.3g} m holds {hpj / dx:.0f} particles across the jet (>= 20): breaking resolved"
        return out
    factor = dx / need
    particles, seconds = size_of(cfg)
    dim = 2 if cfg.case == "flare2dt" else 3
    out.update(particles_needed=int(round(particles * factor**dim)),
               estimated_run_time_s_needed=round(seconds * factor ** (dim + 1), 1))
    out["advice"] = (f"warning: dx = {dx:.3g} m holds {hpj / dx:.1f} particles across the plunging jet "
                     f"(H_pj = {hpj:.3g} m from the quick 2D+t); breaking needs dx <= H_pj/20 = {need:.3g} m "
                     f"(seed eq. 12): about {out['particles_needed']:.3g} particles and "
                     f"{out['estimated_run_time_s_needed']:.3g} s at this machine's speed")
    return out
