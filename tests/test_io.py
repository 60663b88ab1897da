"""VTKHDF snapshots: layout and round trip; atomic writes."""

from __future__ import annotations

import json

import h5py
import numpy as np

from shipsph.io import SeriesIndex, read_vtkhdf, write_vtkhdf


def test_vtkhdf_layout_and_round_trip(tmp_path):
    rng = np.random.default_rng(0)
    n = 57
    pts = rng.standard_normal((n, 3))
    fields = {"velocity": rng.standard_normal((n, 3)), "pressure": rng.standard_normal(n),
              "global_id": np.arange(n, dtype=np.int64)}
    path = tmp_path / "snap.vtkhdf"
    write_vtkhdf(path, pts, fields, time=1.25)
    with h5py.File(path) as f:
        root = f["VTKHDF"]
        assert root.attrs["Type"] == b"UnstructuredGrid"
        assert list(root.attrs["Version"]) == [2, 2]
        assert root["NumberOfPoints"][0] == n and root["NumberOfCells"][0] == n
        assert root["NumberOfConnectivityIds"][0] == n
        assert root["Points"].shape == (n, 3)
        np.testing.assert_array_equal(root["Offsets"][...], np.arange(n + 1))
        assert np.all(root["Types"][...] == 1)
    p2, f2, t = read_vtkhdf(path)
    np.testing.assert_array_equal(p2, pts)
    for k, v in fields.items():
        np.testing.assert_array_equal(f2[k], v)
    assert t == 1.25
    assert [p.name for p in tmp_path.iterdir()] == ["snap.vtkhdf"]  # no temporary left behind


def test_vtkhdf_readable_by_vtk_when_installed(tmp_path):
    import pytest

    vtk = pytest.importorskip("vtk")
    path = tmp_path / "snap.vtkhdf"
    write_vtkhdf(path, np.eye(3), {"pressure": np.array([1.0, 2.0, 3.0])})
    r = vtk.vtkHDFReader()
    r.SetFileName(str(path))
    r.Update()
    assert r.GetOutput().GetNumberOfPoints() == 3


def test_series_index(tmp_path):
    s = SeriesIndex(tmp_path / "p.vtkhdf.series")
    s.add("a.vtkhdf", 0.0)
    s.add("b.vtkhdf", 0.5)
    doc = json.loads((tmp_path / "p.vtkhdf.series").read_text())
    assert doc["file-series-version"] == "1.0"
    assert doc["files"] == [{"name": "a.vtkhdf", "time": 0.0}, {"name": "b.vtkhdf", "time": 0.5}]


def test_vtu_and_pvd_layout_and_round_trip(tmp_path):
    import xml.etree.ElementTree as ET

    from shipsph.io import PvdIndex, read_vtu, write_vtu

    rng = np.random.default_rng(1)
    n = 41
    pts = rng.standard_normal((n, 3))
    fields = {"velocity": rng.standard_normal((n, 3)), "pressure": rng.standard_normal(n),
              "kind": np.zeros(n, dtype=np.int32), "global_id": np.arange(n, dtype=np.int64) * 7}
    path = tmp_path / "snap.vtu"
    write_vtu(path, pts, fields, time=0.75)
    root = ET.parse(path).getroot()
    assert root.get("type") == "UnstructuredGrid" and root.get("header_type") == "UInt64"
    piece = root.find("UnstructuredGrid/Piece")
    assert piece.get("NumberOfPoints") == str(n) and piece.get("NumberOfCells") == str(n)
    p2, f2, t, cells = read_vtu(path)
    np.testing.assert_array_equal(p2, pts)
    for k, v in fields.items():
        np.testing.assert_array_equal(f2[k], v)
    assert t == 0.75
    np.testing.assert_array_equal(cells["offsets"], np.arange(1, n + 1))
    assert np.all(cells["types"] == 1)
    pvd = PvdIndex(tmp_path / "p.pvd")
    pvd.add("snap.vtu", 0.75)
    pvd.add("later.vtu", 1.5)
    pvd.keep_until(1.0)
    again = PvdIndex(tmp_path / "p.pvd")
    again.load()
    assert again.files == [{"name": "snap.vtu", "time": 0.75}]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["p.pvd", "snap.vtu"]


def test_vtu_and_pvd_readable_by_vtk_when_installed(tmp_path):
    import pytest

    vtk = pytest.importorskip("vtk")
    from vtk.util.numpy_support import vtk_to_numpy

    from shipsph.io import PvdIndex, write_vtu

    pts = np.random.default_rng(2).standard_normal((5, 3))
    write_vtu(tmp_path / "a.vtu", pts, {"pressure": np.arange(5.0), "velocity": pts * 2}, time=0.5)
    r = vtk.vtkXMLUnstructuredGridReader()
    r.SetFileName(str(tmp_path / "a.vtu"))
    r.Update()
    grid = r.GetOutput()
    assert grid.GetNumberOfPoints() == 5 and grid.GetNumberOfCells() == 5
    np.testing.assert_array_equal(vtk_to_numpy(grid.GetPoints().GetData()), pts)
    np.testing.assert_array_equal(vtk_to_numpy(grid.GetPointData().GetArray("pressure")), np.arange(5.0))
    np.testing.assert_array_equal(vtk_to_numpy(grid.GetPointData().GetArray("velocity")), pts * 2)
    PvdIndex(tmp_path / "a.pvd").add("a.vtu", 0.5)
    pr = vtk.vtkPVDReader() if hasattr(vtk, "vtkPVDReader") else None
    if pr is not None:
        pr.SetFileName(str(tmp_path / "a.pvd"))
        pr.Update()


def test_simulation_snapshots_read_by_vtk_when_installed(tmp_path):
    """A real run's VTKHDF snapshot read with VTK's own HDF reader: points and fields agree."""
    import pytest

    vtk = pytest.importorskip("vtk")
    from vtk.util.numpy_support import vtk_to_numpy

    from shipsph import cases

    for fmt in ("vtkhdf", "vtu"):
        sim = cases.build("dambreak2d", ["geometry.a_over_dx=6", "run.t_end=0.01", "run.output_interval=0.01",
                                         "run.progress=false", f"run.output_format={fmt}"])
        sim.run(tmp_path / fmt)
        snap = sorted((tmp_path / fmt / "particles").iterdir())[-1]
        r = vtk.vtkHDFReader() if fmt == "vtkhdf" else vtk.vtkXMLUnstructuredGridReader()
        r.SetFileName(str(snap))
        r.Update()
        grid = r.GetOutput()
        st = sim.model.store
        assert grid.GetNumberOfPoints() == st.n
        gid = vtk_to_numpy(grid.GetPointData().GetArray("global_id"))
        pts = vtk_to_numpy(grid.GetPoints().GetData())
        order = np.argsort(gid)
        mine = np.argsort(st.ids)
        np.testing.assert_array_equal(pts[order], st.positions.T[mine])
        for name in ("velocity", "pressure", "density", "volume", "kind"):
            assert grid.GetPointData().GetArray(name) is not None, (fmt, name)
    assert (tmp_path / "vtu" / "particles.pvd").exists()


def test_a_resumed_time_series_takes_the_newer_versions_added_columns(tmp_path):
    """A run resumed by a version that records more probes continues its diagnostics.csv: the
    old rows get nan in the new columns. A file with a column the run no longer writes is refused."""
    import pytest

    from shipsph.io.timeseries import CsvWriter

    path = tmp_path / "diagnostics.csv"
    old = CsvWriter(path, ["time", "fx"])
    for t in (0.0, 0.1, 0.2):
        old.write({"time": t, "fx": 2 * t})
    old.close()
    new = CsvWriter(path, ["time", "fx", "fx_exchange"], keep_rows=2)
    assert new.last_kept == {"time": "0.1", "fx": "0.2", "fx_exchange": "nan"}
    new.write({"time": 0.15, "fx": 0.3, "fx_exchange": 0.5})
    new.close()
    assert path.read_text().splitlines() == ["time,fx,fx_exchange", "0.0,0.0,nan", "0.1,0.2,nan", "0.15,0.3,0.5"]
    with pytest.raises(ValueError, match=r"has columns this run does not write \(fx_exchange\)"):
        CsvWriter(path, ["time", "fx"], keep_rows=1)
