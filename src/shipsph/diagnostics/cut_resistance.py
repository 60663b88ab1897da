"""Wave resistance from longitudinal wave cuts (the towing tank's method: Eggers 1963, Sharma 1963).

Behind a ship the free waves are a superposition of plane waves, one per direction theta,

    eta(x, y) = Re int_{-pi/2}^{pi/2} A(theta) exp(i k (x cos theta + y sin theta)) d theta,

and the resistance is the energy they carry away (``thin_ship.resistance_of_waves``). A cut
eta(x, y0) at y0 > 0, Fourier-transformed in x, measures A: with the x wave number
u = k cos(theta) and v = k sin(theta),

    C(u) = int eta(x, y0) exp(-i u x) dx = pi A(theta) exp(-i v y0) d theta / du     (theta > 0),

because the field is zero ahead of the hull: as a function of the transverse wave number beta,
the transform (1/2 pi) int eta^(u, beta) exp(i beta y0) d beta closes in the upper half-plane,
where it meets one pole of the dispersion relation (the radiation condition puts the other one
below) and the branch cut of |k| from i u upwards, the local disturbance, which fades as
exp(-u y0). So one cut gives |A| with no zeros to divide by, and every cut gives the same A;
the cuts are averaged (``amplitude``) and each one's resistance is kept (``per_cut``). The
half-plane argument needs open water beside the cut: tank walls reflect the waves back across
it (Eggers' method for a tank of finite width, with cos(n pi y / b) modes, is the other form).

A cut ends where the tank (or the domain) ends, while the transverse waves along it fade only
as (x - x_c)^(-1/2). Sharma's truncation correction: the cut's last transverse wavelength is
fitted by Re[c exp(i u0 x)] / sqrt(x - x_c) (u0 = k(theta = 0), x_c the wave system's origin,
the hull's centre) and that tail's transform, from the cut's end to infinity, is added (a
Laplace-type integral after the contour is turned onto the imaginary axis; smooth, so Gauss-
Legendre does it). Without it a cut of a few wavelengths smears the transverse peak of the
spectrum, which carries most of the resistance at Fr <= 0.35 (the tests measure how much).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from shipsph.diagnostics.thin_ship import G, RHO, resistance_of_waves, wave_numbers

_GL_T, _GL_W = np.polynomial.legendre.leggauss(64)
_W_MAX = 7.0  # exp(-49): the end of the tail integral in w (t = w^2)


@dataclass(frozen=True)
class CutResistance:
    """R_w [N] from the cuts' mean spectrum, R_w of each cut alone (``per_cut``), and the mean
    free-wave spectrum A(theta) [m/rad] (``amplitude``) at the nodes ``sec_theta`` on [0, theta_max)."""

    r_w: float
    per_cut: tuple
    sec_theta: np.ndarray
    amplitude: np.ndarray
    theta_max_deg: float
    tail: bool


def _tail_integral(omega: np.ndarray, s0: float) -> np.ndarray:
    """int_{s0}^inf exp(i omega s) s^(-1/2) ds for omega != 0, s0 >= 0: turned onto the ray
    s = s0 + i sgn(omega) t / |omega|, t = w^2, it is
    exp(i omega s0) (i sgn / |omega|) int_0^inf 2 w exp(-w^2) / sqrt(s0 + i sgn w^2 / |omega|) dw."""
    omega = np.asarray(omega, dtype=float)[:, None]
    sg, a = np.sign(omega), np.abs(omega)
    # two Gauss-Legendre panels split at w = 3 sqrt(s0 |omega|), where the root turns from ~sqrt(s0) to ~w
    split = np.minimum(3.0 * np.sqrt(s0 * a), _W_MAX)
    integral = np.zeros(omega.shape[0], dtype=complex)
    for lo, hi in ((0.0, split), (split, _W_MAX)):
        w = lo + 0.5 * (hi - lo) * (1.0 + _GL_T)[None, :]
        root = np.sqrt(s0 + 1j * sg * w * w / a)
        f = 2.0 * w * np.exp(-w * w) / np.where(w > 0.0, root, 1.0)  # w = 0 only in an empty panel (s0 = 0)
        integral += 0.5 * (hi - lo)[:, 0] * (f @ _GL_W)
    return np.exp(1j * omega[:, 0] * s0) * (1j * sg[:, 0] / a[:, 0]) * integral


def _transform(x: np.ndarray, eta: np.ndarray, u: np.ndarray, rows: int = 512) -> np.ndarray:
    """int eta exp(-i u x) dx over the cut, exact for eta linear between the samples (Filon:
    the hat functions' integrals), so any u is fine however close to the sampling's limit."""
    dx = np.diff(x)
    out = np.empty(u.size, dtype=complex)
    for i in range(0, u.size, rows):
        s = -1j * u[i:i + rows, None]
        z = s * dx[None, :]
        e1 = np.exp(s * x[None, :-1])
        e2 = np.exp(s * x[None, 1:])
        small = np.abs(z) < 1e-3
        zs = np.where(small, 1.0, z)
        # int over [x_j, x_j+1] of (eta_j (1 - t) + eta_j+1 t) e^(s x): A = int e^(zt), B = int t e^(zt)
        wa = np.where(small, dx * e1 * (1 + z / 2 + z**2 / 6), dx * (e2 - e1) / zs)
        wb = np.where(small, dx * e1 * (0.5 + z / 3 + z**2 / 8), dx * (e2 * (zs - 1.0) + e1) / zs**2)
        out[i:i + rows] = (wa - wb) @ eta[:-1] + wb @ eta[1:]
    return out


def _tail(x: np.ndarray, eta: np.ndarray, u: np.ndarray, u0: float, x_c: float) -> np.ndarray:
    """Sharma's correction: the transform from the cut's end to infinity of the fit
    Re[c e^(i u0 x)] / sqrt(x - x_c) to the cut's last transverse wavelength."""
    x_end = float(x[-1])
    sel = x >= x_end - 2.0 * math.pi / u0
    s = x[sel] - x_c
    if s.size < 4 or np.any(s <= 0.0):
        return np.zeros(u.size, dtype=complex)
    basis = np.stack([np.cos(u0 * x[sel]), np.sin(u0 * x[sel])], axis=1) / np.sqrt(s)[:, None]
    (a, b), *_ = np.linalg.lstsq(basis, eta[sel], rcond=None)
    c = a - 1j * b  # Re[c e^(i u0 x)] = a cos(u0 x) + b sin(u0 x)
    s0 = x_end - x_c
    # (c/2) e^(i(u0 - u)x) + (conj c / 2) e^(-i(u0 + u)x), x = x_c + s
    plus = 0.5 * c * np.exp(1j * (u0 - u) * x_c) * _tail_integral(u0 - u, s0)
    minus = 0.5 * np.conj(c) * np.exp(-1j * (u0 + u) * x_c) * _tail_integral(-(u0 + u), s0)
    return plus + minus


def cut_resistance(x, cuts_y, cuts_eta, *, speed: float, x_centre: float, depth: float = math.inf,
                   k_max: float | None = None, tail: bool = True, g: float = G, rho: float = RHO,
                   nodes: int = 2000) -> CutResistance:
    """R_w [N] of a hull symmetric about y = 0 from longitudinal cuts eta(x, y_m) [m] in open
    water (y_m != 0; the sign of y_m does not matter).

    x (n,) [m], increasing, downstream (the stream runs along +x); cuts_y (m,) [m]; cuts_eta
    (m, n) [m], the mean free surface along each cut (NaN samples, inside a hull, are not
    allowed: cut beside it). The cuts should start ahead of the waves (ahead of the bow) and
    run as far behind the hull as the tank allows. ``k_max``: the shortest waves counted
    (default pi / (2 dx), half the samples' Nyquist wave number: shorter waves are not resolved
    by the run that made the cuts). ``x_centre``: the hull's mid-length (the origin of the
    tail's 1/sqrt decay). ``tail``: Sharma's truncation correction."""
    x = np.asarray(x, dtype=float)
    ys = np.atleast_1d(np.asarray(cuts_y, dtype=float))
    etas = np.atleast_2d(np.asarray(cuts_eta, dtype=float))
    if etas.shape != (ys.size, x.size):
        raise ValueError(f"cuts_eta has shape {etas.shape}, expected ({ys.size}, {x.size})")
    if not np.all(np.isfinite(etas)):
        raise ValueError("a wave cut holds NaN (it crosses the hull): take cuts beside the hull")
    if x.size < 8 or np.any(np.diff(x) <= 0.0):
        raise ValueError("x must increase, with at least 8 samples")
    k0 = g / speed**2
    if k_max is None:
        k_max = 0.5 * math.pi / float(np.median(np.diff(x)))
    sec_max = math.sqrt(k_max / k0)  # k >= k0 sec^2 at any depth
    if sec_max <= 1.0:
        raise ValueError(f"the cuts' sampling resolves no free wave (k_max {k_max:.3g} below k0 {k0:.3g} 1/m)")
    # nodes uniform in theta, midpoints (theta = 0, where du/dtheta = 0, is never a node)
    theta_max = math.acos(1.0 / sec_max)
    theta = (np.arange(nodes) + 0.5) * (theta_max / nodes)
    weights = np.full(nodes, theta_max / nodes)
    sec = 1.0 / np.cos(theta)
    k = wave_numbers(sec, k0, depth)
    ok = np.isfinite(k)
    theta, weights, sec, k = theta[ok], weights[ok], sec[ok], k[ok]
    u, v = k / sec, k * np.sin(theta)
    du_dtheta = np.gradient(u, theta)
    spectra = np.stack([_transform(x, e, u) for e in etas])
    if tail:
        u0 = float(wave_numbers(np.array([1.0]), k0, depth)[0])
        spectra += np.stack([_tail(x, e, u, u0, x_centre) for e in etas])
    each = spectra * np.exp(1j * v[None, :] * np.abs(ys)[:, None]) * du_dtheta / math.pi
    amplitude = each.mean(axis=0)
    r_w = resistance_of_waves(sec, weights, amplitude, speed, depth, g, rho)
    per_cut = tuple(resistance_of_waves(sec, weights, a, speed, depth, g, rho) for a in each)
    return CutResistance(r_w, per_cut, sec, amplitude, math.degrees(theta_max), tail)
