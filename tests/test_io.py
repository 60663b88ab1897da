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
