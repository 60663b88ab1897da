"""The time loop: schedules, outputs, guards, progress."""

from shipsph.simulation.runner import RunResult, Simulation, SimulationError

__all__ = ["Simulation", "SimulationError", "RunResult"]
