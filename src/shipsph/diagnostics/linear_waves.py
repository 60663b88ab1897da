"""Linear theory of the steady waves behind a moving Gaussian pressure patch (METHOD.md 9.5).

The reference the Kelvin cases are measured against, processed by the same diagnostics as
the SPH field (``waves.wavelength``, ``waves.cusp_angle``), so that a measure's own bias is
not mistaken for an error of the scheme. In the patch's frame the water streams along +x at
U over depth d; linearised potential flow with a vanishing Rayleigh damping mu (the
radiation condition: waves only downstream) gives, for the Fourier transform of the
elevation,

    eta^(k) = -(p^(k)/rho) kappa / (g kappa + (i U k_x + mu)^2),   kappa = |k| tanh(|k| d),

with p^(k) = p0 pi b^2 exp(-|k|^2 b^2/4) in 3D (p0 sqrt(pi) b exp(-k^2 b^2/4) for the 2D line
load). It is evaluated by an FFT on a periodic grid long enough that the wave train, damped
at the spatial rate ~ 2 mu/U, has died out before it wraps round; the patch's transform is
analytic, so the grid need only resolve the waves.

Measured with the default damping (mu = 0.005 U k0, 128 wavelengths of grid), changing mu by
2x or the grid spacing from lambda/32 to lambda/64 moves the cusp angle of the near field by
< 0.1 degree and the track wavelength by < 0.1 %.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


def _fft_size(length: float, spacing: float) -> int:
    n = int(math.ceil(length / spacing))
    return 1 << max(4, (n - 1).bit_length())  # a power of two


def _response(kx, k_abs, speed: float, depth: float, g: float, rho: float, mu: float, p_hat):
    kappa = k_abs * np.tanh(k_abs * depth) if math.isfinite(depth) else k_abs
    den = g * kappa + (1j * speed * kx + mu) ** 2
    zero = k_abs == 0.0
    den[zero] = 1.0
    out = -(p_hat / rho) * kappa / den
    out[zero] = 0.0  # the mean level (the patch's static depression integrates to a level shift)
    return out


def patch_elevation(xs, ys, *, speed: float, radius: float, p0: float, x0: float, y0: float = 0.0,
                    depth: float = math.inf, rho: float = 1000.0, g: float = 9.81, dim: int = 3,
                    damping: float = 0.005, wavelengths: float = 128.0) -> np.ndarray:
    """eta [m] of linear theory on the uniform grid xs (n_x,) x ys (n_y,) [m] (3D) or at xs (2D).

    speed U [m/s], radius b [m] and amplitude p0 [Pa] of p0 exp(-r^2/b^2) centred at (x0, y0);
    damping: the Rayleigh damping mu in units of U k0 (k0 = g/U^2); wavelengths: the periodic
    grid's length in 2 pi/k0 (it must hold many e-folding lengths U/(2 mu) of the train)."""
    xs = np.asarray(xs, dtype=float)
    lam = 2.0 * math.pi * speed**2 / g
    mu = damping * speed * g / speed**2
    hx = float(xs[1] - xs[0]) if xs.size > 1 else lam / 32
    spacing = min(hx, lam / 16)
    step = max(1, int(round(hx / spacing)))  # the FFT grid refines the output grid by an integer factor
    spacing = hx / step
    nx = _fft_size(max(wavelengths * lam, 2.0 * (xs[-1] - xs[0]) + 8 * lam), spacing)
    # grid origin: an output sample, with a quarter of the grid upstream of the output range
    x_start = xs[0] - (nx // 4) * spacing
    kx = 2.0 * math.pi * np.fft.fftfreq(nx, spacing)
    if dim == 2:
        p_hat = p0 * math.sqrt(math.pi) * radius * np.exp(-(kx * radius) ** 2 / 4.0) / spacing
        p_hat = p_hat * np.exp(-1j * kx * (x0 - x_start))
        eta = np.real(np.fft.ifft(_response(kx, np.abs(kx), speed, depth, g, rho, mu, p_hat)))
        idx = nx // 4 + step * np.arange(xs.size)
        return eta[idx]
    grid = SpectralGrid.around(xs, ys, y0, lam, wavelengths)
    p_hat = p0 * math.pi * radius**2 * np.exp(-(grid.k_abs * radius) ** 2 / 4.0) / grid.cell
    p_hat = p_hat * grid.shift(x0, y0)
    return grid.on_output(np.real(np.fft.ifft2(_response(grid.kx, grid.k_abs, speed, depth, g, rho, mu, p_hat))))


@dataclass(frozen=True)
class SpectralGrid:
    """The periodic grid a steady wave field is synthesised on by a 2D FFT: it refines the output
    grid xs x ys by integer factors to at most lambda/16, holds ``wavelengths`` wavelengths along
    x (a quarter of them upstream of the output) and the output's span plus 4 lambda on each
    side of y0 across."""

    kx: np.ndarray  # (nx, ny) wave numbers
    ky: np.ndarray
    k_abs: np.ndarray
    x_start: float
    y_start: float
    cell: float  # the FFT grid's cell area
    ix: np.ndarray  # the output samples on the FFT grid
    iy: np.ndarray

    @classmethod
    def around(cls, xs, ys, y0: float, lam: float, wavelengths: float) -> "SpectralGrid":
        xs, ys = np.asarray(xs, dtype=float), np.asarray(ys, dtype=float)
        hx = float(xs[1] - xs[0]) if xs.size > 1 else lam / 32
        step = max(1, int(round(hx / min(hx, lam / 16))))
        spacing = hx / step
        nx = _fft_size(max(wavelengths * lam, 2.0 * (xs[-1] - xs[0]) + 8 * lam), spacing)
        x_start = xs[0] - (nx // 4) * spacing
        hy = float(ys[1] - ys[0]) if ys.size > 1 else hx
        stepy = max(1, int(round(hy / spacing)))
        spacing_y = hy / stepy
        half_span = max(abs(ys[0] - y0), abs(ys[-1] - y0)) + 4 * lam
        ny = _fft_size(max(2.0 * half_span, 0.25 * wavelengths * lam), spacing_y)
        y_start = ys[0] - (ny // 2) * spacing_y
        kx = 2.0 * math.pi * np.fft.fftfreq(nx, spacing)
        ky = 2.0 * math.pi * np.fft.fftfreq(ny, spacing_y)
        KX, KY = np.meshgrid(kx, ky, indexing="ij")
        return cls(KX, KY, np.hypot(KX, KY), x_start, y_start, spacing * spacing_y,
                   nx // 4 + step * np.arange(xs.size), ny // 2 + stepy * np.arange(ys.size))

    def shift(self, x0: float, y0: float) -> np.ndarray:
        """The phase that puts a transform about (x0, y0) onto the grid's origin."""
        return np.exp(-1j * (self.kx * (x0 - self.x_start) + self.ky * (y0 - self.y_start)))

    def on_output(self, field: np.ndarray) -> np.ndarray:
        return field[np.ix_(self.ix, self.iy)]
