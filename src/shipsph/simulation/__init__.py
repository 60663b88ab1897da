"""The time loop: schedules, outputs, checkpoints, guards, monitoring, user callbacks."""

from shipsph.simulation.errors import CallbackError, OutputError, RunInterrupted, SimulationError
from shipsph.simulation.runner import RunResult, Simulation

__all__ = ["Simulation", "SimulationError", "OutputError", "RunInterrupted", "CallbackError", "RunResult"]
