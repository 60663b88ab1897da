"""The start-up transient of a towed hull's waves (Wehausen 1964; Wehausen & Laitone 1960, 13-14).

A hull started from rest radiates waves of every length. Those whose group velocity equals
the hull's speed, c_g(k) = U, travel with it: their energy stays by the hull, and the wave
resistance oscillates at their frequency in the hull's frame,

    omega_c = omega(k_c) - k_c U,     c_g(k_c) = U,     omega^2 = g k tanh(k d),

decaying only slowly (as t^-1/2 for the tank's waves that span its width, which a towing tank
guides like a 2D flume). In deep water k_c = g / (4 U^2) and omega_c = g / (4 U): Wehausen's
tau = U omega / g = 1/4. In finite depth c_g < sqrt(g d), so there is a critical wave only
below the depth-critical speed, U < sqrt(g d).

Measured on the Wigley at Fr = 0.3 and 0.25 in a 0.3 L deep tank started over 0.5 L/U:
the pressure drag swings by +-35 % with periods whose ratio (1.35-1.4) is this theory's
(1.40); the cut-based C_w, from waves that have left the hull, does not (validation/README.md).

``ramp_excitation`` tells how much of the critical wave a smooth start leaves: linear
(thin-ship) theory with the source strength proportional to U(t), the hull at x_s(t) =
int U dt, gives the transient amplitude, relative to an impulsive start,

    A(T) = |int_0^T d/dt[U / (omega - k U)] exp(i (omega t - k x_s)) dt| / (U_T / omega_c),

(integrate the source history by parts: the steady waves are the end term, the rest is the
transient). The phase runs at omega - k U(t), from omega at rest down to omega_c, so no ramp
length cancels it exactly; A falls roughly as 1/T. The shape is the stream's own ramp
(``physics.ramps.ramp``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from shipsph.physics.ramps import ramp

G = 9.81


@dataclass(frozen=True)
class CriticalWave:
    """The wave that travels with the hull: wavenumber [1/m], frequency at rest omega(k) and in
    the hull's frame omega_c [rad/s], for the stream speed [m/s] over the depth [m]."""

    wavenumber: float
    omega: float
    frequency: float
    speed: float
    depth: float

    @property
    def period(self) -> float:
        """2 pi / omega_c [s]: the period of the drag's start-up oscillation."""
        return 2.0 * math.pi / self.frequency


def _omega(k: float, depth: float, g: float) -> float:
    return math.sqrt(g * k * (math.tanh(k * depth) if math.isfinite(depth) else 1.0))


def group_velocity(k: float, depth: float, g: float = G) -> float:
    """c_g = (omega / 2 k) (1 + 2 k d / sinh 2 k d) [m/s] of gravity waves of wavenumber k [1/m]."""
    w = _omega(k, depth, g)
    kd2 = 2.0 * k * depth
    return 0.5 * w / k * (1.0 + (kd2 / math.sinh(kd2) if kd2 < 700.0 else 0.0))


def critical_wave(speed: float, depth: float = math.inf, g: float = G) -> CriticalWave | None:
    """The wave with c_g = U (``speed``) over ``depth`` [m] (inf: deep water); None at or above
    the depth-critical speed sqrt(g d), where no wave is that fast."""
    if not speed > 0.0:
        raise ValueError(f"speed = {speed}: expected > 0")
    if not math.isfinite(depth):
        k = g / (4.0 * speed * speed)
    else:
        if speed >= math.sqrt(g * depth) * (1.0 - 1e-12):
            return None
        # c_g falls monotonically from sqrt(g d) at k -> 0 to 0: bisect in log k
        lo = hi = g / (4.0 * speed * speed)  # deep water's k_c: a start for the bracket
        while group_velocity(lo, depth, g) <= speed:
            lo *= 0.5
        while group_velocity(hi, depth, g) > speed:
            hi *= 2.0
        for _ in range(200):
            mid = math.sqrt(lo * hi)
            if group_velocity(mid, depth, g) > speed:
                lo = mid
            else:
                hi = mid
            if hi / lo - 1.0 < 1e-14:
                break
        k = math.sqrt(lo * hi)
    w = _omega(k, depth, g)
    return CriticalWave(k, w, w - k * speed, float(speed), float(depth))


def ramp_excitation(wave: CriticalWave, ramp_time: float, samples: int = 4000) -> float:
    """A(T): the critical wave's amplitude after the stream's ramp over ``ramp_time`` [s],
    relative to an impulsive start (1 for T = 0; the module's docstring gives the integral)."""
    if ramp_time <= 0.0:
        return 1.0
    t = np.linspace(0.0, ramp_time, int(samples) + 1)
    u = wave.speed * np.array([ramp(s, ramp_time) for s in t])
    x = np.concatenate([[0.0], np.cumsum(0.5 * (u[1:] + u[:-1]) * np.diff(t))])
    source = u / (wave.omega - wave.wavenumber * u)
    phase = np.exp(1j * (wave.omega * t - wave.wavenumber * x))
    dsource = np.diff(source)  # the integral of d source over each interval, phase at its midpoint
    mid = 0.5 * (phase[1:] + phase[:-1])
    return float(abs(np.sum(dsource * mid)) / (wave.speed / wave.frequency))


def steady_fit(t: np.ndarray, c: np.ndarray, period: float) -> dict | None:
    """The steady value under a decaying start-up oscillation of known ``period`` [s]: the
    least-squares fit c(t) = C + t^-1/2 (a cos w t + b sin w t), w = 2 pi / period, over the
    samples (t [s], c). Returns C (``steady``), (a, b) (``cos_sin``), the oscillation's amplitude at the last sample
    (``amplitude_end``) and the RMS residual; None with less than one period of samples, which
    cannot tell the mean from the oscillation. The t^-1/2 decay is the critical wave's across the
    tank; on the Wigley runs of validation/README.md decays t^0 and t^-1 move C by < 3 %."""
    t, c = np.asarray(t, dtype=float), np.asarray(c, dtype=float)
    if t.size < 6 or t[-1] - t[0] < period or t[0] <= 0.0:
        return None
    w = 2.0 * math.pi / period
    decay = t ** -0.5
    basis = np.stack([np.ones_like(t), decay * np.cos(w * t), decay * np.sin(w * t)], axis=1)
    coef, *_ = np.linalg.lstsq(basis, c, rcond=None)
    return {"steady": float(coef[0]), "cos_sin": [float(coef[1]), float(coef[2])],
            "amplitude_end": float(math.hypot(coef[1], coef[2]) * decay[-1]),
            "rms_residual": float(np.sqrt(np.mean((basis @ coef - c) ** 2))), "window": [float(t[0]), float(t[-1])]}
