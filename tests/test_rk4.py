"""RK4 is fourth-order on an ODE."""

from __future__ import annotations

import math

import numpy as np

from shipsph.integrate import RK4


class Oscillator:
    """y'' = -y written as a first-order system; exact solution (cos t, -sin t)."""

    def __init__(self):
        self.state = np.array([[1.0], [0.0]])

    def rates(self, t, state, out):
        out[0] = state[1]
        out[1] = -state[0] + 0.0 * t

    def accept_stage(self, state, start):
        return True


def _error(n_steps: int, t_end: float = 2.0) -> float:
    sys = Oscillator()
    rk = RK4()
    dt = t_end / n_steps
    for k in range(n_steps):
        assert rk.step(sys, k * dt, dt)
    return abs(sys.state[0, 0] - math.cos(t_end))


def test_rk4_converges_at_fourth_order():
    errs = [_error(n) for n in (10, 20, 40)]
    orders = [math.log2(errs[i] / errs[i + 1]) for i in range(2)]
    assert all(3.9 < q < 4.1 for q in orders), orders


def test_rejected_stage_restores_the_state():
    class Refuse(Oscillator):
        def accept_stage(self, state, start):
            return False

    s = Refuse()
    before = s.state.copy()
    assert not RK4().step(s, 0.0, 0.1)
    np.testing.assert_array_equal(s.state, before)
