"""The time loop: schedules, outputs, checkpoints, guards, monitoring."""

from shipsph.simulation.runner import OutputError, RunInterrupted, RunResult, Simulation, SimulationError

__all__ = ["Simulation", "SimulationError", "OutputError", "RunInterrupted", "RunResult"]
