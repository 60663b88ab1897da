"""Wave measurements (diagnostics/waves.py), the 2D Kelvin wave train (METHOD.md 9.5, reduced)
and `shipsph post` on saved output."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from shipsph.cases import build
from shipsph.cli.main import main
from shipsph.diagnostics.waves import WaveField, cusp_angle, wave_cut, wavelength, zero_crossings


def test_wave_field_mean_and_rms_skip_missing_samples():
    f = WaveField(np.arange(3.0), np.arange(2.0))
    a = np.array([[1.0, 2.0], [3.0, np.nan], [0.0, 0.0]])
    f.add(a, 0.0)
    f.add(a + 2.0, 1.0)
    assert np.allclose(f.mean, [[2.0, 3.0], [4.0, np.nan], [1.0, 1.0]], equal_nan=True)
    assert np.allclose(f.rms[~np.isnan(a)], 1.0)
    assert f.times == [0.0, 1.0]


def test_wave_cut_interpolates_between_rows():
    xs, ys = np.arange(4.0), np.array([0.0, 1.0, 2.0])
    field = np.add.outer(xs, 10 * ys)  # eta = x + 10 y
    assert np.allclose(wave_cut(xs, ys, field, 1.25), xs + 12.5)


def test_wavelength_of_a_sine_from_zero_crossings():
    x = np.linspace(0.0, 10.0, 801)
    lam = 1.37
    eta = 0.02 * np.sin(2 * np.pi * x / lam + 0.3) + 0.005  # an offset is removed first
    got, waves = wavelength(x, eta, 1.0, 9.0)
    assert waves >= 5 and got == pytest.approx(lam, rel=1e-3)
    assert np.allclose(np.sin(2 * np.pi * zero_crossings(x, np.sin(2 * np.pi * x / lam)) / lam), 0.0, atol=1e-4)


def test_cusp_angle_of_a_synthetic_wedge():
    xs, ys = np.linspace(0.0, 10.0, 201), np.linspace(0.0, 5.0, 201)
    X, Y = np.meshgrid(xs, ys, indexing="ij")
    angle = 19.47
    ridge = np.tan(np.radians(angle)) * (X - 1.0)
    field = np.exp(-((Y - ridge) / 0.2) ** 2) * (X > 1.0)
    got, _, _ = cusp_angle(xs, ys, field, 1.0, 0.0, 3.0, 9.5, y_min=0.3)
    assert got == pytest.approx(angle, abs=0.3)


def test_kelvin2d_wavelength_within_3_percent_and_post_figures(tmp_path):
    """The reduced Kelvin case: steady waves behind a 2D pressure patch at Fr_b = 1, lambda/dx = 32,
    8 lambda/U; `shipsph post` measures the wavelength along the track against
    U^2 k = g tanh(k d) (METHOD 9.5: within 3 %)."""
    out = tmp_path / "kelvin2d"
    res = build("kelvin2d", ["run.progress=false"]).run(out)
    assert res.column("inside_walls").max() == 0
    assert main(["post", str(out)]) == 0
    summary = json.loads((out / "post" / "summary.json").read_text())
    assert summary["waves_measured"] >= 2
    assert abs(summary["wavelength_error"]) < 0.03, summary
    ref = json.loads((out / "reference.json").read_text())
    assert summary["wavelength_theory"] == pytest.approx(ref["wavelength"])
    assert ref["wavelength"] == pytest.approx(ref["deep_wavelength"] / math.tanh(2 * math.pi / ref["wavelength"] * ref["z_still"]), rel=1e-9)
    for name in ("elevation.png", "wave_cuts.png", "time_series.png", "waves.npz"):
        assert (out / "post" / name).stat().st_size > 1000, name
    waves = np.load(out / "post" / "waves.npz")
    assert waves["eta_mean"].shape == (waves["xs"].size, 1) and np.nanmax(np.abs(waves["eta_mean"])) > 0.01


def test_post_on_a_3d_channel_writes_the_map_cuts_and_transverse_cut(tmp_path):
    out = tmp_path / "ch3"
    build("channel3d", ["run.progress=false", "geometry.length=2.0", "run.t_end=0.4", "run.output_interval=0.1",
                        "run.snapshot_every=1"]).run(out)
    assert main(["post", str(out), "--window", "0.2", "--cut-y", "0.1", "--slab-x", "1.0"]) == 0
    summary = json.loads((out / "post" / "summary.json").read_text())
    assert summary["snapshots_averaged"] == 3 and summary["transverse_cut_x"] == 1.0
    assert summary["eta_max_abs"] < 0.5 * summary["dx"]  # a still-level stream
    for name in ("elevation.png", "wave_cuts.png", "time_series.png", "transverse_cut.png"):
        assert (out / "post" / name).stat().st_size > 1000, name


def test_post_refuses_a_folder_that_is_not_a_run(tmp_path, capsys):
    assert main(["post", str(tmp_path)]) == 2
    assert "not a run folder" in capsys.readouterr().err
