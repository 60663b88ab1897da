"""Why a run stopped before t_end, each with what the user can do about it."""

from __future__ import annotations

import signal
from pathlib import Path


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


class CallbackError(RuntimeError):
    """A callback registered with ``Simulation.add_callback`` raised; the run wrote a checkpoint
    of the state it had reached (the step was complete) and stopped. ``__cause__`` is the
    callback's own exception (None on the ranks where it did not raise)."""

    def __init__(self, name: str, what: str, time: float, step: int, checkpoint: Path | None):
        self.name, self.time, self.step, self.checkpoint = name, time, step, checkpoint
        where = (f"; checkpoint {checkpoint} (continue with --resume auto, or run(resume='auto'), once it is fixed)"
                 if checkpoint else "")
        super().__init__(f"callback {name!r} failed at t = {time:.6g} s (step {step}): {what}{where}")
