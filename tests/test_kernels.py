"""Kernel normalisation and derivatives (METHOD.md 1.2) to 1e-10."""

from __future__ import annotations

import math

import numpy as np
import pytest

from shipsph.kernels import make_kernel

TOL = 1e-10


def radial_integral(k, f, n=400):
    """int over the ball of radius R of f(r) dV, by Gauss-Legendre on 16 sub-intervals."""
    x, w = np.polynomial.legendre.leggauss(n)
    edges = np.linspace(0.0, k.radius, 17)
    total = 0.0
    for a, b in zip(edges[:-1], edges[1:]):
        r = 0.5 * (b - a) * x + 0.5 * (b + a)
        shell = 2 * math.pi * r if k.dim == 2 else 4 * math.pi * r * r
        total += 0.5 * (b - a) * np.sum(w * shell * f(r))
    return total


@pytest.mark.parametrize("name", ["gaussian", "wendland"])
@pytest.mark.parametrize("dim", [2, 3])
def test_kernel_integrates_to_one(name, dim):
    k = make_kernel(name, 0.013, dim)
    assert abs(radial_integral(k, k.w) - 1.0) < TOL


@pytest.mark.parametrize("name", ["gaussian", "wendland"])
@pytest.mark.parametrize("dim", [2, 3])
def test_f_is_minus_w_prime_over_r(name, dim):
    k = make_kernel(name, 0.5, dim)
    r = np.linspace(0.05, 0.98, 200) * k.radius
    d = 1e-4 * k.h

    def central(step):
        return (k.w(r + step) - k.w(r - step)) / (2 * step)

    wprime = (4 * central(d / 2) - central(d)) / 3  # Richardson: O(d^4)
    peak = k.f(np.array([0.0]))[0] * k.h
    assert np.max(np.abs(-wprime / r - k.f(r))) * k.h < TOL * peak


def test_gaussian_constants_match_method():
    assert make_kernel("gaussian", 1.0, 2).c == pytest.approx(0.318703, abs=1e-6)
    assert make_kernel("gaussian", 1.0, 3).c == pytest.approx(0.180118, abs=1e-6)


def test_compiled_kernel_matches_host():
    from shipsph.backend import serial
    from shipsph.kernels import kernel_wf

    @serial
    def evaluate(kid, r2, inv_h2, c, w_out, f_out):
        for i in range(r2.size):
            w_out[i], f_out[i] = kernel_wf(kid, r2[i], inv_h2, c)

    for name in ("gaussian", "wendland"):
        k = make_kernel(name, 0.3, 3)
        r = np.linspace(0, 0.999 * k.radius, 101)
        w, f = np.empty_like(r), np.empty_like(r)
        evaluate(k.kid, r * r, k.inv_h2, k.c, w, f)
        np.testing.assert_allclose(w, k.w(r), rtol=1e-13, atol=1e-14 * k.c)
        np.testing.assert_allclose(f, k.f(r), rtol=1e-13, atol=1e-14 * k.c)


def test_exp_neg_polynomial_matches_exp_over_the_support():
    """The vectorisable exp(-x) of the Gaussian pair loops, against math.exp on [0, 9]:
    relative error below 5e-14 (the rounding of its five squarings)."""
    import math

    from numba import njit

    from shipsph.kernels.gaussian import exp_neg

    f = njit(lambda xs: np.array([exp_neg(x) for x in xs]))
    x = np.linspace(0.0, 9.0, 90001)
    want = np.array([math.exp(-v) for v in x])
    assert np.max(np.abs(f(x) / want - 1.0)) < 5e-14
    assert f(np.array([12.0]))[0] == f(np.array([9.0]))[0]  # clipped beyond the support
