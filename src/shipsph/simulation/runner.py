"""Simulation: run a Model to t_end with outputs, checkpoints and a guard.

Every ``output_interval`` the loop lands exactly on the output time, appends a row to
``diagnostics.csv`` (global sums plus the case's own probes), rewrites ``status.json``
and, on the snapshot schedule, writes a particle file (the first at t = 0) indexed by
``particles.vtkhdf.series`` (or ``particles.pvd`` for VTU output). Checkpoints go to
``checkpoints/`` on a step or wall-clock interval, at the end and on SIGINT/SIGTERM;
``run(resume=...)`` continues from one bit for bit. A guard checks every step for NaN,
implausible density and particles leaving the domain; it stops the run, writes the
offending particles and the last good state to ``failure/`` and explains the likely cause.
"""

from __future__ import annotations

import contextlib
import copy
import json
import signal
import sys
import threading
import time as _time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

import numpy as np

from shipsph.config import ConfigError
from shipsph.diagnostics import summary, vorticity
from shipsph.particles import FLUID
from shipsph.parallel import get_comm
from shipsph.io import (
    CheckpointError,
    CsvWriter,
    PvdIndex,
    SeriesIndex,
    checkpoint_name,
    list_checkpoints,
    newest_valid_checkpoint,
    read_checkpoint,
    write_checkpoint,
    write_text_atomic,
    write_vtkhdf,
    write_vtu,
)
from shipsph.simulation.monitor import Monitor
from shipsph.simulation.restart import capture, model_arrays, restore_model, swapped_in

BASE_COLUMNS = ("time", "dt", "n_particles", "mass", "e_kin", "e_pot", "e_elastic", "max_u",
                "rho_min", "rho_max", "clamp_events", "inside_walls")
DENSITY_BAND = 0.25  # |rho/rho0 - 1| beyond this is a blow-up for a weakly compressible run


class SimulationError(RuntimeError):
    """The run became unphysical; the message says what happened and what to change."""


class OutputError(RuntimeError):
    """Writing an output or a checkpoint failed (a full disk, a lost mount, no permission):
    the run stopped there; the message names the file, the reason and the last good checkpoint."""

    def __init__(self, exc: OSError, time: float, step: int, checkpoint: Path | None):
        self.time, self.step, self.checkpoint = time, step, checkpoint
        what = exc.strerror or str(exc)
        where = f" {exc.filename}" if exc.filename else ""
        last = (f"the last good checkpoint, {checkpoint}, is intact: free the space (or fix the folder) and "
                "continue with --resume auto" if checkpoint else "no checkpoint was written yet")
        super().__init__(f"cannot write{where}: {what}. The run stopped at t = {time:.6g} s (step {step}); {last}.")


class RunInterrupted(RuntimeError):
    """SIGINT/SIGTERM arrived; a checkpoint was written first."""

    def __init__(self, signum: int, time: float, step: int, checkpoint: Path | None):
        self.signum, self.time, self.step, self.checkpoint = signum, time, step, checkpoint
        where = f"; checkpoint {checkpoint}" if checkpoint else ""
        super().__init__(f"stopped by {signal.Signals(signum).name} at t = {time:.6g} s (step {step}){where}")


@dataclass
class RunResult:
    rows: list = field(default_factory=list)
    steps: int = 0
    wall_seconds: float = 0.0
    out_dir: Path | None = None
    resumed_from: Path | None = None

    def column(self, name: str) -> np.ndarray:
        return np.array([r[name] for r in self.rows])


class Simulation:
    """model: a ``Model``; probes: column name -> f(model) evaluated at every output;
    reference: the case's theoretical values (written to OUT/reference.json for ``post``)."""

    def __init__(self, model, config, probes: dict[str, Callable] | None = None, name: str = "",
                 reference: dict | None = None):
        self.model = model
        self.config = config
        self.probes = dict(probes or {})
        self.reference = dict(reference or {})
        self.name = name or config.case
        self._signal = None
        self._replica = None
        self.comm = get_comm()
        if self.comm.size > 1:
            model.distribute(self.comm, balance_every=config.run.balance_every,
                             threshold=config.run.balance_threshold, balance_by=config.run.balance_by)

    # -- the global state for output (MPI: gathered on rank 0) ---------------------------
    def _view(self, store=None):
        """The model to measure and write: the model itself on one rank; with MPI, on rank 0
        a serial replica holding every rank's particles (collective; None elsewhere)."""
        m = self.model
        if self.comm.size == 1:
            return m
        clamp_events = self.comm.allreduce(m.stats.clamp_events, "sum")
        next_gid = self.comm.allreduce(m.store.next_gid, "max")
        totals = None if m.openings is None else self.comm.allreduce(m.openings.totals, "sum")
        if store is not None:
            saved, m.store = m.store, store
        try:
            got = m.gather()
        finally:
            if store is not None:
                m.store = saved
        if got is None:
            return None
        from shipsph.model import Model
        from shipsph.particles import ParticleStore

        data, gid, kind = got
        if self._replica is None:
            self._replica = Model(ParticleStore(gid.size), m.scheme, m.walls, m.wall_options, m.grid, m.options)
            self._replica.forcing, self._replica.profile = m.forcing, m.profile
        r = self._replica
        r.store.n = 0
        r.store.append_columns(data, gid, kind)
        r.store.next_gid = next_gid
        if totals is not None:
            r.openings = copy.copy(m.openings)
            r.openings.totals = totals
        r.time, r.step_count, r.last_dt = m.time, m.step_count, m.last_dt
        r.stats.clamp_events, r.stats.skin_retries, r.stats.steps = clamp_events, m.stats.skin_retries, m.stats.steps
        return r

    # -- what is measured and written ----------------------------------------------------
    def row(self, m=None) -> dict:
        m = m or self.model
        fluid = m.store.kinds == FLUID  # buffer particles are not part of the water's budget
        s = summary(m.store, m.scheme.rho0, m.scheme.c0, m.gravity(m.time), select=fluid)
        r = {"time": m.time, "dt": m.last_dt if m.step_count else 0.0, "n_particles": int(fluid.sum())}
        r.update(s)
        r["clamp_events"] = m.stats.clamp_events
        r["inside_walls"] = m.inside_walls()
        for name, f in self.probes.items():
            r[name] = f(m)
        return r

    def snapshot(self, path: Path, mask: np.ndarray | None = None, m=None) -> None:
        """Write the particles (or those in ``mask``) in the configured format."""
        m = m or self.model
        m.refresh_derived()
        omega = vorticity(m)  # the same (cell, id) order as the refreshed fields
        st, n = m.store, m.store.n
        sel = slice(None) if mask is None else mask
        fields = {
            "velocity": st.velocities.T[sel],
            "pressure": m.p[:n][sel],
            "density": st["rho"][sel],
            "volume": m.vol[:n][sel],
            "mass": st["m"][sel],
            "gamma": m.gamma[:n][sel],
            "lambda_min": m.lmin[:n][sel],
            "vorticity": omega.T[sel],
            "kind": st.kinds.astype(np.int32)[sel],
            "global_id": st.ids[sel],
        }
        if m.openings is not None:  # Lagrangian trackers: the inflow layer each particle came through
            fields["inflow_layer"] = m.openings.inflow_layer(st.ids)[sel]
        writer = write_vtu if path.suffix == ".vtu" else write_vtkhdf
        writer(path, st.positions.T[sel], fields, time=m.time)

    def _bad_particles(self):
        st = self.model.store
        bad_nan = ~np.all(np.isfinite(st.state), axis=0)
        with np.errstate(invalid="ignore"):
            bad_rho = ~(np.abs(st["rho"] / self.model.scheme.rho0 - 1.0) <= DENSITY_BAND)
        bad_out = self.model.grid.outside(st.positions) & ~bad_nan
        return bad_nan, bad_rho & ~bad_nan, bad_out

    def check(self) -> None:
        """Raise SimulationError if any particle is NaN, off in density or out of the domain
        (on every rank at once: the counts are reduced over the ranks)."""
        m = self.model
        bad_nan, bad_rho, bad_out = self._bad_particles()
        bad = bad_nan | bad_rho | bad_out
        counts = np.array([bad_nan.sum(), bad_rho.sum(), bad_out.sum()])
        if self.comm.size > 1:
            counts = self.comm.allreduce(counts, "sum")
        if not counts.any():
            return
        ids = m.store.ids[bad][:10].tolist()
        if self.comm.size > 1:
            ids = sorted(i for part in self.comm.allgather(ids) for i in part)[:10]
        what = []
        if counts[0]:
            what.append(f"{int(counts[0])} particle(s) with NaN/inf state")
        if counts[1]:
            what.append(f"{int(counts[1])} particle(s) with density off by more than {DENSITY_BAND:.0%}")
        if counts[2]:
            what.append(f"{int(counts[2])} particle(s) outside the domain")
        hint = ("Probable causes: a time step too large (lower numerics.cfl, now "
                f"{self.config.numerics.cfl}), too coarse a resolution, or a speed of sound too low for the "
                f"flow (raise numerics.c0_factor, now {self.config.numerics.c0_factor}); particles leaving "
                "the domain usually mean a leaking wall set-up.")
        raise SimulationError(
            f"run stopped at t = {m.time:.6g} s (step {m.step_count}): {'; '.join(what)} "
            f"(global ids {ids}). {hint}"
        )

    # -- checkpoints ---------------------------------------------------------------------
    def write_checkpoint(self, folder: Path, n_out: int, m=None) -> Path:
        m = m or self.model
        arrays, attrs = model_arrays(m)
        attrs.update(n_out=n_out, case=self.config.case, config_toml=self.config.to_toml(),
                     problem_digest=self.config.problem_digest(), threads=_threads())
        folder.mkdir(parents=True, exist_ok=True)
        path = folder / checkpoint_name(m.step_count)
        write_checkpoint(path, arrays, attrs)
        for old in list_checkpoints(folder)[: -self.config.run.checkpoints_kept]:
            old.unlink(missing_ok=True)
        return path

    # -- the loop ------------------------------------------------------------------------
    def run(self, out_dir=None, resume=None) -> RunResult:
        """resume: None (fresh), "auto" (newest valid checkpoint in OUT/checkpoints, else
        fresh) or a checkpoint path. With MPI every rank calls this; rank 0 writes."""
        rc = self.config.run
        m = self.model
        comm = self.comm
        root = comm.rank == 0
        out = Path(out_dir) if out_dir is not None else None
        result = RunResult(out_dir=out)
        n_out = 0
        if resume is not None:
            path = _resolve_resume(resume, out)
            if path is not None:
                n_out = self._restore(path)
                result.resumed_from = path
        series = csv = None
        ext = ".vtu" if rc.output_format == "vtu" else ".vtkhdf"
        columns = list(BASE_COLUMNS) + list(self.probes)
        writes = out is not None and root
        if writes:
            out.mkdir(parents=True, exist_ok=True)
            (out / "particles").mkdir(exist_ok=True)
            write_text_atomic(out / "case.toml", self.config.to_toml())
            write_text_atomic(out / "case.sha256", self.config.digest() + "\n")
            if self.reference:
                write_text_atomic(out / "reference.json", json.dumps(self.reference, indent=1))
            series = PvdIndex(out / "particles.pvd") if ext == ".vtu" else SeriesIndex(out / "particles.vtkhdf.series")
            if result.resumed_from is not None:
                series.load()
                series.keep_until(m.time)
            try:
                csv = CsvWriter(out / "diagnostics.csv", columns,
                                keep_rows=n_out if result.resumed_from is not None else None)
            except ValueError as exc:
                raise ConfigError(f"cannot resume: {exc}") from None
        ckpt_dir = out / "checkpoints" if out is not None else None
        t_end = rc.t_end
        monitor = Monitor(self.name, out if root else None, rc.progress and root, t_end, m)
        last_ckpt_wall = _time.perf_counter()
        last_ckpt: Path | None = None
        last_output_time = None
        t0 = _time.perf_counter()

        def output(final: bool = False):
            nonlocal n_out, last_output_time
            v = self._view()
            last_output_time = m.time
            every = rc.snapshot_every
            if v is not None:
                # sums over particles in global-id order: the same digits on any number of ranks
                v.store.permute(np.argsort(v.store.ids, kind="stable"))
                row = self.row(v)
                result.rows.append(row)
                if csv is not None:
                    csv.write(row)
                if series is not None and (n_out == 0 or final or (every and n_out % every == 0)):
                    name = f"particles/{self.name}_{n_out:05d}{ext}"
                    self.snapshot(out / name, m=v)
                    series.add(name, m.time)
                monitor.output(row, last_ckpt)
            n_out += 1

        def checkpoint(saved=None, n_saved=0):
            """The model's state, or ``saved`` (with its output count ``n_saved``)."""
            nonlocal last_ckpt, last_ckpt_wall
            if ckpt_dir is not None:
                with swapped_in(m, saved) if saved is not None else contextlib.nullcontext():
                    v = self._view()
                    if v is not None:
                        last_ckpt = self.write_checkpoint(ckpt_dir, n_saved if saved is not None else n_out, m=v)
                last_ckpt_wall = _time.perf_counter()

        previous = self._install_signal_handlers()
        good = cut_short = None
        try:
            if result.resumed_from is None:
                output()
            while m.time < t_end * (1 - 1e-12):
                good, n_before = capture(m), n_out
                next_out = rc.output_interval * n_out
                next_t = min(t_end, next_out)
                dt_max = max(next_t - m.time, 1e-300)
                dt = m.step(dt_max=dt_max)
                # a last step cut short by t_end alone (t_end off the output grid) is not a step of the
                # longer run: the final checkpoint holds the state before it, so that a run extended with
                # --resume auto --set run.t_end=LATER takes the straight run's steps, bit for bit
                ended = m.time >= t_end * (1 - 1e-12)
                cut_short = (good, n_before) if ended and dt == dt_max and t_end < next_out else None
                self.check()
                monitor.step(dt)
                if m.time >= next_t * (1 - 1e-12) or m.time >= t_end * (1 - 1e-12):
                    output(final=ended)  # the snapshot at t_end, wherever the snapshot schedule is
                if rc.max_steps and m.step_count >= rc.max_steps:
                    if last_output_time != m.time:
                        output(final=True)
                    break
                due = not ended and (bool(rc.checkpoint_every and m.step_count % rc.checkpoint_every == 0) or bool(
                    rc.checkpoint_interval and _time.perf_counter() - last_ckpt_wall >= rc.checkpoint_interval))
                signum = self._signal or 0
                if comm.size > 1:  # the ranks decide together (wall clocks and signals differ)
                    due, signum = comm.allreduce(int(due), "max"), comm.allreduce(signum, "max")
                if due:
                    checkpoint()
                if signum:
                    checkpoint()
                    monitor.finish("interrupted", last_ckpt)
                    raise RunInterrupted(signum, m.time, m.step_count, last_ckpt)
            checkpoint(*(cut_short or ()))
            monitor.finish("finished", last_ckpt)
        except SimulationError as exc:
            if out is not None and good is not None:
                self._write_failure(out / "failure", good, exc, n_out)
            monitor.finish("failed", last_ckpt, str(exc))
            raise
        except OSError as exc:  # every write is atomic: what was written before is whole
            error = OutputError(exc, m.time, m.step_count, last_ckpt)
            with contextlib.suppress(OSError):
                monitor.finish("failed", last_ckpt, str(error))
            raise error from None
        finally:
            self._restore_signal_handlers(previous)
            monitor.close()
            if csv is not None:
                csv.close()
        result.steps = m.step_count
        result.wall_seconds = _time.perf_counter() - t0
        return result

    def _restore(self, path: Path) -> int:
        arrays, attrs = read_checkpoint(path)
        if attrs.get("case") != self.config.case:
            raise CheckpointError(f"{path}: written by case {attrs.get('case')!r}, not {self.config.case!r}.")
        if attrs.get("problem_digest") != self.config.problem_digest():
            raise CheckpointError(
                f"{path}: written for a different problem (digest {attrs.get('problem_digest')}, this case "
                f"{self.config.problem_digest()}); only [numerics] and [run] keys may change on resume. "
                "The checkpoint's configuration is stored in its 'config_toml' attribute.")
        changed = _changed_numerics(attrs.get("config_toml", ""), self.config)
        if changed:
            print(f"shipsph: note: resuming with changed numerics ({changed}); the run will not reproduce an "
                  "uninterrupted one bit for bit.", file=sys.stderr)
        restore_model(self.model, arrays, attrs, str(path))
        if self.comm.size > 1:  # the checkpoint holds every particle: split it over this run's ranks
            self.model.distribute(self.comm, self.model.balance_every, self.model.balance_threshold,
                                  self.model.balance_by)
            if self.comm.rank:  # counters are summed over the ranks: keep the restored total once
                self.model.stats.clamp_events = 0
                if self.model.openings is not None:
                    self.model.openings.totals[:] = 0.0
        return int(attrs["n_out"])

    def _write_failure(self, folder: Path, good, exc: SimulationError, n_out: int) -> None:
        """The offending particles now, and the last good state (snapshot + checkpoint)."""
        m = self.model
        bad_nan, bad_rho, bad_out = self._bad_particles()
        bad = bad_nan | bad_rho | bad_out
        st = m.store
        flags = np.stack([bad_nan, bad_rho, bad_out]).astype(np.int8)[:, bad]
        parts = self.comm.gather((st.positions[:, bad], st.velocities[:, bad], st["rho"][bad], st.ids[bad], flags))
        t_bad = m.time
        with swapped_in(m, good):  # the model holds the last good state inside the block
            v = self._view()  # collective
            if parts is None:
                return
            folder.mkdir(parents=True, exist_ok=True)
            cat = lambda k: np.concatenate([p[k] for p in parts], axis=-1)  # noqa: E731
            pos, vel, rho, ids, fl = cat(0), cat(1), cat(2), cat(3), cat(4)
            write_vtkhdf(folder / "offending_particles.vtkhdf", np.nan_to_num(pos.T),
                         {"velocity": vel.T, "density": rho, "global_id": ids, "nan": fl[0],
                          "density_out_of_band": fl[1], "outside_domain": fl[2]}, time=t_bad)
            self.snapshot(folder / "last_good_state.vtkhdf", m=v)
            arrays, attrs = model_arrays(v)
            attrs.update(n_out=n_out, case=self.config.case, config_toml=self.config.to_toml(),
                         problem_digest=self.config.problem_digest(), threads=_threads())
            write_checkpoint(folder / "last_good_state.h5", arrays, attrs)
            write_text_atomic(folder / "README.txt", f"{exc}\n\noffending_particles.vtkhdf: the particles that "
                              "tripped the guard, one step after\nlast_good_state.vtkhdf / last_good_state.h5: the "
                              f"state at t = {good.time:.6g} s (step {good.step}), a snapshot for ParaView and a "
                              "checkpoint\nfor `shipsph run ... --resume failure/last_good_state.h5`.\n")

    # -- signals -------------------------------------------------------------------------
    def _install_signal_handlers(self):
        self._signal = None
        if threading.current_thread() is not threading.main_thread():
            return None

        def handler(signum, frame):
            if self._signal is not None:  # second signal: stop now
                signal.signal(signum, signal.SIG_DFL)
                raise KeyboardInterrupt
            self._signal = signum

        return {s: signal.signal(s, handler) for s in (signal.SIGINT, signal.SIGTERM)}

    def _restore_signal_handlers(self, previous) -> None:
        for s, h in (previous or {}).items():
            signal.signal(s, h)


def _resolve_resume(resume, out: Path | None) -> Path | None:
    if str(resume) == "auto":
        if out is None:
            raise ConfigError("--resume auto needs an output folder (--out) to look for checkpoints in.")
        skipped: list = []
        path = newest_valid_checkpoint(out / "checkpoints", skipped)
        for bad, reason in skipped:
            print(f"shipsph: warning: skipping checkpoint {bad.name}: {reason}", file=sys.stderr)
        return path
    path = Path(resume)
    read_checkpoint(path)  # raises CheckpointError with the reason
    return path


def _changed_numerics(toml_text: str, cfg) -> str:
    import tomllib

    try:
        old = tomllib.loads(toml_text).get("numerics", {})
    except tomllib.TOMLDecodeError:
        return ""
    new = cfg.to_dict()["numerics"]
    # the thread count never changes the answer (every sum runs in the (cell, id) order; tests/test_mpi.py)
    return ", ".join(f"{k}: {old[k]!r} -> {v!r}" for k, v in new.items()
                     if k in old and old[k] != v and k != "threads")


def _threads() -> int:
    from shipsph.backend import get_threads

    return int(get_threads())

