"""Read-only diagnostics of a model state."""

from shipsph.diagnostics.conservation import summary
from shipsph.diagnostics.probes import column_top, surge_front

__all__ = ["summary", "surge_front", "column_top"]
