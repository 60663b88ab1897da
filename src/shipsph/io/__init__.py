"""Output: VTKHDF particle snapshots with a .series index, CSV time series, atomic writes."""

from shipsph.io.atomic import atomic_path, write_text_atomic
from shipsph.io.timeseries import CsvWriter
from shipsph.io.vtkhdf import SeriesIndex, read_vtkhdf, write_vtkhdf

__all__ = ["atomic_path", "write_text_atomic", "CsvWriter", "write_vtkhdf", "read_vtkhdf", "SeriesIndex"]
