"""Wave resistance from longitudinal wave cuts (diagnostics/cut_resistance.py), checked against
thin-ship theory: the energy relation against Michell's integral, the cut transform against the
linear field of the same hull (``thin_ship.ship_elevation``, near field included), the tail
integral against its closed form."""

import math

import numpy as np
import pytest

from shipsph.diagnostics import thin_ship as ts
from shipsph.diagnostics.cut_resistance import _tail_integral, cut_resistance
from shipsph.geometry.offsets import wigley_offsets

L, B, T = 2.5, 0.25, 0.15625  # Wigley L/B = 10, L/T = 16
G = 9.81


@pytest.mark.parametrize("depth", [math.inf, 0.5 * L, 0.3])
@pytest.mark.parametrize("froude", [0.25, 0.3, 0.5])
def test_the_free_waves_carry_michells_resistance(froude, depth):
    """Havelock's energy relation with the far field's amplitude is Michell's integral."""
    off = wigley_offsets(L, B, T)
    u = froude * math.sqrt(G * L)
    k0 = G / u**2
    sec, w = ts._theta_grid(k0, 0.5 * L, depth, u, G)
    k = ts.wave_numbers(sec, k0, depth)
    ok = np.isfinite(k)
    amp = ts.free_wave_amplitude(off, sec[ok], k[ok], u, depth)
    r = ts.resistance_of_waves(sec[ok], w[ok], amp, u, depth)
    assert r == pytest.approx(ts.michell_resistance(off, u, depth), rel=1e-12)


@pytest.mark.parametrize("omega", [-7.0, -0.3, 0.05, 2.0, 40.0])
@pytest.mark.parametrize("s0", [0.0, 0.01, 0.7, 5.0])
def test_tail_integral(omega, s0):
    """int_s0^inf e^(i omega s) / sqrt(s) ds = sqrt(pi/|omega|) e^(i sgn pi/4) - 2 int_0^sqrt(s0) e^(i omega t^2) dt."""
    t, w = np.polynomial.legendre.leggauss(200)
    r = math.sqrt(s0)
    head = 0.5 * r * np.sum(w * np.exp(1j * omega * (0.5 * r * (1 + t)) ** 2))
    exact = math.sqrt(math.pi / abs(omega)) * np.exp(1j * math.copysign(math.pi / 4, omega)) - 2.0 * head
    assert abs(_tail_integral(np.array([omega]), s0)[0] - exact) < 1e-9 * max(1.0, abs(exact))


def _reference(off, res, speed, depth=math.inf):
    """The theory's own R_w over the directions the cuts resolve (theta < theta_max)."""
    s = res.sec_theta
    amp = ts.free_wave_amplitude(off, s, ts.wave_numbers(s, G / speed**2, depth), speed, depth)
    w = np.full(s.size, math.radians(res.theta_max_deg) / s.size)
    return ts.resistance_of_waves(s, w, amp, speed, depth)


@pytest.fixture(scope="module")
def linear_cuts():
    """The Wigley at Fr = 0.3 in deep water: thin-ship theory's whole linear field (near field
    included) at y/L = 0.12, 0.18, 0.24 from 1 L ahead of midship to 2 L behind the stern,
    every 0.032 L. Rayleigh damping 0.001 (the FFT field needs some) lowers the waves 2-3 % by
    the end of the cuts, which the tolerances below absorb."""
    off = wigley_offsets(L, B, T, nz=11)
    speed = 0.3 * math.sqrt(G * L)
    ys = np.array([0.12, 0.18, 0.24]) * L
    x = np.arange(-2.5, 0.5 * L + 2 * L, 0.08)
    eta = ts.ship_elevation(off, x, ys, speed=speed, damping=0.001, wavelengths=256).T
    return off, speed, x, ys, eta


@pytest.mark.parametrize("behind", [1.0, 2.0])
def test_cuts_measure_the_thin_ships_resistance(linear_cuts, behind):
    """Cuts ending 1 L (the towing case's domain) or 2 L behind the stern: with Sharma's tail
    correction R_w within 8 % of the theory's (measured: +6.2 %, -5.4 %); without it the short
    cut loses a quarter (-27.8 %: the transverse waves' spectral peak is smeared)."""
    off, speed, x, ys, eta = linear_cuts
    sel = x <= 0.5 * L + behind * L
    res = cut_resistance(x[sel], ys, eta[:, sel], speed=speed, x_centre=0.0)
    bare = cut_resistance(x[sel], ys, eta[:, sel], speed=speed, x_centre=0.0, tail=False)
    ref = _reference(off, res, speed)
    assert abs(res.r_w / ref - 1.0) < 0.08
    assert abs(res.r_w / ref - 1.0) < 0.4 * abs(bare.r_w / ref - 1.0)
    assert res.theta_max_deg == pytest.approx(math.degrees(math.acos(math.sqrt(G / speed**2 / (math.pi / 0.16)))))
    if behind == 2.0:  # every cut measures the same spectrum on its own
        assert max(res.per_cut) / min(res.per_cut) < 1.05
        assert max(abs(r / ref - 1.0) for r in res.per_cut) < 0.08


@pytest.mark.slow
def test_cuts_in_shallow_water():
    """Depth 0.12 L (k0 h = 1.3, Fr_h = 0.87): the finite-depth spectrum and tail, within 5 % (measured
    -1.4 % with the cuts ending 1 L behind the stern)."""
    depth = 0.3
    off = wigley_offsets(L, B, T, nz=11)
    speed = 0.3 * math.sqrt(G * L)
    ys = np.array([0.12, 0.18, 0.24]) * L
    x = np.arange(-2.5, 0.5 * L + L, 0.08)
    eta = ts.ship_elevation(off, x, ys, speed=speed, damping=0.001, wavelengths=256, depth=depth).T
    res = cut_resistance(x, ys, eta, speed=speed, x_centre=0.0, depth=depth)
    assert abs(res.r_w / _reference(off, res, speed, depth) - 1.0) < 0.05


def test_bad_cuts_are_refused():
    x = np.linspace(0.0, 5.0, 100)
    eta = np.zeros((2, 100))
    with pytest.raises(ValueError, match="shape"):
        cut_resistance(x, [0.3, 0.4, 0.5], eta, speed=1.5, x_centre=0.0)
    eta[1, 50] = np.nan
    with pytest.raises(ValueError, match="NaN"):
        cut_resistance(x, [0.3, 0.4], eta, speed=1.5, x_centre=0.0)
    with pytest.raises(ValueError, match="resolves no free wave"):
        cut_resistance(x, [0.3, 0.4], np.zeros((2, 100)), speed=0.2, x_centre=0.0, k_max=1.0)
