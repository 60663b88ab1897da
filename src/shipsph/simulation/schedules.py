"""When an action of the loop runs: every N steps, every T seconds of simulated time, every
S seconds of wall-clock time, or on the output times (which the loop lands on exactly).

Each schedule has ``start(model)``, called when a run starts or resumes (so that a restored
run goes on at the times the uninterrupted one would have used), and ``due(model)``, asked
once after every step. Only the output times shorten a step: every other schedule waits for
the first step that reaches its time, so that nothing registered on it changes the answer.
"""

from __future__ import annotations

import math
import time as _time

TOL = 1e-12  # relative: a time this close to a target counts as on it


class Steps:
    """Due after every ``every``-th step of the run (by the step count, which a checkpoint
    holds); ``every = 0``: never."""

    def __init__(self, every: int):
        if every < 0:
            raise ValueError(f"a step schedule needs every >= 0, not {every}")
        self.every = int(every)

    def start(self, model) -> None:
        pass

    def due(self, model) -> bool:
        return self.every > 0 and model.step_count % self.every == 0

    def __repr__(self) -> str:
        return f"every {self.every} steps"


EVERY_STEP = Steps(1)


class SimTime:
    """Due at the end of the first step that reaches each multiple of ``interval`` [s]."""

    def __init__(self, interval: float):
        if not interval > 0.0 or not math.isfinite(interval):
            raise ValueError(f"a time schedule needs a finite interval > 0, not {interval}")
        self.interval = float(interval)
        self.next = self.interval

    def _after(self, t: float) -> float:
        """The first multiple of the interval beyond ``t`` (one that ``t`` is on has been served)."""
        return self.interval * (math.floor(t / self.interval * (1.0 + TOL)) + 1)

    def start(self, model) -> None:
        self.next = self._after(model.time)

    def due(self, model) -> bool:
        if model.time < self.next * (1.0 - TOL):
            return False
        self.next = self._after(model.time)
        return True

    def __repr__(self) -> str:
        return f"every {self.interval:g} s"


class WallClock:
    """Due once ``seconds`` of wall-clock time have passed since it started or was ``reset``;
    ``seconds = 0``: never. With a communicator the ranks decide together (clocks differ)."""

    def __init__(self, seconds: float, comm=None):
        self.seconds, self.comm = float(seconds), comm
        self.last = _time.perf_counter()

    def start(self, model) -> None:
        self.reset()

    def reset(self) -> None:
        self.last = _time.perf_counter()

    def due(self, model) -> bool:
        due = self.seconds > 0.0 and _time.perf_counter() - self.last >= self.seconds
        if self.comm is not None and self.comm.size > 1:
            due = bool(self.comm.allreduce(int(due), "max"))
        return due


class OutputTimes:
    """The output schedule: output k at k * interval (the first at t = 0), t_end always one.
    ``count`` is the number of outputs written (a checkpoint holds it); the loop ends each
    step on the next output time or t_end at the latest (``dt_max``)."""

    def __init__(self, interval: float, t_end: float, count: int = 0):
        self.interval, self.t_end, self.count = float(interval), float(t_end), int(count)

    def start(self, model) -> None:
        pass

    @property
    def next_time(self) -> float:
        return self.interval * self.count

    def dt_max(self, model) -> float:
        return max(min(self.t_end, self.next_time) - model.time, 1e-300)

    def ended(self, model) -> bool:
        return model.time >= self.t_end * (1.0 - TOL)

    def due(self, model) -> bool:
        return model.time >= min(self.t_end, self.next_time) * (1.0 - TOL) or self.ended(model)
