"""Michell's thin-ship theory (1898): the wave resistance of a hull from its offsets, in deep
or finite water, the reference every ship run is compared with (METHOD 9.6).

The hull y = +-f(x, z) in a stream U along +x (the bow upstream) is a sheet of sources of
strength 2 U f_x on its centre plane. With the linearised free surface and a flat bottom at
z = -h, the Lagally force on the sheet, by Fourier transform in (x, y) and the radiation
condition (only the waves on the dispersion curve carry a drag), is

    R_w = (4 rho U^2 / pi) int_theta0^(pi/2) k^2 cos(theta) |F(theta)|^2
                                 / [tanh(kh) (1 - 2kh / sinh(2kh))] d theta,

    F(theta) = int int f_x(x, z) cosh(k (z + h)) / cosh(kh) exp(i k cos(theta) x) dx dz,

where k(theta) is the wave number of the waves travelling at theta to the track,
k cos^2(theta) = k0 tanh(kh) with k0 = g / U^2, and theta0 = arccos(1 / Fr_h) when the depth
Froude number Fr_h = U / sqrt(g h) exceeds 1 (no transverse waves), else 0. In deep water
k = k0 sec^2(theta), the bracket is 1, the depth function exp(kz), and R_w is METHOD 9.6's
(4 rho g^2 / (pi U^2)) int sec^3(theta) |F|^2 d theta (derivation: docs/design-notes.md,
"Thin-ship theory").

Numerics. theta = gd(t) (sec theta = cosh t, d theta = dt / cosh t) maps the waves' fast
oscillation near theta = pi/2 onto a slowly growing phase; Simpson's rule in t with a step
that keeps the phase k0 sec(theta) L / 2 below 0.25 rad per step, up to sec(theta) = 60 (the
integrand falls as sec^-4, so the rest is below 1e-6 of C_w). F is integrated exactly for the
offsets' bilinear interpolant (Filon's idea in both directions: the hat functions'
integrals against exp(i kappa x) and the depth function are analytic), so any k is exact for
the given offsets; f_x is integrated by parts, the end values (a transom) kept.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

G = 9.81
RHO = 1000.0
#: the largest sec(theta) integrated (the integrand falls as sec^-4)
SEC_MAX = 60.0


@dataclass(frozen=True)
class Resistance:
    """Michell's wave resistance at one speed: R_w [N], C_w = R_w / (rho U^2 S / 2)."""

    froude: float
    speed: float
    r_w: float
    c_w: float


def wave_numbers(sec_theta: np.ndarray, k0: float, depth: float) -> np.ndarray:
    """k(theta): k cos^2(theta) = k0 tanh(k h) (k0 sec^2(theta) in deep water); NaN where no
    wave travels at theta (Fr_h > 1, theta < theta0)."""
    k = k0 * sec_theta**2
    if not math.isfinite(depth):
        return k
    c2 = 1.0 / sec_theta**2
    with np.errstate(divide="ignore", invalid="ignore"):  # no root: NaN below
        k = _newton(k, c2, k0, depth)
    return np.where(k0 * depth > c2 * (1.0 + 1e-12), k, np.nan)


def _newton(k, c2, k0, depth):
    for _ in range(60):  # Newton from the deep-water value, above the root of a convex function
        th = np.tanh(k * depth)
        f = k * c2 - k0 * th
        step = f / (c2 - k0 * depth * (1.0 - th * th))
        k = k - step
        if np.all(np.abs(step) <= 1e-14 * k):
            break
    return k


def _hat_weights(nodes: np.ndarray, s: np.ndarray, shift: np.ndarray | float = 0.0) -> np.ndarray:
    """int hat_j(x) exp(s x + shift) dx for the piecewise-linear hats on ``nodes`` (n,), for
    each rate s (m,) (complex or real): (m, n). Stable for |s h| -> 0 (series)."""
    s = np.asarray(s)[:, None]
    a, h = nodes[:-1][None, :], np.diff(nodes)[None, :]
    shift = np.asarray(shift).reshape(-1, 1)
    z = s * h
    e1, e2 = np.exp(s * a + shift), np.exp(s * (a + h) + shift)  # never e^(s h) alone: it overflows
    small = np.abs(z) < 1e-2
    zs = np.where(small, 1.0, z)
    # h e1 A and h e1 B with A = int_0^1 e^(z t) dt, B = int_0^1 t e^(z t) dt (series for small z)
    wa = np.where(small, h * e1 * (1 + z / 2 + z**2 / 6 + z**3 / 24 + z**4 / 120), h * (e2 - e1) / zs)
    wb = np.where(small, h * e1 * (0.5 + z / 3 + z**2 / 8 + z**3 / 30 + z**4 / 144), h * (e2 * (zs - 1.0) + e1) / zs**2)
    w = np.zeros((s.shape[0], nodes.size), dtype=np.result_type(z, float))
    w[:, :-1] += wa - wb
    w[:, 1:] += wb
    return w


def _depth_weights(z_nodes: np.ndarray, k: np.ndarray, depth: float) -> np.ndarray:
    """int hat_l(z) cosh(k (z + h)) / cosh(k h) dz (exp(k z) in deep water): (m, nz)."""
    if not math.isfinite(depth):
        return _hat_weights(z_nodes, k)
    q = np.exp(-2.0 * k * depth)
    # cosh(k(z+h))/cosh(kh) = (e^(kz) + e^(-k(z + 2h))) / (1 + e^(-2kh))
    return (_hat_weights(z_nodes, k) + _hat_weights(z_nodes, -k, -2.0 * k * depth)) / (1.0 + q)[:, None]


def kochin(offsets, kappa: np.ndarray, k: np.ndarray, depth: float) -> np.ndarray:
    """F at each (kappa = k cos(theta), k) for the offsets' bilinear interpolant."""
    along = _along(offsets.x, offsets.f, 1j * kappa)
    return np.einsum("ml,ml->m", along, _depth_weights(offsets.z, k, depth))


def _along(x: np.ndarray, f: np.ndarray, s: np.ndarray) -> np.ndarray:
    """int f_x exp(s x) dx on each waterline of the offsets f (nx, nz), for each rate s (m,):
    (m, nz), by parts, [f e^(s x)] - s int f e^(s x) dx, the end values (a transom) kept."""
    ends = np.exp(s * x[-1])[:, None] * f[-1][None, :] - np.exp(s * x[0])[:, None] * f[0][None, :]
    return ends - s[:, None] * (_hat_weights(x, s) @ f)


def _dispersion_slope(k: np.ndarray, depth: float):
    """tanh(kh) (1 - 2kh / sinh 2kh): |dD/dk| / g on the dispersion curve (1 in deep water),
    written with decaying exponentials only."""
    if not math.isfinite(depth):
        return 1.0
    kh = k * depth
    return np.tanh(kh) * (1.0 - 4.0 * kh * np.exp(-2.0 * kh) / (1.0 - np.exp(-4.0 * kh)))


def wigley_kochin(length: float, beam: float, draft: float, kappa: np.ndarray, k: np.ndarray,
                  depth: float) -> np.ndarray:
    """F of the exact Wigley hull f = (B/2)(1 - (2x/L)^2)(1 - (z/T)^2), from its analytic
    x and z integrals: the cross-check of ``kochin``."""
    a, T = 0.5 * length, draft
    u = kappa * a
    us = np.where(u < 1e-3, 1.0, u)
    # int_-a^a x e^(i kappa x) dx = 2 i a^2 (sin u / u^2 - cos u / u)
    xs = np.where(u < 1e-3, u / 3 - u**3 / 30, np.sin(us) / us**2 - np.cos(us) / us)
    along = -8.0 / length**2 * 2j * a * a * xs

    def poly_exp(rate, shift=0.0):  # int_-T^0 (1 - z^2/T^2) e^(rate z + shift) dz, rate != 0
        def prim(zz):
            return np.exp(rate * zz + shift) * ((1.0 - zz**2 / T**2) / rate + 2 * zz / (T**2 * rate**2)
                                                 - 2 / (T**2 * rate**3))
        return prim(0.0) - prim(-T)

    kt = k * T
    gl_t, gl_w = np.polynomial.legendre.leggauss(24)
    zq = -0.5 * T * (1.0 + gl_t)  # Gauss-Legendre on [-T, 0] where kT is small (cancellation)
    kz = k[:, None] * zq[None, :]
    dfun = np.exp(kz)
    if math.isfinite(depth):  # cosh(k(z+h))/cosh(kh) = (e^(kz) + e^(-k(z+2h))) / (1 + e^(-2kh))
        dfun = (dfun + np.exp(-kz - 2.0 * k[:, None] * depth)) / (1.0 + np.exp(-2.0 * k * depth))[:, None]
    quad = 0.5 * T * (dfun * (1.0 - zq**2 / T**2)[None, :]) @ gl_w
    ks = np.where(kt < 0.5, 1.0, k)
    exact = poly_exp(ks)
    if math.isfinite(depth):
        exact = (exact + poly_exp(-ks, -2.0 * ks * depth)) / (1.0 + np.exp(-2.0 * ks * depth))
    vertical = np.where(kt < 0.5, quad, exact)
    return 0.5 * beam * along * vertical


def _theta_grid(k0: float, half_length: float, depth: float, speed: float, g: float):
    """Simpson nodes in t (sec theta = cosh t) and their weights in theta."""
    fr_h = speed / math.sqrt(g * depth) if math.isfinite(depth) else 0.0
    t0 = math.acosh(fr_h) if fr_h > 1.0 else 0.0
    t1 = math.acosh(SEC_MAX)
    phase = k0 * half_length * (SEC_MAX - math.cosh(t0))  # total phase of the end waves over t
    n = max(2001, 2 * int(math.ceil(phase / 0.25 / 2)) + 1)
    t = np.linspace(t0, t1, n)
    w = np.full(n, 2.0)
    w[1::2] = 4.0
    w[0] = w[-1] = 1.0
    w *= (t[1] - t[0]) / 3.0 / np.cosh(t)  # d theta = dt / cosh t
    return np.cosh(t), w


def michell_resistance(offsets, speed: float, depth: float = math.inf, g: float = G, rho: float = RHO,
                       wigley: tuple[float, float, float] | None = None) -> float:
    """R_w [N] of the hull ``offsets`` (a ``geometry.offsets.Offsets``) at ``speed`` [m/s] in
    water of ``depth`` [m] (inf: deep); ``wigley`` = (L, B, T): use the exact Wigley F instead
    (the offsets then only give the length)."""
    if depth < -float(offsets.z[0]):
        raise ValueError(f"depth {depth:g} m is less than the draft {-float(offsets.z[0]):g} m")
    k0 = g / speed**2
    half = 0.5 * float(offsets.x[-1] - offsets.x[0])
    sec, w = _theta_grid(k0, half, depth, speed, g)
    k = wave_numbers(sec, k0, depth)
    ok = np.isfinite(k)
    sec, w, k = sec[ok], w[ok], k[ok]
    kappa = k / sec
    F = wigley_kochin(*wigley, kappa, k, depth) if wigley else kochin(offsets, kappa, k, depth)
    integrand = k**2 / sec * np.abs(F) ** 2 / _dispersion_slope(k, depth)
    return float(4.0 * rho * speed**2 / math.pi * np.sum(w * integrand))


def michell(offsets, froudes, length: float, wetted_surface: float, depth: float = math.inf, g: float = G,
            rho: float = RHO, wigley: tuple[float, float, float] | None = None) -> list[Resistance]:
    """Michell's R_w and C_w = R_w / (rho U^2 S / 2) at each Froude number U / sqrt(g L)."""
    out = []
    for fr in froudes:
        u = float(fr) * math.sqrt(g * length)
        r = michell_resistance(offsets, u, depth, g, rho, wigley)
        out.append(Resistance(float(fr), u, r, r / (0.5 * rho * u * u * wetted_surface)))
    return out


def ship_elevation(offsets, xs, ys, *, speed: float, depth: float = math.inf, g: float = G,
                   damping: float = 0.005, wavelengths: float = 128.0) -> np.ndarray:
    """Linear thin-ship theory's steady elevation [m] on the grid xs (n_x,) x ys (n_y,) [m]: the
    hull of ``offsets`` (x in the frame of xs, centre plane y = 0, waterline z = 0 of water
    ``depth`` deep) in the stream U = ``speed`` along +x, near field included. The cost grows
    as the FFT grid times the waterlines (seconds for a coarse grid): the reference that
    ``wave_elevation`` is tested against. The source sheet's transform,

        eta^(alpha, beta) = -i alpha U Q / D,   Q = int int 2 U f_x cosh(kappa (z + h)) / cosh(kappa h)
                                                     exp(-i alpha x) dx dz,

    with D = g kappa tanh(kappa h) + (i U alpha + mu)^2 (the Rayleigh damping mu = ``damping`` U
    k0), synthesised on the pressure patch's periodic grid (``linear_waves.SpectralGrid``)."""
    from shipsph.diagnostics.linear_waves import SpectralGrid

    lam = 2.0 * math.pi * speed**2 / g
    mu = damping * g / speed
    grid = SpectralGrid.around(xs, ys, 0.0, lam, wavelengths)
    alpha = grid.kx[:, 0]
    z = offsets.z
    along = _along(offsets.x, offsets.f, -1j * alpha)  # M_l(alpha) = int f_x exp(-i alpha x) dx
    q = np.empty(grid.k_abs.shape, dtype=complex)
    rows = max(1, 2_000_000 // (grid.k_abs.shape[1] * z.size))  # bounded memory: (rows x n_y, n_z) weights
    for i in range(0, alpha.size, rows):
        kap = grid.k_abs[i:i + rows]
        v = _depth_weights(z, kap.ravel(), depth).reshape(*kap.shape, z.size)
        q[i:i + rows] = np.einsum("aby,ay->ab", v, along[i:i + rows])
    q *= 2.0 * speed
    kappa_t = grid.k_abs * np.tanh(grid.k_abs * depth) if math.isfinite(depth) else grid.k_abs
    den = g * kappa_t + (1j * speed * grid.kx + mu) ** 2
    eta_hat = -1j * grid.kx * speed * q / den / grid.cell * grid.shift(0.0, 0.0)
    eta_hat[0, 0] = 0.0  # the mean level
    return grid.on_output(np.real(np.fft.ifft2(eta_hat)))


def free_wave_amplitude(offsets, sec_theta: np.ndarray, k: np.ndarray, speed: float, depth: float = math.inf,
                        g: float = G) -> np.ndarray:
    """A(theta) [m/rad] of the thin ship's free waves, eta_w = Re int A exp(i k (x cos theta +
    y sin theta)) d theta over (-pi/2, pi/2) behind the hull (``wave_elevation``):
    A = -(U / (pi g)) k^2 cos(theta) Q / [tanh kh (1 - 2kh/sinh 2kh)], Q = 2 U conj(F)."""
    q = 2.0 * speed * np.conj(kochin(offsets, k / sec_theta, k, depth))
    return -(speed / (math.pi * g)) * k**2 / sec_theta * q / _dispersion_slope(k, depth)


def resistance_of_waves(sec_theta: np.ndarray, weights: np.ndarray, amplitude: np.ndarray, speed: float,
                        depth: float = math.inf, g: float = G, rho: float = RHO) -> float:
    """The wave resistance [N] that a symmetric free-wave system A(theta) carries away (Havelock's
    energy relation; theta nodes on [0, pi/2) with quadrature ``weights``, A even in theta):

        R = (pi rho g^2 / U^2) int_0^(pi/2) |A|^2 tanh kh (1 - 2kh/sinh 2kh) / (k^2 cos theta) d theta,

    in deep water (pi rho U^2 / 2) int_(-pi/2)^(pi/2) |A|^2 cos^3(theta) d theta. With A from
    ``free_wave_amplitude`` it is Michell's integral term by term (tested); the wave-cut
    method (``cut_resistance``) measures A instead."""
    k = wave_numbers(np.asarray(sec_theta, dtype=float), g / speed**2, depth)
    integrand = np.abs(amplitude) ** 2 * _dispersion_slope(k, depth) * sec_theta / k**2
    return float(math.pi * rho * g**2 / speed**2 * np.sum(weights * integrand))


def wave_elevation(offsets, xs, ys, *, speed: float, x_centre: float, depth: float = math.inf, g: float = G,
                   k_max: float | None = None) -> np.ndarray:
    """The thin ship's far-field waves [m] on the grid xs (n_x,) x ys (n_y,): Havelock's form,
    the residues of ``ship_elevation``'s transform at the dispersion curve,

        eta_w(x, y) = -(U / (pi g)) Re int_{-pi/2}^{pi/2} H(r) k^2 cos(theta) Q(theta) exp(i k r)
                                                           / [tanh kh (1 - 2kh/sinh 2kh)] d theta,

    r = x cos(theta) + y sin(theta), Q = 2 U conj(F) (``kochin``, the offsets in the frame of xs),
    H the unit step of (x - x_centre) cos(theta) + y sin(theta) about the hull's centre: exact
    behind the hull, without the local disturbance next to it.
    Waves shorter than 2 pi / ``k_max`` (default: those the output grid cannot hold, k > pi/dx)
    are left out, smoothly (a cosine taper over the last third of the band), as the grid would."""
    k0 = g / speed**2
    if k_max is None:
        k_max = math.pi / float(xs[1] - xs[0])
    sec_max = math.sqrt(k_max / k0)  # k >= k0 sec^2(theta) at any depth
    if sec_max <= 1.0:
        return np.zeros((len(xs), len(ys)))
    t = np.linspace(0.0, math.acosh(sec_max), 4001)
    sec = np.cosh(t)
    w = np.full(t.size, t[1] - t[0]) / sec  # d theta = dt / cosh t (trapezoid)
    w[0] *= 0.5
    w[-1] *= 0.5
    k = wave_numbers(sec, k0, depth)
    ok = np.isfinite(k) & (k < k_max)
    sec, w, k = sec[ok], w[ok], k[ok]
    taper = np.clip((k_max - k) / (k_max / 3.0), 0.0, 1.0)
    taper = 0.5 - 0.5 * np.cos(math.pi * taper)
    amp = w * taper * free_wave_amplitude(offsets, sec, k, speed, depth, g)
    sin = np.sqrt(1.0 - 1.0 / sec**2)
    xs, ys = np.asarray(xs, dtype=float), np.asarray(ys, dtype=float)
    Y = ys[None, :, None]
    eta = np.zeros((xs.size, ys.size))
    rows = max(1, 4_000_000 // (ys.size * k.size))  # bounded memory: rows x n_y x n_theta at a time
    for i in range(0, xs.size, rows):
        X = xs[i:i + rows, None, None]
        for sign in (1.0, -1.0):  # theta and -theta: Q is even in theta
            ahead = (X - x_centre) / sec + sign * Y * sin > 0.0
            waves = np.where(ahead, amp * np.exp(1j * k * (X / sec + sign * Y * sin)), 0.0)
            eta[i:i + rows] += np.real(waves.sum(axis=2))
    return eta
