"""VTU + PVD particle output: the fallback for readers without VTKHDF support.

Each snapshot is an XML UnstructuredGrid (``.vtu``) of vertex cells with its arrays
inline as base64 binary (``header_type="UInt64"``, little endian), readable by ParaView,
VisIt and the ``vtk`` Python package. A ``.pvd`` collection lists the snapshots with
their times. Both files are written atomically.
"""

from __future__ import annotations

import base64
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np

from shipsph.files import atomic_path, write_text_atomic
from shipsph.io.timeindex import TimeIndex

_VTK_TYPES = {np.dtype("float64"): "Float64", np.dtype("float32"): "Float32", np.dtype("int64"): "Int64",
              np.dtype("int32"): "Int32", np.dtype("int8"): "Int8", np.dtype("uint8"): "UInt8"}
_NP_TYPES = {v: k for k, v in _VTK_TYPES.items()}


def _encode(arr: np.ndarray) -> str:
    raw = np.ascontiguousarray(arr).astype(arr.dtype.newbyteorder("<"), copy=False).tobytes()
    return base64.b64encode(np.uint64(len(raw)).tobytes() + raw).decode("ascii")


def _array_xml(name: str, arr: np.ndarray) -> str:
    arr = np.asarray(arr)
    if arr.dtype not in _VTK_TYPES:
        arr = arr.astype(np.float64)
    ncomp = 1 if arr.ndim == 1 else arr.shape[1]
    return (f'<DataArray type="{_VTK_TYPES[arr.dtype]}" Name="{name}" NumberOfComponents="{ncomp}" '
            f'format="binary">{_encode(arr)}</DataArray>')


def write_vtu(path, points: np.ndarray, point_data: dict, time: float | None = None) -> None:
    """points: (n, 3); point_data: name -> (n,) or (n, 3) arrays."""
    points = np.ascontiguousarray(points, dtype=np.float64)
    n = points.shape[0]
    parts = ['<?xml version="1.0"?>',
             '<VTKFile type="UnstructuredGrid" version="1.0" byte_order="LittleEndian" header_type="UInt64">',
             "<UnstructuredGrid>"]
    if time is not None:
        parts.append(f'<FieldData>{_array_xml("TimeValue", np.array([time], dtype=np.float64))}</FieldData>')
    parts.append(f'<Piece NumberOfPoints="{n}" NumberOfCells="{n}">')
    parts.append("<PointData>")
    for name, arr in point_data.items():
        if np.asarray(arr).shape[0] != n:
            raise ValueError(f"point field {name!r} has {np.asarray(arr).shape[0]} values for {n} points")
        parts.append(_array_xml(name, arr))
    parts.append("</PointData>")
    parts.append(f"<Points>{_array_xml('Points', points)}</Points>")
    parts.append("<Cells>")
    parts.append(_array_xml("connectivity", np.arange(n, dtype=np.int64)))
    parts.append(_array_xml("offsets", np.arange(1, n + 1, dtype=np.int64)))
    parts.append(_array_xml("types", np.ones(n, dtype=np.uint8)))
    parts.append("</Cells></Piece></UnstructuredGrid></VTKFile>\n")
    with atomic_path(path) as tmp:
        Path(tmp).write_text("\n".join(parts))


def _decode(elem) -> np.ndarray:
    raw = base64.b64decode(elem.text.strip())
    size = int(np.frombuffer(raw[:8], dtype="<u8")[0])
    arr = np.frombuffer(raw[8 : 8 + size], dtype=_NP_TYPES[elem.get("type")].newbyteorder("<"))
    ncomp = int(elem.get("NumberOfComponents", "1"))
    return arr.reshape(-1, ncomp) if ncomp > 1 else arr


def read_vtu(path) -> tuple[np.ndarray, dict, float | None, dict]:
    """Read a snapshot written by ``write_vtu``: (points, point_data, time, cells)."""
    root = ET.parse(path).getroot()
    grid = root.find("UnstructuredGrid")
    tv = grid.find("FieldData/DataArray[@Name='TimeValue']")
    piece = grid.find("Piece")
    data = {e.get("Name"): _decode(e) for e in piece.find("PointData")}
    points = _decode(piece.find("Points/DataArray"))
    cells = {e.get("Name"): _decode(e) for e in piece.find("Cells")}
    return points, data, (float(_decode(tv)[0]) if tv is not None else None), cells


class PvdIndex(TimeIndex):
    """A ParaView ``.pvd`` collection (XML)."""

    def _read(self) -> list[dict]:
        root = ET.parse(self.path).getroot()
        return [{"name": d.get("file"), "time": float(d.get("timestep"))} for d in root.iter("DataSet")]

    def _write(self) -> None:
        rows = "\n".join(f'  <DataSet timestep="{f["time"]!r}" part="0" file="{f["name"]}"/>' for f in self.files)
        write_text_atomic(self.path, '<?xml version="1.0"?>\n<VTKFile type="Collection" version="1.0">\n'
                          f"<Collection>\n{rows}\n</Collection>\n</VTKFile>\n")
