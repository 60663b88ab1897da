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
    16 lambda/U; `shipsph post` measures the wavelength along the track against
    U^2 k = g tanh(k d) (METHOD 9.5: within 3 %; measured -0.4 %), and compares the field with
    linear theory measured the same way: the theory's own wavelength must come out exact (0.5 %),
    and the SPH trough under the patch and first crest behind it within 20 % of the theory's
    (measured -16 % and -9 %: the artificial viscosity, nu ~ alpha h c0, lowers them; not a METHOD
    criterion, a guard against a change that loses the waves)."""
    out = tmp_path / "kelvin2d"
    res = build("kelvin2d", ["run.progress=false"]).run(out)
    assert res.column("inside_walls").max() == 0
    assert main(["post", str(out)]) == 0
    summary = json.loads((out / "post" / "summary.json").read_text())
    assert summary["waves_measured"] >= 2
    assert abs(summary["wavelength_error"]) < 0.03, summary
    lin = summary["linear_theory"]
    assert abs(lin["wavelength_error"]) < 0.005, lin
    assert summary["trough"] == pytest.approx(lin["trough"], rel=0.2)
    assert summary["crest_behind"] == pytest.approx(lin["crest_behind"], rel=0.2)
    assert (out / "post" / "wave_cuts.png").stat().st_size > 1000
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


def _patch_case():
    g, b = 9.81, 0.1
    U = math.sqrt(g * b)
    return dict(speed=U, radius=b, p0=0.1 * 1000.0 * g * b, g=g, rho=1000.0), 2 * math.pi * U**2 / g


def test_linear_theory_of_a_2d_line_load_gives_the_far_field_amplitude_and_wavelength():
    """Deep water: behind p0 exp(-x^2/b^2) the steady train has the wavelength 2 pi U^2/g and the
    amplitude 2 k0 p0 b sqrt(pi) exp(-k0^2 b^2/4) / (rho g) (Lamb, art. 242); none upstream."""
    from shipsph.diagnostics.linear_waves import patch_elevation

    kw, lam = _patch_case()
    dx = lam / 32
    xs = np.arange(-3 * lam, 6 * lam, dx)
    eta = patch_elevation(xs, None, x0=0.0, dim=2, damping=0.0002, wavelengths=8192, **kw)
    k0 = kw["g"] / kw["speed"] ** 2
    amplitude = 2 * k0 * kw["p0"] * kw["radius"] * math.sqrt(math.pi) * math.exp(-0.25 * (k0 * kw["radius"]) ** 2) \
        / (kw["rho"] * kw["g"])
    behind = (xs > 2 * lam) & (xs < 4 * lam)
    assert 0.5 * (eta[behind].max() - eta[behind].min()) == pytest.approx(amplitude, rel=0.03)
    assert wavelength(xs, eta, 1 * lam, 5 * lam)[0] == pytest.approx(lam, rel=0.002)
    assert np.abs(eta[xs < -1.5 * lam]).max() < 0.01 * amplitude


def test_linear_kelvin_pattern_measured_like_the_sph_field():
    """The 3D pattern of METHOD 9.5 (depth lambda/2): the cusp-line measure (locus of the largest
    |eta| off the track) reaches the Kelvin angle 19.47 +- 1.5 deg only far behind the patch, and
    gives about 14.7 deg in the window 1-3.5 lambda that the METHOD's domain allows: the Airy
    maximum of the cusp waves lies inside the caustic, by a distance that grows like x^(1/3)."""
    from shipsph.cases.channel import kelvin_wavelength
    from shipsph.diagnostics.linear_waves import patch_elevation

    kw, lam = _patch_case()
    depth = lam / 2
    dx = lam / 16
    xs = np.arange(-lam, 31 * lam, dx)
    ys = np.arange(0.0, 12 * lam, dx)
    eta = patch_elevation(xs, ys, x0=0.0, depth=depth, **kw)
    track = eta[:, 0]
    assert wavelength(xs, track, 5 * lam, 25 * lam)[0] == pytest.approx(kelvin_wavelength(kw["speed"], depth), rel=0.002)
    far, _, _ = cusp_angle(xs, ys, eta, 0.0, 0.0, 10 * lam, 30 * lam, y_min=0.25 * lam, envelope=0.5 * lam)
    near, _, _ = cusp_angle(xs, ys, eta, 0.0, 0.0, 1 * lam, 3.5 * lam, y_min=0.25 * lam, envelope=0.5 * lam)
    assert abs(far - math.degrees(math.asin(1 / 3))) < 1.5, far
    assert 13.5 < near < 16.0, near
