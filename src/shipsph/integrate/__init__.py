"""Time integration on the packed prognostic block."""

from shipsph.integrate.rk4 import RK4, RatesModel

__all__ = ["RK4", "RatesModel"]
