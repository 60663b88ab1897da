"""Simulation: run a Model to t_end with outputs on a fixed schedule.

Every ``output_interval`` the loop lands exactly on the output time, appends a row to
``diagnostics.csv`` (global sums plus the case's own probes) and, on the snapshot
schedule, writes a VTKHDF particle file (the first at t = 0) indexed by
``particles.vtkhdf.series``. A guard checks every step for NaN, implausible density and
particles leaving the domain, and stops the run with an explanation.
"""

from __future__ import annotations

import math
import sys
import time as _time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

import numpy as np

from shipsph.diagnostics import summary
from shipsph.io import CsvWriter, SeriesIndex, write_text_atomic, write_vtkhdf

BASE_COLUMNS = ("time", "dt", "n_particles", "mass", "e_kin", "e_pot", "e_elastic", "max_u",
                "rho_min", "rho_max", "clamp_events", "inside_walls")
DENSITY_BAND = 0.25  # |rho/rho0 - 1| beyond this is a blow-up for a weakly compressible run


class SimulationError(RuntimeError):
    """The run became unphysical; the message says what happened and what to change."""


@dataclass
class RunResult:
    rows: list = field(default_factory=list)
    steps: int = 0
    wall_seconds: float = 0.0
    out_dir: Path | None = None

    def column(self, name: str) -> np.ndarray:
        return np.array([r[name] for r in self.rows])


class Simulation:
    """model: a ``Model``; probes: column name -> f(model) evaluated at every output."""

    def __init__(self, model, config, probes: dict[str, Callable] | None = None, name: str = ""):
        self.model = model
        self.config = config
        self.probes = dict(probes or {})
        self.name = name or config.case

    # ------------------------------------------------------------------------------
    def row(self) -> dict:
        m = self.model
        s = summary(m.store, m.scheme.rho0, m.scheme.c0, m.gravity(m.time))
        r = {"time": m.time, "dt": m.last_dt if m.step_count else 0.0, "n_particles": m.store.n}
        r.update(s)
        r["clamp_events"] = m.stats.clamp_events
        r["inside_walls"] = m.inside_walls()
        for name, f in self.probes.items():
            r[name] = f(m)
        return r

    def snapshot(self, path: Path) -> None:
        m = self.model
        m.refresh_derived()
        st, n = m.store, m.store.n
        write_vtkhdf(
            path,
            st.positions.T,
            {
                "velocity": st.velocities.T,
                "pressure": m.p[:n],
                "density": st["rho"],
                "volume": m.vol[:n],
                "mass": st["m"],
                "gamma": m.gamma[:n],
                "lambda_min": m.lmin[:n],
                "kind": st.kinds.astype(np.int32),
                "global_id": st.ids,
            },
            time=m.time,
        )

    def check(self) -> None:
        m = self.model
        st = m.store
        rho0 = m.scheme.rho0
        bad_nan = ~np.all(np.isfinite(st.state), axis=0)
        bad_rho = np.abs(st["rho"] / rho0 - 1.0) > DENSITY_BAND
        bad_out = m.grid.outside(st.positions)
        bad = bad_nan | bad_rho | bad_out
        if not bad.any():
            return
        ids = st.ids[bad][:10].tolist()
        what = []
        if bad_nan.any():
            what.append(f"{int(bad_nan.sum())} particle(s) with NaN/inf state")
        if bad_rho.any():
            what.append(f"{int(bad_rho.sum())} particle(s) with density off by more than {DENSITY_BAND:.0%}")
        if bad_out.any():
            what.append(f"{int(bad_out.sum())} particle(s) outside the domain")
        hint = ("Probable causes: a time step too large (lower numerics.cfl, now "
                f"{self.config.numerics.cfl}), too coarse a resolution, or a speed of sound too low for the "
                f"flow (raise numerics.c0_factor, now {self.config.numerics.c0_factor}); particles leaving "
                "the domain usually mean a leaking wall set-up.")
        raise SimulationError(
            f"run stopped at t = {m.time:.6g} s (step {m.step_count}): {'; '.join(what)} "
            f"(global ids {ids}). {hint}"
        )

    # ------------------------------------------------------------------------------
    def run(self, out_dir=None) -> RunResult:
        rc = self.config.run
        m = self.model
        out = Path(out_dir) if out_dir is not None else None
        series = csv = None
        if out is not None:
            out.mkdir(parents=True, exist_ok=True)
            (out / "particles").mkdir(exist_ok=True)
            write_text_atomic(out / "case.toml", self.config.to_toml())
            write_text_atomic(out / "case.sha256", self.config.digest() + "\n")
            series = SeriesIndex(out / "particles.vtkhdf.series")
        result = RunResult(out_dir=out)
        columns = list(BASE_COLUMNS) + list(self.probes)
        if out is not None:
            csv = CsvWriter(out / "diagnostics.csv", columns)
        n_out = 0
        t_end = rc.t_end
        n_outputs = int(math.floor(t_end / rc.output_interval + 1e-9))
        bar = self._progress(t_end)
        t0 = _time.perf_counter()

        def output(final: bool = False):
            nonlocal n_out
            row = self.row()
            result.rows.append(row)
            if csv is not None:
                csv.write(row)
            every = rc.snapshot_every
            if series is not None and (n_out == 0 or final or (every and n_out % every == 0)):
                name = f"particles/{self.name}_{n_out:05d}.vtkhdf"
                self.snapshot(out / name)
                series.add(name, m.time)
            n_out += 1

        try:
            output()
            while m.time < t_end * (1 - 1e-12):
                next_t = min(t_end, rc.output_interval * n_out)
                dt = m.step(dt_max=max(next_t - m.time, 1e-300))
                self.check()
                if bar is not None:
                    bar.update(dt)
                if m.time >= next_t * (1 - 1e-12) or m.time >= t_end * (1 - 1e-12):
                    output(final=m.time >= t_end * (1 - 1e-12) or n_out >= n_outputs)
                if rc.max_steps and m.step_count >= rc.max_steps:
                    if not result.rows or result.rows[-1]["time"] != m.time:
                        output(final=True)
                    break
        finally:
            if bar is not None:
                bar.close()
            if csv is not None:
                csv.close()
        result.steps = m.step_count
        result.wall_seconds = _time.perf_counter() - t0
        return result

    def _progress(self, t_end):
        if not self.config.run.progress or not sys.stderr.isatty():
            return None
        from tqdm import tqdm

        return tqdm(total=t_end, unit="s(sim)", desc=self.name, bar_format="{l_bar}{bar}| {n:.3f}/{total:.3f} s [{elapsed}<{remaining}]")
