"""Read-only diagnostics of a model state."""

from shipsph.diagnostics.conservation import summary
from shipsph.diagnostics.elevation import colour, elevation
from shipsph.diagnostics.free_surface import free_surface
from shipsph.diagnostics.probes import centre_of_mass, column_top, pressure_at, surge_front
from shipsph.diagnostics.vorticity import vorticity

__all__ = ["summary", "surge_front", "column_top", "pressure_at", "centre_of_mass", "vorticity", "free_surface", "elevation", "colour"]
