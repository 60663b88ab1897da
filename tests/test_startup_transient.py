"""The start-up transient of a towed hull (diagnostics.startup_transient): the wave that
travels with the hull, its excitation by the stream's ramp, and the steady drag under it."""

import math

import numpy as np
import pytest

from shipsph.diagnostics.startup_transient import critical_wave, group_velocity, ramp_excitation, steady_fit

G = 9.81


def test_deep_water_gives_wehausens_tau_of_one_quarter():
    """Deep water: k_c = g / (4 U^2), and the hull-frame frequency omega_c = g / (4 U)."""
    for u in (0.5, 1.0, 2.0):
        w = critical_wave(u)
        assert w.wavenumber == pytest.approx(G / (4 * u * u), rel=1e-12)
        assert w.frequency * u / G == pytest.approx(0.25, rel=1e-12)


def test_finite_depth_wave_has_the_hulls_group_velocity_and_tends_to_deep_water():
    u = 0.3 * math.sqrt(G)  # the Wigley at Fr 0.3, L = 1 m
    w = critical_wave(u, 0.3)
    assert group_velocity(w.wavenumber, 0.3) == pytest.approx(u, rel=1e-10)
    assert w.frequency == pytest.approx(w.omega - w.wavenumber * u, rel=1e-12)
    assert w.period == pytest.approx(3.168, rel=1e-3)  # 2.98 L/U (an independent root-finder: 3.1679 s)
    deep = critical_wave(u)
    assert critical_wave(u, 50.0).frequency == pytest.approx(deep.frequency, rel=1e-9)
    assert w.frequency < deep.frequency  # the shallow tank slows the oscillation


def test_no_critical_wave_at_or_above_the_depth_critical_speed():
    d = 0.3
    assert critical_wave(math.sqrt(G * d), d) is None
    assert critical_wave(1.2 * math.sqrt(G * d), d) is None
    near = critical_wave(0.99 * math.sqrt(G * d), d)
    assert near.frequency < 0.01 * critical_wave(0.5 * math.sqrt(G * d), d).frequency  # omega_c -> 0


def test_a_longer_ramp_excites_less_and_the_integral_is_converged():
    u = 0.3 * math.sqrt(G)
    w = critical_wave(u, 0.3)
    l_over_u = 1.0 / u
    assert ramp_excitation(w, 0.0) == 1.0
    a = [ramp_excitation(w, r * l_over_u) for r in (0.05, 0.5, 1.0, 2.0, 4.5, 8.0)]
    assert a[0] == pytest.approx(1.0, abs=2e-3)  # a very short ramp is an impulsive start
    assert all(x > y for x, y in zip(a, a[1:]))
    assert a[1] == pytest.approx(0.922, abs=2e-3) and a[4] == pytest.approx(0.202, abs=2e-3)  # scipy quadrature: 0.922, 0.202
    fine = ramp_excitation(w, 4.5 * l_over_u, samples=64000)
    assert ramp_excitation(w, 4.5 * l_over_u) == pytest.approx(fine, rel=1e-4)


def test_steady_fit_recovers_the_mean_under_a_decaying_oscillation():
    period = 3.17
    t = np.linspace(1.6, 5.3, 36)
    w = 2 * math.pi / period
    c = 0.005 + 0.004 * t**-0.5 * np.cos(w * t + 1.0)
    rng = np.random.default_rng(1)
    fit = steady_fit(t, c + 1e-5 * rng.standard_normal(t.size), period)
    assert fit["steady"] == pytest.approx(0.005, rel=0.01)
    assert fit["amplitude_end"] == pytest.approx(0.004 / math.sqrt(5.3), rel=0.02)
    assert fit["rms_residual"] < 2e-5
    assert fit["cos_sin"] == pytest.approx([0.004 * math.cos(1.0), -0.004 * math.sin(1.0)], rel=0.02)
    # the plain mean over the same samples is off by the oscillation's unfinished cycle
    assert abs(np.mean(c) - 0.005) > 10 * abs(fit["steady"] - 0.005)
    assert steady_fit(t[t < 1.6 + 0.9 * period], c[t < 1.6 + 0.9 * period], period) is None
