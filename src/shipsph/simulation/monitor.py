"""Live monitoring: a tqdm bar on a terminal (log rows otherwise) and ``status.json``.

``status.json`` is rewritten atomically at every output, at the end and on failure or
interruption, so a script (or a person over ssh) can read where a run is without parsing
logs: state, simulated time, step, steps per second, estimated time left, the wall time of
this process from its ``first_step`` on (0, or the step a resumed run started from) on its
threads and ranks, the newest
checkpoint and the last diagnostics row.
"""

from __future__ import annotations

import json
import math
import os
import sys
import time as _time
from pathlib import Path

from shipsph.io import write_text_atomic

LOG_EVERY_S = 10.0  # minimum wall time between log rows when not on a terminal


class Monitor:
    def __init__(self, name: str, out: Path | None, progress: bool, t_end: float, model, ranks: int = 1):
        from shipsph.backend import get_threads

        self.name, self.out, self.t_end, self.model = name, out, t_end, model
        self.threads, self.ranks = int(get_threads()), int(ranks)  # the cost's context, for a later report
        self.t_start_sim = model.time
        self.step_start = model.step_count
        self.wall0 = _time.perf_counter()
        self.started = _time.strftime("%Y-%m-%dT%H:%M:%S%z")
        self.bar = None
        self.log = progress and not sys.stderr.isatty()
        self._last_log = -math.inf
        self._last_row: dict = {}
        if progress and sys.stderr.isatty():
            from tqdm import tqdm

            self.bar = tqdm(total=t_end, initial=model.time, unit="s(sim)", desc=name,
                            bar_format="{l_bar}{bar}| {n:.4g}/{total:.4g} s [{elapsed}<{remaining}{postfix}]")

    # -- rates ---------------------------------------------------------------------------
    def _rates(self) -> tuple[float, float]:
        wall = max(_time.perf_counter() - self.wall0, 1e-9)
        steps = self.model.step_count - self.step_start
        sim = self.model.time - self.t_start_sim
        eta = (self.t_end - self.model.time) * wall / sim if sim > 0 else math.nan
        return steps / wall, eta

    def step(self, dt: float) -> None:
        if self.bar is not None:
            self.bar.update(dt)
            sps, _ = self._rates()
            self.bar.set_postfix_str(f"{sps:.3g} steps/s", refresh=False)

    def output(self, row: dict, checkpoint: Path | None) -> None:
        self._last_row = row
        self._status("running", checkpoint)
        now = _time.perf_counter()
        if self.log and (now - self._last_log >= LOG_EVERY_S or self.model.time >= self.t_end * (1 - 1e-12)):
            self._last_log = now
            sps, eta = self._rates()
            print(f"[{self.name}] t = {self.model.time:.5g}/{self.t_end:.5g} s, step {self.model.step_count}, "
                  f"{sps:.3g} steps/s, ETA {eta:.0f} s, max|u| = {row.get('max_u', math.nan):.3g} m/s",
                  file=sys.stderr, flush=True)

    def finish(self, state: str, checkpoint: Path | None, message: str = "") -> None:
        self._status(state, checkpoint, message)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()
            self.bar = None

    def _status(self, state: str, checkpoint: Path | None, message: str = "") -> None:
        if self.out is None:
            return
        sps, eta = self._rates()
        m = self.model
        status = {
            "case": self.name, "state": state, "message": message, "pid": os.getpid(),
            "started": self.started, "updated": _time.strftime("%Y-%m-%dT%H:%M:%S%z"),
            "time": m.time, "t_end": self.t_end, "step": m.step_count, "n_particles": m.store.n,
            "steps_per_second": sps, "eta_seconds": None if math.isnan(eta) else eta,
            "wall_seconds": _time.perf_counter() - self.wall0, "first_step": self.step_start,
            "threads": self.threads, "ranks": self.ranks,
            "checkpoint": str(checkpoint) if checkpoint else None,
            "last_row": {k: (v if isinstance(v, (int, str)) or math.isfinite(v) else None)
                         for k, v in self._last_row.items()},
        }
        write_text_atomic(self.out / "status.json", json.dumps(status, indent=1))
