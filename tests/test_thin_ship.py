"""Michell's thin-ship wave resistance (diagnostics/thin_ship.py) and the hull offsets it
integrates (geometry/offsets.py)."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from shipsph.diagnostics import thin_ship as ts
from shipsph.geometry import place_hull, wigley_hull, wigley_wetted_surface
from shipsph.geometry.offsets import hull_offsets, wigley_offsets

L, B, T = 1.0, 0.1, 0.0625  # the standard Wigley, L/B = 10, L/T = 16
S = wigley_wetted_surface(L, B, T)

#: C_w x 1e3 of this Wigley in deep water by an independent implementation of Michell's
#: integral, D. Read's (2009) Filon code as transcribed in noahbagz/ShipD
#: (ModifiedMichellCw.py: offsets integrated in the y = f form with the end terms, log-spaced
#: angles), run with 401 x 81 exact offsets and 20 000 angles (session 12)
READ_2009 = {0.2: 0.88751, 0.25: 1.06385, 0.3: 2.14152, 0.35: 1.24784, 0.4: 2.73373, 0.5: 4.51692}


def _cw(offsets, fr, depth=math.inf, exact=False):
    return ts.michell(offsets, [fr], L, S, depth=depth, wigley=(L, B, T) if exact else None)[0].c_w


@pytest.mark.parametrize("fr", sorted(READ_2009))
def test_the_wigley_against_an_independent_michell_code(fr):
    assert _cw(wigley_offsets(L, B, T), fr, exact=True) * 1e3 == pytest.approx(READ_2009[fr], rel=2e-4)


@pytest.mark.parametrize("depth", [math.inf, 1.0, 0.25, 0.12])
@pytest.mark.parametrize("fr", [0.25, 0.3, 0.5])
def test_offsets_integrated_exactly_agree_with_the_analytic_wigley(fr, depth):
    """Two ways: the bilinear offsets' Filon integral and the Wigley's closed-form x and z
    integrals, in deep water, at Fr_h < 1, near 1 and beyond (0.12 L: Fr_h = 0.72-1.44)."""
    exact = _cw(wigley_offsets(L, B, T), fr, depth, exact=True)
    assert _cw(wigley_offsets(L, B, T, nx=401, nz=81), fr, depth) == pytest.approx(exact, rel=1e-4)
    assert _cw(wigley_offsets(L, B, T), fr, depth) == pytest.approx(exact, rel=1e-3)


def test_deep_water_is_the_limit_of_finite_depth_and_shallow_water_has_its_critical_speed():
    off = wigley_offsets(L, B, T)
    assert _cw(off, 0.3, depth=5.0, exact=True) == pytest.approx(_cw(off, 0.3, exact=True), rel=1e-9)
    # towards the depth Froude number U/sqrt(gh) = 1 the drag rises (the transverse waves slow
    # down to the ship's speed), beyond it (no transverse waves) it falls: Fr = 0.5, h = 1-0.11 L
    by_fr_h = [_cw(off, 0.5, depth=(0.5 / fr_h) ** 2 * L, exact=True) for fr_h in (0.5, 0.9, 0.98, 1.05, 1.2, 1.5)]
    assert by_fr_h[0] < by_fr_h[1] < by_fr_h[2] and by_fr_h[2] > by_fr_h[3] > by_fr_h[4] > by_fr_h[5]
    with pytest.raises(ValueError, match="draft"):
        _cw(off, 0.3, depth=0.5 * T)


def test_the_dispersion_residue_against_the_damped_fourier_integral():
    """The finite-depth formula's own step: the drag of one submerged source m at depth zeta,
    -rho m phi_x, from the (alpha, beta) Fourier integral with a small Rayleigh damping eps
    (the radiation condition, the dispersion singularity left in place), against
    (rho/pi) int k^2 cos(theta) |Q|^2 / [tanh kh (1 - 2kh/sinh 2kh)] d theta, Q = m
    cosh(k(zeta + h))/cosh(kh): what ``michell_resistance`` integrates with Q = 2 U F."""
    g, U, rho, m = 1.0, 1.0, 1.0, 1.0
    k0, h, zeta, eps = g / U**2, 2.0, -0.3, 2e-4
    # the residue form
    theta = np.linspace(0.0, 0.5 * math.pi, 200001)[:-1]
    sec = 1.0 / np.cos(theta)
    k = ts.wave_numbers(sec, k0, h)
    kh = k * h
    q2 = ((np.exp(k * zeta) + np.exp(-k * (zeta + 2 * h))) / (1 + np.exp(-2 * kh))) ** 2
    integrand = k**2 * np.cos(theta) * q2 / (np.tanh(kh) * (1.0 - 4.0 * kh * np.exp(-2.0 * kh) / (1.0 - np.exp(-4.0 * kh))))
    residue = rho / math.pi * m**2 * np.trapezoid(integrand, theta)
    # the damped integral over the whole (alpha, beta) plane, in polar (kappa, theta), kappa
    # mapped onto the Lorentzian around the root k(theta): kappa = k + w tan(phi)
    th = np.linspace(-math.pi, math.pi, 801)[:-1] + math.pi / 800
    kr = ts.wave_numbers(1.0 / np.abs(np.cos(th)), k0, h)
    alpha_r = kr * np.cos(th)
    width = 2 * U**2 * np.abs(alpha_r) * eps / (g * np.tanh(kr * h) * (1 - 4 * kr * h * np.exp(-2 * kr * h) / (1 - np.exp(-4 * kr * h))))
    kmax = np.maximum(8.0 * kr, 60.0)
    phi = np.linspace(0.0, 1.0, 4001)[None, :]
    lo, hi = np.arctan(-kr / width)[:, None], np.arctan((kmax - kr) / width)[:, None]
    ph = lo + (hi - lo) * phi
    kap = kr[:, None] + width[:, None] * np.tan(ph)
    dkap = width[:, None] / np.cos(ph) ** 2 * (hi - lo)  # d kappa / d phi-parameter
    a = kap * np.cos(th)[:, None]
    ad = a - 1j * eps  # the damping, in the free-surface condition and so in the dispersion
    # u1(zeta) u2(zeta) / cosh(kappa h), written with decaying exponentials only (no overflow)
    e2z, e2h, e2zh = np.exp(2 * kap * zeta), np.exp(-2 * kap * h), np.exp(-2 * kap * (zeta + h))
    u1u2 = (1 + e2zh) / (1 + e2h) * 0.5 * (g * kap * (e2z + 1) + U**2 * ad**2 * (e2z - 1))
    ghat = -u1u2 / (kap * (g * kap * np.tanh(kap * h) - U**2 * ad**2))  # Green's function at z = zeta
    f = -np.real(1j * a * ghat)  # R = -rho m phi_x, phi_x = m / (4 pi^2) int int i alpha ghat
    inner = np.trapezoid(f * dkap * kap, phi[0], axis=1)  # d alpha d beta = kappa d kappa d theta
    damped = rho * m**2 / (4 * math.pi**2) * inner.sum() * (2 * math.pi / th.size)
    assert damped == pytest.approx(residue, rel=2e-3)


def test_offsets_of_the_wigley_mesh_match_its_formula():
    mesh = place_hull(wigley_hull(L, B, T, 0.04, nx=160, nz=48, clustered=False), T, waterline_z=0.0, x_centre=0.0)
    off = hull_offsets(mesh, nx=201, nz=41)
    exact = wigley_offsets(L, B, T, nx=201, nz=41)
    assert np.allclose(off.x, exact.x) and np.allclose(off.z, exact.z)
    # panels are flat: a chord of the curved surface lies inside it by at most ~1e-4 B here
    assert np.max(np.abs(off.f - exact.f)) < 2e-3 * B
    assert off.volume == pytest.approx(4.0 / 9.0 * L * B * T, rel=2e-3)
    assert _cw(off, 0.3) == pytest.approx(_cw(exact, 0.3), rel=0.01)


def test_theory_michell_from_the_command_line(capsys):
    from shipsph.cli.main import main

    assert main(["theory", "michell", "--froude", "0.25", "0.3", "--json"]) == 0
    rows = json.loads(capsys.readouterr().out)
    assert [set(r) for r in rows] == [{"froude", "c_w"}] * 2
    assert rows[1]["c_w"] * 1e3 == pytest.approx(READ_2009[0.3], rel=2e-4)
    assert rows[1]["c_w"] > rows[0]["c_w"]  # the experiments' ordering too (a hump near 0.32)
    assert main(["theory", "michell", "--hull", "missing.stl", "--draft", "0.1", "--froude", "0.3"]) == 2
    assert "missing.stl" in capsys.readouterr().err
    assert main(["theory", "michell", "--froude", "0.3", "--depth", "0.01"]) == 2  # shallower than the draft


def test_far_field_waves_are_the_residues_of_the_full_linear_field():
    """Havelock's far-field form (the dispersion residues, no damping) against the whole linear
    field synthesised by FFT with a small Rayleigh damping, a wavelength and more behind the
    Wigley's centre at Fr = 0.3: the same pattern (correlation 0.994 measured) and amplitude
    (4 % apart: the damping's decay over 2-4 wavelengths), both waves up to twice the grid's
    Nyquist number (what the FFT grid aliases in)."""
    U = 0.3 * math.sqrt(9.81 * L)
    lam = 2 * math.pi * U**2 / 9.81
    off = wigley_offsets(L, B, T, nx=101, nz=9).shifted(1.0)
    h = lam / 8
    xs, ys = np.arange(2.0, 3.0, h), np.arange(0.0, 0.45, h)
    far = ts.wave_elevation(off, xs, ys, speed=U, x_centre=1.0, k_max=2 * math.pi / h)
    full = ts.ship_elevation(off, xs, ys, speed=U, damping=0.002, wavelengths=256)
    assert np.corrcoef(far.ravel(), full.ravel())[0, 1] > 0.99
    assert np.sqrt(np.mean(far**2)) == pytest.approx(np.sqrt(np.mean(full**2)), rel=0.06)
    assert np.sqrt(np.mean((far - full) ** 2) / np.mean(full**2)) < 0.15
