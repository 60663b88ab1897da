"""Kernel description and compiled dispatch."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from shipsph.backend import device
from shipsph.kernels import gaussian, wendland

GAUSSIAN = 0
WENDLAND = 1
_MODULES = {GAUSSIAN: gaussian, WENDLAND: wendland}
NAMES = {"gaussian": GAUSSIAN, "wendland": WENDLAND}


@device
def kernel_wf(kid, r2, inv_h2, c):
    """(W, F = -W'/r) of kernel ``kid`` at squared distance r2 (inside the support)."""
    if kid == WENDLAND:
        return wendland.w_f(r2, inv_h2, c)
    return gaussian.w_f(r2, inv_h2, c)


@dataclass(frozen=True)
class Kernel:
    """A radial kernel with its numbers.

    kid: GAUSSIAN or WENDLAND; h: smoothing length [m]; dim: 2 or 3;
    radius: support R = kappa h [m]; c: normalisation constant [m^-dim].
    ``h_ref`` = R/3 is the Gaussian-equivalent h used by every h-scaled
    coefficient (delta h c0, alpha h c0, CFL; METHOD.md 1.2 equivalence rule).
    """

    kid: int
    h: float
    dim: int

    @property
    def name(self) -> str:
        return "gaussian" if self.kid == GAUSSIAN else "wendland"

    @property
    def kappa(self) -> float:
        return _MODULES[self.kid].SUPPORT

    @property
    def radius(self) -> float:
        return self.kappa * self.h

    @property
    def h_ref(self) -> float:
        return self.radius / 3.0

    @property
    def c(self) -> float:
        return _MODULES[self.kid].normalisation(self.h, self.dim)

    @property
    def f_scale(self) -> float:
        """F = f_scale * shape(q): 2 C / h^2 (Gaussian: F = 2 C exp(-q^2) / h^2), 5 C / h^2
        (Wendland: F = 5 C (1 - q/2)^3 / h^2); the mixed-precision passes' constant."""
        return (2.0 if self.kid == GAUSSIAN else 5.0) * self.c / (self.h * self.h)

    @property
    def inv_h2(self) -> float:
        return 1.0 / (self.h * self.h)

    def w(self, r):
        """W(r) for an array of distances (numpy, host side)."""
        return kernel_w(self, np.asarray(r, dtype=float))

    def f(self, r):
        """F(r) = -W'(r)/r for an array of distances (numpy, host side)."""
        return kernel_f(self, np.asarray(r, dtype=float))

    def mass_within_table(self, n: int = 4097):
        """Kernel mass inside radius s, M(s) = Omega_d int_0^s t^(d-1) W dt, on s in [0, R].

        Returned as (s, M). Used for the geometric gamma by boundary quadrature
        (METHOD.md 2.4 R1): G(s) = (M(s) - 1) / (Omega_d s^d).
        """
        s = np.linspace(0.0, self.radius, n)
        fine = np.linspace(0.0, self.radius, 64 * (n - 1) + 1)
        omega = 2.0 * math.pi if self.dim == 2 else 4.0 * math.pi
        integrand = omega * fine ** (self.dim - 1) * self.w(fine)
        cum = np.concatenate(
            [[0.0], np.cumsum(0.5 * (integrand[1:] + integrand[:-1]) * np.diff(fine))]
        )
        return s, cum[::64].copy()


def make_kernel(name: str, h: float, dim: int) -> Kernel:
    if name not in NAMES:
        raise ValueError(f"unknown kernel {name!r}; expected one of {sorted(NAMES)}")
    if dim not in (2, 3):
        raise ValueError(f"dimension must be 2 or 3, got {dim}")
    return Kernel(NAMES[name], float(h), int(dim))


def kernel_w(k: Kernel, r):
    q = r / k.h
    if k.kid == GAUSSIAN:
        return np.where(q <= 3.0, k.c * (np.exp(-q * q) - gaussian.E9), 0.0)
    t = np.clip(1.0 - 0.5 * q, 0.0, None)
    return k.c * t**4 * (2.0 * q + 1.0)


def kernel_f(k: Kernel, r):
    q = r / k.h
    if k.kid == GAUSSIAN:
        return np.where(q <= 3.0, 2.0 * k.c * np.exp(-q * q) / k.h**2, 0.0)
    t = np.clip(1.0 - 0.5 * q, 0.0, None)
    return 5.0 * k.c * t**3 / k.h**2
