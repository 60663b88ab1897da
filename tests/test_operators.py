"""Exact identities of the discrete operators (METHOD.md 9.0)."""

from __future__ import annotations

import numpy as np
import pytest

from helpers import interior_mask, lattice_setup
from shipsph.gather import compute_fluid_rates, compute_gradients, renormalisation_matrix

DX = 0.1


@pytest.mark.parametrize("dim", [2, 3])
def test_b_is_identity_in_the_bulk(dim):
    n_side = 14 if dim == 3 else 24
    st, cells, k, sp, prm = lattice_setup(n_side, dim, DX)
    vol = st["m"] / st["rho"]
    B = renormalisation_matrix(st.state, vol, cells, prm)
    bulk = interior_mask(st, n_side, DX, dim, k.radius + 1e-9)
    assert bulk.sum() > 8
    eye = np.array([1, 0, 0, 1, 0, 1.0]) if dim == 3 else np.array([1, 0, 0, 0, 0, 1.0])
    rows = [0, 1, 2, 3, 4, 5] if dim == 3 else [0, 2, 5]
    err = np.abs(B[rows][:, bulk] - eye[rows, None])
    assert err.max() < 3e-3


@pytest.mark.parametrize("dim", [2, 3])
def test_renormalised_gradient_exact_for_linear_field_on_truncated_support(dim):
    n_side = 10 if dim == 3 else 20
    st, cells, k, sp, prm = lattice_setup(n_side, dim, DX, jitter=0.1)
    slope = np.array([0.3, -0.7 if dim == 3 else 0.0, 1.9])
    st["rho"][:] = 1000.0 + slope @ st.positions
    vol = st["m"] / st["rho"]
    grad, lmin = np.zeros((3, st.n)), np.zeros(st.n)
    compute_gradients(st.state, vol, cells, prm, grad, lmin)
    ok = lmin > sp.lmin_min  # not guarded: includes surface and corner particles
    assert (~interior_mask(st, n_side, DX, dim, k.radius))[ok].sum() > 20  # truncated stencils tested
    np.testing.assert_allclose(grad[:, ok], np.broadcast_to(slope[:, None], grad[:, ok].shape), atol=1e-9)


def _random_state(dim, seed=5):
    st, cells, k, sp, prm = lattice_setup(9 if dim == 3 else 18, dim, DX, jitter=0.2, seed=seed)
    rng = np.random.default_rng(seed)
    st["rho"][:] = 1000.0 * (1 + 0.01 * rng.standard_normal(st.n))
    st.velocities[...] = rng.standard_normal((3, st.n)) * np.array([[1], [1 if dim == 3 else 0], [1]])
    return st, cells, k, sp, prm


def _fluid_rates(st, cells, sp, prm):
    """Both passes on the store's state: (vol, drho, gradp, visc)."""
    vol = st["m"] / st["rho"]
    p = sp.c0**2 * (st["rho"] - sp.rho0)
    grad, lmin = np.zeros((3, st.n)), np.zeros(st.n)
    compute_gradients(st.state, vol, cells, prm, grad, lmin)
    drho, gradp, visc = np.zeros(st.n), np.zeros((3, st.n)), np.zeros((3, st.n))
    compute_fluid_rates(st.state, vol, p, grad, cells, prm, drho, gradp, visc)
    return vol, drho, gradp, visc


@pytest.mark.parametrize("dim", [2, 3])
def test_density_diffusion_sums_to_zero(dim):
    """sum_i V_i D_i = 0 (the delta term only redistributes density)."""
    st, cells, k, sp, prm = _random_state(dim)
    st.velocities[...] = 0.0
    vol, drho, _, _ = _fluid_rates(st, cells, sp, prm)
    assert np.abs(drho).max() > 0
    assert abs(np.dot(vol, drho)) < 1e-12 * np.dot(vol, np.abs(drho))


@pytest.mark.parametrize("dim", [2, 3])
def test_fluid_forces_conserve_momentum(dim):
    st, cells, k, sp, prm = _random_state(dim)
    _, _, gradp, visc = _fluid_rates(st, cells, sp, prm)
    m, rho = st["m"], st["rho"]
    f_p = -m * gradp / rho
    f_v = m * visc
    for f in (f_p, f_v):
        scale = np.abs(f).sum()
        assert scale > 0
        assert np.abs(f.sum(axis=1)).max() < 1e-12 * scale


def test_viscosity_decelerates_approaching_particle_and_ignores_translation():
    st, cells, k, sp, prm = lattice_setup(12, 2, DX)
    vol = st["m"] / st["rho"]
    p = np.zeros(st.n)
    grad = np.zeros((3, st.n))
    centre = int(np.argmin(np.sum((st.positions - np.array([[0.6], [0], [0.6]])) ** 2, axis=0)))
    drho, gradp, visc = np.zeros(st.n), np.zeros((3, st.n)), np.zeros((3, st.n))
    st.velocities[0, :] = 0.7  # uniform translation
    compute_fluid_rates(st.state, vol, p, grad, cells, prm, drho, gradp, visc)
    assert np.abs(visc).max() < 1e-12
    st.velocities[...] = 0.0
    st.velocities[0, centre] = 1.0  # moving towards its resting neighbours at +x
    compute_fluid_rates(st.state, vol, p, grad, cells, prm, drho, gradp, visc)
    assert visc[0, centre] < 0.0
