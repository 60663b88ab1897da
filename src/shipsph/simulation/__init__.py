"""The time loop: schedules, outputs, checkpoints, guards, monitoring."""

from shipsph.simulation.runner import RunInterrupted, RunResult, Simulation, SimulationError

__all__ = ["Simulation", "SimulationError", "RunInterrupted", "RunResult"]
