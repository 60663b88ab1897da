"""Simulation: run a Model to t_end, a loop of steps with actions registered on schedules.

After every step the loop asks each registered action's schedule (``simulation.schedules``)
whether it is due, in this order: the guard (NaN, density, domain: ``simulation.guards``),
progress, the outputs (a row of ``diagnostics.csv`` with the case's probes, ``status.json``
and, on the snapshot schedule, a particle file indexed by ``particles.vtkhdf.series`` or
``particles.pvd``: ``simulation.writers``), the user's callbacks (``Simulation.add_callback``),
the stop at ``run.max_steps``, checkpoints (on a step or wall-clock interval) and signals
(SIGINT/SIGTERM: a checkpoint, then stop). The loop lands exactly on each output time and on
t_end; a checkpoint is also written at the end. ``run(resume=...)`` continues from one bit
for bit.
"""

from __future__ import annotations

import contextlib
import functools
import signal
import sys
import threading
import time as _time
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Callable

import numpy as np

from shipsph.config import ConfigError, NumericsConfig
from shipsph.io import CheckpointError, newest_valid_checkpoint, read_checkpoint
from shipsph.parallel import LoadBalancer, get_comm
from shipsph.simulation import guards, writers
from shipsph.simulation.errors import CallbackError, OutputError, RunInterrupted, SimulationError
from shipsph.simulation.monitor import Monitor
from shipsph.simulation.restart import capture, restore_model
from shipsph.simulation.schedules import EVERY_STEP, OutputTimes, SimTime, Steps, WallClock
from shipsph.simulation.view import GlobalView


@dataclass
class RunResult:
    rows: list = field(default_factory=list)
    steps: int = 0
    wall_seconds: float = 0.0
    out_dir: Path | None = None
    resumed_from: Path | None = None
    view: object = None  # the whole run at its last output (rank 0), as ``Simulation.view()`` gives it

    def column(self, name: str) -> np.ndarray:
        return np.array([r[name] for r in self.rows])


@dataclass
class Callback:
    name: str
    schedule: object
    fn: Callable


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
        self.callbacks: list[Callback] = []
        self._signal = None
        self.comm = get_comm()
        self.view = GlobalView(model, self.comm)
        if self.comm.size > 1:
            rc = config.run
            model.distribute(self.comm, LoadBalancer(rc.balance_every, rc.balance_threshold, rc.balance_by))

    def add_callback(self, fn: Callable, *, steps: int = 0, time: float = 0.0, name: str = "") -> Callback:
        """Call ``fn(sim)`` after every ``steps``-th step, or after the first step that reaches each
        multiple of ``time`` [s] (steps are not shortened for it: a callback never changes the
        answer). It runs on every MPI rank, after the outputs of the step and before its checkpoint;
        ``sim.model`` is this rank's part, ``sim.view()`` the whole run on rank 0 (collective).
        The schedule goes on from a restored checkpoint's step and time. If ``fn`` raises, the
        run writes a checkpoint and stops with a CallbackError."""
        if (steps > 0) == (time > 0):
            raise ValueError("add_callback needs exactly one of steps > 0 or time > 0")
        cb = Callback(name or getattr(fn, "__name__", "callback"), Steps(steps) if steps else SimTime(time), fn)
        self.callbacks.append(cb)
        return cb

    # -- what is measured and written (on the model, or the view ``m``) -----------------
    def row(self, m=None) -> dict:
        return writers.diagnostics_row(m or self.model, self.probes)

    def snapshot(self, path: Path, mask: np.ndarray | None = None, m=None) -> None:
        """Write the particles (or those in ``mask``) in the format of the file's suffix."""
        writers.write_snapshot(m or self.model, Path(path), mask)

    def check(self) -> None:
        """Raise SimulationError if any particle is NaN, off in density or out of the domain."""
        guards.check(self.model, self.comm, self.config.numerics)

    def write_checkpoint(self, folder: Path, n_out: int, m=None) -> Path:
        m = m or self.model
        return writers.Checkpoints(self.config, Path(folder)).write(m, n_out)

    # -- the loop ------------------------------------------------------------------------
    def run(self, out_dir=None, resume=None) -> RunResult:
        """resume: None (fresh), "auto" (newest valid checkpoint in OUT/checkpoints, else
        fresh) or a checkpoint path. With MPI every rank calls this; rank 0 writes."""
        out = Path(out_dir) if out_dir is not None else None
        path = _resolve_resume(resume, out) if resume is not None else None
        n_out = self._restore(path) if path is not None else 0
        loop = _Loop(self, out, path, n_out)
        previous = self._install_signal_handlers()
        try:
            loop.run()
        except SimulationError as exc:
            loop.failed(exc)
            raise
        except OSError as exc:  # every write is atomic: what was written before is whole
            raise loop.output_error(exc) from None
        finally:
            self._restore_signal_handlers(previous)
            loop.close()
        return loop.result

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
        m = self.model
        restore_model(m, arrays, attrs, str(path))
        if self.comm.size > 1:  # the checkpoint holds every particle: split it over this run's ranks
            m.distribute(self.comm, m.balancer)
            if self.comm.rank:  # counters are summed over the ranks: keep the restored total once
                m.load_state({**m.state_dict(), **{k: 0 for k in m.summed_keys()}})
        return int(attrs["n_out"])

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


class _Loop:
    """One call of ``Simulation.run``: the writers, the schedules and the registered actions."""

    def __init__(self, sim: Simulation, out: Path | None, resumed_from: Path | None, n_out: int):
        self.sim, self.m, self.comm, self.out = sim, sim.model, sim.comm, out
        rc = sim.config.run
        self.result = RunResult(out_dir=out, resumed_from=resumed_from)
        root = sim.comm.rank == 0
        self.outputs = OutputTimes(rc.output_interval, rc.t_end, n_out)
        self.writer = writers.Outputs(sim.name, sim.config, sim.probes, sim.reference, out if root else None,
                                      resumed_from is not None, n_out)
        if resumed_from is not None:
            self.writer.resume_series(self.m.time)
        self.checkpoints = writers.Checkpoints(sim.config, out / "checkpoints" if out is not None else None)
        self.checkpoint_steps = Steps(rc.checkpoint_every)
        self.checkpoint_clock = WallClock(rc.checkpoint_interval, sim.comm)
        self.monitor = Monitor(sim.name, out if root else None, rc.progress and root, rc.t_end, self.m, sim.comm.size)
        self.good = self.cut_short = None
        self.last_output_time = None
        self.ended = False
        self.t0 = _time.perf_counter()
        self.actions = [Callback("guard", EVERY_STEP, self._guard),
                        Callback("progress", EVERY_STEP, self._progress),
                        Callback("outputs", self.outputs, self._output),
                        *(Callback(cb.name, cb.schedule, functools.partial(self._user, cb)) for cb in sim.callbacks),
                        Callback("max_steps", EVERY_STEP, self._max_steps),
                        Callback("checkpoints", EVERY_STEP, self._checkpoint_if_due),
                        Callback("signals", EVERY_STEP, self._signals)]
        for a in self.actions:
            a.schedule.start(self.m)
        self.checkpoint_steps.start(self.m)
        self.checkpoint_clock.start(self.m)

    def run(self) -> None:
        m, outputs = self.m, self.outputs
        if self.result.resumed_from is None:
            self.output()
        while not outputs.ended(m):
            self.good, n_before, next_out = capture(m), outputs.count, outputs.next_time
            dt_max = outputs.dt_max(m)
            self.dt = m.step(dt_max=dt_max)
            self.ended = outputs.ended(m)
            # a last step cut short by t_end alone (t_end off the output grid) is not a step of the
            # longer run: the final checkpoint holds the state before it, so that a run extended with
            # --resume auto --set run.t_end=LATER takes the straight run's steps, bit for bit
            cut = self.ended and self.dt == dt_max and outputs.t_end < next_out
            self.cut_short = (self.good, n_before) if cut else None
            if self.after_step():
                break
        self.checkpoint(*(self.cut_short or ()))
        self.monitor.finish("finished", self.checkpoints.last)
        self.result.steps = m.step_count
        self.result.wall_seconds = _time.perf_counter() - self.t0

    def after_step(self) -> bool:
        """The due actions, in their order; True when one stops the loop."""
        return any(a.schedule.due(self.m) and a.fn() for a in self.actions)

    # -- the actions ---------------------------------------------------------------------
    def _guard(self) -> None:
        guards.check(self.m, self.comm, self.sim.config.numerics)

    def _progress(self) -> None:
        self.monitor.step(self.dt)

    def _output(self) -> None:
        self.output(final=self.ended)  # the snapshot at t_end, wherever the snapshot schedule is

    def _max_steps(self) -> bool:
        limit = self.sim.config.run.max_steps
        if not (limit and self.m.step_count >= limit):
            return False
        if self.last_output_time != self.m.time:
            # the last state, off the output schedule: not counted, so that a resumed run writes the
            # next scheduled output at its time (and replaces this row and snapshot with it)
            self.output(final=True, counted=False)
        return True

    def _checkpoint_if_due(self) -> None:
        # not at the run's last step, whose checkpoint the end writes (or the state before it)
        if not self.ended and (self.checkpoint_steps.due(self.m) | self.checkpoint_clock.due(self.m)):
            self.checkpoint()

    def _signals(self) -> None:
        signum = self.sim._signal or 0
        if self.comm.size > 1:  # the ranks decide together (signals reach them at different steps)
            signum = self.comm.allreduce(signum, "max")
        if signum:
            self.checkpoint()
            self.monitor.finish("interrupted", self.checkpoints.last)
            raise RunInterrupted(signum, self.m.time, self.m.step_count, self.checkpoints.last)

    def _user(self, cb: Callback) -> None:
        error = None
        try:
            cb.fn(self.sim)
        except Exception as exc:  # noqa: BLE001 - any error of user code stops the run cleanly
            error = exc
        failed = self.comm.allreduce(int(error is not None), "max") if self.comm.size > 1 else error is not None
        if not failed:
            return
        what = f"{type(error).__name__}: {error}" if error is not None else "it raised on another rank"
        self.checkpoint()
        self.monitor.finish("failed", self.checkpoints.last, f"callback {cb.name!r}: {what}")
        raise CallbackError(cb.name, what, self.m.time, self.m.step_count, self.checkpoints.last) from error

    # -- outputs and checkpoints (collective) --------------------------------------------
    def output(self, final: bool = False, counted: bool = True) -> None:
        v = self.sim.view()
        self.last_output_time = self.m.time
        if v is not None:
            row = self.writer.write(v, self.outputs.count, final)
            self.result.rows.append(row)
            if final:
                self.result.view = v
            self.monitor.output(row, self.checkpoints.last)
        self.outputs.count += counted

    def checkpoint(self, saved=None, n_saved: int = 0) -> None:
        """The model's state, or ``saved`` (with its output count ``n_saved``)."""
        if self.checkpoints.folder is None:
            return
        v = self.sim.view(saved)
        if v is not None:
            self.checkpoints.write(v, n_saved if saved is not None else self.outputs.count)
        self.checkpoint_clock.reset()

    # -- endings -------------------------------------------------------------------------
    def failed(self, exc: SimulationError) -> None:
        if self.out is not None and self.good is not None:
            guards.write_failure(self.out / "failure", self.m, self.comm, self.sim.view, self.good, exc,
                                 self.sim.config, self.outputs.count)
        self.monitor.finish("failed", self.checkpoints.last, str(exc))

    def output_error(self, exc: OSError) -> OutputError:
        error = OutputError(exc, self.m.time, self.m.step_count, self.checkpoints.last)
        with contextlib.suppress(OSError):
            self.monitor.finish("failed", self.checkpoints.last, str(error))
        return error

    def close(self) -> None:
        self.monitor.close()
        self.writer.close()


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
    # a key the checkpoint lacks came after it: before, the code did what the key's global default
    # does; a case may default to another value since (towing: numerics.wall_impedance)
    before = {**asdict(NumericsConfig()), **old}
    # the thread count never changes the answer (every sum runs in the (cell, id) order; tests/test_mpi.py)
    return ", ".join(f"{k}: {before[k]!r}{'' if k in old else ' (before the key existed)'} -> {v!r}"
                     for k, v in new.items() if before[k] != v and k != "threads")
