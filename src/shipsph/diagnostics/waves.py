"""Wave measurements on elevation fields eta(x, y) (METHOD.md 4.2, 9.5).

``WaveField`` averages eta over a time window and keeps the RMS of the fluctuation (the
uncertainty band of a steady pattern); ``wave_cut`` samples a field along y = const (a
longitudinal cut, as the towing-tank probes record it); ``wavelength`` measures the
wavelength of a cut from its zero crossings; ``cusp_angle`` fits the locus of the largest
|eta| of the divergent waves through the source point (the Kelvin half-angle).
"""

from __future__ import annotations

import math

import numpy as np


class WaveField:
    """Running mean and RMS fluctuation of eta on a fixed grid (NaN samples are skipped)."""

    def __init__(self, xs, ys):
        self.xs, self.ys = np.asarray(xs, dtype=float), np.asarray(ys, dtype=float)
        shape = (self.xs.size, self.ys.size)
        self.count = np.zeros(shape)
        self.sum = np.zeros(shape)
        self.sum2 = np.zeros(shape)
        self.times: list[float] = []

    def add(self, eta: np.ndarray, time: float) -> None:
        eta = np.asarray(eta, dtype=float).reshape(self.count.shape)
        ok = np.isfinite(eta)
        self.count += ok
        self.sum += np.where(ok, eta, 0.0)
        self.sum2 += np.where(ok, eta * eta, 0.0)
        self.times.append(float(time))

    @property
    def mean(self) -> np.ndarray:
        with np.errstate(invalid="ignore", divide="ignore"):
            return np.where(self.count > 0, self.sum / self.count, np.nan)

    @property
    def rms(self) -> np.ndarray:
        """RMS of eta - mean over the window."""
        with np.errstate(invalid="ignore", divide="ignore"):
            var = np.where(self.count > 0, self.sum2 / self.count, np.nan) - self.mean**2
        return np.sqrt(np.maximum(var, 0.0))


def wave_cut(xs, ys, field: np.ndarray, y: float) -> np.ndarray:
    """field (len(xs), len(ys)) sampled along y = const, linear between grid rows."""
    ys = np.asarray(ys, dtype=float)
    field = np.asarray(field, dtype=float).reshape(len(xs), ys.size)
    if ys.size == 1:
        return field[:, 0].copy()
    j = int(np.clip(np.searchsorted(ys, y) - 1, 0, ys.size - 2))
    w = (y - ys[j]) / (ys[j + 1] - ys[j])
    return (1.0 - w) * field[:, j] + w * field[:, j + 1]


def zero_crossings(x, eta, direction: int = 0) -> np.ndarray:
    """x positions where eta changes sign (linear interpolation), NaN gaps skipped;
    direction +1: upward crossings only, -1: downward only, 0: both."""
    x, eta = np.asarray(x, dtype=float), np.asarray(eta, dtype=float)
    ok = np.isfinite(eta)
    x, eta = x[ok], eta[ok]
    s = np.signbit(eta)
    i = np.flatnonzero(s[1:] != s[:-1])
    if direction:
        i = i[(eta[i + 1] > eta[i]) == (direction > 0)]
    return x[i] - eta[i] * (x[i + 1] - x[i]) / (eta[i + 1] - eta[i])


def wavelength(x, eta, x_min: float = -math.inf, x_max: float = math.inf) -> tuple[float, int]:
    """(wavelength, whole waves used) of a cut between x_min and x_max: the mean spacing of
    successive upward zero crossings of eta minus its mean, averaged with that of the
    downward ones. Crossings of one direction are a whole wave apart whatever offset the
    mean leaves, so a window that is not a whole number of waves does not bias the result.
    NaN when fewer than two crossings of each direction are found."""
    x, eta = np.asarray(x, dtype=float), np.asarray(eta, dtype=float)
    sel = (x >= x_min) & (x <= x_max)
    e = eta[sel] - np.nanmean(eta[sel])
    spans, waves = [], 0
    for direction in (1, -1):
        z = zero_crossings(x[sel], e, direction)
        if z.size < 2:
            return math.nan, 0
        spans.append((z[-1] - z[0]) / (z.size - 1))
        waves += z.size - 1
    return float(np.mean(spans)), int(waves // 2)


def cusp_angle(xs, ys, field: np.ndarray, x0: float, y0: float, x_min: float, x_max: float,
               y_min: float = 0.0, envelope: float = 0.0) -> tuple[float, np.ndarray, np.ndarray]:
    """(half-angle [deg], xs used, y of max |eta|) of the line through (x0, y0) fitted (least
    squares through that point) to the lateral position of the largest |eta| at each x in
    [x_min, x_max], ignoring y < y_min (the transverse waves along the track). ``envelope``
    [m] > 0 first replaces |eta| by its maximum over |x' - x| <= envelope (half a wavelength:
    the wave envelope), so the peak follows the cusp line instead of the phase of the crests."""
    xs, ys = np.asarray(xs, dtype=float), np.asarray(ys, dtype=float)
    f = np.abs(np.nan_to_num(np.asarray(field, dtype=float).reshape(xs.size, ys.size)))
    if envelope > 0:
        half = max(1, int(round(envelope / (xs[1] - xs[0]))))
        pad = np.pad(f, ((half, half), (0, 0)), mode="edge")
        f = np.max(np.stack([pad[i:i + xs.size] for i in range(2 * half + 1)]), axis=0)
    sel = np.flatnonzero((xs >= x_min) & (xs <= x_max))
    lateral = ys >= y_min
    y_peak = np.array([ys[lateral][np.argmax(f[i, lateral])] for i in sel])
    dxs, dys = xs[sel] - x0, y_peak - y0
    slope = float(np.dot(dxs, dys) / np.dot(dxs, dxs))
    return math.degrees(math.atan(slope)), xs[sel], y_peak
